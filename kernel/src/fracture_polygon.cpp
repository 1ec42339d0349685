#include "dfnkit/kernel/fracture_polygon.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <tuple>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"

namespace dfn::kernel {

namespace {

bool lex_less(const Point3& a, const Point3& b) {
  return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string fmt(const Point3& p) {
  std::ostringstream s;
  s.precision(17);
  s << '(' << p.x << ", " << p.y << ", " << p.z << ')';
  return s.str();
}

[[noreturn]] void reject(PolygonDefect d, int corner, double value, const std::string& what) {
  throw PolygonError(d, corner, value, "fracture polygon: " + what);
}

// Exact sign of the normal component along `axis` of the triangle (a, b, c): the orientation
// of the triangle projected on the other two coordinates.
Sign normal_component_sign(const Point3& a, const Point3& b, const Point3& c, int axis) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  return orient2d(a[u], a[v], b[u], b[v], c[u], c[v]);
}

// Inexact differences c[j] - A, all multiplied by one power of two so that the largest
// component is in [1, 2): physical value = d[j] * 2^exponent. Deterministic for a given A and
// corner set. Computed as c/4 - A/4 when a plain difference overflows.
struct ScaledDifferences {
  std::vector<Point3> d;
  int exponent = 0;
};

ScaledDifferences scaled_differences(const std::vector<Point3>& c, const Point3& A) {
  ScaledDifferences r;
  r.d.resize(c.size());
  bool overflow = false;
  for (std::size_t j = 0; j < c.size(); ++j) {
    r.d[j] = sub_inexact(c[j], A);
    overflow = overflow || !is_finite(r.d[j]);
  }
  int shift = 0;
  if (overflow) {
    shift = 2;
    auto q = [](double x) { return std::ldexp(x, -2); };
    for (std::size_t j = 0; j < c.size(); ++j)
      r.d[j] = {q(c[j].x) - q(A.x), q(c[j].y) - q(A.y), q(c[j].z) - q(A.z)};
  }
  double m = 0;
  for (const Point3& d : r.d) m = std::max({m, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
  if (m == 0) return r;
  const int e = std::ilogb(m);
  for (Point3& d : r.d) d = {std::ldexp(d.x, -e), std::ldexp(d.y, -e), std::ldexp(d.z, -e)};
  r.exponent = e + shift;
  return r;
}

}  // namespace

FracturePolygon::FracturePolygon(std::vector<Point3> corners, const PolygonOptions& options)
    : corners_(std::move(corners)) {
  const std::size_t n = corners_.size();
  if (n < 3)
    reject(PolygonDefect::TooFewCorners, -1, 0,
           "has " + std::to_string(n) + " corner(s); at least 3 are needed");
  for (std::size_t k = 0; k < n; ++k)
    if (!is_finite(corners_[k]))
      reject(PolygonDefect::NonFiniteCorner, int(k), 0,
             "corner " + std::to_string(k) + " has a non-finite coordinate " + fmt(corners_[k]));
  for (std::size_t k = 0; k < n; ++k)
    if (corners_[k] == corners_[next(k)])
      reject(PolygonDefect::RepeatedCorner, int(std::max(k, next(k))), 0,  // the later one
             "corners " + std::to_string(k) + " and " + std::to_string(next(k)) +
                 " are equal " + fmt(corners_[k]) + " (zero-length edge)");
  // Equal corners anywhere: sorted order puts them side by side.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return lex_less(corners_[i], corners_[j]); });
  for (std::size_t i = 1; i < n; ++i)
    if (corners_[order[i]] == corners_[order[i - 1]]) {
      const auto [lo, hi] = std::minmax(order[i], order[i - 1]);
      reject(PolygonDefect::RepeatedCorner, int(hi), 0,
             "corners " + std::to_string(lo) + " and " + std::to_string(hi) + " are equal " +
                 fmt(corners_[lo]));
    }
  // All corners on one line (checked before consecutive triples, which it implies): no
  // plane at all. Corners are distinct here, so corner 0 and corner 1 span a line.
  {
    bool on_line = true;
    for (std::size_t k = 2; k < n && on_line; ++k)
      on_line = are_collinear(corners_[0], corners_[1], corners_[k]);
    if (on_line) reject(PolygonDefect::Degenerate, -1, 0, "all corners lie on one line");
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t p = (k + n - 1) % n, q = next(k);
    if (are_collinear(corners_[p], corners_[k], corners_[q]))
      reject(PolygonDefect::CollinearCorners, int(k), 0,
             "corner " + std::to_string(k) + " lies on the line through its neighbours " +
                 std::to_string(p) + " and " + std::to_string(q) +
                 " (remove it, or check the corner order)");
  }

  // Canonical triple, from the corner set alone (see the header). The selection measures are
  // inexact but deterministic; they use differences scaled by one power of two, so that
  // polygons at any scale (1e-300 or 1e300) are measured without underflow or overflow.
  const std::size_t ia = order[0];
  const Point3& A = corners_[ia];
  const ScaledDifferences diff = scaled_differences(corners_, A);
  const std::vector<Point3>& D = diff.d;
  std::size_t ib = ia;
  double best = -1;
  for (std::size_t j : order) {  // sorted order makes ties deterministic under rotation
    const double d = dot_inexact(D[j], D[j]);
    if (d > best) best = d, ib = j;
  }
  DFN_ASSERT(ib != ia, "distinct corners have a non-zero scaled difference");
  std::size_t ic = ia;
  best = -1;
  for (std::size_t j : order) {
    const Point3 h = cross_inexact(D[ib], D[j]);
    const double h2 = dot_inexact(h, h);
    if (h2 > best) best = h2, ic = j;
  }
  if (ic == ia || ic == ib || are_collinear(A, corners_[ib], corners_[ic])) {
    // Rounding hid the height of a very thin polygon: take the first corner (in sorted order)
    // that is exactly off the line AB. One exists: not all corners are on one line.
    ic = ia;
    for (std::size_t j : order)
      if (!are_collinear(A, corners_[ib], corners_[j])) {
        ic = j;
        break;
      }
    DFN_ASSERT(ic != ia, "some corner is off the line AB");
  }
  // Cyclic order of the three as in the polygon, starting from the smallest of them (ia).
  {
    auto pos = [&](std::size_t j) { return (j + n - ia) % n; };
    if (pos(ib) > pos(ic)) std::swap(ib, ic);
    plane_corners_ = {ia, ib, ic};
  }
  const Point3& P0 = corners_[plane_corners_[0]];
  const Point3& P1 = corners_[plane_corners_[1]];
  const Point3& P2 = corners_[plane_corners_[2]];
  plane_ = PlaneClassifier(P0, P1, P2);

  // Normal: exact, divided exactly by its largest component, then rounded and normalised.
  // The projection axis is the exact normal's largest component (the first one on ties).
  {
    const Epeck::Vector_3 nn =
        CGAL::cross_product(to_exact(P1) - to_exact(P0), to_exact(P2) - to_exact(P0));
    const ExactNumber comp[3] = {CGAL::abs(nn.x()), CGAL::abs(nn.y()), CGAL::abs(nn.z())};
    int chosen = 0;
    for (int axis = 1; axis < 3; ++axis)
      if (comp[axis] > comp[chosen]) chosen = axis;
    DFN_ASSERT(CGAL::sign(nn[chosen]) != CGAL::ZERO,
               "a non-collinear triangle has a non-zero normal component");
    axis_ = chosen;
    projected_orientation_ = normal_component_sign(P0, P1, P2, axis_);
    DFN_ASSERT(projected_orientation_ == to_sign(CGAL::sign(nn[chosen])),
               "the projected orientation is the sign of the normal component");
    const ExactNumber& m = comp[chosen];
    const Point3 r{round_to_nearest(nn.x() / m), round_to_nearest(nn.y() / m),
                   round_to_nearest(nn.z() / m)};
    const double len = norm_inexact(r);  // in [1, sqrt 3]
    normal_ = {r.x / len, r.y / len, r.z / len};
  }

  // Planarity, against a tolerance relative to the diameter, measured in scaled units.
  double diameter_scaled = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      diameter_scaled = std::max(diameter_scaled, norm_inexact(sub_inexact(D[i], D[j])));
  diameter_ = std::ldexp(diameter_scaled, diff.exponent);
  corner_side_.resize(n);
  const double allowed_scaled = options.planarity_tolerance * diameter_scaled;
  double max_offset_scaled = 0;
  for (std::size_t k = 0; k < n; ++k) {
    corner_side_[k] = plane_.classify(corners_[k]);
    if (corner_side_[k] == Side::On) continue;
    exactly_planar_ = false;
    const double off_scaled = std::fabs(dot_inexact(D[k], normal_));
    max_offset_scaled = std::max(max_offset_scaled, off_scaled);
    if (!(off_scaled <= allowed_scaled)) {
      const double off = std::ldexp(off_scaled, diff.exponent);
      reject(PolygonDefect::NotPlanar, int(k), off,
             "corner " + std::to_string(k) + " is " + fmt(off) + " off the plane of corners " +
                 std::to_string(plane_corners_[0]) + ", " + std::to_string(plane_corners_[1]) +
                 ", " + std::to_string(plane_corners_[2]) + " (allowed: " +
                 fmt(options.planarity_tolerance) + " x diameter " + fmt(diameter_) + " = " +
                 fmt(std::ldexp(allowed_scaled, diff.exponent)) + ")");
    }
  }
  max_offset_ = std::ldexp(max_offset_scaled, diff.exponent);

  // Convexity in the plane, exactly, in the projection (oriented by the polygon's
  // orientation, which for a simple polygon is that of the canonical triangle: its three
  // corners are convex-hull vertices, which a simple polygon visits in hull order).
  const int u = (axis_ + 1) % 3, v = (axis_ + 2) % 3;
  auto turn = [&](std::size_t a, std::size_t b, std::size_t c) {
    const Point3 &pa = corners_[a], &pb = corners_[b], &pc = corners_[c];
    return projected_orientation_ * orient2d(pa[u], pa[v], pb[u], pb[v], pc[u], pc[v]);
  };
  // First every corner's own turn, so that a reflex corner is the one named.
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t p = (k + n - 1) % n, q = next(k);
    const Sign s = turn(p, k, q);
    if (s == Sign::Zero)
      reject(PolygonDefect::CollinearCorners, int(k),
             0, "corner " + std::to_string(k) + " lies on the line through its neighbours " +
                    std::to_string(p) + " and " + std::to_string(q) + " in the polygon's plane");
    if (s == Sign::Negative)
      reject(PolygonDefect::NotConvex, int(k), 0,
             "not convex: corner " + std::to_string(k) +
                 " is a reflex corner (the boundary turns the other way there)");
  }
  // Then every corner strictly left of every edge: rejects stars, which turn the same way at
  // every corner but wind around more than once. Quadratic.
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == k || j == next(k)) continue;
      const Sign s = turn(k, next(k), j);
      if (s == Sign::Positive) continue;
      reject(PolygonDefect::NotConvex, int(j), 0,
             "not convex: corner " + std::to_string(j) +
                 (s == Sign::Zero ? " lies on" : " is outside") + " the line of edge " +
                 std::to_string(k) + "-" + std::to_string(next(k)) +
                 " (the corners wind around more than once, or cross)");
    }
  }

  // Lifted corners (exact): replace the projection-axis coordinate by the plane's value.
  lifted_.reserve(n);
  const Epeck::Plane_3 pl = exact_plane();
  for (std::size_t k = 0; k < n; ++k) {
    if (corner_side_[k] == Side::On) {
      lifted_.push_back(to_exact(corners_[k]));
      continue;
    }
    const ExactPoint3 p = to_exact(corners_[k]);
    const ExactNumber coeff[3] = {pl.a(), pl.b(), pl.c()};
    const ExactNumber coord[3] = {p.x(), p.y(), p.z()};
    ExactNumber rest = pl.d();
    for (int axis = 0; axis < 3; ++axis)
      if (axis != axis_) rest += coeff[axis] * coord[axis];
    ExactNumber lifted[3] = {coord[0], coord[1], coord[2]};
    lifted[axis_] = -rest / coeff[axis_];
    lifted[axis_].exact();  // resolve now: no lazy DAG kept alive per corner
    lifted_.emplace_back(lifted[0], lifted[1], lifted[2]);
    DFN_ASSERT(CGAL::orientation(to_exact(P0), to_exact(P1), to_exact(P2), lifted_.back()) ==
                   CGAL::COPLANAR,
               "a lifted corner lies on the plane");
  }
}

