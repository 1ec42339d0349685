#pragma once
/// \file distributions.h
/// The generator's distributions, sampled by inverse CDF from uniforms of RandomStream, and
/// their CDFs (for statistical tests and reports). Only IEEE arithmetic, sqrt and the C
/// library's log, exp, pow, sin, cos and erfc are used.

#include "dfnkit/generator/parameters.h"
#include "dfnkit/generator/random.h"
#include "dfnkit/kernel/point.h"

namespace dfn::generator {

using kernel::Point3;

/// CDF of the size law at radius r.
double size_cdf(const SizeSpec& size, double r);
/// The radius of quantile u in (0, 1).
double size_quantile(const SizeSpec& size, double u);
/// A radius of the size law.
double sample_radius(const SizeSpec& size, RandomStream& random);

/// Standard normal CDF and its inverse (Newton's method on erfc, at most 100 steps).
double normal_cdf(double z);
double normal_quantile(double p);

/// The unit pole of trend and plunge in degrees (see OrientationSpec).
Point3 pole_from_trend_plunge(double trend_degrees, double plunge_degrees);
/// Trend and plunge (degrees) of a pole, taken pointing down (plunge >= 0).
void trend_plunge_from_pole(const Point3& pole, double& trend_degrees, double& plunge_degrees);

/// A unit pole of the orientation law (Fisher by inverse CDF of the cosine to the mean pole).
Point3 sample_pole(const OrientationSpec& orientation, RandomStream& random);

/// Two unit in-plane axes of a pole: `first` horizontal when the pole is not vertical (along
/// +x when it is), `second` = pole x first.
void plane_axes(const Point3& pole, Point3& first, Point3& second);

}  // namespace dfn::generator
