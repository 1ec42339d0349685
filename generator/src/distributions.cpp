// Inverse-CDF sampling of the generator's size and orientation laws (distributions.h).
#include "dfnkit/generator/distributions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "dfnkit/kernel/check.h"

namespace dfn::generator {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// The standardised truncation bounds of a log-normal law (-inf / +inf when not truncated).
void lognormal_bounds(const SizeSpec& s, double& a, double& b) {
  const double inf = std::numeric_limits<double>::infinity();
  a = s.r_min > 0 ? (std::log(s.r_min) - s.log_mean) / s.log_sd : -inf;
  b = std::isfinite(s.r_max) ? (std::log(s.r_max) - s.log_mean) / s.log_sd : inf;
}

// 1 - (r_min / r)^alpha, accurate when r is close to r_min.
double power_tail(double ratio, double alpha) { return -std::expm1(alpha * std::log(ratio)); }

}  // namespace

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

double normal_quantile(double p) {
  DFN_ASSERT(p > 0 && p < 1, "normal_quantile of a probability outside (0, 1)");
  if (p > 0.5) return -normal_quantile(1 - p);
  if (p == 0.5) return 0;
  // Newton's method on ln Phi(z) = ln p: ln Phi is increasing and concave, so after the first
  // step the iterates rise monotonically to the root.
  const double target = std::log(p);
  double z = -std::sqrt(-2 * target);
  constexpr int kMaxSteps = 100;
  for (int step = 0; step < kMaxSteps; ++step) {
    const double cdf = normal_cdf(z);
    const double density = std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi);
    const double delta = (std::log(cdf) - target) * cdf / density;
    z -= delta;
    if (std::abs(delta) <= 1e-15 * (1 + std::abs(z))) break;
  }
  return z;
}

double size_cdf(const SizeSpec& s, double r) {
  switch (s.law) {
    case SizeLaw::Constant:
      return r < s.r_min ? 0.0 : 1.0;
    case SizeLaw::PowerLaw:
      if (r <= s.r_min) return 0;
      if (r >= s.r_max) return 1;
      return power_tail(s.r_min / r, s.alpha) / power_tail(s.r_min / s.r_max, s.alpha);
    case SizeLaw::LogNormal: {
      double a = 0, b = 0;
      lognormal_bounds(s, a, b);
      if (r <= 0) return 0;
      const double z = (std::log(r) - s.log_mean) / s.log_sd;
      if (z <= a) return 0;
      if (z >= b) return 1;
      return (normal_cdf(z) - normal_cdf(a)) / (normal_cdf(b) - normal_cdf(a));
    }
  }
  return 0;
}

double size_quantile(const SizeSpec& s, double u) {
  switch (s.law) {
    case SizeLaw::Constant:
      return s.r_min;
    case SizeLaw::PowerLaw: {
      if (s.r_max == s.r_min) return s.r_min;
      // F(r) = u  <=>  (r_min / r)^alpha = 1 - u (1 - (r_min / r_max)^alpha).
      const double rest = 1 - u * power_tail(s.r_min / s.r_max, s.alpha);
      const double r = s.r_min * std::exp(-std::log(rest) / s.alpha);
      return std::clamp(r, s.r_min, s.r_max);
    }
    case SizeLaw::LogNormal: {
      double a = 0, b = 0;
      lognormal_bounds(s, a, b);
      double z = 0;
      if (a > 0) {
        // Truncated in the upper tail: work with survival probabilities, which keep their
        // digits there (Phi(-x) = 1 - Phi(x)).
        const double sa = normal_cdf(-a), sb = normal_cdf(-b);
        z = -normal_quantile(sa - u * (sa - sb));
      } else {
        const double fa = normal_cdf(a), fb = normal_cdf(b);
        z = normal_quantile(fa + u * (fb - fa));
      }
      const double r = std::exp(s.log_mean + s.log_sd * z);
      return std::clamp(r, s.r_min, s.r_max);
    }
  }
  return s.r_min;
}

double sample_radius(const SizeSpec& size, RandomStream& random) {
  return size_quantile(size, random.uniform_open());
}

Point3 pole_from_trend_plunge(double trend, double plunge) {
  const double t = trend * kDegree, p = plunge * kDegree;
  return {std::cos(p) * std::sin(t), std::cos(p) * std::cos(t), -std::sin(p)};
}

void trend_plunge_from_pole(const Point3& pole, double& trend, double& plunge) {
  const Point3 d = pole.z > 0 ? Point3{-pole.x, -pole.y, -pole.z} : pole;
  const double n = kernel::norm_inexact(d);
  plunge = std::asin(std::clamp(-d.z / n, -1.0, 1.0)) / kDegree;
  trend = std::atan2(d.x, d.y) / kDegree;
  if (trend < 0) trend += 360;
}

void plane_axes(const Point3& pole, Point3& first, Point3& second) {
  const double h = std::hypot(pole.x, pole.y);
  first = h > 0 ? Point3{-pole.y / h, pole.x / h, 0} : Point3{1, 0, 0};
  second = kernel::cross_inexact(pole, first);
}

Point3 sample_pole(const OrientationSpec& o, RandomStream& random) {
  const double u = random.uniform_open();
  const double phi = random.uniform(0, 2 * std::numbers::pi);
  Point3 mean{0, 0, 1};
  double w = 0;  // cosine of the angle to the mean pole
  if (o.law == OrientationLaw::Uniform) {
    w = 2 * u - 1;
  } else {
    // Fisher: P(cos <= w) = (exp(kappa w) - exp(-kappa)) / (2 sinh kappa), inverted in a form
    // that does not overflow for large kappa.
    w = 1 + std::log(u + (1 - u) * std::exp(-2 * o.kappa)) / o.kappa;
    mean = pole_from_trend_plunge(o.trend, o.plunge);
  }
  w = std::clamp(w, -1.0, 1.0);
  const double s = std::sqrt(1 - w * w);
  Point3 a, b;
  plane_axes(mean, a, b);
  const double c = s * std::cos(phi), d = s * std::sin(phi);
  return {w * mean.x + c * a.x + d * b.x, w * mean.y + c * a.y + d * b.y, w * mean.z + c * a.z + d * b.z};
}

}  // namespace dfn::generator
