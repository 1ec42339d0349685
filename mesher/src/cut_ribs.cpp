// Thesis 3.2.2-3.2.4 and the first part of 3.4: the side of every node, the ribs the
// fracture cuts, and the polyhedra its surface goes through under its limit.
#include <algorithm>
#include <cmath>

#include "dfnkit/kernel/plane_distance.h"
#include "dfnkit/kernel/point_in_polygon.h"
#include "dfnkit/kernel/segment_polygon.h"
#include "dfnkit/kernel/segment_triangle.h"
#include "insertion_steps.h"

namespace dfn::mesher::detail {
namespace {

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

// Marks the polyhedra on both sides of face fc not marked yet, and lists them.
void take_polyhedra_of(const Face& fc, Scratch& s, std::vector<Index>& candidates) {
  for (Index p : fc.polyhedra)
    if (p >= 0 && !s.polyhedron_mark[p]) {
      s.polyhedron_mark[p] = 1;
      candidates.push_back(p);
    }
}

// Every polyhedron around a rib that crosses the polygon.
void take_polyhedra_around(const SkeletonMesh& m, Scratch& s, const std::vector<Index>& in_bounds,
                           std::vector<Index>& candidates) {
  for (Index r : in_bounds) {
    const Card first = m.rib(r).first_card;
    Card c = first;
    do {
      take_polyhedra_of(m.face(face_of_card(c)), s, candidates);
      c = m.next_card(c);
    } while (c != first);
  }
}

// Polyhedra that the polygon enters through a face without crossing any of their ribs
// (near its corners): a polygon edge crosses one of their faces. Only faces with a
// straddling rib can meet the polygon's edges, which lie in its plane.
void take_polyhedra_entered_through_faces(const SkeletonMesh& m, const Fracture& f, Scratch& s,
                                          std::vector<Index>& candidates) {
  for (Index g : faces_around(m, straddling_ribs(s.rib_state))) {
    const Face& fc = m.face(g);
    const bool needed = (fc.polyhedra[0] >= 0 && !s.polyhedron_mark[fc.polyhedra[0]]) ||
                        (fc.polyhedra[1] >= 0 && !s.polyhedron_mark[fc.polyhedra[1]]);
    if (needed && polygon_edge_crosses_face(m, f.polygon, fc)) take_polyhedra_of(fc, s, candidates);
  }
}

}  // namespace

std::vector<Index> straddling_ribs(const std::vector<std::uint8_t>& rib_state) {
  std::vector<Index> ribs;
  for (Index r = 0; r < Index(rib_state.size()); ++r)
    if (rib_state[r] != 0) ribs.push_back(r);
  return ribs;
}

std::vector<Index> faces_around(const SkeletonMesh& m, const std::vector<Index>& ribs) {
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
  return faces;
}

// Step 0 (thesis 3.2.2): the side of every node, exactly. The binary view counts On as below.
// A node within the rounding floor of the plane (kRoundingFloor x the coordinates'
// magnitude, decided exactly by kernel::compare_plane_distance) is on it: the nodes of an
// earlier fracture in the same plane, constructed and rounded, are then on this one too,
// where their sides would be the noise of rounding (a rib between two of them would be cut
// within rounding of its ends, which the floor takes to the ends anyway).
void classify_nodes(const SkeletonMesh& m, const Fracture& f, Scratch& s) {
  s.side.resize(m.node_count());
  const kernel::PlaneClassifier& plane = f.polygon.plane();
  double magnitude = 0;
  for (std::size_t n = 0; n < m.node_count(); ++n) {
    const Point3& p = m.node(Index(n));
    magnitude = std::max({magnitude, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  }
  const double floor = kRoundingFloor * magnitude;
  // |orient3d(a, b, c, p)| / |normal| bounds the distance from above up to the rounding of
  // doubles; only points it puts within twice the floor go to the exact comparison.
  const Point3 a = plane.a(), u = kernel::sub_inexact(plane.b(), a), v = kernel::sub_inexact(plane.c(), a);
  const Point3 normal = kernel::cross_inexact(u, v);
  const double norm = kernel::norm_inexact(normal);
  for (std::size_t n = 0; n < m.node_count(); ++n) {
    const Point3& p = m.node(Index(n));
    Side side = plane.classify(p);
    if (side != Side::On && floor > 0 &&
        std::fabs(kernel::dot_inexact(normal, kernel::sub_inexact(p, a))) <= 2 * floor * norm &&
        kernel::compare_plane_distance(plane, p, floor) != kernel::Comparison::Larger)
      side = Side::On;
    s.side[n] = side;
  }
}

namespace {

// Does rib a-b, straddling in the binary view, cross the polygon? With an end on the plane
// the meeting point is that end; one that is On only within the rounding floor is located
// in the polygon directly (the kernel's crossing test takes exact sides).
bool rib_crosses_polygon(const SkeletonMesh& m, const Fracture& f, const Scratch& s, Index a, Index b) {
  for (Index e : {a, b})
    if (s.side[e] == Side::On && f.polygon.plane().classify(m.node(e)) != Side::On)
      return kernel::locate_in_polygon(f.polygon, m.node(e)).where != kernel::PolygonLocation::Outside;
  return kernel::segment_crosses_polygon(f.polygon, m.node(a), m.node(b), s.side[a], s.side[b]).kind !=
         kernel::CrossingKind::None;
}

}  // namespace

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
    if (rib_crosses_polygon(m, f, s, a, b)) {
      s.rib_state[r] = 2;
      in_bounds.push_back(r);
    }
  }
  f.in_bounds_ribs = in_bounds.size();
}

void classify_and_find_cut_ribs(SkeletonMesh& m, Fracture& f, Scratch& s, std::vector<Index>& in_bounds) {
  classify_nodes(m, f, s);
  split_alternating_quads(m, [&](Index n) { return above(s, n); });
  find_cut_ribs(m, f, s, in_bounds);
  if (!in_bounds.empty()) return;
  // No rib crosses the polygon. When the plane passes through nodes with none of the mesh
  // above them (a fracture on the mesh's upper boundary, or on a face there), counting On
  // as below leaves it no rib to cut at all, and as above it has: that view is taken when it
  // finds ribs crossing the polygon, or when the first found no straddling rib.
  const std::size_t straddling_below = f.straddling_ribs;
  s.on_counts_above = true;
  f.straddling_ribs = 0;
  find_cut_ribs(m, f, s, in_bounds);
  if (in_bounds.empty() && straddling_below != 0) {
    s.on_counts_above = false;
    f.straddling_ribs = 0;
    find_cut_ribs(m, f, s, in_bounds);
    return;
  }
  // The quadrilaterals that alternate in this view are split, and their diagonals join.
  split_alternating_quads(m, [&](Index n) { return above(s, n); });
  in_bounds.clear();
  f.straddling_ribs = 0;
  find_cut_ribs(m, f, s, in_bounds);
}

// A segment in the triangle's plane does not count (Coplanar): then the fracture lies on the
// face, a case of incorporation.
bool polygon_edge_crosses_face(const SkeletonMesh& m, const kernel::FracturePolygon& poly, const Face& fc) {
  auto meets = [&](const Point3& p, const Point3& q, int i, int j, int k) {
    return kernel::segment_crosses_triangle(p, q, m.node(fc.nodes[i]), m.node(fc.nodes[j]), m.node(fc.nodes[k]))
        .meets();
  };
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Point3& p = poly.corner(k);
    const Point3& q = poly.corner(poly.next(k));
    if (meets(p, q, 0, 1, 2)) return true;
    if (fc.corner_count() == 4 && meets(p, q, 0, 2, 3)) return true;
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
  take_polyhedra_around(m, s, in_bounds, candidates);
  if (f.limit != FractureLimit::Truncated) take_polyhedra_entered_through_faces(m, f, s, candidates);
  std::sort(candidates.begin(), candidates.end());
  if (f.limit != FractureLimit::Truncated) return candidates;  // extended, and recovered before recovery
  std::vector<Index> kept;
  std::vector<OrientedFace> tmp;
  for (Index p : candidates)
    if (shell_fully_in_bounds(m, s, p, tmp)) kept.push_back(p);
  return kept;
}

}  // namespace dfn::mesher::detail
