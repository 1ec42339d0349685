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
      reject(PolygonDefect::RepeatedCorner, int(next(k)), 0,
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
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t p = (k + n - 1) % n, q = next(k);
    if (are_collinear(corners_[p], corners_[k], corners_[q]))
      reject(PolygonDefect::CollinearCorners, int(k), 0,
             "corner " + std::to_string(k) + " lies on the line through its neighbours " +
                 std::to_string(p) + " and " + std::to_string(q) +
                 " (remove it, or check the corner order)");
  }

  // Canonical triple, from the corner set alone (see the header).
  const std::size_t ia = order[0];
  const Point3& A = corners_[ia];
  std::size_t ib = ia;
  double best = -1;
  for (std::size_t j : order) {  // sorted order makes ties deterministic under rotation
    const double d = distance_inexact(corners_[j], A);
    if (d > best) best = d, ib = j;
  }
  const Point3 ab = sub_inexact(corners_[ib], A);
  std::size_t ic = ia;
  best = -1;
  for (std::size_t j : order) {
    const double h = norm_inexact(cross_inexact(ab, sub_inexact(corners_[j], A)));
    if (h > best) best = h, ic = j;
  }
  if (ic == ia || ic == ib || are_collinear(A, corners_[ib], corners_[ic]))
    reject(PolygonDefect::Degenerate, -1, 0, "all corners lie on one line");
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
  {
    const Point3 nn = cross_inexact(sub_inexact(P1, P0), sub_inexact(P2, P0));
    const double len = norm_inexact(nn);
    normal_ = {nn.x / len, nn.y / len, nn.z / len};
  }

  // Planarity, against a tolerance relative to the diameter.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      diameter_ = std::max(diameter_, distance_inexact(corners_[i], corners_[j]));
  corner_side_.resize(n);
  const double allowed = options.planarity_tolerance * diameter_;
  for (std::size_t k = 0; k < n; ++k) {
    corner_side_[k] = plane_.classify(corners_[k]);
    if (corner_side_[k] == Side::On) continue;
    exactly_planar_ = false;
    const double off = std::fabs(dot_inexact(sub_inexact(corners_[k], P0), normal_));
    max_offset_ = std::max(max_offset_, off);
    if (!(off <= allowed))
      reject(PolygonDefect::NotPlanar, int(k), off,
             "corner " + std::to_string(k) + " is " + fmt(off) + " off the plane of corners " +
                 std::to_string(plane_corners_[0]) + ", " + std::to_string(plane_corners_[1]) +
                 ", " + std::to_string(plane_corners_[2]) + " (allowed: " +
                 fmt(options.planarity_tolerance) + " x diameter " + fmt(diameter_) + " = " +
                 fmt(allowed) + ")");
  }

  // Projection axis: the largest normal component among those exactly non-zero.
  {
    const double comp[3] = {std::fabs(normal_.x), std::fabs(normal_.y), std::fabs(normal_.z)};
    int chosen = -1;
    for (int axis = 0; axis < 3; ++axis) {
      if (normal_component_sign(P0, P1, P2, axis) == Sign::Zero) continue;
      if (chosen < 0 || comp[axis] > comp[chosen]) chosen = axis;
    }
    DFN_ASSERT(chosen >= 0, "a non-collinear triangle has a non-zero normal component");
    axis_ = chosen;
    projected_orientation_ = normal_component_sign(P0, P1, P2, axis_);
  }

  // Convexity in the plane, exactly: every corner strictly left of every other edge in the
  // projection (oriented by the polygon's orientation). Quadratic, which also rejects stars.
  const int u = (axis_ + 1) % 3, v = (axis_ + 2) % 3;
  for (std::size_t k = 0; k < n; ++k) {
    const Point3& e0 = corners_[k];
    const Point3& e1 = corners_[next(k)];
    for (std::size_t j = 0; j < n; ++j) {
      if (j == k || j == next(k)) continue;
      const Sign s = projected_orientation_ *
                     orient2d(e0[u], e0[v], e1[u], e1[v], corners_[j][u], corners_[j][v]);
      if (s == Sign::Positive) continue;
      if (s == Sign::Zero && j == next(next(k)))
        reject(PolygonDefect::CollinearCorners, int(next(k)), 0,
               "corner " + std::to_string(next(k)) + " lies on the line through its neighbours " +
                   std::to_string(k) + " and " + std::to_string(j) + " in the polygon's plane");
      reject(PolygonDefect::NotConvex, int(j), 0,
             "not convex: corner " + std::to_string(j) + (s == Sign::Zero ? " lies on" : " is outside") +
                 " the line of edge " + std::to_string(k) + "-" + std::to_string(next(k)) +
                 " (corners must go around a convex polygon in order)");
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
