#pragma once
/// \file generators.h
/// RapidCheck generators for kernel tests: coordinates at every scale, convex polygons placed
/// exactly in 3D (or slightly off their plane), and degenerate points built exactly on planes,
/// edges and corners. Exactness of "built exactly" points is checked with the rational
/// reference (exact_reference.h), never assumed.

#include <rapidcheck.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <ostream>
#include <utility>
#include <vector>

#include "dfnkit/kernel/point.h"
#include "support/exact_reference.h"

namespace dfn::kernel {
/// Printing for RapidCheck counterexamples and Catch messages (all 17 digits).
inline std::ostream& operator<<(std::ostream& os, const Point3& p) {
  const auto old = os.precision(17);
  os << '(' << p.x << ", " << p.y << ", " << p.z << ')';
  os.precision(old);
  return os;
}
}  // namespace dfn::kernel

namespace dfn::testgen {

using dfn::kernel::Point3;
namespace ref = dfn::reference;

/// Uniform integer in [lo, hi] (inclusive), independent of RapidCheck's size; shrinks to lo.
template <class T>
rc::Gen<T> uniform(T lo, T hi) {
  return rc::gen::resize(100, rc::gen::inRange<T>(lo, T(hi + 1)));
}

inline rc::Gen<bool> coin() { return rc::gen::resize(100, rc::gen::arbitrary<bool>()); }

/// x moved by k ulps (k > 0 towards +inf, k < 0 towards -inf).
inline double nudge(double x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, std::numeric_limits<double>::infinity());
  for (; k < 0; ++k) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
  return x;
}

// ----------------------------------------------------------------------------------------
// Coordinates.

/// Integers in [-lim, lim].
inline rc::Gen<double> small_int_coord(int lim = 8) {
  return rc::gen::map(uniform<int>(-lim, lim), [](int k) { return double(k); });
}

/// Dyadic rationals k / 2^j, |k| <= 2^20, j <= 24: few significant bits, exact sums.
inline rc::Gen<double> dyadic_coord() {
  return rc::gen::exec([] {
    const int k = *uniform<int>(-(1 << 20), 1 << 20);
    const int j = *uniform<int>(0, 24);
    return std::ldexp(double(k), -j);
  });
}

/// A full 53-bit mantissa with a binary exponent in [emin, emax] and a random sign.
inline rc::Gen<double> full_mantissa_coord(int emin, int emax) {
  return rc::gen::exec([=] {
    const std::int64_t m = *uniform<std::int64_t>(std::int64_t(1) << 52, (std::int64_t(1) << 53) - 1);
    const int e = *uniform<int>(emin, emax);
    const bool neg = *coin();
    const double v = std::ldexp(double(m), e - 52);
    return neg ? -v : v;
  });
}

/// Ordinary doubles of magnitude about 2^-10 .. 2^10.
inline rc::Gen<double> random_coord() { return full_mantissa_coord(-10, 10); }
/// About 1e300 (2^990 .. 2^1010).
inline rc::Gen<double> huge_coord() { return full_mantissa_coord(990, 1010); }
/// About 1e-300 (2^-1010 .. 2^-990), still normal doubles.
inline rc::Gen<double> tiny_coord() { return full_mantissa_coord(-1010, -990); }

/// Any of the above, or zero.
inline rc::Gen<double> any_scale_coord() {
  return rc::gen::oneOf(small_int_coord(), dyadic_coord(), random_coord(), huge_coord(),
                        tiny_coord(), rc::gen::just(0.0));
}

inline rc::Gen<Point3> point_of(rc::Gen<double> coord) {
  return rc::gen::exec([=] { return Point3{*coord, *coord, *coord}; });
}

/// A point whose three coordinates all come from one scale class.
inline rc::Gen<Point3> point_one_scale() {
  return rc::gen::oneOf(point_of(small_int_coord()), point_of(dyadic_coord()),
                        point_of(random_coord()), point_of(huge_coord()),
                        point_of(tiny_coord()));
}

/// A point whose coordinates each come from any scale class.
inline rc::Gen<Point3> point_mixed_scale() { return point_of(any_scale_coord()); }

/// p with each coordinate moved by up to `max_ulps` ulps.
inline rc::Gen<Point3> ulp_neighbour(Point3 p, int max_ulps = 2) {
  return rc::gen::exec([=] {
    return Point3{nudge(p.x, *uniform<int>(-max_ulps, max_ulps)),
                  nudge(p.y, *uniform<int>(-max_ulps, max_ulps)),
                  nudge(p.z, *uniform<int>(-max_ulps, max_ulps))};
  });
}

