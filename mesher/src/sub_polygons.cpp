// Thesis 3.3: the sub-polygon of the fracture in one polyhedron (Algorithm 3.3.2,
// BuildSubPolygon), made simple where snapping pinched it, then an existing face
// (Algorithm 3.3.3, TryFaceIncorporation) or triangles, checked against the polyhedron's
// shell (overlap, direction, dihedral angles: thesis Figure 3.3.3).
#include <algorithm>
#include <cmath>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quad_diagonals.h"
#include "dfnkit/kernel/rolodex.h"
#include "dfnkit/kernel/triangle_pair.h"
#include "insertion_steps.h"

namespace dfn::mesher::detail {
namespace {

using Loop = std::pair<std::vector<Index>, std::vector<Index>>;  // nodes, and the ribs joining them

constexpr const char* kOverlapsExistingFace = "would overlap an existing face after snapping";

// Algorithm 3.3.2, BuildSubPolygon: from face to face of cfs through the exit rib, from face
// `start` back to it (marked in `used`). pts[j] is where step j leaves face via[j].
// Returns false when the walk does not come back to `start` within one visit per cut face:
// snapping can make a rib the exit of more than two cut faces, and the walk would then go
// round a loop that does not hold its start.
bool walk_cut_faces(const Scratch& s, const std::vector<CutFace>& cfs, std::size_t start,
                    std::vector<std::uint8_t>& used, std::vector<Index>& pts, std::vector<Index>& via) {
  std::size_t cur = start;
  Index entry = cfs[start].rib_in;
  for (std::size_t step = 0;; ++step) {
    if (step >= cfs.size()) return false;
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
    if (next == start) return true;
    cur = next;
  }
}

// The sub-polygon that starts at cut face `start`: its nodes (repeats of a snapped point
// dropped) and the rib of each edge, ribs[j] joining nodes[j] and nodes[j + 1].
Loop build_sub_polygon(const SkeletonMesh& m, const Scratch& s, const std::vector<CutFace>& cfs, std::size_t start,
                       std::vector<std::uint8_t>& used, bool& closed) {
  std::vector<Index> pts, via;  // point sequence and the face each step crosses
  closed = walk_cut_faces(s, cfs, start, used, pts, via);
  if (!closed) return {};
  // Step j runs from pts[j-1] to pts[j].
  Loop loop;
  auto& [nodes, ribs] = loop;
  const std::size_t L = pts.size();
  for (std::size_t j = 0; j < L; ++j) {
    const Index from = pts[(j + L - 1) % L], to = pts[j];
    if (from == to) continue;
    nodes.push_back(to);
    const Index r = rib_in_face(m, via[j], from, to);
    DFN_ASSERT(r != kNone, "a sub-polygon edge is a rib of its face");
    if (r == kNone) throw kernel::AssertionError("sub-polygon edge without a rib");
    ribs.push_back(r);
  }
  // ribs[j] joins nodes[j-1] and nodes[j]: rotate so it joins nodes[j] and nodes[j+1].
  if (!ribs.empty()) std::rotate(ribs.begin(), ribs.begin() + 1, ribs.end());
  return loop;
}

// Snapping can make a sub-polygon's loop revisit a node: a spike (a rib walked there and
// back) or a pinch (two loops through one node). Spikes are removed and pinches split, so
// every loop left is simple (or has fewer than 3 nodes: collapsed). ribs[j] joins nodes[j]
// and nodes[j + 1].
void remove_spikes(std::vector<Index>& nodes, std::vector<Index>& ribs) {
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
}

std::vector<Loop> simple_loops(std::vector<Index> nodes, std::vector<Index> ribs) {
  remove_spikes(nodes, ribs);
  std::vector<Loop> out;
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

// A quadrilateral's two triangles: the diagonal whose two triangles keep the loop's
// orientation in the projection along `axis` (exactly), the one with the larger smallest
// angle when both do; none when the projected loop crosses itself or degenerates. With
// `other_diagonal`, the other one of two valid diagonals (none when only one is valid).
Triangles quadrilateral_triangles(const SkeletonMesh& m, int axis, const std::vector<Index>& v, bool other_diagonal) {
  const kernel::QuadDiagonals valid =
      kernel::projected_quad_diagonals(m.node(v[0]), m.node(v[1]), m.node(v[2]), m.node(v[3]), axis);
  const bool d02 = kernel::has_first(valid), d13 = kernel::has_second(valid);
  if (!d02 && !d13) return {};
  auto quality = [&](Index a, Index b, Index c, Index d) {  // triangles (a, b, c), (a, c, d)
    return std::min(min_angle(m.node(a), m.node(b), m.node(c)), min_angle(m.node(a), m.node(c), m.node(d)));
  };
  bool use02 = d02 && (!d13 || quality(v[0], v[1], v[2], v[3]) >= quality(v[1], v[2], v[3], v[0]));
  if (other_diagonal) {
    if (!(d02 && d13)) return {};
    use02 = !use02;
  }
  if (use02) return {{v[0], v[1], v[2]}, {v[0], v[2], v[3]}};
  return {{v[1], v[2], v[3]}, {v[1], v[3], v[0]}};
}

// CGAL's constrained Delaunay triangulation of the loop projected along `axis`: the faces at
// odd nesting levels from the infinite face. Empty when two nodes project onto one point or
// the projected edges cross.
Triangles constrained_triangles(const SkeletonMesh& m, int axis, const std::vector<Index>& v) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<Index, K>;
  using Fbi = CGAL::Triangulation_face_base_with_info_2<int, K>;
  using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;
  const int n = int(v.size());
  const int u0 = (axis + 1) % 3, u1 = (axis + 2) % 3;
  CDT cdt;
  std::vector<CDT::Vertex_handle> vh;
  for (Index node : v) {
    auto h = cdt.insert(K::Point_2(m.node(node)[u0], m.node(node)[u1]));
    h->info() = node;
    vh.push_back(h);
  }
  if (int(cdt.number_of_vertices()) != n) return {};  // two nodes project onto one point
  try {
    for (int i = 0; i < n; ++i) cdt.insert_constraint(vh[i], vh[(i + 1) % n]);
  } catch (const std::exception&) {
    return {};  // the projected edges cross
  }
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
  Triangles out;
  for (auto fh = cdt.finite_faces_begin(); fh != cdt.finite_faces_end(); ++fh)
    if (fh->info() % 2 == 1) out.push_back({fh->vertex(0)->info(), fh->vertex(1)->info(), fh->vertex(2)->info()});
  if (int(out.size()) != n - 2) return {};
  return out;
}

// Triangles of a sub-polygon (node loop), without new nodes and without splitting its edges:
// one triangle (not when its corners are collinear, as snapping or rounding can make them: no
// projection of it is a triangle), the better valid diagonal of a quadrilateral, or the
// constrained Delaunay triangulation of the loop projected along `axis`. Empty when the loop
// does not project to a simple polygon along `axis`.
Triangles triangulate_sub_polygon(const SkeletonMesh& m, int axis, const std::vector<Index>& v,
                                  bool other_diagonal = false) {
  if (v.size() == 3) {
    if (kernel::are_collinear(m.node(v[0]), m.node(v[1]), m.node(v[2]))) return {};
    return {{v[0], v[1], v[2]}};
  }
  if (v.size() == 4) return quadrilateral_triangles(m, axis, v, other_diagonal);
  return constrained_triangles(m, axis, v);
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

// The loop rib under triangle edge (a, b), or kNone when (a, b) is a diagonal.
Index loop_rib(const std::vector<Index>& nodes, const std::vector<Index>& ribs, Index a, Index b) {
  const int n = int(nodes.size());
  for (int j = 0; j < n; ++j)
    if ((nodes[j] == a && nodes[(j + 1) % n] == b) || (nodes[j] == b && nodes[(j + 1) % n] == a)) return ribs[j];
  return kNone;
}

// Would a triangle of the sub-polygon lie in the same half-plane as an existing face around
// one of the loop's ribs (kernel::dihedral_turn exactly Zero)?
bool overlaps_existing_face(const SkeletonMesh& m, const std::vector<Index>& nodes, const std::vector<Index>& ribs,
                            const Triangles& tris) {
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      const Index a = t[k], b = t[(k + 1) % 3], apex = t[(k + 2) % 3];
      const Index r = loop_rib(nodes, ribs, a, b);
      if (r == kNone) continue;
      const Card first = m.rib(r).first_card;
      Card c = first;
      do {
        if (kernel::dihedral_turn(m.node(a), m.node(b), m.node(apex), m.card_point(c)) == kernel::DihedralTurn::Zero)
          return true;
        c = m.next_card(c);
      } while (c != first);
    }
  return false;
}

// Does the triangle with apex q at rib r point into polyhedron p? Around r it must fall, in
// the exact dihedral order, strictly inside a gap between two consecutive faces that p owns:
// from a card of p towards increasing angles up to the next card. (Side 0 of a face aligned
// with its rib opens towards increasing angles.)
bool points_into_at_rib(SkeletonMesh& m, Index p, Index r, const Point3& q) {
  if (!m.rib(r).rolodex_sorted) m.sort_rolodex(r);
  const Point3& o = m.node(m.rib(r).nodes[0]);
  const Point3& d = m.node(m.rib(r).nodes[1]);
  const Card first = m.rib(r).first_card;
  Card c = first;
  do {
    const Card next = m.next_card(c);
    const Face& fc = m.face(face_of_card(c));
    if (fc.polyhedra[m.card_aligned(c) ? 0 : 1] == p) {
      const kernel::DihedralOrder order(o, d, m.card_point(c));
      if (order.range(q) != kernel::AngleRange::Zero &&
          (next == c || order.range(m.card_point(next)) == kernel::AngleRange::Zero ||
           order.compare(q, m.card_point(next)) == kernel::Comparison::Smaller))
        return true;
    }
    c = next;
  } while (c != first);
  return false;
}

// Does every triangle of a sub-polygon at a loop edge point into polyhedron p? Snapping can
// bend a loop so that its triangulation leaves p there; such a cut would not separate p (and
// polyhedron assembly would walk out of it).
bool cut_points_into(SkeletonMesh& m, Index p, const std::vector<Index>& nodes, const std::vector<Index>& ribs,
                     const Triangles& tris) {
  const int n = int(nodes.size());
  for (int j = 0; j < n; ++j) {
    const Index apex = apex_at_edge(tris, nodes[j], nodes[(j + 1) % n]);
    if (apex == kNone || !points_into_at_rib(m, p, ribs[j], m.node(apex))) return false;
  }
  return true;
}

// The smallest internal dihedral angle (radians, rounded: a quality measure) that the
// triangles `tris` of a sub-polygon make with the faces of polyhedron p's shell around the
// sub-polygon's edges (thesis Figure 3.3.3). ribs[j] joins nodes[j] and nodes[j + 1].
double smallest_cut_dihedral(const SkeletonMesh& m, Index p, const std::vector<Index>& nodes,
                             const std::vector<Index>& ribs, const Triangles& tris) {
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

// Polyhedron P's shell as triangles and as the node pairs of its ribs, made when a snapped
// loop needs them.
struct ShellView {
  bool ready = false;
  Triangles tris;
  std::vector<std::array<Point3, 2>> boxes;  // per triangle: lowest and highest corner
  std::vector<std::pair<Index, Index>> ribs;  // sorted node pairs, smaller first
};

std::array<Point3, 2> box_of(const Point3& a, const Point3& b, const Point3& c) {
  return {Point3{std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}), std::min({a.z, b.z, c.z})},
          Point3{std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y}), std::max({a.z, b.z, c.z})}};
}

