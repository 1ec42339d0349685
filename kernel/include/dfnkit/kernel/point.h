#pragma once
/// \file point.h
/// Plain double coordinates: what a mesh stores, what predicates take.

#include <array>
#include <cmath>

namespace dfn::kernel {

/// A point (or vector) of IEEE doubles. Node coordinates are set once and never moved.
struct Point3 {
  double x = 0, y = 0, z = 0;

  /// Coordinate by axis: 0 = x, 1 = y, 2 = z.
  constexpr double operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
  friend constexpr bool operator==(const Point3& a, const Point3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend constexpr bool operator!=(const Point3& a, const Point3& b) { return !(a == b); }
};

/// True when all three coordinates are finite (no NaN, no infinity).
inline bool is_finite(const Point3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Inexact vector helpers, for measures and reports only; never for decisions.
inline Point3 sub_inexact(const Point3& a, const Point3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline double dot_inexact(const Point3& a, const Point3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Point3 cross_inexact(const Point3& a, const Point3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm_inexact(const Point3& a) { return std::sqrt(dot_inexact(a, a)); }
inline double distance_inexact(const Point3& a, const Point3& b) { return norm_inexact(sub_inexact(a, b)); }

}  // namespace dfn::kernel
