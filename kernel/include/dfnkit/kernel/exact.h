#pragma once
/// \file exact.h
/// The one place that names CGAL's kernels. Epick: exact predicates on double inputs.
/// Epeck: exact constructions, for arguments that are themselves constructed (an
/// intersection point that has not been rounded yet). Only LGPL parts of CGAL are used.

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

/// An exactly constructed point. Keep it short-lived: round it once into a Point3 when it
/// becomes a node, and never build constructions on top of constructions across fractures.
using ExactPoint3 = Epeck::Point_3;
/// An exact number (lazily evaluated rational).
using ExactNumber = Epeck::FT;

inline Epick::Point_3 to_epick(const Point3& p) { return {p.x, p.y, p.z}; }
inline ExactPoint3 to_exact(const Point3& p) { return {p.x, p.y, p.z}; }

/// The double nearest to an exact number (ties to even): rounding happens once, here.
double round_to_nearest(const ExactNumber& v);
/// Each coordinate rounded to its nearest double.
Point3 round_to_nearest(const ExactPoint3& p);

inline Sign to_sign(CGAL::Sign s) { return static_cast<Sign>(static_cast<int>(s)); }
inline Comparison to_comparison(CGAL::Comparison_result c) {
  return static_cast<Comparison>(static_cast<int>(c));
}

}  // namespace dfn::kernel
