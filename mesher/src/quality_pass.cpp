// The quality pass after the volume mesh, in the spirit of TetWild's local operations: the
// tetrahedra below Parameters::optimize_gamma, worst first, each given the first operation
// that improves it (edge removals of its edges, moves of its nodes, 2-3 flips across its
// faces, a split of its longest splittable edge), in at most optimize_passes sweeps. The operations and
// why they keep the mesh valid: quality_ops.h; the working region: quality_mesh.h.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "dfnkit/kernel/quality.h"
#include "parallel.h"
#include "quality_ops.h"
#include "two_scale_steps.h"

namespace dfn::mesher {
namespace quality {
namespace {

/// Edges of a tetrahedron by slots.
constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
/// Edges a sliver's split tries, longest first (a second one rarely succeeded).
constexpr int kSplitTries = 1;

void count(Outcome o, OperationCount& c) {
  if (o == Outcome::Accepted) ++c.accepted;
  if (o == Outcome::Rejected) ++c.rejected;
}

// Per-vertex stamps of the sweeps (grown when splits add nodes): the last sweep that moved
// the node, and the last that tried to.
struct Stamps {
  std::vector<int> changed, tried;
  void fit(std::size_t n) {
    if (changed.size() < n) {
      changed.resize(n + n / 2 + 16, 0);
      tried.resize(changed.size(), 0);
    }
  }
};

// The first operation that improves tetrahedron t, the most often successful first (measured
// on Table 4.2 and the Berre cases): edge removals (3-2, 4-4), moves of its
// nodes (each at most once per sweep), 2-3 flips, a split of its longest edge.
bool improve_tet(QualityMesh& m, Local t, int sweep, Scratch& s, Stamps& st, QualityPassReport& r) {
  for (const auto& e : kEdges) {
    std::size_t ring = 0;
    const Outcome o = remove_edge(m, t, e[0], e[1], s, ring);
    count(o, ring == 3 ? r.flips_3_2 : r.flips_4_4);  // rings of 3 and 4 only
    if (o == Outcome::Accepted) return true;
  }
  const Tet tet = m.tet(t);
  for (Node v : tet) {
    const std::int32_t lv = m.vertex_of(v);
    if (st.tried[std::size_t(lv)] == sweep) continue;
    st.tried[std::size_t(lv)] = sweep;
    const VertexData& vd = m.vertex(lv);
    OperationCount& c = vd.mobility != Mobility::Sliding                 ? r.smoothing
                        : std::size_t(vd.plane) < m.fracture_plane_count() ? r.fracture_sliding
                                                                           : r.face_sliding;
    const Outcome o = move_node(m, v, s);
    count(o, c);
    if (o == Outcome::Accepted) return true;
  }
  for (int k = 0; k < 4; ++k) {
    const Outcome o = flip_2_3(m, t, k, s);
    count(o, r.flips_2_3);
    if (o == Outcome::Accepted) return true;
  }
  // A split, longest edges first (ties by slot order), until one is tried.
  std::array<int, 6> order{0, 1, 2, 3, 4, 5};
  double len[6];
  for (int e = 0; e < 6; ++e)
    len[e] = kernel::distance_inexact(m.nodes[std::size_t(tet[std::size_t(kEdges[e][0])])],
                                      m.nodes[std::size_t(tet[std::size_t(kEdges[e][1])])]);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return len[a] > len[b]; });
  int tries = 0;
  for (int e : order) {
    const Outcome o = split_edge(m, t, kEdges[e][0], kEdges[e][1], s);
    count(o, r.edge_splits);
    if (o == Outcome::Accepted) return true;
    if (o == Outcome::Rejected && ++tries == kSplitTries) break;
  }
  return false;
}

// Sweeps over the tetrahedra below target, worst first (ties by id: deterministic). The
// first sweep visits all of them; a later one only those the sweep before made or reshaped
// (added, or with a node moved): a tetrahedron no operation improved stays so unless it
// changes. Each sweep's queue is fixed when it starts (at most the working mesh's size), and
// each queued tetrahedron gets at most one operation: every sweep is bounded.
void run_sweeps(QualityMesh& m, const Parameters& parameters, QualityPassReport& r) {
  Scratch s;
  Stamps st;
  std::vector<Local> queue;
  const double target = parameters.optimize_gamma;
  Local first_new = 0;  // the tetrahedra added by the sweep before start here
  for (int sweep = 1; sweep <= parameters.optimize_passes; ++sweep) {
    st.fit(m.vertex_count());
    queue.clear();
    for (Local t = 0; t < Local(m.tet_count()); ++t) {
      if (m.dead(t) || !(m.gamma(t) < target)) continue;
      bool changed = sweep == 1 || t >= first_new;
      for (Node n : m.tet(t)) changed |= st.changed[std::size_t(m.vertex_of(n))] == sweep - 1;
      if (changed) queue.push_back(t);
    }
    if (queue.empty()) break;
    std::sort(queue.begin(), queue.end(), [&](Local a, Local b) {
      return m.gamma(a) < m.gamma(b) || (m.gamma(a) == m.gamma(b) && a < b);
    });
    ++r.passes_run;
    s.new_sweep();
    first_new = Local(m.tet_count());
    std::size_t accepted = 0;
    for (Local t : queue) {
      if (m.dead(t) || !(m.gamma(t) < target)) continue;
      s.moved = -1;
      if (!improve_tet(m, t, sweep, s, st, r)) continue;
      ++accepted;
      st.fit(m.vertex_count());
      if (s.moved >= 0) st.changed[std::size_t(m.vertex_of(s.moved))] = sweep;
    }
    if (accepted == 0) break;
  }
}

}  // namespace
}  // namespace quality