bool boxes_meet(const std::array<Point3, 2>& u, const std::array<Point3, 2>& v) {
  return u[0].x <= v[1].x && v[0].x <= u[1].x && u[0].y <= v[1].y && v[0].y <= u[1].y && u[0].z <= v[1].z &&
         v[0].z <= u[1].z;
}

const ShellView& shell_view(const SkeletonMesh& m, Index P, ShellView& view) {
  if (view.ready) return view;
  view.ready = true;
  std::vector<OrientedFace> shell;
  m.youngest_shell(P, shell);
  for (OrientedFace o : shell) {
    const Face& fc = m.face(face_of(o));
    face_triangles(fc, view.tris);
    for (int k = 0; k < fc.corner_count(); ++k) {
      const Rib& rb = m.rib(fc.ribs[k]);
      view.ribs.emplace_back(std::min(rb.nodes[0], rb.nodes[1]), std::max(rb.nodes[0], rb.nodes[1]));
    }
  }
  for (const auto& t : view.tris) view.boxes.push_back(box_of(m.node(t[0]), m.node(t[1]), m.node(t[2])));
  std::sort(view.ribs.begin(), view.ribs.end());
  return view;
}

// Does a triangle of `tris` meet the shell anywhere but at shared corners and edges, or
// (being a diagonal of the loop) join two nodes that a shell rib joins already? Decided
// exactly (kernel::triangle_pair_contact); bounding boxes only skip pairs apart.
bool crosses_shell(const SkeletonMesh& m, const ShellView& shell, const std::vector<Index>& nodes,
                   const std::vector<Index>& ribs, const Triangles& tris) {
  for (const auto& t : tris) {
    const Point3 &a = m.node(t[0]), &b = m.node(t[1]), &c = m.node(t[2]);
    if (kernel::are_collinear(a, b, c)) return true;
    for (int k = 0; k < 3; ++k) {
      const Index u = t[k], v = t[(k + 1) % 3];
      if (loop_rib(nodes, ribs, u, v) == kNone &&
          std::binary_search(shell.ribs.begin(), shell.ribs.end(), std::make_pair(std::min(u, v), std::max(u, v))))
        return true;
    }
    const auto box = box_of(a, b, c);
    for (std::size_t j = 0; j < shell.tris.size(); ++j) {
      if (!boxes_meet(box, shell.boxes[j])) continue;
      const auto& w = shell.tris[j];
      if (kernel::triangle_pair_contact(a, b, c, m.node(w[0]), m.node(w[1]), m.node(w[2])) ==
          kernel::TrianglePairContact::Overlapping)
        return true;
    }
  }
  return false;
}

