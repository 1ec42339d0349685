#include "dfnkit/kernel/rolodex.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"

namespace dfn::kernel {

const char* to_string(AngleRange r) {
  switch (r) {
    case AngleRange::Zero: return "zero";
    case AngleRange::BelowPi: return "below pi";
    case AngleRange::Pi: return "pi";
    case AngleRange::AbovePi: return "above pi";
  }
  return "?";
}

const char* to_string(DihedralTurn t) {
  switch (t) {
    case DihedralTurn::Zero: return "zero";
    case DihedralTurn::LessThanPi: return "less than pi";
    case DihedralTurn::Pi: return "pi";
    case DihedralTurn::MoreThanPi: return "more than pi";
  }
  return "?";
}

namespace {

// Orientation of (o, d, p) projected along coordinate axis `drop`: the side of p's
// projection against the projected axis line.
Sign projected_side(int drop, const Point3& o, const Point3& d, const Point3& p) {
  const int i = (drop + 1) % 3, j = (drop + 2) % 3;
  return orient2d(o[i], o[j], d[i], d[j], p[i], p[j]);
}

// A coordinate projection under which the triangle (o, d, p) stays a proper triangle, and
// the side of p in it. Such a projection maps the plane (o, d, p) one-to-one onto a
// coordinate plane, so two points of that plane are on the same side of the axis line
// exactly when their projections are on the same side of the projected axis. (It is the
// orient3d test against the helper point o + e_drop, without constructing that point.)
// Returns false when there is none: o, d, p are collinear.
bool find_projection(const Point3& o, const Point3& d, const Point3& p, int& drop, Sign& side) {
  // Try the largest component of the (rounded) normal first: the filter certifies it
  // fastest. Every axis is tried in turn, whatever the rounded normal says.
  const Point3 n = cross_inexact(sub_inexact(d, o), sub_inexact(p, o));
  const double m[3] = {std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)};
  int start = 0;
  for (int k = 1; k < 3; ++k)
    if (m[k] > m[start]) start = k;  // false for NaN: then the order does not matter
  for (int step = 0; step < 3; ++step) {
    const int k = (start + step) % 3;
    const Sign s = projected_side(k, o, d, p);
    if (s != Sign::Zero) {
      drop = k;
      side = s;
      return true;
    }
  }
  return false;
}

}  // namespace

DihedralOrder::DihedralOrder(const Point3& o, const Point3& d, const Point3& r)
    : o_(o), d_(d), r_(r) {
  DFN_PRECONDITION(is_finite(o) && is_finite(d) && is_finite(r),
                   "axis and reference must be finite");
  DFN_PRECONDITION(o != d, "the axis needs two distinct points");
  [[maybe_unused]] const bool ok = find_projection(o, d, r, drop_, r_side_);
  DFN_PRECONDITION(ok, "the reference point must lie off the axis line");
}

AngleRange DihedralOrder::range(const Point3& p) const {
  DFN_PRECONDITION(is_finite(p), "face point must be finite");
  switch (orient3d(o_, d_, r_, p)) {
    case Sign::Positive: return AngleRange::BelowPi;
    case Sign::Negative: return AngleRange::AbovePi;
    case Sign::Zero: break;
  }
  // p is in the plane (o, d, r): angle 0 or pi, told apart by the side of the axis line.
  const Sign s = projected_side(drop_, o_, d_, p);
  DFN_PRECONDITION(s != Sign::Zero, "face point must lie off the axis line");
  return s == r_side_ ? AngleRange::Zero : AngleRange::Pi;
}

Comparison DihedralOrder::compare_in_range(const Point3& p, const Point3& q,
                                           AngleRange common) const {
  DFN_ASSERT(range(p) == common && range(q) == common, "both points lie in the given range");
  if (common == AngleRange::Zero || common == AngleRange::Pi) return Comparison::Equal;
  // Both angles lie in one open half-turn, so their difference lies in (-pi, pi) and its
  // sine has the sign of orient3d(o, d, p, q). Zero means one half-plane.
  switch (orient3d(o_, d_, p, q)) {
    case Sign::Positive: return Comparison::Smaller;
    case Sign::Negative: return Comparison::Larger;
    case Sign::Zero: break;
  }
  return Comparison::Equal;
}

Comparison DihedralOrder::compare(const Point3& p, const Point3& q) const {
  const AngleRange rp = range(p), rq = range(q);
  if (rp != rq) return rp < rq ? Comparison::Smaller : Comparison::Larger;
  return compare_in_range(p, q, rp);
}

AngleRange classify_dihedral_angle(const Point3& o, const Point3& d, const Point3& r,
                                   const Point3& p) {
  return DihedralOrder(o, d, r).range(p);
}

Comparison compare_dihedral_angles(const Point3& o, const Point3& d, const Point3& r,
                                   const Point3& p, const Point3& q) {
  return DihedralOrder(o, d, r).compare(p, q);
}

