// Fractures that cross no rib of the mesh (thesis chapter 5, first limitation): exact point
// location in polyhedra and the polyhedra such a fracture's surface goes through.
#include "dfnkit/mesher/small_fracture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/point_in_triangle.h"
#include "dfnkit/kernel/segment_triangle.h"
#include "insertion_steps.h"

namespace dfn::mesher {
namespace {

using kernel::Point3;
using kernel::Sign;
using kernel::orient3d;

// A shell triangle, oriented so that its right-hand normal points out of the polyhedron.
using Tri = std::array<Index, 3>;

// Ray directions: fixed generic ones, then a deterministic pseudo-random sequence.
Point3 direction(int k) {
  static const Point3 fixed[6] = {{0.5773502691896258, 0.6123724356957945, 0.5400617248673217},
                                  {-0.7071067811865476, 0.3090169943749474, 0.6363961030678927},
                                  {0.2360679774997897, -0.9428090415820634, 0.2357022603955158},
                                  {-0.3819660112501051, -0.4472135954999579, -0.8090169943749475},
                                  {0.8660254037844386, -0.1736481776669303, -0.4694715627858908},
                                  {-0.1545084971874737, 0.9876883405951378, -0.0261769483078731}};
  if (k < 6) return fixed[k];
  std::uint64_t x = 0x9E3779B97F4A7C15ull * std::uint64_t(k + 1);
  auto next = [&] {
    x ^= x >> 33;
    x *= 0xFF51AFD7ED558CCDull;
    x ^= x >> 29;
    return double(x >> 11) / double(1ull << 53) * 2 - 1;
  };
  return {next(), next(), next()};
}

PointLocation parity_location(const SkeletonMesh& m, const std::vector<Tri>& tris, const Point3& q) {
  Point3 lo = m.node(tris[0][0]), hi = lo;
  for (const Tri& t : tris)
    for (Index n : t) {
      const Point3& p = m.node(n);
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
  // On the shell?
  for (const Tri& t : tris) {
    const Point3 &a = m.node(t[0]), &b = m.node(t[1]), &c = m.node(t[2]);
    if (orient3d(a, b, c, q) == Sign::Zero &&
        kernel::locate_in_triangle(a, b, c, q).where != kernel::PolygonLocation::Outside)
      return PointLocation::Boundary;
  }
  // A length that takes the segment's end beyond the bounding box along every direction
  // whose largest component is at least 1/2 (shorter directions are skipped).
  double reach = 1;
  for (int axis = 0; axis < 3; ++axis)
    reach = std::max(reach, std::abs(q[axis] - lo[axis]) + std::abs(q[axis] - hi[axis]) + (hi[axis] - lo[axis]));
  reach *= 4;
  for (int k = 0; k < 64; ++k) {
    const Point3 d = direction(k);
    const double big = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
    if (big < 0.5) continue;
    const Point3 r{q.x + reach * d.x, q.y + reach * d.y, q.z + reach * d.z};
    bool degenerate = false, inside = false;
    for (const Tri& t : tris) {
      const Point3 &a = m.node(t[0]), &b = m.node(t[1]), &c = m.node(t[2]);
      const kernel::SegmentCrossing x = kernel::segment_crosses_triangle(q, r, a, b, c);
      if (x.kind == kernel::CrossingKind::Coplanar) {
        degenerate = true;  // the segment lies in the triangle's plane
        break;
      }
      // q in the plane (but not in the triangle: tested above) or r in it (r is outside the
      // bounding box, so not in the triangle): the segment touches the plane off the triangle.
      if (x.source_side == kernel::Side::On || x.target_side == kernel::Side::On) continue;
      if (x.kind == kernel::CrossingKind::None) continue;  // the line passes beside the triangle
      if (x.kind != kernel::CrossingKind::Interior) {
        degenerate = true;  // through an edge or a vertex
        break;
      }
      inside = !inside;
    }
    if (!degenerate) return inside ? PointLocation::Inside : PointLocation::Outside;
  }
  throw kernel::AssertionError("point location: every ray direction meets an edge of the shell");
}

}  // namespace

PointLocation locate_in_polyhedron(const SkeletonMesh& m, Index p, const Point3& q, bool force_parity) {
  std::vector<OrientedFace> shell;
  std::vector<Tri> tris;
  outward_shell_triangles(m, p, shell, tris);
  // The half-space test needs every quadrilateral exactly planar.
  bool planar = true;
  for (OrientedFace o : shell) {
    const Face& fc = m.face(face_of(o));
    if (fc.corner_count() == 4 &&
        orient3d(m.node(fc.nodes[0]), m.node(fc.nodes[1]), m.node(fc.nodes[2]), m.node(fc.nodes[3])) != Sign::Zero)
      planar = false;
  }
  if (tris.empty()) return PointLocation::Outside;
  if (force_parity || !planar || !m.polyhedron(p).convex) return parity_location(m, tris, q);
  bool on = false;
  for (const Tri& t : tris) {
    const Sign s = orient3d(m.node(t[0]), m.node(t[1]), m.node(t[2]), q);
    if (s == Sign::Positive) return PointLocation::Outside;  // beyond this outward face
    on |= s == Sign::Zero;
  }
  return on ? PointLocation::Boundary : PointLocation::Inside;
}

std::vector<Index> polyhedra_containing(const SkeletonMesh& m, std::span<const Index> candidates, const Point3& q) {
  std::vector<Index> out;
  std::vector<OrientedFace> shell;
  for (Index p : candidates) {
    if (p < 0 || !m.polyhedron(p).alive) continue;
    shell.clear();
    m.youngest_shell(p, shell);
    bool outside = false;
    for (int axis = 0; axis < 3 && !outside; ++axis) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (OrientedFace o : shell) {
        const Face& fc = m.face(face_of(o));
        for (int k = 0; k < fc.corner_count(); ++k) {
          lo = std::min(lo, m.node(fc.nodes[k])[axis]);
          hi = std::max(hi, m.node(fc.nodes[k])[axis]);
        }
      }
      outside = q[axis] < lo || q[axis] > hi;  // exact comparisons of doubles
    }
    if (outside) continue;
    if (locate_in_polyhedron(m, p, q) != PointLocation::Outside) out.push_back(p);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace detail {

// The index replaces passes over every straddling rib (docs/mesher.md, "The spatial index"):
// - a face a polygon edge meets has a box that meets the polygon's reach, so the faces
//   around straddling ribs that can be met are the reach's youngest faces with one;
// - the polyhedra around straddling ribs are located only where their shell's box contains
//   the point (polyhedra_containing's own filter), and the index lists every polyhedron
//   whose registered box, which holds its youngest shell, contains it.
std::vector<Index> small_fracture_polyhedra(const SkeletonMesh& m, Fracture& f, Scratch& s) {
  f.no_rib_crossing = true;
  const std::string name = "fracture " + std::to_string(f.index);
  if (f.limit == FractureLimit::Truncated) {
    // Truncation keeps the polyhedra whose cross-section the polygon covers; a polygon that
    // crosses no rib covers none.
    f.warnings.push_back(name +
                         " crosses no rib of the mesh: truncated, it covers no polyhedron's cross-section and is "
                         "left out (use limit recovered or extended to mesh it)");
    return {};
  }
  std::vector<Index> touched, faces;
  // Polyhedra on both sides of the faces the polygon's edges meet.
  reach_faces(m, f, s, faces);
  for (Index g : faces) {
    const Face& fc = m.face(g);
    if (!fc.is_youngest() || !has_straddling_rib(s, fc)) continue;
    if (polygon_edge_crosses_face(m, f.polygon, fc))
      for (Index p : fc.polyhedra)
        if (p >= 0) touched.push_back(p);
  }
  // No face met: the polygon lies inside one polyhedron's closure, or outside the mesh. The
  // candidates are the alive polyhedra around a straddling rib (one of their youngest shell
  // faces has one) whose box may contain the point.
  std::vector<Index> around;
  auto candidates_at = [&](const Point3& q) {
    around.clear();
    std::vector<Index> at;
    s.index->polyhedra_at(q, at);
    std::vector<OrientedFace> shell;
    for (Index p : at) {
      if (!m.polyhedron(p).alive) continue;
      shell.clear();
      m.youngest_shell(p, shell);
      for (OrientedFace o : shell)
        if (has_straddling_rib(s, m.face(face_of(o)))) {
          around.push_back(p);
          break;
        }
    }
    return polyhedra_containing(m, around, q);
  };
  if (touched.empty()) {
    Point3 centroid{0, 0, 0};
    const double n = double(f.polygon.size());
    for (const Point3& p : f.polygon.corners()) centroid = {centroid.x + p.x / n, centroid.y + p.y / n, centroid.z + p.z / n};
    touched = candidates_at(centroid);
    for (std::size_t k = 0; k < f.polygon.size() && touched.empty(); ++k) touched = candidates_at(f.polygon.corner(k));
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  if (touched.empty()) {
    f.warnings.push_back(name + " crosses no rib of the mesh and lies in no polyhedron of it (outside the domain); "
                                "it is left out");
    return {};
  }
  // Their straddling ribs are the intersected ribs; a polyhedron without any is touched by
  // the plane at nodes only and has no cross-section.
  std::vector<Index> kept;
  std::vector<OrientedFace> shell;
  for (Index p : touched) {
    shell.clear();
    m.youngest_shell(p, shell);
    bool any = false;
    for (OrientedFace o : shell) {
      const Face& fc = m.face(face_of(o));
      for (int k = 0; k < fc.corner_count(); ++k)
        if (s.rib_state(fc.ribs[k]) != 0) {
          s.set_rib_state(fc.ribs[k], 2);
          any = true;
        }
    }
    if (any) kept.push_back(p);
  }
  if (kept.empty())
    f.warnings.push_back(name + " crosses no rib of the mesh and its plane cuts no rib of the polyhedra it touches "
                                "(only nodes); it is left out");
  return kept;
}

}  // namespace detail

}  // namespace dfn::mesher
