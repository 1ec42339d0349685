#pragma once
/// \file point_in_cell.h
/// Exact location of a point relative to a convex cell given by the planes of its facets
/// (a coarse mesh element, say), from orient3d signs of the input doubles.

#include <cstdint>
#include <span>

#include "dfnkit/kernel/point.h"

namespace dfn::kernel {

/// Where a point lies relative to a closed convex cell.
enum class CellLocation : std::uint8_t {
  Outside,   ///< strictly beyond the plane of some facet
  Interior,  ///< strictly inside the plane of every facet
  OnFace,    ///< on the plane of exactly one facet, inside the others: in that facet
  OnEdge,    ///< on the planes of exactly two: in the relative interior of their common edge
  OnVertex,  ///< on the planes of three or more: at a vertex
};

const char* to_string(CellLocation l);

/// A facet of a convex cell: three points of it, not on one line, ordered so that the normal
/// (b - a) x (c - a) points out of the cell (orient3d(a, b, c, p) is Negative for p inside).
struct CellFacet {
  Point3 a, b, c;
};

/// Exact location of q relative to the intersection of the closed inner half-spaces of the
/// facets' planes. A facet whose three points are on one line has no plane: it bounds nothing
/// and is skipped. OnFace, OnEdge and OnVertex name the face, edge and vertex of a convex
/// polyhedron when the facets are its faces with each plane listed once (a face split into
/// coplanar triangles must be listed once); for other lists they count the planes through q
/// (one, two, three or more). No facets: every point is Interior.
CellLocation locate_in_convex_cell(std::span<const CellFacet> facets, const Point3& q);

}  // namespace dfn::kernel
