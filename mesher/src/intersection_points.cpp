// Thesis 3.2.6: the intersection points of the cut ribs, snapped to a rib end by TolDist
// (decided exactly) or TolAngle (a quality measure), before they become nodes.
#include <cmath>

#include <algorithm>
#include <tuple>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/rib_plane.h"
#include "insertion_steps.h"

namespace dfn::mesher::detail {
namespace {

// The corner of child ch with the smallest interior angle, and that angle (radians).
int smallest_corner(const PointAt& at, const FaceChild& ch, double& smallest) {
  smallest = 10;
  int corner = -1;
  for (int k = 0; k < ch.count; ++k) {
    const Point3& p = at(ch.nodes[k]);
    const Point3 u = kernel::sub_inexact(at(ch.nodes[(k + ch.count - 1) % ch.count]), p);
    const Point3 w = kernel::sub_inexact(at(ch.nodes[(k + 1) % ch.count]), p);
    const double ang = std::atan2(kernel::norm_inexact(kernel::cross_inexact(u, w)), kernel::dot_inexact(u, w));
    if (ang < smallest) {
      smallest = ang;
      corner = k;
    }
  }
  return corner;
}

// The position in child ch of its candidate point nearest corner `corner`, or -1 when it has
// only existing nodes.
int nearest_candidate(const PointAt& at, const Scratch& s, const FaceChild& ch, int corner) {
  int pick = -1;
  double best = 0;
  for (int k = 0; k < ch.count; ++k) {
    if (ch.nodes[k] < s.candidate_base) continue;
    const double d = kernel::distance_inexact(at(ch.nodes[k]), at(ch.nodes[corner]));
    if (pick < 0 || d < best) {
      pick = k;
      best = d;
    }
  }
  return pick;
}

// Snaps candidate point `id` to the nearer end of its rib, unless that moves it by more than
// tan(TolAngle) x the rib's length: in a thin face an angle is small even far from the
// corner, and snapping there would move the surface by up to the face's size. Returns
// whether it snapped.
bool snap_candidate(const SkeletonMesh& m, Fracture& f, Scratch& s, const PointAt& at, Index id, double tol_angle) {
  const std::size_t c = std::size_t(id - s.candidate_base);
  const Index r = s.candidate_rib[c];
  const Index near_end = m.rib(r).nodes[s.candidate_near_source[c] ? 0 : 1];
  const double moved = kernel::distance_inexact(at(id), m.node(near_end));
  const double length = kernel::distance_inexact(m.node(m.rib(r).nodes[0]), m.node(m.rib(r).nodes[1]));
  if (moved > std::tan(tol_angle) * length) return false;
  if (s.backoff && !s.backoff->allows(m.node(near_end))) return false;
  s.rib_point.set(r, near_end);
  s.rib_new.set(r, 0);
  s.rib_snapped.set(r, 1);
  ++f.angle_snaps;
  return true;
}

// One TolAngle snap in the children of face g, if any child needs one: whether it snapped.
bool snap_in_face(const SkeletonMesh& m, Fracture& f, Scratch& s, Index g, double tol_angle,
                  std::vector<Index>& loop, std::vector<std::uint8_t>& on_edge) {
  const PointAt at{m, &s};
  int ca, cb;
  if (!face_cut_loop(m, s, g, loop, on_edge, ca, cb)) return false;
  for (const FaceChild& ch : split_face_with(at, loop, on_edge, ca, cb)) {
    double smallest;
    const int corner = smallest_corner(at, ch, smallest);
    if (smallest >= tol_angle) continue;
    const int pick = nearest_candidate(at, s, ch, corner);
    if (pick < 0) continue;  // only existing nodes: nothing may move
    if (snap_candidate(m, f, s, at, ch.nodes[pick], tol_angle)) return true;
  }
  return false;
}

// Two ribs whose crossing points round to one double triple (ribs from one node, both cut
// within rounding of it) would make two nodes at one place, and a chord of length zero
// between them. Each such point becomes the nearer end of its rib instead: the exact points
// are closer to it than one rounding step can tell apart. Sorting makes it n log n.
void merge_coincident_candidates(const SkeletonMesh& m, Scratch& s) {
  const std::size_t n = s.candidate_point.size();
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t k = 0; k < n; ++k) order[k] = k;
  auto key = [&](std::uint32_t k) {
    const Point3& p = s.candidate_point[k];
    return std::tie(p.x, p.y, p.z);
  };
  std::sort(order.begin(), order.end(), [&](std::uint32_t i, std::uint32_t j) { return key(i) < key(j); });
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && s.candidate_point[order[j]] == s.candidate_point[order[i]]) ++j;
    if (j - i > 1)
      for (std::size_t k = i; k < j; ++k) {
        const Index r = s.candidate_rib[order[k]];
        s.rib_point.set(r, m.rib(r).nodes[s.candidate_near_source[order[k]] ? 0 : 1]);
        s.rib_new.set(r, 0);
      }
    i = j;
  }
}

}  // namespace