// Do two pieces of one polyhedron's cut cross each other (snapping can bring two loops of
// one cut together)?
bool pieces_cross(const SkeletonMesh& m, const std::vector<Piece>& pieces) {
  for (std::size_t i = 0; i < pieces.size(); ++i)
    for (std::size_t j = i + 1; j < pieces.size(); ++j)
      for (const auto& t : pieces[i].tris)
        for (const auto& u : pieces[j].tris)
          if (kernel::triangle_pair_contact(m.node(t[0]), m.node(t[1]), m.node(t[2]), m.node(u[0]), m.node(u[1]),
                                            m.node(u[2])) == kernel::TrianglePairContact::Overlapping)
            return true;
  return false;
}

// The checked triangles of a simple loop of P's cut in `tris`; returns why it cannot be
// meshed, or nullptr. Triangulated in the fracture's coordinate plane, or, if snapping bent
// the loop too much for that, in the plane that best fits the loop (Newell's normal).
const char* triangulate_loop(SkeletonMesh& m, const Fracture& f, Index P, const std::vector<Index>& nodes,
                             const std::vector<Index>& ribs, Index first_new_node, ShellView& shell, Triangles& tris) {
  int axis = f.polygon.projection_axis();
  tris = triangulate_sub_polygon(m, axis, nodes);
  if (tris.empty()) tris = triangulate_sub_polygon(m, axis = newell_axis(m, nodes), nodes);
  if (nodes.size() == 4 && !tris.empty() && overlaps_existing_face(m, nodes, ribs, tris)) {
    // A quadrilateral has another diagonal, which may not lie on the existing face.
    auto other = triangulate_sub_polygon(m, axis, nodes, true);
    if (!other.empty()) tris = std::move(other);
  }
  // Snapping laid this piece onto an existing face, bent it past any projection, or bent it
  // out of its polyhedron: meshing it would fold the shell. Only a loop through existing
  // (snapped) nodes can be bent out of P: a loop of new points lies in the fracture's plane,
  // and so does its triangulation.
  if (tris.empty()) return "does not project to a simple polygon after snapping";
  if (overlaps_existing_face(m, nodes, ribs, tris)) return kOverlapsExistingFace;
  const bool snapped_loop = std::any_of(nodes.begin(), nodes.end(), [&](Index n) { return n < first_new_node; });
  if (snapped_loop && !cut_points_into(m, P, nodes, ribs, tris)) return "would leave its polyhedron after snapping";
  // A plane's section of a non-convex polyhedron may wrap around a dent of its shell.
  if ((snapped_loop || !m.polyhedron(P).convex) && crosses_shell(m, shell_view(m, P, shell), nodes, ribs, tris))
    return "would cross its polyhedron's shell after snapping";
  return nullptr;
}