namespace {

template <class Index>
void sort_faces(const DihedralOrder& order, std::span<const Point3> points,
                std::span<Index> faces) {
  auto range = [&](Index f) {
    DFN_PRECONDITION(static_cast<std::size_t>(f) < points.size(), "face index out of range");
    return order.range(points[f]);
  };
  // Two partition passes put the four ranges in order, then each open half-turn is sorted
  // with one predicate per comparison. Equal angles fall back on the index.
  const auto first = faces.begin(), last = faces.end();
  const auto upper = std::partition(first, last, [&](Index f) {
    const AngleRange r = range(f);
    return r == AngleRange::Zero || r == AngleRange::BelowPi;
  });
  const auto below_pi =
      std::partition(first, upper, [&](Index f) { return range(f) == AngleRange::Zero; });
  const auto above_pi =
      std::partition(upper, last, [&](Index f) { return range(f) == AngleRange::Pi; });

  std::sort(first, below_pi);
  std::sort(upper, above_pi);
  auto sort_open = [&](auto begin, auto end, AngleRange common) {
    std::sort(begin, end, [&](Index a, Index b) {
      const Comparison c = order.compare_in_range(points[a], points[b], common);
      return c == Comparison::Equal ? a < b : c == Comparison::Smaller;
    });
  };
  sort_open(below_pi, upper, AngleRange::BelowPi);
  sort_open(above_pi, last, AngleRange::AbovePi);
}

}  // namespace

void sort_around_axis(const DihedralOrder& order, std::span<const Point3> points,
                      std::span<std::size_t> faces) {
  sort_faces(order, points, faces);
}

void sort_around_axis(const DihedralOrder& order, std::span<const Point3> points,
                      std::span<std::uint32_t> faces) {
  sort_faces(order, points, faces);
}

void sort_around_axis(const Point3& o, const Point3& d, const Point3& r,
                      std::span<const Point3> points, std::span<std::size_t> faces) {
  sort_faces(DihedralOrder(o, d, r), points, faces);
}

void sort_around_axis(const Point3& o, const Point3& d, const Point3& r,
                      std::span<const Point3> points, std::span<std::uint32_t> faces) {
  sort_faces(DihedralOrder(o, d, r), points, faces);
}

DihedralTurn dihedral_turn(const Point3& o, const Point3& d, const Point3& p, const Point3& q) {
  DFN_PRECONDITION(is_finite(o) && is_finite(d) && is_finite(p) && is_finite(q),
                   "points must be finite");
  DFN_PRECONDITION(o != d, "the axis needs two distinct points");
  // The sine of the turn from p to q has the sign of orient3d(o, d, p, q).
  switch (orient3d(o, d, p, q)) {
    case Sign::Positive: return DihedralTurn::LessThanPi;
    case Sign::Negative: return DihedralTurn::MoreThanPi;
    case Sign::Zero: break;
  }
  int drop = 2;
  Sign p_side = Sign::Zero;
  [[maybe_unused]] const bool ok = find_projection(o, d, p, drop, p_side);
  DFN_PRECONDITION(ok, "face point p must lie off the axis line");
  const Sign q_side = projected_side(drop, o, d, q);
  DFN_PRECONDITION(q_side != Sign::Zero, "face point q must lie off the axis line");
  return q_side == p_side ? DihedralTurn::Zero : DihedralTurn::Pi;
}

namespace {
// Direction of v as a unit vector; scaled first so that squaring cannot overflow.
Point3 unit_inexact(const Point3& v) {
  const double m = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  if (!(m > 0) || !std::isfinite(m)) return {0, 0, 0};
  const Point3 w{v.x / m, v.y / m, v.z / m};
  const double n = norm_inexact(w);
  return {w.x / n, w.y / n, w.z / n};
}
}  // namespace

double dihedral_angle_inexact(const Point3& o, const Point3& d, const Point3& r,
                              const Point3& p) {
  const Point3 a = unit_inexact(sub_inexact(d, o));
  const Point3 u = unit_inexact(sub_inexact(r, o));
  const Point3 v = unit_inexact(sub_inexact(p, o));
  // With a unit, (a x u).(a x v) and a.(u x v) are |u_perp||v_perp| times the cosine and the
  // sine of the right-handed angle from u to v about a.
  const double c = dot_inexact(cross_inexact(a, u), cross_inexact(a, v));
  const double s = dot_inexact(a, cross_inexact(u, v));
  if (!std::isfinite(c) || !std::isfinite(s)) return 0;
  constexpr double two_pi = 2 * std::numbers::pi;
  double t = std::atan2(s, c);
  if (t < 0) t += two_pi;
  return t < two_pi ? t : 0;
}

}  // namespace dfn::kernel