/// a + l (b - a) + m (c - a) for dyadic l, m with few bits; the result must be exactly a
/// double, which holds when a, b, c are small integers (checked exactly).
inline Point3 affine_exact(const Point3& a, const Point3& b, const Point3& c, const ref::Q& l,
                           const ref::Q& m) {
  const ref::QPoint qa = ref::to_q(a);
  const ref::QPoint p =
      ref::add(qa, ref::add(ref::scale(l, ref::sub(ref::to_q(b), qa)),
                            ref::scale(m, ref::sub(ref::to_q(c), qa))));
  return ref::exact_double(p);
}

/// A dyadic rational i / 2^j with |i / 2^j| <= range, j <= 8.
inline rc::Gen<ref::Q> dyadic_q(int range = 2) {
  return rc::gen::exec([=] {
    const int j = *uniform<int>(0, 8);
    const int i = *uniform<int>(-(range << j), range << j);
    return ref::Q(ref::Q(i) / ref::Q(1 << j));
  });
}

// ----------------------------------------------------------------------------------------
// Convex polygons.

/// How a 2D polygon is placed in 3D.
enum class Placement {
  AxisAligned,    ///< one coordinate constant: exactly planar
  IntegerPlane,   ///< w = alpha u + beta v + gamma with small integers, exact: planar
  RoundedPlane,   ///< w = alpha u + beta v + gamma with alpha, beta not dyadic, rounded
  Nudged,         ///< exactly planar, then some corners moved by a few ulps off the plane
};

struct PolygonSample {
  std::vector<Point3> corners;
  Placement placement = Placement::AxisAligned;
  int w_axis = 2;  ///< the coordinate that is a function of the other two
};

inline std::ostream& operator<<(std::ostream& os, const PolygonSample& s) {
  os << "placement " << int(s.placement) << " w_axis " << s.w_axis << " corners";
  for (const Point3& p : s.corners) os << ' ' << p;
  return os;
}

/// 2D corners of a convex polygon: points of an ellipse (radii rx, ry, rotated by phi) at
/// n sorted distinct angles out of `slots` equal steps, optionally rounded to multiples of
/// 2^-quantum_bits. Clockwise when `clockwise`. Not checked for convexity here.
inline std::vector<std::pair<double, double>> ellipse_points(const std::vector<int>& slots_used,
                                                            int slots, double cx, double cy,
                                                            double rx, double ry, double phi,
                                                            int quantum_bits, bool clockwise) {
  std::vector<std::pair<double, double>> pts;
  const double two_pi = 6.283185307179586;
  for (int s : slots_used) {
    const double t = two_pi * s / slots;
    const double ex = rx * std::cos(t), ey = ry * std::sin(t);
    double x = cx + ex * std::cos(phi) - ey * std::sin(phi);
    double y = cy + ex * std::sin(phi) + ey * std::cos(phi);
    if (quantum_bits >= 0) {
      x = std::ldexp(std::nearbyint(std::ldexp(x, quantum_bits)), -quantum_bits);
      y = std::ldexp(std::nearbyint(std::ldexp(y, quantum_bits)), -quantum_bits);
    }
    pts.emplace_back(x, y);
  }
  if (clockwise) std::reverse(pts.begin(), pts.end());
  return pts;
}

/// Strictly convex (exactly, in 2D) with distinct corners.
inline bool is_strictly_convex_2d(const std::vector<std::pair<double, double>>& pts) {
  std::vector<Point3> flat;
  for (const auto& [x, y] : pts) flat.push_back({x, y, 0.0});
  if (flat.size() < 3) return false;
  const ref::Polygon poly(flat, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 2);
  return poly.is_strictly_convex();
}

/// n distinct sorted slots out of `slots` (n <= slots). No rejection loop, so shrinking
/// (which drives draws towards their minimum) cannot make it spin: n draws from
/// [0, slots - n], sorted, plus their rank, are strictly increasing.
inline rc::Gen<std::vector<int>> sorted_slots(int n, int slots) {
  return rc::gen::exec([=] {
    std::vector<int> v;
    for (int i = 0; i < n; ++i) v.push_back(*uniform<int>(0, slots - n));
    std::sort(v.begin(), v.end());
    for (int i = 0; i < n; ++i) v[i] += i;
    return v;
  });
}