// Thesis 3.2.6, TolDist: what an intersection point becomes, on rib r: the nearer end when
// within tolerance (decided exactly), or when rounding lands on an end; else a candidate
// point, which TolAngle may still snap before it becomes a node.
void decide_intersection_points(SkeletonMesh& m, const kernel::PlaneClassifier& plane, Scratch& s,
                                const std::vector<Index>& ribs, double tol,
                                const NodeFlags* on_surface, const NodeSides* sides) {
  s.rib_point.clear();
  s.rib_new.clear();
  s.rib_snapped.clear();
  s.candidate_base = Index(m.node_count());
  s.candidate_point.clear();
  s.candidate_rib.clear();
  s.candidate_near_source.clear();
  for (Index r : ribs) {
    const Index a = m.rib(r).nodes[0], b = m.rib(r).nodes[1];
    // An end already on the fracture is the intersection point.
    if (on_surface && ((*on_surface)[a] || (*on_surface)[b])) {
      s.rib_point.set(r, (*on_surface)[a] ? a : b);
      continue;
    }
    // An end on the plane, exactly or within the rounding floor (classify_nodes).
    if (sides && sides->classified(std::max(a, b)) && ((*sides)[a] == Side::On || (*sides)[b] == Side::On)) {
      s.rib_point.set(r, (*sides)[a] == Side::On ? a : b);
      continue;
    }
    const Point3 A = m.node(a), B = m.node(b);
    // Within kRoundingFloor of the rib's length an end is the point whatever the user's
    // tolerance: a point that close cannot be told apart from the end by the double
    // arithmetic of the volume mesher and of readers. It is not a snap (never declined).
    const double floor = kRoundingFloor * kernel::distance_inexact(A, B);
    const auto snap = kernel::snap_rib_to_plane(plane, A, B, std::max(tol, floor));
    const auto& q = snap.query;
    const bool a_within = q.source_distance_vs_tol != kernel::Comparison::Larger;
    const bool b_within = q.target_distance_vs_tol != kernel::Comparison::Larger;
    // An end on the plane (or within the floor) is the point itself; one within TolDist is a
    // snap, which the back-off may decline. Which it is needs a second exact query only when
    // an end is within a TolDist larger than the floor.
    bool a_forced = a_within, b_forced = b_within;
    if ((a_within || b_within) && tol > floor) {
      const auto forced = kernel::query_rib_snap(plane, A, B, floor);
      a_forced = forced.source_distance_vs_tol != kernel::Comparison::Larger;
      b_forced = forced.target_distance_vs_tol != kernel::Comparison::Larger;
    }
    auto allowed = [&](const Point3& p) { return !s.backoff || s.backoff->allows(p); };
    const bool a_close = a_forced || (a_within && allowed(A));
    const bool b_close = b_forced || (b_within && allowed(B));
    Index node = kNone;
    if (a_close && (q.nearer != kernel::NearerEnd::Target || !b_close)) node = a;
    else if (b_close) node = b;
    if (node != kNone) {
      s.rib_snapped.set(r, !(node == a ? a_forced : b_forced));
    } else {
      const Point3 x = snap.has_point ? snap.point : kernel::construct_rib_plane_intersection(plane, A, B);
      if (x == A) node = a;
      else if (x == B) node = b;
      else {
        node = s.candidate_base + Index(s.candidate_point.size());
        s.candidate_point.push_back(x);
        s.candidate_rib.push_back(r);
        s.candidate_near_source.push_back(q.nearer != kernel::NearerEnd::Target);
        s.rib_new.set(r, 1);
      }
    }
    s.rib_point.set(r, node);
  }
  merge_coincident_candidates(m, s);
}

// Thesis 3.2.6, TolAngle: while a child of an intersected face would have an interior angle
// below tol_angle, the candidate point of that child nearest the small angle snaps to the
// nearer end of its rib, unless that moves it by more than tan(tol_angle) x the rib's length.
// Snapping on a rib changes every face around it, so faces are revisited (from the first)
// until none changes; each snap moves a point from a rib to a node, so it ends. Angles are
// quality measures (rounded); the topology stays decided by exact predicates.
void impose_tol_angle(const SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& faces,
                      double tol_angle) {
  if (tol_angle <= 0 || s.candidate_point.empty()) return;
  std::vector<Index> loop;
  std::vector<std::uint8_t> on_edge;
  // Bound: each round but the last snaps one candidate, and a snapped one never returns.
  const std::size_t rounds = s.candidate_point.size() + 1;
  for (std::size_t round = 0; round < rounds; ++round) {
    bool changed = false;
    for (Index g : faces)
      if (snap_in_face(m, f, s, g, tol_angle, loop, on_edge)) {
        changed = true;
        break;
      }
    if (!changed) return;
  }
  DFN_ASSERT(false, "TolAngle snaps at most every candidate once");
}

// The candidates still standing become nodes and split their ribs.
void create_intersection_nodes(SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& ribs) {
  for (Index r : ribs) {
    if (!s.rib_new[r]) {
      ++f.snapped_points;
      continue;
    }
    const std::size_t k = std::size_t(s.rib_point[r] - s.candidate_base);
    const Index node = m.add_node(s.candidate_point[k]);
    m.split_rib(r, node);
    s.rib_point.set(r, node);
    ++f.split_ribs;
  }
  s.candidate_base = Index(m.node_count());
  s.candidate_point.clear();
}

}  // namespace dfn::mesher::detail