namespace {

// Figures of a set of gammas.
struct GammaSummary {
  double min = std::numeric_limits<double>::infinity(), sum = 0;
  std::size_t count = 0, below_target = 0, below_0_1 = 0;
  void add(double g, double target) {
    min = std::min(min, g);
    sum += g;
    ++count;
    below_target += g < target;
    below_0_1 += g < 0.1;
  }
};

}  // namespace

QualityPassReport improve_quality(TwoScaleState& state, const Parameters& parameters) {
  QualityPassReport r;
  if (!parameters.optimize || state.tets.empty()) return r;
  const auto start = std::chrono::steady_clock::now();
  r.optimized = true;
  const double target = parameters.optimize_gamma;
  const auto& nodes = state.mesh.nodes;
  std::vector<double> gamma(state.tets.size());
  for_each_chunk(state.tets.size(), std::size_t(1) << 15, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t) {
      const auto& q = state.tets[t];
      gamma[t] = kernel::tetrahedron_gamma_gmsh(nodes[std::size_t(q[0])], nodes[std::size_t(q[1])],
                                                nodes[std::size_t(q[2])], nodes[std::size_t(q[3])]);
    }
  });
  GammaSummary before;  // in order: the sums do not depend on the thread count
  for (double g : gamma) before.add(g, target);
  r.gamma_min_before = before.min;
  r.gamma_mean_before = before.sum / double(before.count);
  r.below_target_before = before.below_target;
  r.below_0_1_before = before.below_0_1;
  GammaSummary after = before;
  if (before.below_target > 0 && parameters.optimize_passes > 0) {
    quality::QualityMesh m(state, gamma, target);
    r.region_tetrahedra = m.original_count();
    quality::run_sweeps(m, parameters, r);
    // After: the tetrahedra outside the region as they were, the region's alive ones.
    after = {};
    const double kRegion = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < m.original_count(); ++t) gamma[std::size_t(m.origin(quality::Local(t)))] = kRegion;
    for (double g : gamma)
      if (g != kRegion) after.add(g, target);
    for (quality::Local t = 0; t < quality::Local(m.tet_count()); ++t)
      if (!m.dead(t)) after.add(m.gamma(t), target);
    m.write_back(state);
  }
  r.gamma_min_after = after.min;
  r.gamma_mean_after = after.sum / double(after.count);
  r.below_target_after = after.below_target;
  r.below_0_1_after = after.below_0_1;
  r.seconds_quality = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace dfn::mesher
