// The quality pass's sliver removal by a new node: an edge inside one coarse element split,
// its new node placed by a short smoothing search. See quality_ops.h for the acceptance rule.
#include <algorithm>

#include "quality_ops.h"
#include "quality_search.h"

namespace dfn::mesher::quality {

Outcome split_edge(QualityMesh& m, Local t, int i, int j, Scratch& s) {
  const Node a = m.tet(t)[std::size_t(i)], b = m.tet(t)[std::size_t(j)];
  if (!s.failed_splits.insert(edge_key(a, b)).second) return Outcome::NotApplicable;  // tried this sweep
  if (m.edge_constrained(a, b)) return Outcome::NotApplicable;
  if (!edge_ring(m, a, b, m.coarse(t), kMaxSplitRing, s)) return Outcome::NotApplicable;
  SetQuality old;
  for (Local u : s.ring) old.add(m.gamma(u), m.target());
  // Each ring tetrahedron cut in two: the new node (not created yet) in a's slot, then in b's.
  s.moving.clear();
  for (Local u : s.ring) {
    const Tet& r = m.tet(u);
    const int sa = int(std::find(r.begin(), r.end(), a) - r.begin());
    const int sb = int(std::find(r.begin(), r.end(), b) - r.begin());
    s.moving.add(r, sa);
    s.moving.add(r, sb);
  }
  const Point3& pa = m.nodes[std::size_t(a)];
  const Point3& pb = m.nodes[std::size_t(b)];
  const Point3 mid{(pa.x + pb.x) / 2, (pa.y + pb.y) / 2, (pa.z + pb.z) / 2};
  // The midpoint, then the search from it; the better.
  const SetQuality at_mid = star_quality(m.nodes, s.moving, mid, old, m.target(), &s.gammas);
  if (at_mid.worst < 0) return Outcome::Rejected;
  Point3 p = mid;
  SetQuality bound = old;
  if (better(at_mid, old)) bound.worst = at_mid.worst;
  Point3 moved;
  if (split_position(m, s, mid, bound, moved)) {
    p = moved;
  } else if (!better(at_mid, old)) {
    return Outcome::Rejected;
  } else {
    star_quality(m.nodes, s.moving, mid, old, m.target(), &s.gammas);
  }
  const Node n = m.add_node(p);
  s.new_tets.clear();
  for (std::size_t k = 0; k < s.moving.size(); ++k) {
    Tet x = s.moving.tets[k];
    x[s.moving.slot[k]] = n;
    s.new_tets.push_back(x);
  }
  replace(m, s.ring.data(), s.ring.data() + s.ring.size(), s.new_tets, s.gammas, m.coarse(t), s);
  return Outcome::Accepted;
}

}  // namespace dfn::mesher::quality