// The region of P's shell that the loop bounds on the fracture, added to the cut's
// incorporated faces, when there is one.
bool incorporate_region(const SkeletonMesh& m, const Fracture& f, Index P, const std::vector<Index>& nodes,
                        const std::vector<Index>& ribs, PolyhedronCut& cut) {
  std::vector<Index> region;
  if (!try_region_incorporation(m, f, P, nodes, ribs, region)) return false;
  cut.incorporated.insert(cut.incorporated.end(), region.begin(), region.end());
  return true;
}

// One simple loop of P's cut: collapsed, incorporated, or triangulated into a piece (or the
// cut's failure).
void add_loop(SkeletonMesh& m, Fracture& f, Index P, Loop&& loop, Index first_new_node,
              const InsertionOptions& options, ShellView& shell, PolyhedronCut& cut) {
  auto& [nodes, ribs] = loop;
  if (nodes.size() < 3) {
    ++f.collapsed_sub_polygons;
    return;
  }
  ++f.sub_polygons;
  const Index g = try_face_incorporation(m, nodes, ribs);
  if (g != kNone) {
    cut.incorporated.push_back(g);
    return;
  }
  // The loop may bound faces of the shell that are on the fracture already (a coplanar
  // fracture's, a coarse face that others refined): when it runs through existing nodes
  // only, or when triangles over it would lie on existing faces, that region is the piece.
  const bool existing_nodes = std::all_of(nodes.begin(), nodes.end(), [&](Index n) { return n < first_new_node; });
  if (existing_nodes && incorporate_region(m, f, P, nodes, ribs, cut)) return;
  Triangles tris;
  if (const char* failure = triangulate_loop(m, f, P, nodes, ribs, first_new_node, shell, tris)) {
    if (!existing_nodes && failure == kOverlapsExistingFace &&
        incorporate_region(m, f, P, nodes, ribs, cut))
      return;
    if (cut.failure.empty()) cut.failure = failure;
    return;
  }
  if (options.min_dihedral > 0)
    cut.smallest_dihedral = std::min(cut.smallest_dihedral, smallest_cut_dihedral(m, P, nodes, ribs, tris));
  cut.pieces.push_back({std::move(nodes), std::move(ribs), std::move(tris)});
}

}  // namespace

