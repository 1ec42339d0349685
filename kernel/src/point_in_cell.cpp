#include "dfnkit/kernel/point_in_cell.h"

#include "dfnkit/kernel/orient.h"

namespace dfn::kernel {

const char* to_string(CellLocation l) {
  switch (l) {
    case CellLocation::Outside: return "outside";
    case CellLocation::Interior: return "interior";
    case CellLocation::OnFace: return "on face";
    case CellLocation::OnEdge: return "on edge";
    case CellLocation::OnVertex: return "on vertex";
  }
  return "?";
}

CellLocation locate_in_convex_cell(std::span<const CellFacet> facets, const Point3& q) {
  int planes_through_q = 0;
  for (const CellFacet& f : facets) {
    const Sign s = orient3d(f.a, f.b, f.c, q);
    if (s == Sign::Positive) return CellLocation::Outside;
    // orient3d is Zero for every point when the facet's points are on one line: asked only then.
    if (s == Sign::Zero && !are_collinear(f.a, f.b, f.c)) ++planes_through_q;
  }
  switch (planes_through_q) {
    case 0: return CellLocation::Interior;
    case 1: return CellLocation::OnFace;
    case 2: return CellLocation::OnEdge;
    default: return CellLocation::OnVertex;
  }
}

}  // namespace dfn::kernel
