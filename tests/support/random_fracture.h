#pragma once
// Random convex fractures for the pipeline's RapidCheck properties (test_two_scale_mesh,
// test_quality_pass): 3 to 6 corners on an ellipse in a random plane through the unit box,
// with a random limit. Draws with RapidCheck, so it is called inside a property.

#include <rapidcheck.h>

#include <cmath>
#include <vector>

#include "dfnkit/kernel/point.h"
#include "dfnkit/mesh/fracture_spec.h"

namespace dfn::test {

inline std::vector<kernel::Point3> ellipse_polygon(int corners, kernel::Point3 centre, kernel::Point3 u,
                                                   kernel::Point3 v, double ru, double rv, double phase) {
  std::vector<kernel::Point3> p;
  for (int k = 0; k < corners; ++k) {
    const double t = phase + 2 * M_PI * k / corners;
    const double a = ru * std::cos(t), b = rv * std::sin(t);
    p.push_back({centre.x + a * u.x + b * v.x, centre.y + a * u.y + b * v.y, centre.z + a * u.z + b * v.z});
  }
  return p;
}

inline kernel::Point3 normalized(kernel::Point3 p) {
  const double l = kernel::norm_inexact(p);
  return {p.x / l, p.y / l, p.z / l};
}

/// Fracture `index` (material 100 + index), drawn as described above.
inline FractureSpec random_fracture(int index) {
  using kernel::Point3;
  auto coord = [] { return *rc::gen::inRange(0, 1000) / 1000.0; };
  const Point3 c{coord(), coord(), coord()};
  Point3 n{coord() - 0.5, coord() - 0.5, coord() - 0.5};
  if (kernel::norm_inexact(n) < 0.05) n = {0, 0, 1};
  n = normalized(n);
  const Point3 seed = std::abs(n.x) < 0.9 ? Point3{1, 0, 0} : Point3{0, 1, 0};
  const Point3 u = normalized(kernel::cross_inexact(n, seed));
  const Point3 v = kernel::cross_inexact(n, u);
  const double ru = 0.1 + coord(), rv = 0.1 + coord();
  const int k = *rc::gen::inRange(3, 7);
  FractureSpec s;
  s.index = index;
  s.material_id = 100 + index;
  s.limit = *rc::gen::element(FractureLimit::Extended, FractureLimit::Truncated, FractureLimit::Recovered);
  s.corners = ellipse_polygon(k, c, u, v, ru, rv, coord() * 6);
  return s;
}

}  // namespace dfn::test