Index apex_at_edge(const Triangles& tris, Index a, Index b) {
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k)
      if ((t[k] == a && t[(k + 1) % 3] == b) || (t[k] == b && t[(k + 1) % 3] == a)) return t[(k + 2) % 3];
  return kNone;
}

// Algorithm 3.3.1's body for one polyhedron: one sub-polygon per closed loop of its cut faces.
PolyhedronCut cut_sub_polygons(SkeletonMesh& m, Fracture& f, const Scratch& s, Index P,
                               const std::vector<CutFace>& cfs, Index first_new_node,
                               const InsertionOptions& options) {
  PolyhedronCut cut;
  ShellView shell;
  std::vector<std::uint8_t> used(cfs.size(), 0);
  for (std::size_t start = 0; start < cfs.size(); ++start) {
    if (used[start]) continue;
    bool closed = true;
    auto [nodes, ribs] = build_sub_polygon(m, s, cfs, start, used, closed);
    if (!closed) {
      if (cut.failure.empty()) cut.failure = "does not close after snapping";
      continue;
    }
    for (Loop& loop : simple_loops(std::move(nodes), std::move(ribs)))
      add_loop(m, f, P, std::move(loop), first_new_node, options, shell, cut);
  }
  if (cut.failure.empty() && cut.pieces.size() > 1 && pieces_cross(m, cut.pieces))
    cut.failure = "has pieces that cross each other after snapping";
  return cut;
}

}  // namespace dfn::mesher::detail
