#pragma once
/// \file triangle_pair.h
/// How two triangles of a surface meet, decided exactly: only where faces of one surface may
/// meet (shared corners, a shared edge), or anywhere else. The mesher uses it to accept a
/// piece of fracture surface inside a polyhedron only when it crosses nothing of the shell.

#include <cstdint>

#include "dfnkit/kernel/point.h"

namespace dfn::kernel {

enum class TrianglePairContact : std::uint8_t {
  Apart,        ///< no common point
  Shared,       ///< common points only at the corners they share, or along their shared edge
  Overlapping,  ///< a common point anywhere else: they cross, touch, or lie on each other
};
const char* to_string(TrianglePairContact c);

/// The contact of the closed triangles (a0, a1, a2) and (b0, b1, b2). Corners with equal
/// coordinates are shared. Two triangles with one shared corner v overlap exactly when the
/// edge of one opposite v meets the other (their intersection is convex and contains v, so
/// any other common point makes an extreme point on such an edge); with a shared edge, when
/// they are coplanar with their third corners on the same side of it; with three, always.
/// Precondition: neither triangle is flat (collinear corners).
TrianglePairContact triangle_pair_contact(const Point3& a0, const Point3& a1, const Point3& a2, const Point3& b0,
                                          const Point3& b1, const Point3& b2);

}  // namespace dfn::kernel
