#include "quality_geometry.h"

#include <algorithm>
#include <cmath>

#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"

namespace dfn::mesher::quality {

using kernel::cross_inexact;
using kernel::norm_inexact;
using kernel::sub_inexact;

Point3 unit_normal(const Point3& a, const Point3& b, const Point3& c) {
  const Point3 n = cross_inexact(sub_inexact(b, a), sub_inexact(c, a));
  const double l = norm_inexact(n);
  if (!(l > 0)) return {0, 0, 0};
  return {n.x / l, n.y / l, n.z / l};
}

namespace {
const Point3& corner(const std::vector<Point3>& nodes, const Tet& t, int s, const Point3& p, int k) {
  return k == s ? p : nodes[std::size_t(t[std::size_t(k)])];
}
}  // namespace

bool positive_with(const std::vector<Point3>& nodes, const Tet& t, int s, const Point3& p) {
  const Point3 &a = corner(nodes, t, s, p, 0), &b = corner(nodes, t, s, p, 1), &c = corner(nodes, t, s, p, 2),
               &d = corner(nodes, t, s, p, 3);
  // Four corners with one coordinate equal (on an axis-parallel fracture or face) are exactly
  // coplanar: decided here, without orient3d's exact fallback, which such inputs always reach.
  for (int k = 0; k < 3; ++k)
    if (a[k] == b[k] && a[k] == c[k] && a[k] == d[k]) return false;
  return kernel::orient3d(a, b, c, d) == kernel::Sign::Positive;
}

double gamma_with(const std::vector<Point3>& nodes, const Tet& t, int s, const Point3& p) {
  return kernel::tetrahedron_gamma_gmsh(corner(nodes, t, s, p, 0), corner(nodes, t, s, p, 1),
                                        corner(nodes, t, s, p, 2), corner(nodes, t, s, p, 3));
}

double gamma_of(const std::vector<Point3>& nodes, const Tet& t) {
  return kernel::tetrahedron_gamma_gmsh(nodes[std::size_t(t[0])], nodes[std::size_t(t[1])], nodes[std::size_t(t[2])],
                                        nodes[std::size_t(t[3])]);
}

SetQuality star_quality(const std::vector<Point3>& nodes, const MovingStar& star, const Point3& p,
                        const SetQuality& bound, double target, std::vector<double>* gammas) {
  for (std::size_t i = 0; i < star.size(); ++i)
    if (!positive_with(nodes, star.tets[i], star.slot[i], p)) return kInvalid;
  SetQuality q;
  if (gammas) gammas->clear();
  for (std::size_t i = 0; i < star.size(); ++i) {
    const double g = gamma_with(nodes, star.tets[i], star.slot[i], p);
    q.add(g, target);
    if (gammas) {
      gammas->push_back(g);
    } else if (g <= bound.worst || q.below_target > bound.below_target || q.below_0_1 > bound.below_0_1) {
      return kInvalid;
    }
  }
  return q;
}

namespace {

// The point that makes the tetrahedron regular on its face opposite slot s, on the side the
// positive orientation puts that slot: the face's centroid plus sqrt(2/3) times its mean edge
// along its normal (orient3d is alternating: moving slot s to slot 3 takes 3 - s swaps).
Point3 ideal_apex(const std::vector<Point3>& nodes, const Tet& t, int s) {
  Point3 f[3];
  int k = 0;
  for (int j = 0; j < 4; ++j)
    if (j != s) f[k++] = nodes[std::size_t(t[std::size_t(j)])];
  const Point3 n = unit_normal(f[0], f[1], f[2]);
  const double mean_edge =
      (kernel::distance_inexact(f[0], f[1]) + kernel::distance_inexact(f[1], f[2]) + kernel::distance_inexact(f[2], f[0])) / 3;
  const double h = ((3 - s) % 2 == 0 ? 1.0 : -1.0) * std::sqrt(2.0 / 3.0) * mean_edge;
  return {(f[0].x + f[1].x + f[2].x) / 3 + h * n.x, (f[0].y + f[1].y + f[2].y) / 3 + h * n.y,
          (f[0].z + f[1].z + f[2].z) / 3 + h * n.z};
}

}  // namespace

std::array<Point3, 3> smoothing_targets(const std::vector<Point3>& nodes, const MovingStar& star, std::size_t worst) {
  double c[3] = {0, 0, 0}, a[3] = {0, 0, 0};
  for (std::size_t i = 0; i < star.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      if (k == star.slot[i]) continue;
      const Point3& q = nodes[std::size_t(star.tets[i][std::size_t(k)])];
      c[0] += q.x;
      c[1] += q.y;
      c[2] += q.z;
    }
    const Point3 ap = ideal_apex(nodes, star.tets[i], star.slot[i]);
    a[0] += ap.x;
    a[1] += ap.y;
    a[2] += ap.z;
  }
  const double n = double(star.size());
  return {Point3{c[0] / (3 * n), c[1] / (3 * n), c[2] / (3 * n)}, Point3{a[0] / n, a[1] / n, a[2] / n},
          ideal_apex(nodes, star.tets[worst], star.slot[worst])};
}

bool order_cycle(const std::vector<std::array<Node, 2>>& edges, std::vector<Node>& cycle,
                 std::vector<std::uint8_t>& used) {
  const std::size_t n = edges.size();
  cycle.clear();
  if (n < 3) return false;
  used.assign(n, 0);
  used[0] = 1;
  cycle.push_back(edges[0][0]);
  Node cur = edges[0][1];
  // Each step uses one edge: at most n steps, each scanning the n edges.
  for (std::size_t step = 1; step < n; ++step) {
    if (std::find(cycle.begin(), cycle.end(), cur) != cycle.end()) return false;  // closed early
    cycle.push_back(cur);
    std::size_t found = n;
    Node next = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (used[i] || (edges[i][0] != cur && edges[i][1] != cur)) continue;
      if (found != n) return false;  // three edges at one node: not a cycle
      found = i;
      next = edges[i][0] == cur ? edges[i][1] : edges[i][0];
    }
    if (found == n) return false;  // an open end
    used[found] = 1;
    cur = next;
  }
  return cur == cycle.front();
}

bool order_fan(Node v, const ConstrainedTri* b, const ConstrainedTri* e, FanScratch& fan) {
  const std::size_t n = std::size_t(e - b);
  if (n < 3 || n > std::size_t(kMaxFan)) return false;
  fan.edges.clear();
  for (const ConstrainedTri* c = b; c != e; ++c) {
    const auto& t = c->nodes;
    const int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    fan.edges.push_back({t[std::size_t((k + 1) % 3)], t[std::size_t((k + 2) % 3)]});
  }
  return order_cycle(fan.edges, fan.link, fan.used);
}

kernel::Sign fan_sign(const std::vector<Point3>& nodes, const FanScratch& fan, int axis, const Point3& p) {
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  kernel::Sign sign = kernel::Sign::Zero;
  const std::size_t n = fan.link.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point3& a = nodes[std::size_t(fan.link[i])];
    const Point3& b = nodes[std::size_t(fan.link[(i + 1) % n])];
    const kernel::Sign s = kernel::orient2d(p[u], p[w], a[u], a[w], b[u], b[w]);
    if (s == kernel::Sign::Zero || (i > 0 && s != sign)) return kernel::Sign::Zero;
    sign = s;
  }
  return sign;
}

}  // namespace dfn::mesher::quality
