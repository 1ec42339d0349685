// The quality pass's node moves: smoothing of free nodes, sliding of nodes in their plane,
// and the search for a new node's position after an edge split (quality_split.cpp). See
// quality_ops.h for the acceptance rule.
#include <algorithm>
#include <cmath>

#include "dfnkit/kernel/plane_lift.h"
#include "quality_ops.h"
#include "quality_search.h"

namespace dfn::mesher::quality {
namespace {

// p moved by the displacement d projected into the plane (rounded), then put back on the
// plane along its lift axis in doubles: a candidate, lifted exactly only if it wins.
Point3 slide_candidate(const SlidePlane& sp, const Point3& p, Point3 d) {
  const Point3& n = sp.unit_normal;
  const double dn = kernel::dot_inexact(d, n);
  d = {d.x - dn * n.x, d.y - dn * n.y, d.z - dn * n.z};
  Point3 q{p.x + d.x, p.y + d.y, p.z + d.z};
  const Point3& a = sp.plane.a();
  const int ax = sp.axis, u = (ax + 1) % 3, w = (ax + 2) % 3;
  if (n[ax] == 0) return q;
  const double value = a[ax] - (n[u] * (q[u] - a[u]) + n[w] * (q[w] - a[w])) / n[ax];
  (ax == 0 ? q.x : ax == 1 ? q.y : q.z) = value;
  return q;
}

// Candidate p against the best so far (`bound`, `best_p`, `found`): kept when it beats it.
void consider(const QualityMesh& m, const Scratch& s, const Point3& p0, const Point3& p, SetQuality& bound,
              Point3& best_p, bool& found) {
  if (!kernel::is_finite(p) || p == p0) return;
  const SetQuality q = star_quality(m.nodes, s.moving, p, bound, m.target());
  if (better(q, bound)) {
    bound.worst = q.worst;
    best_p = p;
    found = true;
  }
}

}  // namespace

bool best_position(const QualityMesh& m, Scratch& s, const Point3& p0, const SetQuality& old, std::size_t worst,
                   const SlideConstraint* slide, Point3& best_p) {
  const std::array<Point3, 3> targets = smoothing_targets(m.nodes, s.moving, worst);
  SetQuality bound = old;  // worst gamma to beat: the best so far; counts: the old ones
  bool found = false;
  for (const Point3& c : targets) {
    for (double step : kMoveSteps) {
      const Point3 d{step * (c.x - p0.x), step * (c.y - p0.y), step * (c.z - p0.z)};
      Point3 p{p0.x + d.x, p0.y + d.y, p0.z + d.z};
      if (slide) {
        p = slide_candidate(*slide->plane, p0, d);
        if (fan_sign(m.nodes, s.fan, slide->plane->axis, p) != slide->sign) continue;
      }
      consider(m, s, p0, p, bound, best_p, found);
    }
  }
  if (!found) return false;
  if (slide) {
    // The winner exactly on the plane (rounded once), checked again there.
    const auto lifted = kernel::lift_onto_plane(slide->plane->plane, slide->plane->axis, best_p);
    if (!lifted || *lifted == p0 || fan_sign(m.nodes, s.fan, slide->plane->axis, *lifted) != slide->sign) return false;
    best_p = *lifted;
  }
  return better(star_quality(m.nodes, s.moving, best_p, old, m.target(), &s.gammas), old);
}

bool split_position(const QualityMesh& m, Scratch& s, const Point3& p0, const SetQuality& old, Point3& best_p) {
  const Point3 c = smoothing_targets(m.nodes, s.moving, 0)[1];
  SetQuality bound = old;
  bool found = false;
  for (int k = 0; k < 2; ++k) {
    const double step = kMoveSteps[k];
    const Point3 p{p0.x + step * (c.x - p0.x), p0.y + step * (c.y - p0.y), p0.z + step * (c.z - p0.z)};
    consider(m, s, p0, p, bound, best_p, found);
  }
  return found && better(star_quality(m.nodes, s.moving, best_p, old, m.target(), &s.gammas), old);
}

Outcome move_node(QualityMesh& m, Node v, Scratch& s) {
  const VertexData& vd = m.vertex(m.vertex_of(v));
  if (vd.mobility == Mobility::Fixed) return Outcome::NotApplicable;
  SlideConstraint slide;
  if (vd.mobility == Mobility::Sliding) {
    slide.plane = &m.planes()[std::size_t(vd.plane)];
    if (!order_fan(v, m.constraints_begin(v), m.constraints_end(v), s.fan)) return Outcome::NotApplicable;
    slide.sign = fan_sign(m.nodes, s.fan, slide.plane->axis, m.nodes[std::size_t(v)]);
    if (slide.sign == kernel::Sign::Zero) return Outcome::NotApplicable;
  }
  // Worst first, so that a candidate's evaluation stops early.
  m.star(v, s.star);
  if (s.star.empty()) return Outcome::NotApplicable;
  std::sort(s.star.begin(), s.star.end(), [&](Local a, Local b) {
    return m.gamma(a) < m.gamma(b) || (m.gamma(a) == m.gamma(b) && a < b);
  });
  s.moving.clear();
  for (Local u : s.star) {
    const Tet& t = m.tet(u);
    s.moving.add(t, int(std::find(t.begin(), t.end(), v) - t.begin()));
  }
  SetQuality old;
  for (Local u : s.star) old.add(m.gamma(u), m.target());
  const Point3 p0 = m.nodes[std::size_t(v)];
  Point3 p;
  if (!best_position(m, s, p0, old, 0, vd.mobility == Mobility::Sliding ? &slide : nullptr, p))
    return Outcome::Rejected;
  m.nodes[std::size_t(v)] = p;
  s.moved = v;
  s.touched.clear();
  for (std::size_t k = 0; k < s.star.size(); ++k) {
    m.set_gamma(s.star[k], s.gammas[k]);
    s.touched.insert(s.touched.end(), s.moving.tets[k].begin(), s.moving.tets[k].end());
  }
  return Outcome::Accepted;
}

}  // namespace dfn::mesher::quality
