#pragma once
/// \file polygon_area.h
/// The area of a fracture polygon inside a tetrahedron: the measure behind "how much of
/// this fracture lies inside the domain", against which a meshed surface is compared.
///
/// Every decision is exact: the side of each tetrahedron vertex against the polygon's
/// canonical plane, which tetrahedron edges the plane crosses, and, in the polygon's
/// projection (the coordinates other than FracturePolygon::projection_axis, where the
/// polygon is its input doubles), which parts of the section lie inside the polygon. The
/// clipped section is built in exact rationals when the polygon's boundary crosses it;
/// when the tetrahedron's projection lies strictly inside the polygon, the section is the
/// whole cut and its area needs no clipping. Only the area itself is rounded.

#include <cstdint>

#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

/// How the polygon's plane meets a closed tetrahedron.
enum class SectionKind : std::uint8_t {
  Empty,     ///< not at all, or at a vertex or an edge only (no area); also a flat tetrahedron
  Crossing,  ///< through its interior: the section is a triangle or a quadrilateral
  InFace,    ///< the plane contains one of its faces (three vertices exactly on the plane)
};

const char* to_string(SectionKind k);

/// The polygon inside a tetrahedron.
struct TetrahedronSection {
  SectionKind kind = SectionKind::Empty;
  /// For InFace: the side of the plane the tetrahedron lies on (its fourth vertex's side),
  /// Above or Below. On otherwise.
  Side side = Side::On;
  /// Area of the polygon intersected with the closed tetrahedron (for InFace: with that
  /// face), rounded once; 0 for Empty.
  double area = 0;
};

/// The polygon (its lifted corners) intersected with the closed tetrahedron (a, b, c, d), in
/// any orientation. A polygon lying in a face of a tetrahedron meets both tetrahedra that
/// share the face: callers that sum over a mesh count it once by the side (see
/// dfnkit/mesh/polygon_area_in_mesh.h).
TetrahedronSection polygon_in_tetrahedron(const FracturePolygon& polygon, const Point3& a, const Point3& b,
                                          const Point3& c, const Point3& d);

/// Area of the polygon (rounded): the area of its lifted corners.
double polygon_area_inexact(const FracturePolygon& polygon);
/// Perimeter of the polygon's input corners (rounded).
double polygon_perimeter_inexact(const FracturePolygon& polygon);

}  // namespace dfn::kernel
