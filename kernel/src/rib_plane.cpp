#include "dfnkit/kernel/rib_plane.h"

#include <cmath>
#include <sstream>
#include <string>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"

namespace dfn::kernel {

const char* to_string(NearerEnd e) {
  switch (e) {
    case NearerEnd::Source: return "source";
    case NearerEnd::Target: return "target";
    case NearerEnd::Equidistant: return "equidistant";
  }
  return "?";
}

namespace {

// Exact parameter u of x = s + u (t - s) on the plane: u = ds / (ds - dt), where d is the
// (exact) orientation determinant of a point against the plane.
ExactNumber exact_parameter(const PlaneClassifier& plane, const Point3& s, const Point3& t) {
  const Side ss = plane.classify(s), ts = plane.classify(t);
  if (ss == ts)
    throw InputError("rib-plane intersection: both ends of the rib are " +
                     std::string(to_string(ss)) + " the plane");
  const ExactPoint3 a = to_exact(plane.a());
  const auto n = CGAL::cross_product(to_exact(plane.b()) - a, to_exact(plane.c()) - a);
  const ExactNumber ds = n * (to_exact(s) - a);
  const ExactNumber dt = n * (to_exact(t) - a);
  ExactNumber u = ds / (ds - dt);
  u.exact();  // one short DAG, resolved now
  return u;
}

}  // namespace

ExactPoint3 construct_rib_plane_intersection_exact(const PlaneClassifier& plane, const Point3& s,
                                                   const Point3& t) {
  const ExactNumber u = exact_parameter(plane, s, t);
  const ExactPoint3 es = to_exact(s), et = to_exact(t);
  return es + u * (et - es);
}

Point3 construct_rib_plane_intersection(const PlaneClassifier& plane, const Point3& s,
                                        const Point3& t) {
  return round_to_nearest(construct_rib_plane_intersection_exact(plane, s, t));
}

RibSnapQuery query_rib_snap(const PlaneClassifier& plane, const Point3& s, const Point3& t,
                            double tol) {
  if (!(tol >= 0) || !std::isfinite(tol)) {
    std::ostringstream got;
    got.precision(17);
    got << tol;
    throw InputError("rib snapping: the distance tolerance must be finite and >= 0, got " +
                     got.str());
  }
  const ExactNumber u = exact_parameter(plane, s, t);
  const auto d = to_exact(t) - to_exact(s);
  const ExactNumber len2 = d.squared_length();
  const ExactNumber tol2 = ExactNumber(tol) * ExactNumber(tol);
  const ExactNumber half(0.5);
  RibSnapQuery q;
  const auto c = CGAL::compare(u, half);
  q.nearer = c == CGAL::SMALLER ? NearerEnd::Source
                                : (c == CGAL::LARGER ? NearerEnd::Target : NearerEnd::Equidistant);
  // |x - s|^2 = u^2 |t - s|^2 and |x - t|^2 = (1 - u)^2 |t - s|^2, against tol^2.
  q.source_distance_vs_tol = to_comparison(CGAL::compare(u * u * len2, tol2));
  const ExactNumber w = ExactNumber(1) - u;
  q.target_distance_vs_tol = to_comparison(CGAL::compare(w * w * len2, tol2));
  q.parameter_inexact = CGAL::to_double(u);
  return q;
}

}  // namespace dfn::kernel
