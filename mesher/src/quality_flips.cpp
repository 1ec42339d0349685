// The quality pass's flips: 2-3 across a face, and edge removal (3-2, 4-4 and larger rings
// fanned from one link node). See quality_ops.h for the acceptance rule.
#include <algorithm>

#include "quality_ops.h"

namespace dfn::mesher::quality {
namespace {

bool contains(const Tet& t, Node n) { return t[0] == n || t[1] == n || t[2] == n || t[3] == n; }
int slot_of(const Tet& t, Node n) {
  for (int k = 0; k < 4; ++k)
    if (t[std::size_t(k)] == n) return k;
  return -1;
}

// Does an alive tetrahedron at complete node n contain node x too (an edge n-x exists)?
bool edge_exists(const QualityMesh& m, Node n, Node x, std::vector<Local>& buf) {
  m.star(n, buf);
  return std::any_of(buf.begin(), buf.end(), [&](Local u) { return contains(m.tet(u), x); });
}

// Positive orientation and gammas of s.new_tets (into s.new_gammas), stopping when one is not
// positive or they cannot be better() than `bound`: their quality, or kInvalid.
SetQuality new_tets_quality(const QualityMesh& m, Scratch& s, const SetQuality& bound) {
  for (const Tet& t : s.new_tets)
    if (!positive_with(m.nodes, t, -1, {})) return kInvalid;
  s.new_gammas.clear();
  SetQuality q;
  for (const Tet& t : s.new_tets) {
    const double g = gamma_of(m.nodes, t);
    q.add(g, m.target());
    if (g <= bound.worst || q.below_target > bound.below_target || q.below_0_1 > bound.below_0_1) return kInvalid;
    s.new_gammas.push_back(g);
  }
  return q;
}

// The quality of tetrahedra [b, e) as they are.
SetQuality old_quality(const QualityMesh& m, const Local* b, const Local* e) {
  SetQuality q;
  for (const Local* t = b; t != e; ++t) q.add(m.gamma(*t), m.target());
  return q;
}

}  // namespace

void replace(QualityMesh& m, const Local* old_begin, const Local* old_end, const std::vector<Tet>& tets,
             const std::vector<double>& gammas, Index c, Scratch& s) {
  s.touched.clear();
  for (const Local* it = old_begin; it != old_end; ++it) {
    const Local u = *it;
    m.kill(u);
    s.touched.insert(s.touched.end(), m.tet(u).begin(), m.tet(u).end());
  }
  for (std::size_t k = 0; k < tets.size(); ++k) {
    m.add(tets[k], c, gammas[k]);
    s.touched.insert(s.touched.end(), tets[k].begin(), tets[k].end());
  }
}

Outcome flip_2_3(QualityMesh& m, Local t, int k, Scratch& s) {
  const Tet T = m.tet(t);
  const Node d = T[std::size_t(k)];
  Node f[3];
  for (int j = 0, n = 0; j < 4; ++j)
    if (j != k) f[n++] = T[std::size_t(j)];
  if (m.face_constrained(f[0], f[1], f[2])) return Outcome::NotApplicable;
  const Node* anchor = std::find_if(f, f + 3, [&](Node n) { return m.complete(n); });
  if (anchor == f + 3) return Outcome::NotApplicable;
  m.star(*anchor, s.star);
  Local t2 = -1;
  for (Local u : s.star)
    if (u != t && contains(m.tet(u), f[0]) && contains(m.tet(u), f[1]) && contains(m.tet(u), f[2])) t2 = u;
  if (t2 < 0 || m.coarse(t2) != m.coarse(t) || !(m.gamma(t2) < m.target())) return Outcome::NotApplicable;
  const std::uint64_t pair = (std::uint64_t(std::uint32_t(std::min(t, t2))) << 32) | std::uint32_t(std::max(t, t2));
  if (!s.failed_flips.insert(pair).second) return Outcome::NotApplicable;  // tried from t2 this sweep
  Node e = -1;
  for (Node n : m.tet(t2))
    if (n != f[0] && n != f[1] && n != f[2]) e = n;
  const Node probe = m.complete(d) ? d : (m.complete(e) ? e : -1);
  if (probe < 0) return Outcome::NotApplicable;
  // The faces of t other than the shared one keep their orientation, with e as new apex.
  s.new_tets.clear();
  for (int j = 0; j < 4; ++j) {
    if (j == k) continue;
    Tet n = T;
    n[std::size_t(j)] = e;
    s.new_tets.push_back(n);
  }
  const Local old[2] = {t, t2};
  const SetQuality before = old_quality(m, old, old + 2);
  if (!better(new_tets_quality(m, s, before), before)) return Outcome::Rejected;
  // The new edge d-e must not exist yet (it cannot in a valid mesh: checked, not assumed).
  if (edge_exists(m, probe, probe == d ? e : d, s.star2)) return Outcome::Rejected;
  replace(m, old, old + 2, s.new_tets, s.new_gammas, m.coarse(t), s);
  return Outcome::Accepted;
}

bool edge_ring(const QualityMesh& m, Node a, Node b, Index coarse, std::size_t max_size, Scratch& s) {
  const Node anchor = m.complete(a) ? a : (m.complete(b) ? b : -1);
  if (anchor < 0) return false;
  m.star(anchor, s.star);
  const Node other = anchor == a ? b : a;
  s.ring.clear();
  s.ring_edges.clear();
  for (Local u : s.star) {
    const Tet& t = m.tet(u);
    if (!contains(t, other)) continue;
    if (m.coarse(u) != coarse || s.ring.size() == max_size) return false;
    s.ring.push_back(u);
    std::array<Node, 2> e{-1, -1};
    for (int k = 0, n = 0; k < 4; ++k)
      if (t[std::size_t(k)] != a && t[std::size_t(k)] != b) e[std::size_t(n++)] = t[std::size_t(k)];
    s.ring_edges.push_back(e);
  }
  return s.ring.size() >= 3 && order_cycle(s.ring_edges, s.cycle, s.used);
}

namespace {

// Would the fan from link node q (position iq in s.cycle) add an edge or face that exists
// outside the ring? Its new edges join q to the link nodes not next to it; with a ring of
// three it adds no edge but the link triangle.
bool fan_collides(const QualityMesh& m, std::size_t iq, Scratch& s) {
  const std::size_t n = s.cycle.size();
  const Node q = s.cycle[iq];
  m.star(q, s.star2);
  for (Local u : s.star2) {
    if (std::find(s.ring.begin(), s.ring.end(), u) != s.ring.end()) continue;
    const Tet& t = m.tet(u);
    if (n == 3) {
      if (contains(t, s.cycle[(iq + 1) % 3]) && contains(t, s.cycle[(iq + 2) % 3])) return true;
      continue;
    }
    for (std::size_t k = 2; k + 1 < n; ++k)
      if (contains(t, s.cycle[(iq + k) % n])) return true;
  }
  return false;
}

}  // namespace

Outcome remove_edge(QualityMesh& m, Local t, int i, int j, Scratch& s, std::size_t& ring) {
  ring = 0;
  const Node a = m.tet(t)[std::size_t(i)], b = m.tet(t)[std::size_t(j)];
  if (!s.failed_removals.insert(edge_key(a, b)).second) return Outcome::NotApplicable;  // tried this sweep
  if (m.edge_constrained(a, b)) return Outcome::NotApplicable;
  if (!edge_ring(m, a, b, m.coarse(t), kMaxRemovalRing, s)) return Outcome::NotApplicable;
  ring = s.ring.size();
  const SetQuality old = old_quality(m, s.ring.data(), s.ring.data() + s.ring.size());
  SetQuality best = old;  // the best fan's worst gamma, the old counts as bounds
  std::size_t best_q = s.cycle.size();
  bool tried = false;
  for (std::size_t iq = 0; iq < s.cycle.size(); ++iq) {
    const Node q = s.cycle[iq];
    if (!m.complete(q)) continue;
    tried = true;
    // Each ring tetrahedron without q keeps its two faces away from the edge, with q as the
    // apex in place of b, then of a.
    s.new_tets.clear();
    for (Local u : s.ring) {
      const Tet& r = m.tet(u);
      if (contains(r, q)) continue;
      Tet x = r;
      x[std::size_t(slot_of(r, b))] = q;
      s.new_tets.push_back(x);
      x = r;
      x[std::size_t(slot_of(r, a))] = q;
      s.new_tets.push_back(x);
    }
    const SetQuality g = new_tets_quality(m, s, best);
    if (!better(g, best) || fan_collides(m, iq, s)) continue;
    best.worst = g.worst;
    best_q = iq;
    s.best_tets = s.new_tets;
    s.best_gammas = s.new_gammas;
  }
  if (best_q == s.cycle.size()) return tried ? Outcome::Rejected : Outcome::NotApplicable;
  replace(m, s.ring.data(), s.ring.data() + s.ring.size(), s.best_tets, s.best_gammas, m.coarse(t), s);
  return Outcome::Accepted;
}

}  // namespace dfn::mesher::quality
