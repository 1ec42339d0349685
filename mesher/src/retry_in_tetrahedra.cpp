// Thesis 3.3.2: a polyhedron whose cut cannot be meshed, or is too sharp, is reverted (its cut
// was not added), broken down to tetrahedra from an apex, and the fracture's cut meshed again
// inside them.
#include <algorithm>

#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/kernel/rib_plane.h"
#include "insertion_steps.h"

namespace dfn::mesher::detail {
namespace {

// The sorted distinct vertices of triangles `tris`.
std::vector<Index> vertices_of(const Triangles& tris) {
  std::vector<Index> vertices;
  for (const auto& t : tris) vertices.insert(vertices.end(), t.begin(), t.end());
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  return vertices;
}

// Where to break polyhedron p down to tetrahedra from: a shell vertex, or a new point inside
// (the centroid of its vertices, or of those on either side of the fracture plane). The
// cones from it to the shell triangles `tris` not touching it must all be positively
// oriented (exactly), so that they tile p, and none nearly flat; the fracture must not cross
// a spoke within TolDist of an end that is not on it (those points get new nodes without
// snapping, see retry_in_tetrahedra); a vertex on the fracture is not used (its cones would
// cut the shell's faces out whole). The best smallest gamma wins.
Apex tetrahedra_apex(const SkeletonMesh& m, const Triangles& tris, const std::vector<Index>& surface_nodes,
                     const Scratch& s, const kernel::PlaneClassifier& plane, double tol_dist,
                     double min_apex_gamma) {
  const std::vector<Index> vertices = vertices_of(tris);
  auto on_surface = [&](Index n) { return std::binary_search(surface_nodes.begin(), surface_nodes.end(), n); };
  Apex best;
  if (vertices.size() <= 4) return best;  // a tetrahedron already
  for (Index w : vertices)
    if (!on_surface(w) && !s.side.classified(w)) return best;  // not classified (not expected)
  double best_quality = min_apex_gamma;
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
    const bool d_above = above(s, side);
    for (Index w : vertices) {
      // A spoke with an end on the plane (exactly or within the rounding floor) is cut there.
      if (w == v || on_surface(w) || above(s, w) == d_above || side == Side::On || s.side[w] == Side::On) continue;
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
      best = {true, v, d};
    }
  };
  for (Index v : vertices)
    if (!on_surface(v)) consider(m.node(v), v, s.side[v]);
  // Centroids: of all vertices, of those above, of those below (in the binary view).
  for (int which = 0; which < 3; ++which) {
    double x = 0, y = 0, z = 0;
    int n = 0;
    for (Index w : vertices) {
      const bool w_above = !on_surface(w) && above(s, w);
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

// p's quadrilaterals refined into their two triangles, which their neighbours then share.
void triangulate_shell_quads(SkeletonMesh& m, Index p) {
  std::vector<OrientedFace> shell;
  m.youngest_shell(p, shell);
  for (OrientedFace o : shell) {
    const Face& fc = m.face(face_of(o));
    if (fc.corner_count() != 4) continue;
    Triangles two;
    face_triangles(fc, two);
    FaceChild t[2];
    for (int c = 0; c < 2; ++c) t[c].nodes = {two[c][0], two[c][1], two[c][2], kNone};
    m.refine_face(face_of(o), t);
  }
}

// A shell edge (a < b): its rib and whether a shell triangle around it touches the apex.
struct ShellEdge {
  Index a, b, rib;
  bool at_apex;
};

// The edges of p's triangulated shell, sorted, once each.
std::vector<ShellEdge> shell_edges(const SkeletonMesh& m, Index p, Index apex) {
  std::vector<OrientedFace> shell;
  m.youngest_shell(p, shell);
  std::vector<ShellEdge> edges;
  for (OrientedFace o : shell) {
    const Face& fc = m.face(face_of(o));
    const bool touches = fc.nodes[0] == apex || fc.nodes[1] == apex || fc.nodes[2] == apex;
    for (int k = 0; k < 3; ++k) {
      const Index a = fc.nodes[k], b = fc.nodes[(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), fc.ribs[k], touches});
    }
  }
  std::sort(edges.begin(), edges.end(),
            [](const ShellEdge& x, const ShellEdge& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  // Merge the two uses of each edge.
  std::vector<ShellEdge> unique_edges;
  for (const ShellEdge& e : edges) {
    if (!unique_edges.empty() && unique_edges.back().a == e.a && unique_edges.back().b == e.b)
      unique_edges.back().at_apex |= e.at_apex;
    else
      unique_edges.push_back(e);
  }
  return unique_edges;
}

// The interior faces from `apex` to every shell edge whose triangles do not touch it. Spokes
// (the rib from the apex to a shell node) are shared: existing (a shell edge) or made by the
// first face that needs them.
std::vector<Index> add_cone_faces(SkeletonMesh& m, Index apex, const std::vector<ShellEdge>& edges) {
  std::vector<std::pair<Index, Index>> spoke;  // (node, rib), sorted by node
  for (const ShellEdge& e : edges)
    if (e.a == apex || e.b == apex) spoke.push_back({e.a == apex ? e.b : e.a, e.rib});
  std::sort(spoke.begin(), spoke.end());
  auto find_spoke = [&](Index n) {
    auto it = std::lower_bound(spoke.begin(), spoke.end(), std::make_pair(n, Index(kNone - 1)));
    return it != spoke.end() && it->first == n ? it->second : kNone;
  };
  std::vector<Index> interior;
  for (const ShellEdge& e : edges) {
    if (e.a == apex || e.b == apex || e.at_apex) continue;
    FaceChild c;
    c.count = 3;
    c.nodes = {apex, e.a, e.b, kNone};
    const Index existing[3] = {find_spoke(e.a), e.rib, find_spoke(e.b)};
    const Index nf = m.add_face(c, existing);
    for (int k : {0, 2}) {
      const Index n = k == 0 ? e.a : e.b;
      if (existing[k] == kNone)
        spoke.insert(std::upper_bound(spoke.begin(), spoke.end(), std::make_pair(n, m.face(nf).ribs[k])),
                     {n, m.face(nf).ribs[k]});
    }
    interior.push_back(nf);
  }
  return interior;
}

// Thesis 3.3.2, "break the polyhedral volume down to tetrahedra": the cones from `apex` to
// p's shell triangles become polyhedra of their own. Returns the tetrahedra.
std::vector<Index> break_into_tetrahedra(SkeletonMesh& m, Index p, const Apex& where, int fracture) {
  const Index coarse = m.polyhedron(p).coarse;
  const Index apex = where.vertex != kNone ? where.vertex : m.add_node(where.point);
  triangulate_shell_quads(m, p);
  const std::vector<Index> interior = add_cone_faces(m, apex, shell_edges(m, p, apex));
  std::vector<Index> tets;
  for (Index nf : interior)
    for (int side = 0; side < 2; ++side)
      if (m.polyhedron_of(oriented(nf, side)) == kNone)
        tets.push_back(m.assemble_polyhedron(oriented(nf, side), coarse, fracture));
  return tets;
}

// The ribs of the tetrahedra's shells with ends on both sides are all to cut (rib_state 2).
void mark_cut_ribs(const SkeletonMesh& m, const std::vector<Index>& tets, Scratch& s) {
  s.explicit_rib_states();
  std::vector<OrientedFace> shell;
  for (Index t : tets) {
    shell.clear();
    m.youngest_shell(t, shell);
    for (OrientedFace o : shell) {
      const Face& fc = m.face(face_of(o));
      for (int k = 0; k < fc.corner_count(); ++k) {
        const Rib& rb = m.rib(fc.ribs[k]);
        if (above(s, rb.nodes[0]) != above(s, rb.nodes[1])) s.set_rib_state(fc.ribs[k], 2);
      }
    }
  }
}

}  // namespace

bool plan_retry(const SkeletonMesh& m, const Fracture& f, const Scratch& s, Index P, const std::vector<CutFace>& cfs,
                bool for_angle, const InsertionOptions& options, Retry& retry) {
  std::vector<OrientedFace> shell;
  Triangles shell_tris;
  outward_shell_triangles(m, P, shell, shell_tris);
  std::vector<Index> surface_nodes;
  for (const CutFace& cf : cfs)
    for (Index r : {cf.rib_in, cf.rib_out}) surface_nodes.push_back(s.rib_point[r]);
  std::sort(surface_nodes.begin(), surface_nodes.end());
  surface_nodes.erase(std::unique(surface_nodes.begin(), surface_nodes.end()), surface_nodes.end());
  auto on_surface = [&](Index n) { return std::binary_search(surface_nodes.begin(), surface_nodes.end(), n); };
  // Only when no shell face has all its corners on the fracture: such a face would be cut
  // out of a tetrahedron whole, as surface that the neighbour behind it, meshed without
  // breaking down, does not have (a fold).
  for (const auto& t : shell_tris)
    if (on_surface(t[0]) && on_surface(t[1]) && on_surface(t[2])) return false;
  const Apex apex =
      tetrahedra_apex(m, shell_tris, surface_nodes, s, f.polygon.plane(), options.tol_dist, options.min_apex_gamma);
  if (!apex.found) return false;
  retry.polyhedra.push_back(P);
  retry.apex.push_back(apex);
  retry.retried_for_angle.push_back(for_angle);
  retry.on_counts_above = s.on_counts_above;
  for (const CutFace& cf : cfs)
    for (Index r : {cf.rib_in, cf.rib_out}) retry.surface_nodes.push_back(s.rib_point[r]);
  return true;
}

// Thesis 3.3.2, the retry: each polyhedron is broken down to tetrahedra and the fracture's
// cut is meshed again inside them, once (a cut that still fails is meshed as well as it can
// be, or left out with a warning).
void retry_in_tetrahedra(SkeletonMesh& m, Fracture& f, const Retry& retry, const InsertionOptions& options,
                         WorkspaceState& ws) {
  std::vector<Index> tets;
  for (std::size_t i = 0; i < retry.polyhedra.size(); ++i) {
    const auto t = break_into_tetrahedra(m, retry.polyhedra[i], retry.apex[i], f.index);
    tets.insert(tets.end(), t.begin(), t.end());
    ++f.retried_polyhedra;
    f.retried_for_angle += retry.retried_for_angle[i];
  }
  Scratch& s = ws.retry;
  s.begin(m, ws.index, nullptr);
  classify_nodes(m, f, s);
  s.on_counts_above = retry.on_counts_above;
  NodeFlags& on_surface = ws.on_surface;
  on_surface.clear();
  for (Index n : retry.surface_nodes) on_surface.set(n, 1);
  // The nodes already on the fracture count as on it (binary: below), whatever rounding
  // did to them, so that the shells' ribs already cut are not cut again.
  for (Index n : retry.surface_nodes) s.side.set(n, Side::On);
  mark_cut_ribs(m, tets, s);
  // No snapping here: every end of a new rib is a node of the polyhedron's shell, and a
  // point snapped to one that is not on the fracture yet would take the surface through
  // it inside the polyhedron but not in the neighbours that share it (a fold). The apex
  // was chosen so that no spoke is cut within TolDist of such an end (tetrahedra_apex), so
  // TolDist snaps nothing; TolAngle would snap along thin tetrahedra's faces, and is off.
  InsertionOptions inner = options;
  inner.tol_angle = 0;
  mesh_cut(m, f, s, tets, inner, &on_surface, nullptr);
}

}  // namespace dfn::mesher::detail
