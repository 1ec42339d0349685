#include "dfnkit/kernel/quality.h"

#include <algorithm>
#include <cmath>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"

namespace dfn::kernel {

namespace {

const double sqrt3 = std::sqrt(3.0);
const double sqrt6 = std::sqrt(6.0);

// Edge vectors of one element, multiplied by a power of two so that the largest component
// lies in [1, 2). Scaling by a power of two is exact, so the measures (all scale invariant)
// come out as if computed on the input, but squares and triple products cannot overflow or
// underflow. Returns false for a non-finite or all-zero input: the caller reports 0.
template <std::size_t N>
bool normalise(std::array<Point3, N>& e) {
  double m = 0;
  for (const Point3& v : e) m = std::max({m, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  if (!(m > 0) || !std::isfinite(m)) return false;  // also catches NaN (comparisons false)
  for (const Point3& v : e)
    if (!is_finite(v)) return false;
  const int shift = -std::ilogb(m);
  for (Point3& v : e)
    v = {std::scalbn(v.x, shift), std::scalbn(v.y, shift), std::scalbn(v.z, shift)};
  return true;
}

// Whether normalise() can be skipped with the same result to the last bit: the largest edge
// component m in [2^-100, 2^100] and every nonzero one at least 2^-100 m. Then every
// intermediate of the measures (products of up to four components, their sums and
// differences) is a normal double both as computed and as normalise() would scale it, so
// each rounding is the same, scaled by a power of two, and the scale-invariant quotient is
// identical. This only saves the scaling's time.
template <std::size_t N>
bool unscaled_is_exact(const std::array<Point3, N>& e) {
  double m = 0;
  for (const Point3& v : e) m = std::max({m, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  constexpr double lo = 0x1p-100, hi = 0x1p100;
  if (!(m >= lo && m <= hi)) return false;  // also NaN and infinities
  const double floor = m * 0x1p-100;
  for (const Point3& v : e)
    for (double c : {v.x, v.y, v.z})
      if (c != 0 && std::fabs(c) < floor) return false;
  return true;
}

double det_inexact(const Point3& u, const Point3& v, const Point3& w) {
  return dot_inexact(u, cross_inexact(v, w));
}

// Rounding can push the value of a perfect element a few ulps past 1.
double clamp_quality(double q) { return std::isfinite(q) ? std::clamp(q, 0.0, 1.0) : 0.0; }

}  // namespace

double triangle_alpha_gmsh(const Point3& a, const Point3& b, const Point3& c) {
  std::array<Point3, 3> e{sub_inexact(b, a), sub_inexact(c, a), sub_inexact(c, b)};
  if (!normalise(e)) return 0;
  const double area2 = norm_inexact(cross_inexact(e[0], e[1]));  // twice the area
  if (area2 == 0) return 0;
  const double lc = norm_inexact(e[0]), lb = norm_inexact(e[1]), la = norm_inexact(e[2]);
  // With sin A = area2 / (lb lc) etc., 4 sinA sinB sinC / (sinA + sinB + sinC) reduces to
  // 4 area2^2 / ((la + lb + lc) la lb lc), which needs no angle.
  return clamp_quality(4 * area2 * area2 / ((la + lb + lc) * la * lb * lc));
}

double triangle_alpha_lo(const Point3& a, const Point3& b, const Point3& c) {
  std::array<Point3, 3> e{sub_inexact(b, a), sub_inexact(c, a), sub_inexact(c, b)};
  if (!normalise(e)) return 0;
  const double area2 = norm_inexact(cross_inexact(e[0], e[1]));
  if (area2 == 0) return 0;
  const double s = dot_inexact(e[0], e[0]) + dot_inexact(e[1], e[1]) + dot_inexact(e[2], e[2]);
  return clamp_quality(2 * sqrt3 * area2 / s);
}

double tetrahedron_gamma_gmsh(const Point3& a, const Point3& b, const Point3& c,
                              const Point3& d) {
  // ab, ac, ad, bc, bd, cd
  std::array<Point3, 6> e{sub_inexact(b, a), sub_inexact(c, a), sub_inexact(d, a),
                          sub_inexact(c, b), sub_inexact(d, b), sub_inexact(d, c)};
  if (!unscaled_is_exact(e) && !normalise(e)) return 0;
  const double v6 = std::fabs(det_inexact(e[0], e[1], e[2]));  // six times the volume
  if (v6 == 0) return 0;
  // Twice the face areas: abc, abd, acd, bcd.
  const double faces2 = norm_inexact(cross_inexact(e[0], e[1])) +
                        norm_inexact(cross_inexact(e[0], e[2])) +
                        norm_inexact(cross_inexact(e[1], e[2])) +
                        norm_inexact(cross_inexact(e[3], e[4]));
  double lmax = 0;
  for (const Point3& v : e) lmax = std::max(lmax, norm_inexact(v));
  // 6 sqrt(6) V / (sum A * lmax) with V = v6 / 6 and sum A = faces2 / 2.
  return clamp_quality(2 * sqrt6 * v6 / (faces2 * lmax));
}

double tetrahedron_gamma_lo(const Point3& a, const Point3& b, const Point3& c,
                            const Point3& d) {
  std::array<Point3, 6> e{sub_inexact(b, a), sub_inexact(c, a), sub_inexact(d, a),
                          sub_inexact(c, b), sub_inexact(d, b), sub_inexact(d, c)};
  if (!normalise(e)) return 0;
  const double v6 = std::fabs(det_inexact(e[0], e[1], e[2]));
  if (v6 == 0) return 0;
  double s = 0;
  for (const Point3& v : e) s += dot_inexact(v, v);
  // 72 sqrt(3) V / s^(3/2) with V = v6 / 6.
  return clamp_quality(12 * sqrt3 * v6 / (s * std::sqrt(s)));
}

double tetrahedron_sicn_gmsh(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  std::array<Point3, 3> e{sub_inexact(b, a), sub_inexact(c, a), sub_inexact(d, a)};
  if (!normalise(e)) return 0;
  // J = E W^-1, W the regular tetrahedron's edges from its first vertex, (1, 0, 0),
  // (1/2, sqrt(3)/2, 0), (1/2, sqrt(3)/6, sqrt(2/3)): its columns, from E's columns by back
  // substitution through the triangular W.
  const Point3 j0 = e[0];
  const Point3 j1 = {(e[1].x - 0.5 * j0.x) * (2 / sqrt3), (e[1].y - 0.5 * j0.y) * (2 / sqrt3),
                     (e[1].z - 0.5 * j0.z) * (2 / sqrt3)};
  const double k = std::sqrt(1.5);  // 1 / sqrt(2/3)
  const Point3 j2 = {(e[2].x - 0.5 * j0.x - (sqrt3 / 6) * j1.x) * k, (e[2].y - 0.5 * j0.y - (sqrt3 / 6) * j1.y) * k,
                     (e[2].z - 0.5 * j0.z - (sqrt3 / 6) * j1.z) * k};
  const double det = det_inexact(j0, j1, j2);
  if (det == 0 || !std::isfinite(det)) return 0;
  const double frob2 = dot_inexact(j0, j0) + dot_inexact(j1, j1) + dot_inexact(j2, j2);
  const double q = std::clamp(3 * std::cbrt(det * det) / frob2, 0.0, 1.0);
  return det > 0 ? q : -q;
}

double tetrahedron_volume_inexact(const Point3& a, const Point3& b, const Point3& c,
                                  const Point3& d) {
  return det_inexact(sub_inexact(b, a), sub_inexact(c, a), sub_inexact(d, a)) / 6;
}

Sign tetrahedron_orientation(const Point3& a, const Point3& b, const Point3& c,
                             const Point3& d) {
  return orient3d(a, b, c, d);
}

int QualityHistogram::bin_of(double value) {
  if (!(value > 0)) return 0;  // 0, negative or NaN
  if (value >= 1) return bin_count - 1;
  return std::min(static_cast<int>(value * bin_count), bin_count - 1);
}

void QualityHistogram::add(double value) {
  DFN_PRECONDITION(value >= 0 && value <= 1, "a quality value lies in [0, 1]");
  ++bins_[static_cast<std::size_t>(bin_of(value))];
  ++count_;
  min_ = std::min(min_, value);
  max_ = std::max(max_, value);
  sum_ += value;
}

void QualityHistogram::add_signed(double value) {
  DFN_PRECONDITION(value >= -1 && value <= 1, "a signed quality value lies in [-1, 1]");
  ++bins_[static_cast<std::size_t>(bin_of(value))];
  ++count_;
  negative_ += value < 0;
  min_ = std::min(min_, value);
  max_ = std::max(max_, value);
  sum_ += value;
}

void QualityHistogram::merge(const QualityHistogram& other) {
  for (std::size_t k = 0; k < bins_.size(); ++k) bins_[k] += other.bins_[k];
  count_ += other.count_;
  negative_ += other.negative_;
  min_ = std::min(min_, other.min_);
  max_ = std::max(max_, other.max_);
  sum_ += other.sum_;
}

}  // namespace dfn::kernel
