// Thesis 3.2 (conforming the skeleton to a fracture) and 3.3 (meshing its surface). Each step
// of the thesis' loop body is a function here with its name.
#include "dfnkit/mesher/fracture_insertion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/kernel/rib_plane.h"
#include "dfnkit/kernel/rolodex.h"
#include "dfnkit/kernel/segment_polygon.h"
#include "dfnkit/mesher/small_fracture.h"
#include "dfnkit/mesher/tetrahedral_split.h"

namespace dfn::mesher {
namespace {

using kernel::Point3;
using kernel::Side;

[[noreturn]] void fracture_error(const Fracture& f, const std::string& what) {
  throw kernel::InputError("fracture " + std::to_string(f.index) + ": " + what);
}

// Smallest angle of triangle (a, b, c), in radians; for choosing among valid options only.
double min_angle(const Point3& a, const Point3& b, const Point3& c) {
  auto angle = [](const Point3& o, const Point3& p, const Point3& q) {
    const Point3 u = kernel::sub_inexact(p, o), v = kernel::sub_inexact(q, o);
    return std::atan2(kernel::norm_inexact(kernel::cross_inexact(u, v)), kernel::dot_inexact(u, v));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Per-insertion scratch, sized to the mesh once per fracture.
struct Scratch {
  std::vector<Side> side;               // exact side of every node
  std::vector<std::uint8_t> rib_state;  // 0: not straddling, 1: straddling, 2: crosses the polygon
  std::vector<Index> rib_point;         // intersection node of a rib to split or snap, else kNone
  std::vector<std::uint8_t> rib_new;    // 1 when rib_point is a new node (the rib is split)
  std::vector<std::uint8_t> polyhedron_mark;
  std::vector<std::uint8_t> face_in_cut_shell;
  // Intersection points not snapped yet: rib_point holds `candidate_base + k` for candidate
  // k until create_intersection_nodes makes them nodes.
  Index candidate_base = 0;
  std::vector<Point3> candidate_point;
  std::vector<Index> candidate_rib;
  std::vector<std::uint8_t> candidate_near_source;  // the nearer rib end (exact, TolDist query)
};

// Coordinates of a node or of a candidate intersection point.
struct PointAt {
  const SkeletonMesh& m;
  const Scratch& s;
  const Point3& operator()(Index id) const {
    return id < s.candidate_base ? m.node(id) : s.candidate_point[std::size_t(id - s.candidate_base)];
  }
};

bool above(const Scratch& s, Index n) { return s.side[n] == Side::Above; }

// Step 0 (thesis 3.2.2): the side of every node, exactly. The binary view counts On as below.
void classify_nodes(const SkeletonMesh& m, const Fracture& f, Scratch& s) {
  s.side.resize(m.node_count());
  const kernel::PlaneClassifier& plane = f.polygon.plane();
  for (std::size_t n = 0; n < m.node_count(); ++n) s.side[n] = plane.classify(m.node(Index(n)));
}

// Step 1 (thesis 3.2.3-3.2.4): youngest ribs with ends on both sides, and whether each one
// crosses the polygon (exact, from orientation signs only).
void find_cut_ribs(const SkeletonMesh& m, Fracture& f, Scratch& s, std::vector<Index>& in_bounds) {
  s.rib_state.assign(m.rib_count(), 0);
  for (Index r = 0; r < Index(m.rib_count()); ++r) {
    const Rib& rb = m.rib(r);
    if (!rb.is_youngest() || rb.first_card == kNone) continue;
    const Index a = rb.nodes[0], b = rb.nodes[1];
    if (above(s, a) == above(s, b)) continue;
    s.rib_state[r] = 1;
    ++f.straddling_ribs;
    const auto crossing = kernel::segment_crosses_polygon(f.polygon, m.node(a), m.node(b), s.side[a], s.side[b]);
    if (crossing.kind != kernel::CrossingKind::None) {
      s.rib_state[r] = 2;
      in_bounds.push_back(r);
    }
  }
  f.in_bounds_ribs = in_bounds.size();
}

// A nearly flat quadrilateral (its corners rounded intersection points of earlier fractures)
// can have its corners alternate sides of a plane: all four ribs straddle it, which no cut
// pattern covers. Such youngest quadrilaterals are split first into two triangles along
// the smallest-id diagonal (the rule the volume mesh uses).
template <class Above>
void split_alternating_quads(SkeletonMesh& m, const Above& is_above) {
  const Index faces = Index(m.face_count());
  for (Index g = 0; g < faces; ++g) {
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

// The straddling ribs of polyhedron p's shell, and whether every one crosses the polygon.
bool shell_fully_in_bounds(const SkeletonMesh& m, const Scratch& s, Index p, std::vector<OrientedFace>& tmp) {
  tmp.clear();
  m.youngest_shell(p, tmp);
  for (OrientedFace o : tmp) {
    const Face& fc = m.face(face_of(o));
    for (int k = 0; k < fc.corner_count(); ++k)
      if (s.rib_state[fc.ribs[k]] == 1) return false;
  }
  return true;
}

// Exactly: does segment [p, q] meet the closed triangle (a, b, c)? Not for a segment in the
// triangle's plane (then the fracture lies on the face, a case of incorporation).
bool segment_meets_triangle(const Point3& p, const Point3& q, const Point3& a, const Point3& b, const Point3& c) {
  using kernel::orient3d;
  using kernel::Sign;
  const Sign sp = orient3d(a, b, c, p), sq = orient3d(a, b, c, q);
  if (sp == sq) return false;  // same side, or both on the plane
  const Sign s1 = orient3d(p, q, a, b), s2 = orient3d(p, q, b, c), s3 = orient3d(p, q, c, a);
  const bool has_pos = s1 == Sign::Positive || s2 == Sign::Positive || s3 == Sign::Positive;
  const bool has_neg = s1 == Sign::Negative || s2 == Sign::Negative || s3 == Sign::Negative;
  return !(has_pos && has_neg);
}

bool polygon_edge_crosses_face(const SkeletonMesh& m, const kernel::FracturePolygon& poly, const Face& fc) {
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Point3& p = poly.corner(k);
    const Point3& q = poly.corner(poly.next(k));
    if (segment_meets_triangle(p, q, m.node(fc.nodes[0]), m.node(fc.nodes[1]), m.node(fc.nodes[2]))) return true;
    if (fc.corner_count() == 4 &&
        segment_meets_triangle(p, q, m.node(fc.nodes[0]), m.node(fc.nodes[2]), m.node(fc.nodes[3])))
      return true;
  }
  return false;
}

// Fracture limits, first part (thesis 3.4): the polyhedra the surface will go through. Every
// polyhedron around a rib that crosses the polygon is a candidate; Extended keeps them all
// (their whole cross-section by the plane: the boundary control volumes are extended to
// their shells), Truncated keeps those whose cross-section the polygon covers.
std::vector<Index> select_intersected_polyhedra(const SkeletonMesh& m, const Fracture& f, Scratch& s,
                                                const std::vector<Index>& in_bounds) {
  s.polyhedron_mark.assign(m.polyhedron_count(), 0);
  std::vector<Index> candidates;
  for (Index r : in_bounds) {
    const Card first = m.rib(r).first_card;
    Card c = first;
    do {
      const Face& g = m.face(face_of_card(c));
      for (Index p : g.polyhedra)
        if (p >= 0 && !s.polyhedron_mark[p]) {
          s.polyhedron_mark[p] = 1;
          candidates.push_back(p);
        }
      c = m.next_card(c);
    } while (c != first);
  }
  if (f.limit != FractureLimit::Truncated) {
    // Polyhedra that the polygon enters through a face without crossing any of their ribs
    // (near its corners): a polygon edge crosses one of their faces. Only faces with a
    // straddling rib can meet the polygon's edges, which lie in its plane.
    std::vector<std::uint8_t> seen(m.face_count(), 0);
    for (Index r = 0; r < Index(s.rib_state.size()); ++r) {
      if (s.rib_state[r] == 0) continue;
      const Card first = m.rib(r).first_card;
      Card c = first;
      do {
        const Index g = face_of_card(c);
        c = m.next_card(c);
        if (seen[g]) continue;
        seen[g] = 1;
        const Face& fc = m.face(g);
        const bool needed = (fc.polyhedra[0] >= 0 && !s.polyhedron_mark[fc.polyhedra[0]]) ||
                            (fc.polyhedra[1] >= 0 && !s.polyhedron_mark[fc.polyhedra[1]]);
        if (!needed || !polygon_edge_crosses_face(m, f.polygon, fc)) continue;
        for (Index p : fc.polyhedra)
          if (p >= 0 && !s.polyhedron_mark[p]) {
            s.polyhedron_mark[p] = 1;
            candidates.push_back(p);
          }
      } while (c != first);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  if (f.limit != FractureLimit::Truncated) return candidates;  // extended, and recovered before recovery
  std::vector<Index> kept;
  std::vector<OrientedFace> tmp;
  for (Index p : candidates)
    if (shell_fully_in_bounds(m, s, p, tmp)) kept.push_back(p);
  return kept;
}

// Thesis 3.2.6, TolDist: what an intersection point becomes, on rib r: the nearer end when
// within tolerance (decided exactly), or when rounding lands on an end; else a candidate
// point, which TolAngle may still snap before it becomes a node.
void decide_intersection_points(SkeletonMesh& m, const kernel::PlaneClassifier& plane, Scratch& s,
                                const std::vector<Index>& ribs, double tol,
                                const std::vector<std::uint8_t>* on_surface = nullptr) {
  s.rib_point.assign(m.rib_count(), kNone);
  s.rib_new.assign(m.rib_count(), 0);
  s.candidate_base = Index(m.node_count());
  s.candidate_point.clear();
  s.candidate_rib.clear();
  s.candidate_near_source.clear();
  for (Index r : ribs) {
    const Index a = m.rib(r).nodes[0], b = m.rib(r).nodes[1];
    // An end already on the fracture is the intersection point.
    if (on_surface && !on_surface->empty() && ((*on_surface)[a] || (*on_surface)[b])) {
      s.rib_point[r] = (*on_surface)[a] ? a : b;
      continue;
    }
    const Point3 A = m.node(a), B = m.node(b);
    const auto snap = kernel::snap_rib_to_plane(plane, A, B, tol);
    const auto& q = snap.query;
    Index node = kNone;
    const bool a_close = q.source_distance_vs_tol != kernel::Comparison::Larger;
    const bool b_close = q.target_distance_vs_tol != kernel::Comparison::Larger;
    if (a_close && (q.nearer != kernel::NearerEnd::Target || !b_close)) node = a;
    else if (b_close) node = b;
    if (node == kNone) {
      const Point3 x = snap.point;
      if (x == A) node = a;
      else if (x == B) node = b;
      else {
        node = s.candidate_base + Index(s.candidate_point.size());
        s.candidate_point.push_back(x);
        s.candidate_rib.push_back(r);
        s.candidate_near_source.push_back(q.nearer != kernel::NearerEnd::Target);
        s.rib_new[r] = 1;
      }
    }
    s.rib_point[r] = node;
  }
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
    s.rib_point[r] = node;
    ++f.split_ribs;
  }
  s.candidate_base = Index(m.node_count());
  s.candidate_point.clear();
}

}  // namespace

namespace {

template <class At>
std::vector<FaceChild> split_face_with(const At& at, const std::vector<Index>& loop,
                                       const std::vector<std::uint8_t>& on_edge, int chord_a, int chord_b) {
  DFN_PRECONDITION(loop.size() == on_edge.size(), "one flag per loop node");
  struct Part {
    std::vector<Index> v;
    std::vector<std::uint8_t> straight;  // a node inside one of the father's edges
  };
  const int n = int(loop.size());
  std::vector<Part> parts;
  if (chord_a >= 0) {
    // The chord's ends are corners of both parts.
    Part A, B;
    for (int i = chord_a;; i = (i + 1) % n) {
      A.v.push_back(loop[i]);
      A.straight.push_back(i == chord_a || i == chord_b ? 0 : on_edge[i]);
      if (i == chord_b) break;
    }
    for (int i = chord_b;; i = (i + 1) % n) {
      B.v.push_back(loop[i]);
      B.straight.push_back(i == chord_a || i == chord_b ? 0 : on_edge[i]);
      if (i == chord_a) break;
    }
    parts.push_back(std::move(A));
    parts.push_back(std::move(B));
  } else {
    parts.push_back({loop, on_edge});
  }
  std::vector<FaceChild> out;
  auto triangle = [&](Index a, Index b, Index c) {
    FaceChild ch;
    ch.count = 3;
    ch.nodes = {a, b, c, kNone};
    out.push_back(ch);
  };
  for (Part& p : parts) {
    const int k = int(p.v.size());
    DFN_ASSERT(k >= 3, "a face part has at least three corners");
    // A node inside an edge is never a corner of a child: fan from it (thesis patterns 4 and
    // 8). The fan's triangles are not flat, because the part is convex and the apex lies on
    // none of the other edges' lines.
    int apex = -1;
    for (int i = 0; i < k && apex < 0; ++i)
      if (p.straight[i]) apex = i;
    if (apex >= 0) {
      for (int j = 1; j + 1 < k; ++j) triangle(p.v[apex], p.v[(apex + j) % k], p.v[(apex + j + 1) % k]);
      continue;
    }
    // Strictly convex: keep triangles and quadrilaterals, clip the best ear of larger parts.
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
      triangle(v[(best + kk - 1) % kk], v[best], v[(best + 1) % kk]);
      v.erase(v.begin() + best);
    }
    FaceChild ch;
    ch.count = int(v.size());
    std::copy(v.begin(), v.end(), ch.nodes.begin());
    out.push_back(ch);
  }
  return out;
}

}  // namespace

std::vector<FaceChild> split_face(const SkeletonMesh& m, const std::vector<Index>& loop,
                                  const std::vector<std::uint8_t>& on_edge, int chord_a, int chord_b) {
  return split_face_with([&](Index id) -> const Point3& { return m.node(id); }, loop, on_edge, chord_a, chord_b);
}

namespace {

// What a face of an intersected polyhedron's shell contributes to the sub-polygon.
struct CutFace {
  Index face;
  Index rib_in, rib_out;  // its two ribs to split or snap
};

// The youngest faces around the ribs to split or snap: the faces the fracture intersects.
std::vector<Index> intersected_faces(const SkeletonMesh& m, const std::vector<Index>& ribs) {
  std::vector<Index> faces;
  std::vector<std::uint8_t> seen(m.face_count(), 0);
  for (Index r : ribs) {
    const Card first = m.rib(r).first_card;
    Card c = first;
    do {
      const Index g = face_of_card(c);
      if (!seen[g]) {
        seen[g] = 1;
        faces.push_back(g);
      }
      c = m.next_card(c);
    } while (c != first);
  }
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
    if (r < Index(s.rib_point.size()) && s.rib_point[r] != kNone) {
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

// Thesis 3.2.6, TolAngle: while a child of an intersected face would have an interior angle
// below tol_angle, the candidate point of that child nearest the small angle snaps to the
// nearer end of its rib, unless that moves it by more than tan(tol_angle) x the rib's length.
// Snapping on a rib changes every face around it, so faces are
// revisited until none changes; each snap moves a point from a rib to a node, so it ends.
// Angles are quality measures (rounded); the topology stays decided by exact predicates.
void impose_tol_angle(const SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& faces,
                      double tol_angle) {
  if (tol_angle <= 0 || s.candidate_point.empty()) return;
  const PointAt at{m, s};
  std::vector<Index> loop;
  std::vector<std::uint8_t> on_edge;
  bool changed = true;
  while (changed) {
    changed = false;
    for (Index g : faces) {
      int ca, cb;
      if (!face_cut_loop(m, s, g, loop, on_edge, ca, cb)) continue;
      const auto children = split_face_with(at, loop, on_edge, ca, cb);
      for (const FaceChild& ch : children) {
        // The child's smallest interior angle and where.
        double smallest = 10;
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
        if (smallest >= tol_angle) continue;
        // The candidate of this child nearest the small angle's corner.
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
        if (pick < 0) continue;  // only existing nodes: nothing may move
        const std::size_t c = std::size_t(ch.nodes[pick] - s.candidate_base);
        const Index r = s.candidate_rib[c];
        // A snap moves the point at most tan(TolAngle) x the rib's length: in a thin face an
        // angle is small even far from the corner, and snapping there would move the
        // surface by up to the face's size.
        const Index near_end = m.rib(r).nodes[s.candidate_near_source[c] ? 0 : 1];
        const double moved = kernel::distance_inexact(at(ch.nodes[pick]), m.node(near_end));
        const double length = kernel::distance_inexact(m.node(m.rib(r).nodes[0]), m.node(m.rib(r).nodes[1]));
        if (moved > std::tan(tol_angle) * length) continue;
        s.rib_point[r] = near_end;
        s.rib_new[r] = 0;
        ++f.angle_snaps;
        changed = true;
        break;
      }
      if (changed) break;
    }
  }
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

// Algorithm 3.3.3, TryFaceIncorporation: does the sub-polygon's edge loop bound an existing
// face (after replacing edges by fathers whose ends are all sub-polygon nodes)? Returns it.
Index try_face_incorporation(const SkeletonMesh& m, const std::vector<Index>& nodes, const std::vector<Index>& ribs) {
  auto in_polygon = [&](Index n) { return std::find(nodes.begin(), nodes.end(), n) != nodes.end(); };
  std::vector<Index> reduced;
  for (Index r : ribs) {
    Index cur = r;
    while (m.rib(cur).father != kNone) {
      const Rib& fa = m.rib(m.rib(cur).father);
      if (in_polygon(fa.nodes[0]) && in_polygon(fa.nodes[1])) cur = m.rib(cur).father;
      else break;
    }
    if (std::find(reduced.begin(), reduced.end(), cur) == reduced.end()) reduced.push_back(cur);
  }
  if (reduced.size() > 4 || reduced.size() < 3) return kNone;
  std::sort(reduced.begin(), reduced.end());
  // Candidates: the youngest faces around the first loop rib and their ancestors.
  const Card first = m.rib(ribs[0]).first_card;
  Card c = first;
  do {
    for (Index g = face_of_card(c); g != kNone; g = m.face(g).father) {
      const Face& fc = m.face(g);
      if (fc.corner_count() != int(reduced.size())) continue;
      std::vector<Index> fr(fc.ribs.begin(), fc.ribs.begin() + fc.corner_count());
      std::sort(fr.begin(), fr.end());
      if (fr == reduced) return g;
    }
    c = m.next_card(c);
  } while (c != first);
  return kNone;
}

// Triangles of a sub-polygon (node loop), without new nodes and without splitting its edges:
// one triangle, the better valid diagonal of a quadrilateral, or CGAL's constrained Delaunay
// triangulation of the loop projected on the fracture's coordinate plane.
// Empty when the loop does not project to a simple polygon along `axis`.
std::vector<std::array<Index, 3>> triangulate_sub_polygon(const SkeletonMesh& m, int axis,
                                                          const std::vector<Index>& v, bool other_diagonal = false) {
  const int n = int(v.size());
  const int u0 = (axis + 1) % 3, u1 = (axis + 2) % 3;
  auto coord = [&](Index node, int a) { const Point3& p = m.node(node); return a == 0 ? p.x : a == 1 ? p.y : p.z; };
  std::vector<std::array<Index, 3>> out;
  if (n == 3) {
    // Not when its corners are collinear (snapping or rounding can do that): no projection
    // of it is a triangle.
    const Point3 &a = m.node(v[0]), &b = m.node(v[1]), &c = m.node(v[2]);
    bool flat = true;
    for (int k = 0; k < 3 && flat; ++k) {
      const int p = (k + 1) % 3, q = (k + 2) % 3;
      flat = kernel::orient2d(a[p], a[q], b[p], b[q], c[p], c[q]) == kernel::Sign::Zero;
    }
    if (!flat) out.push_back({v[0], v[1], v[2]});
    return out;
  }
  if (n == 4) {
    // A quadrilateral: the diagonal whose two triangles keep the loop's orientation in the
    // projection (exactly), the one with the larger smallest angle when both do; none when
    // the projected loop crosses itself or degenerates.
    auto orient = [&](Index a, Index b, Index c) {
      return kernel::orient2d(coord(a, u0), coord(a, u1), coord(b, u0), coord(b, u1), coord(c, u0), coord(c, u1));
    };
    const kernel::Sign s012 = orient(v[0], v[1], v[2]), s023 = orient(v[0], v[2], v[3]);
    const kernel::Sign s123 = orient(v[1], v[2], v[3]), s130 = orient(v[1], v[3], v[0]);
    const bool d02 = s012 != kernel::Sign::Zero && s012 == s023;
    const bool d13 = s123 != kernel::Sign::Zero && s123 == s130;
    if (!d02 && !d13) return out;
    auto quality = [&](Index a, Index b, Index c, Index d) {  // triangles (a, b, c), (a, c, d)
      return std::min(min_angle(m.node(a), m.node(b), m.node(c)), min_angle(m.node(a), m.node(c), m.node(d)));
    };
    bool use02 = d02 && (!d13 || quality(v[0], v[1], v[2], v[3]) >= quality(v[1], v[2], v[3], v[0]));
    if (other_diagonal) {
      if (!(d02 && d13)) return out;
      use02 = !use02;
    }
    if (use02) {
      out.push_back({v[0], v[1], v[2]});
      out.push_back({v[0], v[2], v[3]});
    } else {
      out.push_back({v[1], v[2], v[3]});
      out.push_back({v[1], v[3], v[0]});
    }
    return out;
  }
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<Index, K>;
  using Fbi = CGAL::Triangulation_face_base_with_info_2<int, K>;
  using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;
  CDT cdt;
  std::vector<CDT::Vertex_handle> vh;
  for (Index node : v) {
    auto h = cdt.insert(K::Point_2(coord(node, u0), coord(node, u1)));
    h->info() = node;
    vh.push_back(h);
  }
  if (int(cdt.number_of_vertices()) != n) return {};  // two nodes project onto one point
  try {
    for (int i = 0; i < n; ++i) cdt.insert_constraint(vh[i], vh[(i + 1) % n]);
  } catch (const std::exception&) {
    return {};  // the projected edges cross
  }
  // Inside faces: odd nesting level from the infinite face.
  for (auto fh = cdt.all_faces_begin(); fh != cdt.all_faces_end(); ++fh) fh->info() = -1;
  std::vector<std::pair<CDT::Face_handle, int>> stack{{cdt.infinite_face(), 0}};
  while (!stack.empty()) {
    auto [fh, level] = stack.back();
    stack.pop_back();
    if (fh->info() != -1) continue;
    fh->info() = level;
    for (int i = 0; i < 3; ++i) {
      auto nb = fh->neighbor(i);
      if (nb->info() != -1) continue;
      stack.push_back({nb, cdt.is_constrained({fh, i}) ? level + 1 : level});
    }
  }
  for (auto fh = cdt.finite_faces_begin(); fh != cdt.finite_faces_end(); ++fh)
    if (fh->info() % 2 == 1)
      out.push_back({fh->vertex(0)->info(), fh->vertex(1)->info(), fh->vertex(2)->info()});
  if (int(out.size()) != n - 2) return {};
  return out;
}

// The coordinate axis of the largest component of the loop's Newell normal.
int newell_axis(const SkeletonMesh& m, const std::vector<Index>& v) {
  double nx = 0, ny = 0, nz = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point3& a = m.node(v[i]);
    const Point3& b = m.node(v[(i + 1) % v.size()]);
    nx += (a.y - b.y) * (a.z + b.z);
    ny += (a.z - b.z) * (a.x + b.x);
    nz += (a.x - b.x) * (a.y + b.y);
  }
  nx = std::abs(nx), ny = std::abs(ny), nz = std::abs(nz);
  return nx >= ny && nx >= nz ? 0 : (ny >= nz ? 1 : 2);
}

// Would a triangle of the sub-polygon lie in the same half-plane as an existing face around
// one of the loop's ribs (dihedral turn exactly zero)? Decided exactly.
bool overlaps_existing_face(const SkeletonMesh& m, const std::vector<Index>& nodes, const std::vector<Index>& ribs,
                            const std::vector<std::array<Index, 3>>& tris) {
  const int n = int(nodes.size());
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      const Index a = t[k], b = t[(k + 1) % 3], apex = t[(k + 2) % 3];
      for (int j = 0; j < n; ++j) {
        if (!((nodes[j] == a && nodes[(j + 1) % n] == b) || (nodes[j] == b && nodes[(j + 1) % n] == a))) continue;
        const Index r = ribs[j];
        const Card first = m.rib(r).first_card;
        Card c = first;
        do {
          if (kernel::dihedral_turn(m.node(a), m.node(b), m.node(apex), m.card_point(c)) == kernel::DihedralTurn::Zero)
            return true;
          c = m.next_card(c);
        } while (c != first);
      }
    }
  return false;
}

// The corner opposite edge (a, b) in the triangle of `tris` that has that edge, or kNone.
Index apex_at_edge(const std::vector<std::array<Index, 3>>& tris, Index a, Index b) {
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k)
      if ((t[k] == a && t[(k + 1) % 3] == b) || (t[k] == b && t[(k + 1) % 3] == a)) return t[(k + 2) % 3];
  return kNone;
}

// Does every triangle of a sub-polygon at a loop edge point into polyhedron p? Around the
// edge's rib the triangle must fall, in the exact dihedral order, strictly inside a gap
// between two consecutive faces that p owns. Snapping can bend a loop so that its
// triangulation leaves p there; such a cut would not separate p (and polyhedron assembly
// would walk out of it).
bool cut_points_into(SkeletonMesh& m, Index p, const std::vector<Index>& nodes, const std::vector<Index>& ribs,
                     const std::vector<std::array<Index, 3>>& tris) {
  const int n = int(nodes.size());
  for (int j = 0; j < n; ++j) {
    const Index a = nodes[j], b = nodes[(j + 1) % n];
    const Index apex = apex_at_edge(tris, a, b);
    if (apex == kNone) return false;
    const Index r = ribs[j];
    if (!m.rib(r).rolodex_sorted) m.sort_rolodex(r);
    const Point3& o = m.node(m.rib(r).nodes[0]);
    const Point3& d = m.node(m.rib(r).nodes[1]);
    const Point3& q = m.node(apex);
    // The gaps p owns around r: from card c towards increasing angles up to the next card.
    // (Side 0 of a face aligned with its rib opens towards increasing angles.)
    const Card first = m.rib(r).first_card;
    bool inside = false;
    Card c = first;
    do {
      const Card next = m.next_card(c);
      const Face& fc = m.face(face_of_card(c));
      if (fc.polyhedra[m.card_aligned(c) ? 0 : 1] == p) {
        const kernel::DihedralOrder order(o, d, m.card_point(c));
        inside = order.range(q) != kernel::AngleRange::Zero &&
                 (next == c || order.range(m.card_point(next)) == kernel::AngleRange::Zero ||
                  order.compare(q, m.card_point(next)) == kernel::Comparison::Smaller);
        if (inside) break;
      }
      c = next;
    } while (c != first);
    if (!inside) return false;
  }
  return true;
}

// Snapping can make a sub-polygon's loop revisit a node: a spike (a rib walked there and
// back) or a pinch (two loops through one node). Spikes are removed and pinches split, so
// every loop left is simple (or has fewer than 3 nodes: collapsed). ribs[j] joins nodes[j]
// and nodes[j + 1].
std::vector<std::pair<std::vector<Index>, std::vector<Index>>> simple_loops(std::vector<Index> nodes,
                                                                           std::vector<Index> ribs) {
  std::vector<std::pair<std::vector<Index>, std::vector<Index>>> out;
  for (bool again = true; again && nodes.size() >= 3;) {
    again = false;
    const std::size_t n = nodes.size();
    for (std::size_t i = 0; i < n && !again; ++i) {
      const std::size_t prev = (i + n - 1) % n, next = (i + 1) % n;
      if (nodes[prev] != nodes[next]) continue;
      // Spike at i: ribs[prev] and ribs[i] are one rib walked there and back. Drop nodes i
      // and next, and those two ribs; ribs[next] then follows nodes[prev].
      std::vector<Index> nn, rr;
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && j != next) nn.push_back(nodes[j]);
      for (std::size_t j = 0; j < n; ++j)
        if (j != prev && j != i) rr.push_back(ribs[j]);
      // When the spike wraps around the end, node indices shift by one against the ribs.
      if ((i == 0 || i == n - 1) && !rr.empty()) std::rotate(rr.begin(), rr.begin() + 1, rr.end());
      nodes = std::move(nn);
      ribs = std::move(rr);
      again = true;
    }
  }
  if (nodes.size() >= 3) {
    for (std::size_t i = 0; i < nodes.size(); ++i)
      for (std::size_t j = i + 1; j < nodes.size(); ++j)
        if (nodes[i] == nodes[j]) {
          // Pinch: nodes[i..j) is one loop, the rest another.
          std::vector<Index> n1(nodes.begin() + long(i), nodes.begin() + long(j));
          std::vector<Index> r1(ribs.begin() + long(i), ribs.begin() + long(j));
          std::vector<Index> n2(nodes.begin(), nodes.begin() + long(i));
          std::vector<Index> r2(ribs.begin(), ribs.begin() + long(i));
          n2.insert(n2.end(), nodes.begin() + long(j), nodes.end());
          r2.insert(r2.end(), ribs.begin() + long(j), ribs.end());
          for (auto& l : simple_loops(std::move(n1), std::move(r1))) out.push_back(std::move(l));
          for (auto& l : simple_loops(std::move(n2), std::move(r2))) out.push_back(std::move(l));
          return out;
        }
  }
  out.push_back({std::move(nodes), std::move(ribs)});
  return out;
}

// Thesis 3.4, "Recover Fracture Boundaries": for each edge of the polygon, the plane through
// it orthogonal to the fracture cuts the (extended) surface. Surface faces are refined along
// it with the same snapping and split patterns as the fracture itself (their neighbours that
// share a split rib get patterns 4 and 8, for conformity), and the pieces outside the
// polygon leave the surface; they stay in the mesh. Nodes made or snapped on the cut count
// as inside, whatever rounding did to them.
void recover_boundaries(SkeletonMesh& m, Fracture& f, Scratch& s, const InsertionOptions& options) {
  const kernel::Point3& n = f.polygon.normal_inexact();
  const std::size_t corners = f.polygon.size();
  std::vector<Index> surface, leaves;
  for (std::size_t k = 0; k < corners; ++k) {
    surface.clear();
    for (Index g : f.surface) m.youngest_faces(g, surface);
    std::sort(surface.begin(), surface.end());
    surface.erase(std::unique(surface.begin(), surface.end()), surface.end());
    if (surface.empty()) return;
    const Point3& a = f.polygon.corner(k);
    const Point3& b = f.polygon.corner(f.polygon.next(k));
    const Point3 c{a.x + n.x, a.y + n.y, a.z + n.z};
    const kernel::PlaneClassifier plane(a, b, c);
    // The polygon's side: that of a corner off this edge (the polygon is convex, so every
    // other corner lies strictly on one side).
    const Side inside = plane.classify(f.polygon.corner(f.polygon.next(f.polygon.next(k))));
    if (inside == Side::On) continue;
    auto outside = [&](Index node) {
      const Side sd = plane.classify(m.node(node));
      return sd != Side::On && sd != inside;
    };
    split_alternating_quads(m, outside);
    surface.clear();
    for (Index g : f.surface) m.youngest_faces(g, surface);
    std::sort(surface.begin(), surface.end());
    surface.erase(std::unique(surface.begin(), surface.end()), surface.end());
    // Ribs of surface faces with one end outside and one not.
    std::vector<Index> ribs;
    std::vector<std::uint8_t> listed(m.rib_count(), 0);
    s.face_in_cut_shell.assign(m.face_count(), 0);
    bool any_outside = false;
    for (Index g : surface) {
      const Face& fc = m.face(g);
      int cuts = 0;
      for (int e = 0; e < fc.corner_count(); ++e) {
        const Index r = fc.ribs[e];
        const bool oa = outside(m.rib(r).nodes[0]), ob = outside(m.rib(r).nodes[1]);
        any_outside |= oa || ob;
        if (oa == ob) continue;
        ++cuts;
        if (!listed[r]) {
          listed[r] = 1;
          ribs.push_back(r);
        }
      }
      if (cuts == 2) s.face_in_cut_shell[g] = 1;
    }
    if (!any_outside) continue;
    std::sort(ribs.begin(), ribs.end());
    // Binary sides against this plane: "outside" above, the rest below, so the crossing
    // points are found as for the fracture plane.
    decide_intersection_points(m, plane, s, ribs, options.tol_dist);
    std::vector<std::uint8_t> boundary_node(m.node_count() + s.candidate_point.size(), 0);
    const std::vector<Index> faces = intersected_faces(m, ribs);
    impose_tol_angle(m, f, s, faces, options.tol_angle);
    for (Index r : ribs)
      if (!s.rib_new[r]) boundary_node[s.rib_point[r]] = 1;
    create_intersection_nodes(m, f, s, ribs);
    boundary_node.resize(m.node_count(), 0);
    for (Index r : ribs) boundary_node[s.rib_point[r]] = 1;
    refine_intersected_faces(m, f, s, faces);
    // Keep the pieces with no corner outside.
    std::vector<Index> kept;
    for (Index g : surface) {
      leaves.clear();
      m.youngest_faces(g, leaves);
      for (Index h : leaves) {
        const Face& fc = m.face(h);
        bool out = false;
        for (int e = 0; e < fc.corner_count() && !out; ++e)
          out = !boundary_node[fc.nodes[e]] && outside(fc.nodes[e]);
        if (!out) kept.push_back(h);
      }
    }
    f.surface = std::move(kept);
  }
}

// Thesis 3.3.2, where to break polyhedron p down to tetrahedra from: a shell vertex, or a
// new point inside (the centroid of its vertices, or of those on either side of the
// fracture plane). The cones from it to the shell triangles not touching it must all be
// positively oriented (exactly), so that they tile p, and none nearly flat; the fracture
// must not cross a spoke within TolDist of an end that is not on it (those points get new
// nodes without snapping, see retry_in_tetrahedra); a vertex on the fracture is not used
// (its cones would cut the shell's faces out whole). The best smallest gamma wins.
struct Apex {
  bool found = false;
  Index vertex = kNone;  // a shell vertex, or kNone for the new point
  Point3 point;
};

// The smallest gamma a cone of a polyhedron broken down to tetrahedra may have.
constexpr double kMinApexGamma = 1e-3;

Apex tetrahedra_apex(const SkeletonMesh& m, const std::vector<std::array<Index, 3>>& tris,
                     const std::vector<std::uint8_t>& on_surface, const Scratch& s,
                     const kernel::PlaneClassifier& plane, double tol_dist) {
  std::vector<Index> vertices;
  for (const auto& t : tris) vertices.insert(vertices.end(), t.begin(), t.end());
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  Apex best;
  if (vertices.size() <= 4) return best;  // a tetrahedron already
  for (Index w : vertices)
    if (!on_surface[w] && std::size_t(w) >= s.side.size()) return best;  // not classified (not expected)
  double best_quality = kMinApexGamma;
  // The quality of the cones from d (shell vertex v, or kNone), or -1 when they do not do.
  auto quality = [&](const Point3& d, Index v, Side side) {
    double worst = 2;
    for (const auto& t : tris) {
      if (t[0] == v || t[1] == v || t[2] == v) continue;
      const Point3 &a = m.node(t[0]), &b = m.node(t[2]), &c = m.node(t[1]);
      if (kernel::orient3d(a, b, c, d) != kernel::Sign::Positive) return -1.0;
      worst = std::min(worst, kernel::tetrahedron_gamma_gmsh(a, b, c, d));
    }
    if (worst < best_quality) return -1.0;
    const bool d_above = side == Side::Above;
    for (Index w : vertices) {
      if (w == v || on_surface[w] || (s.side[w] == Side::Above) == d_above) continue;
      const auto q = kernel::query_rib_snap(plane, d, m.node(w), tol_dist);
      if (q.source_distance_vs_tol != kernel::Comparison::Larger ||
          q.target_distance_vs_tol != kernel::Comparison::Larger)
        return -1.0;
    }
    return worst;
  };
  auto consider = [&](const Point3& d, Index v, Side side) {
    const double q = quality(d, v, side);
    if (q > best_quality) {
      best_quality = q;
      best.found = true;
      best.vertex = v;
      best.point = d;
    }
  };
  for (Index v : vertices)
    if (!on_surface[v]) consider(m.node(v), v, s.side[v]);
  // Centroids: of all vertices, of those above, of those below (On counts as below).
  for (int which = 0; which < 3; ++which) {
    double x = 0, y = 0, z = 0;
    int n = 0;
    for (Index w : vertices) {
      const bool w_above = !on_surface[w] && s.side[w] == Side::Above;
      if ((which == 1 && !w_above) || (which == 2 && w_above)) continue;
      x += m.node(w).x, y += m.node(w).y, z += m.node(w).z;
      ++n;
    }
    if (n == 0) continue;
    const Point3 c{x / n, y / n, z / n};
    const Side side = plane.classify(c);
    if (side != Side::On) consider(c, kNone, side);
  }
  return best;
}

// Thesis 3.3.2, "break the polyhedral volume down to tetrahedra": the cones from `apex` to
// p's shell triangles become polyhedra of their own (p's quadrilaterals are refined into
// their two triangles first, which their neighbours then share). Returns the tetrahedra.
std::vector<Index> break_into_tetrahedra(SkeletonMesh& m, Index p, const Apex& where, int fracture) {
  const Index coarse = m.polyhedron(p).coarse;
  const Index apex = where.vertex != kNone ? where.vertex : m.add_node(where.point);
  std::vector<OrientedFace> shell;
  m.youngest_shell(p, shell);
  for (OrientedFace o : shell) {
    const Face& fc = m.face(face_of(o));
    if (fc.corner_count() != 4) continue;
    std::vector<std::array<Index, 3>> two;
    face_triangles(fc, two);
    FaceChild t[2];
    for (int c = 0; c < 2; ++c) t[c].nodes = {two[c][0], two[c][1], two[c][2], kNone};
    m.refine_face(face_of(o), t);
  }
  shell.clear();
  m.youngest_shell(p, shell);
  // Shell edges: their rib and whether a shell triangle around them touches the apex.
  struct Edge {
    Index a, b, rib;
    bool at_apex;
  };
  std::vector<Edge> edges;
  for (OrientedFace o : shell) {
    const Face& fc = m.face(face_of(o));
    const bool touches = fc.nodes[0] == apex || fc.nodes[1] == apex || fc.nodes[2] == apex;
    for (int k = 0; k < 3; ++k) {
      const Index a = fc.nodes[k], b = fc.nodes[(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), fc.ribs[k], touches});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  // Merge the two uses of each edge.
  std::vector<Edge> unique_edges;
  for (const Edge& e : edges) {
    if (!unique_edges.empty() && unique_edges.back().a == e.a && unique_edges.back().b == e.b)
      unique_edges.back().at_apex |= e.at_apex;
    else
      unique_edges.push_back(e);
  }
  // Spokes: the rib from the apex to each shell node, existing (a shell edge) or new.
  std::vector<std::pair<Index, Index>> spoke;  // (node, rib), sorted by node
  for (const Edge& e : unique_edges)
    if (e.a == apex || e.b == apex) spoke.push_back({e.a == apex ? e.b : e.a, e.rib});
  std::sort(spoke.begin(), spoke.end());
  auto find_spoke = [&](Index n) {
    auto it = std::lower_bound(spoke.begin(), spoke.end(), std::make_pair(n, Index(kNone - 1)));
    return it != spoke.end() && it->first == n ? it->second : kNone;
  };
  std::vector<Index> interior;
  for (const Edge& e : unique_edges) {
    if (e.a == apex || e.b == apex || e.at_apex) continue;
    FaceChild c;
    c.count = 3;
    c.nodes = {apex, e.a, e.b, kNone};
    const Index existing[3] = {find_spoke(e.a), e.rib, find_spoke(e.b)};
    const Index nf = m.add_face(c, existing);
    for (int k : {0, 2}) {
      const Index n = k == 0 ? e.a : e.b;
      if (existing[k] == kNone) {
        spoke.insert(std::upper_bound(spoke.begin(), spoke.end(), std::make_pair(n, m.face(nf).ribs[k])),
                     {n, m.face(nf).ribs[k]});
      }
    }
    interior.push_back(nf);
  }
  std::vector<Index> tets;
  for (Index nf : interior)
    for (int side = 0; side < 2; ++side)
      if (m.polyhedron_of(oriented(nf, side)) == kNone)
        tets.push_back(m.assemble_polyhedron(oriented(nf, side), coarse, fracture));
  return tets;
}

// The smallest internal dihedral angle (radians, rounded: a quality measure) that the
// triangles `tris` of a sub-polygon make with the faces of polyhedron p's shell around the
// sub-polygon's edges (thesis Figure 3.3.3). ribs[j] joins nodes[j] and nodes[j + 1].
double smallest_cut_dihedral(const SkeletonMesh& m, Index p, const std::vector<Index>& nodes,
                             const std::vector<Index>& ribs, const std::vector<std::array<Index, 3>>& tris) {
  const int n = int(nodes.size());
  double smallest = 10;
  for (int j = 0; j < n; ++j) {
    const Index a = nodes[j], b = nodes[(j + 1) % n];
    const Index apex = apex_at_edge(tris, a, b);
    if (apex == kNone) continue;
    const Point3& A = m.node(a);
    const Point3 e = kernel::sub_inexact(m.node(b), A);
    const double ee = kernel::dot_inexact(e, e);
    auto across = [&](const Point3& q) {  // the component of q - A orthogonal to the edge
      const Point3 d = kernel::sub_inexact(q, A);
      const double t = kernel::dot_inexact(d, e) / ee;
      return Point3{d.x - t * e.x, d.y - t * e.y, d.z - t * e.z};
    };
    const Point3 u = across(m.node(apex));
    const Card first = m.rib(ribs[j]).first_card;
    Card c = first;
    do {
      const Face& g = m.face(face_of_card(c));
      if (g.polyhedra[0] == p || g.polyhedra[1] == p) {
        const Point3 w = across(m.card_point(c));
        smallest = std::min(smallest, std::atan2(kernel::norm_inexact(kernel::cross_inexact(u, w)), kernel::dot_inexact(u, w)));
      }
      c = m.next_card(c);
    } while (c != first);
  }
  return smallest;
}

// What the first meshing of the cut asks for: polyhedra to break down to tetrahedra and
// mesh again (their cut left unmeshed), and the fracture's nodes on their shells.
struct Retry {
  std::vector<Index> polyhedra;
  std::vector<Apex> apex;
  std::vector<std::uint8_t> retried_for_angle;
  std::vector<Index> surface_nodes;
};

// Thesis 3.2.3 to 3.3.3 over the polyhedra `cut` (their straddling shell ribs are marked in
// s.rib_state, 2 for those to cut): intersection points with TolDist and TolAngle, the faces
// refined, and one sub-polygon per polyhedron, incorporated or triangulated and checked for
// its dihedral angles; then the polyhedra on both sides. Nodes flagged in `on_surface` are
// on the fracture already: a straddling rib ending there is cut at that end. With `retry`,
// a polyhedron whose cut fails the checks is left to the caller to break down; without it,
// such a cut is meshed anyway when it can be, else left out with a warning.
void mesh_cut(SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& cut, const InsertionOptions& options,
              const std::vector<std::uint8_t>& on_surface, Retry* retry) {
  // The cut faces of each polyhedron's shell (before refinement) and the ribs to split.
  s.face_in_cut_shell.assign(m.face_count(), 0);
  std::vector<std::vector<CutFace>> cut_faces(cut.size());
  std::vector<Index> ribs;
  std::vector<std::uint8_t> rib_listed(m.rib_count(), 0);
  std::vector<OrientedFace> shell;
  for (std::size_t i = 0; i < cut.size(); ++i) {
    shell.clear();
    m.youngest_shell(cut[i], shell);
    for (OrientedFace o : shell) {
      const Index g = face_of(o);
      const Face& fc = m.face(g);
      Index pair[2] = {kNone, kNone};
      int k2 = 0;
      for (int k = 0; k < fc.corner_count(); ++k) {
        const Index r = fc.ribs[k];
        if (s.rib_state[r] == 0) continue;
        if (k2 < 2) pair[k2] = r;
        ++k2;
        if (!rib_listed[r]) {
          rib_listed[r] = 1;
          ribs.push_back(r);
        }
      }
      DFN_ASSERT(k2 == 0 || k2 == 2, "a convex face has no or two straddling ribs");
      if (k2 == 2) {
        s.face_in_cut_shell[g] = 1;
        cut_faces[i].push_back({g, pair[0], pair[1]});
      }
    }
  }
  std::sort(ribs.begin(), ribs.end());
  decide_intersection_points(m, f.polygon.plane(), s, ribs, options.tol_dist, &on_surface);
  const std::vector<Index> faces = intersected_faces(m, ribs);
  impose_tol_angle(m, f, s, faces, options.tol_angle);
  const Index first_new_node = Index(m.node_count());
  create_intersection_nodes(m, f, s, ribs);
  refine_intersected_faces(m, f, s, faces);

  std::vector<std::uint8_t> apex_scratch;
  std::vector<std::array<Index, 3>> shell_tris;
  // Algorithm 3.3.1, MeshFractureSurface: one sub-polygon per intersected polyhedron.
  for (std::size_t i = 0; i < cut.size(); ++i) {
    const Index P = cut[i];
    const Index coarse = m.polyhedron(P).coarse;
    auto& cfs = cut_faces[i];
    std::vector<std::uint8_t> used(cfs.size(), 0);
    std::vector<Index> new_faces_of_p;
    struct Piece {
      std::vector<Index> nodes, ribs;
      std::vector<std::array<Index, 3>> tris;
    };
    std::vector<Piece> pieces;  // meshed only when every loop of P can be
    std::vector<Index> incorporated;
    std::string failure;  // why the cut of P cannot be meshed as it is
    double smallest_angle = 10;
    for (std::size_t start = 0; start < cfs.size(); ++start) {
      if (used[start]) continue;
      // Algorithm 3.3.2, BuildSubPolygon: from face to face through the exit rib.
      std::vector<Index> pts, via;  // point sequence and the face each step crosses
      std::size_t cur = start;
      Index entry = cfs[start].rib_in;
      while (true) {
        used[cur] = 1;
        const Index exit = cfs[cur].rib_in == entry ? cfs[cur].rib_out : cfs[cur].rib_in;
        pts.push_back(s.rib_point[exit]);
        via.push_back(cfs[cur].face);
        std::size_t next = cfs.size();
        for (std::size_t j = 0; j < cfs.size(); ++j)
          if (j != cur && (cfs[j].rib_in == exit || cfs[j].rib_out == exit)) {
            next = j;
            break;
          }
        DFN_ASSERT(next < cfs.size(), "the cut of a closed shell is a closed loop");
        if (next == cfs.size()) throw kernel::AssertionError("sub-polygon loop is open");
        entry = exit;
        if (next == start) break;
        cur = next;
      }
      // pts[j] is where step j leaves face via[j]; step j runs from pts[j-1] to pts[j].
      std::vector<Index> nodes, loop_ribs;
      const std::size_t L = pts.size();
      for (std::size_t j = 0; j < L; ++j) {
        const Index from = pts[(j + L - 1) % L], to = pts[j];
        if (from == to) continue;
        nodes.push_back(to);
        const Index r = rib_in_face(m, via[j], from, to);
        DFN_ASSERT(r != kNone, "a sub-polygon edge is a rib of its face");
        if (r == kNone) throw kernel::AssertionError("sub-polygon edge without a rib");
        loop_ribs.push_back(r);
      }
      // loop_ribs[j] joins nodes[j-1] and nodes[j]: rotate so it joins nodes[j] and nodes[j+1].
      if (!loop_ribs.empty()) std::rotate(loop_ribs.begin(), loop_ribs.begin() + 1, loop_ribs.end());
      for (auto& [nodes, loop_ribs] : simple_loops(std::move(nodes), std::move(loop_ribs))) {
        if (nodes.size() < 3) {
          ++f.collapsed_sub_polygons;
          continue;
        }
        ++f.sub_polygons;
        const Index g = try_face_incorporation(m, nodes, loop_ribs);
        if (g != kNone) {
          incorporated.push_back(g);
          continue;
        }
        // In the fracture's coordinate plane; if snapping bent the loop too much for that,
        // in the plane that best fits the loop (Newell's normal).
        int axis = f.polygon.projection_axis();
        auto tris = triangulate_sub_polygon(m, axis, nodes);
        if (tris.empty()) tris = triangulate_sub_polygon(m, axis = newell_axis(m, nodes), nodes);
        if (nodes.size() == 4 && !tris.empty() && overlaps_existing_face(m, nodes, loop_ribs, tris)) {
          // A quadrilateral has another diagonal, which may not lie on the existing face.
          auto other = triangulate_sub_polygon(m, axis, nodes, true);
          if (!other.empty()) tris = std::move(other);
        }
        const bool overlaps = !tris.empty() && overlaps_existing_face(m, nodes, loop_ribs, tris);
        // Only a loop through existing (snapped) nodes can be bent out of P: a loop of new
        // points lies in the fracture's plane, and so does its triangulation.
        const bool snapped_loop =
            std::any_of(nodes.begin(), nodes.end(), [&](Index n) { return n < first_new_node; });
        if (tris.empty() || overlaps || (snapped_loop && !cut_points_into(m, P, nodes, loop_ribs, tris))) {
          // Snapping laid this piece onto an existing face, bent it past any projection, or
          // bent it out of its polyhedron: meshing it would fold the shell.
          if (failure.empty())
            failure = tris.empty() ? "does not project to a simple polygon after snapping"
                      : overlaps   ? "would overlap an existing face after snapping"
                                   : "would leave its polyhedron after snapping";
          continue;
        }
        if (options.min_dihedral > 0)
          smallest_angle = std::min(smallest_angle, smallest_cut_dihedral(m, P, nodes, loop_ribs, tris));
        pieces.push_back({std::move(nodes), std::move(loop_ribs), std::move(tris)});
      }
    }
    const bool sharp = failure.empty() && smallest_angle < options.min_dihedral;
    if (retry && (sharp || !failure.empty())) {
      // Thesis 3.3.2: revert (nothing of P's cut is added yet), break P down to
      // tetrahedra and retry there, when it can be (tetrahedra_apex).
      outward_shell_triangles(m, P, shell, shell_tris);
      apex_scratch.assign(m.node_count(), 0);
      for (const CutFace& cf : cfs)
        for (Index r : {cf.rib_in, cf.rib_out}) apex_scratch[s.rib_point[r]] = 1;
      // Only when no shell face has all its corners on the fracture: such a face would be
      // cut out of a tetrahedron whole, as surface that the neighbour behind it, meshed
      // without breaking down, does not have (a fold).
      bool flat_face = false;
      for (const auto& t : shell_tris) flat_face |= apex_scratch[t[0]] && apex_scratch[t[1]] && apex_scratch[t[2]];
      const Apex apex =
          flat_face ? Apex{} : tetrahedra_apex(m, shell_tris, apex_scratch, s, f.polygon.plane(), options.tol_dist);
      if (apex.found) {
        retry->polyhedra.push_back(P);
        retry->apex.push_back(apex);
        retry->retried_for_angle.push_back(sharp);
        for (const CutFace& cf : cfs)
          for (Index r : {cf.rib_in, cf.rib_out}) retry->surface_nodes.push_back(s.rib_point[r]);
        continue;
      }
    }
    if (!failure.empty()) {
      // A part of the cut alone would not separate P: all of it is left out (a hole).
      f.warnings.push_back("fracture " + std::to_string(f.index) + ": its sub-polygon in coarse element " +
                           std::to_string(coarse) + " " + failure +
                           " and is left out (lower TolDist or TolAngle to keep it)");
      f.skipped_sub_polygons += pieces.size() + incorporated.size() + 1;
      continue;
    }
    std::vector<Index> leaves;
    for (Index g : incorporated) {
      leaves.clear();
      m.youngest_faces(g, leaves);
      f.surface.insert(f.surface.end(), leaves.begin(), leaves.end());
      f.incorporated_faces += leaves.size();
    }
    for (auto& piece : pieces) {
      const auto& nodes = piece.nodes;
      const auto& loop_ribs = piece.ribs;
      const auto& tris = piece.tris;
      // Diagonals shared by two triangles get one rib.
      std::vector<std::pair<std::pair<Index, Index>, Index>> diagonals;
      for (const auto& t : tris) {
        FaceChild c;
        c.count = 3;
        c.nodes = {t[0], t[1], t[2], kNone};
        Index existing[3];
        std::array<int, 3> pending{-1, -1, -1};
        for (int k = 0; k < 3; ++k) {
          const Index a = t[k], b = t[(k + 1) % 3];
          existing[k] = kNone;
          const int n = int(nodes.size());
          for (int j = 0; j < n; ++j) {
            const Index x = nodes[j], y = nodes[(j + 1) % n];
            if ((x == a && y == b) || (x == b && y == a)) existing[k] = loop_ribs[j];
          }
          if (existing[k] == kNone) {
            const auto key = std::make_pair(std::min(a, b), std::max(a, b));
            for (const auto& d : diagonals)
              if (d.first == key) existing[k] = d.second;
            if (existing[k] == kNone) pending[k] = 1;
          }
        }
        const Index nf = m.add_face(c, existing);
        for (int k = 0; k < 3; ++k)
          if (pending[k] == 1) {
            const Index a = t[k], b = t[(k + 1) % 3];
            diagonals.push_back({{std::min(a, b), std::max(a, b)}, m.face(nf).ribs[k]});
          }
        new_faces_of_p.push_back(nf);
        f.surface.push_back(nf);
        ++f.new_triangles;
      }
    }
    // The polyhedra on both sides of the new surface (Algorithm 3.1.1), replacing P.
    for (Index nf : new_faces_of_p)
      for (int side = 0; side < 2; ++side) {
        // Sides already claimed by a polyhedron assembled from another new face are skipped.
        if (m.polyhedron_of(oriented(nf, side)) != kNone) continue;
        try {
          m.assemble_polyhedron(oriented(nf, side), coarse, f.index);
        } catch (const kernel::AssertionError& e) {
          fracture_error(f, std::string("its surface overlaps an existing face after snapping (") + e.what() +
                                "); lower TolDist");
        }
      }
    // Each new face must separate two polyhedra. When snapping left a cut that does not
    // (a piece bounded partly by collapsed loops), refuse rather than write an invalid mesh.
    for (Index nf : new_faces_of_p)
      if (m.face(nf).polyhedra[0] == m.face(nf).polyhedra[1])
        fracture_error(f, "after snapping, its surface does not separate a polyhedron in coarse element " +
                              std::to_string(coarse) + "; lower TolDist or TolAngle");
  }
}

// Thesis 3.3.2, the retry: each polyhedron is broken down to tetrahedra and the fracture's
// cut is meshed again inside them, once (a cut that still fails is meshed as well as it can
// be, or left out with a warning).
void retry_in_tetrahedra(SkeletonMesh& m, Fracture& f, const Retry& retry, const InsertionOptions& options) {
  std::vector<Index> tets;
  for (std::size_t i = 0; i < retry.polyhedra.size(); ++i) {
    const auto t = break_into_tetrahedra(m, retry.polyhedra[i], retry.apex[i], f.index);
    tets.insert(tets.end(), t.begin(), t.end());
    ++f.retried_polyhedra;
    f.retried_for_angle += retry.retried_for_angle[i];
  }
  Scratch s;
  classify_nodes(m, f, s);
  std::vector<std::uint8_t> on_surface(m.node_count(), 0);
  for (Index n : retry.surface_nodes) on_surface[n] = 1;
  // The nodes already on the fracture count as on it (binary: below), whatever rounding
  // did to them, so that the shells' ribs already cut are not cut again.
  for (std::size_t n = 0; n < on_surface.size(); ++n)
    if (on_surface[n]) s.side[n] = Side::On;
  s.rib_state.assign(m.rib_count(), 0);
  std::vector<OrientedFace> shell;
  for (Index t : tets) {
    shell.clear();
    m.youngest_shell(t, shell);
    for (OrientedFace o : shell) {
      const Face& fc = m.face(face_of(o));
      for (int k = 0; k < fc.corner_count(); ++k) {
        const Rib& rb = m.rib(fc.ribs[k]);
        if (above(s, rb.nodes[0]) != above(s, rb.nodes[1])) s.rib_state[fc.ribs[k]] = 2;
      }
    }
  }
  // No snapping here: every end of a new rib is a node of the polyhedron's shell, and a
  // point snapped to one that is not on the fracture yet would take the surface through
  // it inside the polyhedron but not in the neighbours that share it (a fold). The apex
  // was chosen so that no spoke is cut within TolDist of such an end (tetrahedra_apex), so
  // TolDist snaps nothing; TolAngle would snap along thin tetrahedra's faces, and is off.
  InsertionOptions inner = options;
  inner.tol_angle = 0;
  mesh_cut(m, f, s, tets, inner, on_surface, nullptr);
}

}  // namespace

void insert_fracture(SkeletonMesh& m, Fracture& f, const InsertionOptions& options) {
  Scratch s;
  classify_nodes(m, f, s);
  std::vector<Index> in_bounds;
  split_alternating_quads(m, [&](Index n) { return above(s, n); });
  find_cut_ribs(m, f, s, in_bounds);
  // A fracture that crosses no rib (thesis chapter 5): the polyhedra it lies in, whole.
  const std::vector<Index> cut =
      in_bounds.empty() ? small_fracture_polyhedra(m, f, s.rib_state,
                                                   [&](const Face& fc) { return polygon_edge_crosses_face(m, f.polygon, fc); })
                        : select_intersected_polyhedra(m, f, s, in_bounds);
  if (cut.empty() && f.no_rib_crossing) return;  // left out, with a warning
  f.cut_polyhedra = cut.size();
  Retry retry;
  mesh_cut(m, f, s, cut, options, {}, options.min_dihedral >= 0 ? &retry : nullptr);
  if (!retry.polyhedra.empty()) retry_in_tetrahedra(m, f, retry, options);
  if (f.limit == FractureLimit::Recovered) recover_boundaries(m, f, s, options);
  // A face incorporated from both of its sides is listed twice (the surface faces are all
  // youngest here).
  std::sort(f.surface.begin(), f.surface.end());
  f.surface.erase(std::unique(f.surface.begin(), f.surface.end()), f.surface.end());
  // Snapping can still fold the surface onto itself: three faces on one rib (a fin). Refuse
  // rather than write a surface that is not a manifold.
  std::vector<Index> used;
  for (Index g : f.surface) {
    const Face& fc = m.face(g);
    for (int k = 0; k < fc.corner_count(); ++k) used.push_back(fc.ribs[k]);
  }
  std::sort(used.begin(), used.end());
  for (std::size_t i = 0; i + 2 < used.size(); ++i)
    if (used[i] == used[i + 2]) {
      const Rib& rb = m.rib(used[i]);
      std::ostringstream where;
      where.precision(17);
      where << "(" << m.node(rb.nodes[0]).x << ", " << m.node(rb.nodes[0]).y << ", " << m.node(rb.nodes[0]).z
            << ") - (" << m.node(rb.nodes[1]).x << ", " << m.node(rb.nodes[1]).y << ", " << m.node(rb.nodes[1]).z
            << ")";
      fracture_error(f, "after snapping, its surface folds onto itself (three faces on the edge " + where.str() +
                            "); lower TolDist or TolAngle");
    }
}

}  // namespace dfn::mesher