/// Puts (u, v, w) into 3D with w on axis `w_axis` and (u, v) on the other two, in order
/// (w_axis + 1, w_axis + 2) or swapped.
inline Point3 place(double u, double v, double w, int w_axis, bool swap_uv) {
  double c[3];
  c[w_axis] = w;
  c[(w_axis + 1) % 3] = swap_uv ? v : u;
  c[(w_axis + 2) % 3] = swap_uv ? u : v;
  return {c[0], c[1], c[2]};
}

/// A strictly convex polygon with n in [min_n, max_n] corners placed in 3D as `placement`.
/// `integer` makes every coordinate a small integer (|coordinate| < 2^16); then Nudged and
/// RoundedPlane are not available (they fall back to IntegerPlane).
inline rc::Gen<PolygonSample> convex_polygon(Placement placement, bool integer = false,
                                             int min_n = 3, int max_n = 10) {
  return rc::gen::exec([=] {
    PolygonSample s;
    s.placement = placement;
    if (integer && (placement == Placement::RoundedPlane || placement == Placement::Nudged))
      s.placement = Placement::IntegerPlane;
    std::vector<std::pair<double, double>> pts;
    for (int attempt = 0;; ++attempt) {
      const int n = *uniform<int>(min_n, max_n);
      const int slots = integer ? 24 : 1440;
      const std::vector<int> used = *sorted_slots(n, slots);
      const bool cw = *coin();
      if (integer) {
        const double rx = *uniform<int>(300, 3000), ry = *uniform<int>(300, 3000);
        const double cx = *uniform<int>(-4000, 4000), cy = *uniform<int>(-4000, 4000);
        const double phi = *uniform<int>(0, 359) * 6.283185307179586 / 360;
        pts = ellipse_points(used, slots, cx, cy, rx, ry, phi, 0, cw);
      } else {
        const double rx = std::ldexp(*uniform<int>(64, 1024), -4);
        const double ry = std::ldexp(*uniform<int>(64, 1024), -4);
        const double cx = *dyadic_coord(), cy = *dyadic_coord();
        const double phi = *uniform<int>(0, 359) * 6.283185307179586 / 360;
        // Exactly planar placements need few bits in u, v (exact products below).
        const bool few_bits = s.placement != Placement::RoundedPlane;
        pts = ellipse_points(used, slots, cx, cy, rx, ry, phi, few_bits ? 20 : -1, cw);
      }
      if (is_strictly_convex_2d(pts)) break;
      if (attempt >= 50)  // a generator bug if convex polygons are this rare
        throw rc::GenerationFailure("convex_polygon: no strictly convex sample in 50 tries");
    }
    s.w_axis = *uniform<int>(0, 2);
    const bool swap_uv = *coin();
    double alpha = 0, beta = 0, gamma = 0;
    switch (s.placement) {
      case Placement::AxisAligned:
        gamma = integer ? double(*uniform<int>(-100, 100)) : *dyadic_coord();
        break;
      case Placement::IntegerPlane:
      case Placement::Nudged:
        alpha = *uniform<int>(-4, 4);
        beta = *uniform<int>(-4, 4);
        gamma = *uniform<int>(-100, 100);
        break;
      case Placement::RoundedPlane:
        alpha = *uniform<int>(-40, 40) * 0.1;  // 0.1 is not dyadic: w gets rounded
        beta = *uniform<int>(-40, 40) * 0.1;
        gamma = *random_coord();
        break;
    }
    for (const auto& [u, v] : pts) {
      const double w = alpha * u + beta * v + gamma;
      s.corners.push_back(place(u, v, w, s.w_axis, swap_uv));
    }
    if (s.placement == Placement::Nudged && s.corners.size() > 3) {
      // Move one to all but three corners off the plane by a few ulps along w.
      const int moved = *uniform<int>(1, int(s.corners.size()) - 3);
      for (int i = 0; i < moved; ++i) {
        const std::size_t k = *uniform<std::size_t>(0, s.corners.size() - 1);
        double c[3] = {s.corners[k].x, s.corners[k].y, s.corners[k].z};
        int ulps = *uniform<int>(-4, 4);
        if (ulps == 0) ulps = 1;
        c[s.w_axis] = nudge(c[s.w_axis], ulps);
        s.corners[k] = {c[0], c[1], c[2]};
      }
    }
    return s;
  });
}

/// Any placement, small or full coordinates.
inline rc::Gen<PolygonSample> any_convex_polygon() {
  return rc::gen::oneOf(convex_polygon(Placement::AxisAligned),
                        convex_polygon(Placement::IntegerPlane),
                        convex_polygon(Placement::RoundedPlane),
                        convex_polygon(Placement::Nudged),
                        convex_polygon(Placement::AxisAligned, true),
                        convex_polygon(Placement::IntegerPlane, true));
}