Side FracturePolygon::side(const ExactPoint3& p) const {
  return to_side(to_sign(CGAL::orientation(to_exact(plane_.a()), to_exact(plane_.b()),
                                           to_exact(plane_.c()), p)));
}

Epeck::Plane_3 FracturePolygon::exact_plane() const {
  return Epeck::Plane_3(to_exact(plane_.a()), to_exact(plane_.b()), to_exact(plane_.c()));
}

std::vector<Point3> remove_collinear_corners(std::vector<Point3> corners) {
  // Repeated consecutive corners first.
  std::vector<Point3> out;
  out.reserve(corners.size());
  for (const Point3& p : corners)
    if (out.empty() || !(out.back() == p)) out.push_back(p);
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  // Then corners strictly between their neighbours on one line, until none is left.
  bool changed = true;
  while (changed && out.size() > 3) {
    changed = false;
    for (std::size_t k = 0; k < out.size() && out.size() > 3; ++k) {
      const std::size_t n = out.size();
      const Point3& p = out[(k + n - 1) % n];
      const Point3& q = out[(k + 1) % n];
      if (is_finite(p) && is_finite(out[k]) && is_finite(q) && are_collinear(p, out[k], q) &&
          CGAL::collinear_are_strictly_ordered_along_line(to_epick(p), to_epick(out[k]),
                                                          to_epick(q))) {
        out.erase(out.begin() + std::ptrdiff_t(k));
        changed = true;
        --k;
      }
    }
  }
  return out;
}

}  // namespace dfn::kernel
