#pragma once
/// \file quad_diagonals.h
/// Which diagonals of a quadrilateral, projected on a coordinate plane, split it into two
/// triangles that keep its orientation, decided exactly from orientation signs.

#include <cstdint>

#include "dfnkit/kernel/point.h"

namespace dfn::kernel {

/// The diagonals of the quadrilateral (p0, p1, p2, p3) along which it splits into two
/// triangles of one and the same non-zero orientation in the projection.
enum class QuadDiagonals : std::uint8_t {
  None,    ///< neither: the projected loop crosses itself or degenerates
  First,   ///< only p0-p2: triangles (p0, p1, p2) and (p0, p2, p3)
  Second,  ///< only p1-p3: triangles (p1, p2, p3) and (p1, p3, p0)
  Both,    ///< both (a strictly convex projection)
};

const char* to_string(QuadDiagonals d);

/// The diagonals of (p0, p1, p2, p3) projected along coordinate axis `axis` (0, 1 or 2): the
/// projection keeps coordinates (axis + 1) % 3 and (axis + 2) % 3, in that order. Diagonal
/// p0-p2 is valid when orient2d(p0, p1, p2) and orient2d(p0, p2, p3) are equal and non-zero,
/// that is when p1 and p3 lie strictly on opposite sides of the line through p0 and p2;
/// likewise p1-p3. Degenerate cases: three corners on a line, or two corners equal, in the
/// projection make a zero sign, and the diagonals it involves are not valid; a loop that
/// crosses itself in the projection (a bow tie) has None. A concave projection has the
/// diagonal from its reflex corner only. Precondition: 0 <= axis <= 2.
QuadDiagonals projected_quad_diagonals(const Point3& p0, const Point3& p1, const Point3& p2,
                                       const Point3& p3, int axis);

/// True for First and Both: diagonal p0-p2 is valid.
constexpr bool has_first(QuadDiagonals d) { return d == QuadDiagonals::First || d == QuadDiagonals::Both; }
/// True for Second and Both: diagonal p1-p3 is valid.
constexpr bool has_second(QuadDiagonals d) { return d == QuadDiagonals::Second || d == QuadDiagonals::Both; }

}  // namespace dfn::kernel
