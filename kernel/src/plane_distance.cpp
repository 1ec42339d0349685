#include "dfnkit/kernel/plane_distance.h"

#include <cmath>
#include <string>

#include "dfnkit/kernel/error.h"
#include "exact_kernel.h"

namespace dfn::kernel {

Comparison compare_plane_distance(const PlaneClassifier& plane, const Point3& p, double tol) {
  if (!(tol >= 0) || !std::isfinite(tol))
    throw InputError("plane distance: the tolerance must be finite and >= 0, got " + std::to_string(tol));
  if (plane.classify(p) == Side::On) return tol == 0 ? Comparison::Equal : Comparison::Smaller;
  if (tol == 0) return Comparison::Larger;
  using detail::ENumber;
  using detail::to_ek;
  // distance = |n . (p - a)| / |n|: compare (n . (p - a))^2 with tol^2 |n|^2, in rationals.
  const auto a = to_ek(plane.a());
  const auto n = CGAL::cross_product(to_ek(plane.b()) - a, to_ek(plane.c()) - a);
  const ENumber d = n * (to_ek(p) - a);
  const ENumber t(tol);
  return to_comparison(CGAL::compare(d * d, t * t * n.squared_length()));
}

}  // namespace dfn::kernel
