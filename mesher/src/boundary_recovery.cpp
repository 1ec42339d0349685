// Thesis 3.4, "Recover Fracture Boundaries": the recovered limit. The extended surface is cut
// back along the plane through each polygon edge orthogonal to the fracture.
#include <algorithm>

#include "insertion_steps.h"

namespace dfn::mesher::detail {
namespace {

// The youngest faces of the fracture's surface, sorted, once each.
void surface_leaves(const SkeletonMesh& m, const Fracture& f, std::vector<Index>& surface) {
  surface.clear();
  for (Index g : f.surface) m.youngest_faces(g, surface);
  std::sort(surface.begin(), surface.end());
  surface.erase(std::unique(surface.begin(), surface.end()), surface.end());
}

// The ribs of surface faces with one end outside and one not, sorted; faces with two of them
// are marked in s.face_in_cut_shell. Returns whether any surface node is outside.
template <class Outside>
bool ribs_across(const SkeletonMesh& m, Scratch& s, const std::vector<Index>& surface, const Outside& outside,
                 std::vector<Index>& ribs) {
  s.rib_listed.clear();
  s.face_in_cut_shell.clear();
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
      if (!s.rib_listed[r]) {
        s.rib_listed.set(r, 1);
        ribs.push_back(r);
      }
    }
    if (cuts == 2) s.face_in_cut_shell.set(g, 1);
  }
  s.rib_listed.clear();
  std::sort(ribs.begin(), ribs.end());
  return any_outside;
}

// The youngest pieces of `surface` with no corner outside (nodes made or snapped on the cut,
// `on_cut`, count as inside).
template <class Outside>
std::vector<Index> pieces_inside(const SkeletonMesh& m, const std::vector<Index>& surface,
                                 const SparseArray<std::uint8_t>& on_cut, const Outside& outside) {
  std::vector<Index> kept, leaves;
  for (Index g : surface) {
    leaves.clear();
    m.youngest_faces(g, leaves);
    for (Index h : leaves) {
      const Face& fc = m.face(h);
      bool out = false;
      for (int e = 0; e < fc.corner_count() && !out; ++e) out = !on_cut[fc.nodes[e]] && outside(fc.nodes[e]);
      if (!out) kept.push_back(h);
    }
  }
  return kept;
}

// The surface cut back along the plane through polygon edge k orthogonal to the fracture.
void recover_edge(SkeletonMesh& m, Fracture& f, Scratch& s, const InsertionOptions& options, std::size_t k,
                  std::vector<Index>& surface) {
  const kernel::Point3& n = f.polygon.normal_inexact();
  const Point3& a = f.polygon.corner(k);
  const Point3& b = f.polygon.corner(f.polygon.next(k));
  const Point3 c{a.x + n.x, a.y + n.y, a.z + n.z};
  const kernel::PlaneClassifier plane(a, b, c);
  // The polygon's side: that of a corner off this edge (the polygon is convex, so every
  // other corner lies strictly on one side).
  const Side inside = plane.classify(f.polygon.corner(f.polygon.next(f.polygon.next(k))));
  if (inside == Side::On) return;
  auto outside = [&](Index node) {
    const Side sd = plane.classify(m.node(node));
    return sd != Side::On && sd != inside;
  };
  split_alternating_quads(m, *s.index, plane, outside);
  surface_leaves(m, f, surface);
  std::vector<Index> ribs;
  if (!ribs_across(m, s, surface, outside, ribs)) return;
  // Binary sides against this plane: "outside" above, the rest below, so the crossing
  // points are found as for the fracture plane.
  conform_to_cut(m, f, s, plane, ribs, options, nullptr);
  s.node_mark.clear();
  for (Index r : ribs) s.node_mark.set(s.rib_point[r], 1);
  f.surface = pieces_inside(m, surface, s.node_mark, outside);
  s.node_mark.clear();
}

}  // namespace

// Surface faces are refined along each edge's plane with the same snapping and split patterns
// as the fracture itself (their neighbours that share a split rib get patterns 4 and 8, for
// conformity), and the pieces outside the polygon leave the surface; they stay in the mesh.
void recover_boundaries(SkeletonMesh& m, Fracture& f, Scratch& s, const InsertionOptions& options) {
  std::vector<Index> surface;
  for (std::size_t k = 0; k < f.polygon.size(); ++k) {
    surface_leaves(m, f, surface);
    if (surface.empty()) return;
    recover_edge(m, f, s, options, k, surface);
  }
}

}  // namespace dfn::mesher::detail
