// Thesis 3.2.5: the split patterns of Figure 3.2.7 in their generic form, and the refinement
// of the faces the fracture (or a recovery plane) intersects.
#include <algorithm>

#include "dfnkit/kernel/check.h"
#include "dfnkit/mesher/tetrahedral_split.h"
#include "insertion_steps.h"

namespace dfn::mesher {
namespace detail {
namespace {

// A part of a face cut by its chord.
struct Part {
  std::vector<Index> v;
  std::vector<std::uint8_t> straight;  // a node inside one of the father's edges
};

// The face's loop, or its two parts when a chord joins positions chord_a and chord_b. The
// chord's ends are corners of both parts.
std::vector<Part> face_parts(const std::vector<Index>& loop, const std::vector<std::uint8_t>& on_edge, int chord_a,
                             int chord_b) {
  if (chord_a < 0) return {{loop, on_edge}};
  const int n = int(loop.size());
  auto part = [&](int from, int to) {
    Part p;
    for (int i = from;; i = (i + 1) % n) {
      p.v.push_back(loop[i]);
      p.straight.push_back(i == chord_a || i == chord_b ? 0 : on_edge[i]);
      if (i == to) break;
    }
    return p;
  };
  std::vector<Part> parts;
  parts.push_back(part(chord_a, chord_b));
  parts.push_back(part(chord_b, chord_a));
  return parts;
}

void add_triangle(std::vector<FaceChild>& out, Index a, Index b, Index c) {
  FaceChild ch;
  ch.count = 3;
  ch.nodes = {a, b, c, kNone};
  out.push_back(ch);
}

// The children of one convex part. A node inside an edge is never a corner of a child: fan
// from it (thesis patterns 4 and 8). The fan's triangles are not flat, because the part is
// convex and the apex lies on none of the other edges' lines. Otherwise the part is strictly
// convex: triangles and quadrilaterals are kept, larger parts lose their best ears.
void split_part(const PointAt& at, const Part& p, std::vector<FaceChild>& out) {
  const int k = int(p.v.size());
  DFN_ASSERT(k >= 3, "a face part has at least three corners");
  int apex = -1;
  for (int i = 0; i < k && apex < 0; ++i)
    if (p.straight[i]) apex = i;
  if (apex >= 0) {
    for (int j = 1; j + 1 < k; ++j) add_triangle(out, p.v[apex], p.v[(apex + j) % k], p.v[(apex + j + 1) % k]);
    return;
  }
  std::vector<Index> v = p.v;
  while (v.size() > 4) {
    const int kk = int(v.size());
    int best = 0;
    double best_angle = -1;
    for (int i = 0; i < kk; ++i) {
      const double a = min_angle(at(v[(i + kk - 1) % kk]), at(v[i]), at(v[(i + 1) % kk]));
      if (a > best_angle) {
        best_angle = a;
        best = i;
      }
    }
    add_triangle(out, v[(best + kk - 1) % kk], v[best], v[(best + 1) % kk]);
    v.erase(v.begin() + best);
  }
  FaceChild ch;
  ch.count = int(v.size());
  std::copy(v.begin(), v.end(), ch.nodes.begin());
  out.push_back(ch);
}

}  // namespace

std::vector<FaceChild> split_face_with(const PointAt& at, const std::vector<Index>& loop,
                                       const std::vector<std::uint8_t>& on_edge, int chord_a, int chord_b) {
  DFN_PRECONDITION(loop.size() == on_edge.size(), "one flag per loop node");
  std::vector<FaceChild> out;
  for (const Part& p : face_parts(loop, on_edge, chord_a, chord_b)) split_part(at, p, out);
  return out;
}

// A nearly flat quadrilateral (its corners rounded intersection points of earlier fractures)
// can have its corners alternate sides of a plane: all four ribs straddle it, which no cut
// pattern covers. Such youngest quadrilaterals are split first into two triangles along
// the smallest-id diagonal (the rule the volume mesh uses).
void split_alternating_quads(SkeletonMesh& m, SkeletonIndex& index, const kernel::PlaneClassifier& plane,
                             const std::function<bool(Index)>& is_above) {
  // Only a quadrilateral that may alternate (not exactly planar and strictly convex) can,
  // and its box then meets the plane: the index's candidates near the plane are all there
  // is to test. They are split in increasing order, as a pass over every face would.
  index.update(m);
  std::vector<Index> quads;
  index.quads_near_plane(plane, quads);
  for (Index g : quads) {
    const Face& fc = m.face(g);
    if (!fc.is_youngest() || fc.corner_count() != 4) continue;
    const bool a0 = is_above(fc.nodes[0]), a1 = is_above(fc.nodes[1]), a2 = is_above(fc.nodes[2]),
               a3 = is_above(fc.nodes[3]);
    if (a0 == a1 || a1 == a2 || a2 == a3 || a3 == a0) continue;
    const std::array<std::int64_t, 4> ids{fc.nodes[0], fc.nodes[1], fc.nodes[2], fc.nodes[3]};
    FaceChild t[2];
    const auto tri = quad_triangles(quad_diagonal(ids));
    for (int c = 0; c < 2; ++c) {
      t[c].count = 3;
      t[c].nodes = {fc.nodes[tri[c][0]], fc.nodes[tri[c][1]], fc.nodes[tri[c][2]], kNone};
    }
    m.refine_face(g, t);
  }
}

// The youngest faces around the ribs to split or snap: the faces the fracture intersects.
std::vector<Index> intersected_faces(const SkeletonMesh& m, const std::vector<Index>& ribs) {
  std::vector<Index> faces = faces_around(m, ribs);
  std::sort(faces.begin(), faces.end());
  return faces;
}

// Face g's corners with its ribs' new points inserted, and the chord of its cut when the
// cut joins two loop nodes that no edge joins (thesis 3.2.5, the status vector in loop
// form). Returns whether the face must be refined.
bool face_cut_loop(const SkeletonMesh& m, const Scratch& s, Index g, std::vector<Index>& loop,
                   std::vector<std::uint8_t>& on_edge, int& ca, int& cb) {
  const Face& fc = m.face(g);
  const int n = fc.corner_count();
  loop.clear();
  on_edge.clear();
  Index cut[2] = {kNone, kNone};
  int cuts = 0;
  for (int k = 0; k < n; ++k) {
    loop.push_back(fc.nodes[k]);
    on_edge.push_back(0);
    const Index r = fc.ribs[k];
    if (s.rib_point[r] != kNone) {
      if (cuts < 2) cut[cuts] = r;
      ++cuts;
      if (s.rib_new[r]) {
        loop.push_back(s.rib_point[r]);
        on_edge.push_back(1);
      }
    }
  }
  DFN_ASSERT(cuts <= 2, "a convex face has at most two straddling ribs");
  auto position = [&](Index node) {
    for (int i = 0; i < int(loop.size()); ++i)
      if (loop[i] == node) return i;
    return -1;
  };
  ca = cb = -1;
  if (cuts == 2 && s.face_in_cut_shell[g]) {
    const Index P = s.rib_point[cut[0]], Q = s.rib_point[cut[1]];
    const int L = int(loop.size());
    const int i = position(P), j = position(Q);
    if (P != Q && (i + 1) % L != j && (j + 1) % L != i) {
      ca = std::min(i, j);
      cb = std::max(i, j);
    }
  }
  return int(loop.size()) != n || ca >= 0;
}

// Thesis 3.2.5: refine every face that has a new node on a rib, or whose cut segment joins
// two of its nodes that no edge joins (the split patterns of Figure 3.2.7).
void refine_intersected_faces(SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& faces) {
  std::vector<Index> loop;
  std::vector<std::uint8_t> on_edge;
  for (Index g : faces) {
    int ca, cb;
    if (!face_cut_loop(m, s, g, loop, on_edge, ca, cb)) continue;
    const auto children = split_face(m, loop, on_edge, ca, cb);
    m.refine_face(g, children);
    ++f.refined_faces;
  }
}

Index conform_to_cut(SkeletonMesh& m, Fracture& f, Scratch& s, const kernel::PlaneClassifier& plane,
                     const std::vector<Index>& ribs, const InsertionOptions& options,
                     const NodeFlags* on_surface, const NodeSides* sides) {
  decide_intersection_points(m, plane, s, ribs, options.tol_dist, on_surface, sides);
  const std::vector<Index> faces = intersected_faces(m, ribs);
  impose_tol_angle(m, f, s, faces, options.tol_angle);
  const Index first_new_node = Index(m.node_count());
  create_intersection_nodes(m, f, s, ribs);
  refine_intersected_faces(m, f, s, faces);
  return first_new_node;
}

// The youngest rib joining u and v among the descendants of face g (g included).
Index rib_in_face(const SkeletonMesh& m, Index g, Index u, Index v) {
  std::vector<Index> leaves;
  m.youngest_faces(g, leaves);
  for (Index h : leaves) {
    const Face& fc = m.face(h);
    for (int k = 0; k < fc.corner_count(); ++k) {
      const Rib& rb = m.rib(fc.ribs[k]);
      if ((rb.nodes[0] == u && rb.nodes[1] == v) || (rb.nodes[0] == v && rb.nodes[1] == u)) return fc.ribs[k];
    }
  }
  return kNone;
}

}  // namespace detail

std::vector<FaceChild> split_face(const SkeletonMesh& m, const std::vector<Index>& loop,
                                  const std::vector<std::uint8_t>& on_edge, int chord_a, int chord_b) {
  return detail::split_face_with(detail::PointAt{m}, loop, on_edge, chord_a, chord_b);
}

}  // namespace dfn::mesher