/// Exactly planar, small-integer polygons: exact degenerate points can be built on them.
inline rc::Gen<PolygonSample> integer_convex_polygon(int min_n = 3, int max_n = 10) {
  return rc::gen::oneOf(convex_polygon(Placement::AxisAligned, true, min_n, max_n),
                        convex_polygon(Placement::IntegerPlane, true, min_n, max_n));
}

// ----------------------------------------------------------------------------------------
// Degenerate points for a small-integer polygon (all exact; checked by exact_double).

/// Corner k + t (corner k+1 - corner k) for dyadic t: t in (0, 1) is on edge k, t outside
/// [0, 1] on the edge's line beyond its ends.
inline Point3 on_edge_line(const std::vector<Point3>& corners, std::size_t k, const ref::Q& t) {
  const std::size_t k1 = (k + 1) % corners.size();
  return ref::exact_double(ref::lerp(ref::to_q(corners[k]), ref::to_q(corners[k1]), t));
}

/// A point exactly in the plane of corners 0, 1, 2 of an exactly planar small-integer polygon:
/// interior, outside, on an edge (line), or a corner, chosen at random.
inline rc::Gen<Point3> point_in_plane(std::vector<Point3> corners) {
  return rc::gen::exec([corners] {
    const std::size_t n = corners.size();
    switch (*uniform<int>(0, 4)) {
      case 0: return corners[*uniform<std::size_t>(0, n - 1)];
      case 1: {  // relative interior of an edge
        const int j = *uniform<int>(1, 8);
        const int i = *uniform<int>(1, (1 << j) - 1);
        const ref::Q t = ref::Q(i) / ref::Q(1 << j);
        return on_edge_line(corners, *uniform<std::size_t>(0, n - 1), t);
      }
      case 2: {  // on an edge's line, beyond its ends
        const int j = *uniform<int>(0, 6);
        const int i = *uniform<int>(1, 2 << j);
        ref::Q t = ref::Q(i) / ref::Q(1 << j);
        if (*coin()) t = -t; else t += 1;
        return on_edge_line(corners, *uniform<std::size_t>(0, n - 1), t);
      }
      case 3: {  // a centroid-ish interior point: average of three corners
        const std::size_t a = *uniform<std::size_t>(0, n - 1);
        const std::size_t b = (a + 1 + *uniform<std::size_t>(0, n - 2)) % n;
        std::size_t c = *uniform<std::size_t>(0, n - 1);
        while (c == a || c == b) c = (c + 1) % n;
        const ref::QPoint sum =
            ref::add(ref::to_q(corners[a]), ref::add(ref::to_q(corners[b]), ref::to_q(corners[c])));
        const ref::QPoint p = ref::scale(ref::Q(ref::Q(1) / ref::Q(4)), ref::add(sum, ref::to_q(corners[a])));
        return ref::exact_double(p);  // (2a + b + c) / 4: exact for integers
      }
      default:
        return affine_exact(corners[0], corners[1], corners[2], *dyadic_q(3), *dyadic_q(3));
    }
  });
}

/// A point of the polygon's plane, or a point off it by a small integer vector.
inline rc::Gen<Point3> point_near_plane(std::vector<Point3> corners) {
  return rc::gen::exec([corners] {
    const Point3 p = *point_in_plane(corners);
    if (*coin()) return p;
    return Point3{p.x + *uniform<int>(-3, 3), p.y + *uniform<int>(-3, 3),
                  p.z + *uniform<int>(-3, 3)};
  });
}

/// A segment through a given point x: s = x + d, t = x - lambda d, with a small integer
/// vector d != 0 and dyadic lambda > 0 (all exact for integer-ish x).
inline rc::Gen<std::pair<Point3, Point3>> segment_through(Point3 x) {
  return rc::gen::exec([x] {
    Point3 d{double(*uniform<int>(-5, 5)), double(*uniform<int>(-5, 5)),
             double(*uniform<int>(-5, 5))};
    if (d == Point3{0, 0, 0}) d = {1, 2, 3};  // no rejection loop (see sorted_slots)
    const double lambda = std::ldexp(double(*uniform<int>(1, 16)), -*uniform<int>(0, 3));
    const Point3 s{x.x + d.x, x.y + d.y, x.z + d.z};
    const Point3 t{x.x - lambda * d.x, x.y - lambda * d.y, x.z - lambda * d.z};
    return *coin() ? std::make_pair(s, t) : std::make_pair(t, s);
  });
}

}  // namespace dfn::testgen
