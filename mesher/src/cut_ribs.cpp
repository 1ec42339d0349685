// Thesis 3.2.2-3.2.4 and the first part of 3.4: the side of every node, the ribs the
// fracture cuts, and the polyhedra its surface goes through under its limit.
#include <algorithm>
#include <cmath>

#include "dfnkit/kernel/exact.h"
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
      if (s.rib_state(fc.ribs[k]) == 1) return false;
  }
  return true;
}

// Marks the polyhedra on both sides of face fc not marked yet, and lists them.
void take_polyhedra_of(const Face& fc, Scratch& s, std::vector<Index>& candidates) {
  for (Index p : fc.polyhedra)
    if (p >= 0 && !s.polyhedron_mark[p]) {
      s.polyhedron_mark.set(p, 1);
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
// (near its corners): a polygon edge crosses one of their faces. Only faces around a
// straddling rib (youngest faces with a straddling rib) can meet the polygon's edges, which
// lie in its plane, and a face an edge meets has a box that meets the polygon's reach: the
// reach's faces with a straddling rib are all the faces there are to test.
void take_polyhedra_entered_through_faces(const SkeletonMesh& m, const Fracture& f, Scratch& s,
                                          std::vector<Index>& candidates) {
  std::vector<Index> faces;
  reach_faces(m, f, s, faces);
  for (Index g : faces) {
    const Face& fc = m.face(g);
    if (!fc.is_youngest() || !has_straddling_rib(s, fc)) continue;
    const bool needed = (fc.polyhedra[0] >= 0 && !s.polyhedron_mark[fc.polyhedra[0]]) ||
                        (fc.polyhedra[1] >= 0 && !s.polyhedron_mark[fc.polyhedra[1]]);
    if (needed && polygon_edge_crosses_face(m, f.polygon, fc)) take_polyhedra_of(fc, s, candidates);
  }
}

// Is a straddling rib anywhere on the plane (binary sides of the scratch)? The ribs near
// the plane are the index's candidates: a straddling rib's box meets the plane.
bool any_straddling_rib(const Fracture& f, Scratch& s) {
  std::vector<Index> ribs;
  s.index->ribs_near_plane(f.polygon.plane(), ribs);
  for (Index r : ribs)
    if (s.rib_state(r) != 0) return true;
  return false;
}

}  // namespace

bool has_straddling_rib(const Scratch& s, const Face& fc) {
  for (int k = 0; k < fc.corner_count(); ++k)
    if (s.rib_state(fc.ribs[k]) != 0) return true;
  return false;
}

Box polygon_reach(const kernel::FracturePolygon& polygon) {
  Box b;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    b.add(polygon.corner(k));
    if (polygon.corner_side(k) == Side::On) continue;  // its own lift
    const kernel::ExactPoint3& q = polygon.lifted_corner(k);
    const auto x = CGAL::to_interval(q.x()), y = CGAL::to_interval(q.y()), z = CGAL::to_interval(q.z());
    b.add(Point3{x.first, y.first, z.first});
    b.add(Point3{x.second, y.second, z.second});
  }
  return b;
}

void reach_faces(const SkeletonMesh& m, const Fracture& f, Scratch& s, std::vector<Index>& faces) {
  // A face with a straddling rib that a polygon edge meets, meets it at a point of the reach
  // within the corners' offset from the plane (the edges join the input corners).
  const double thickness = SkeletonIndex::height_offset(f.polygon.plane(), f.polygon.corners());
  s.index->faces_meeting(m, polygon_reach(f.polygon), f.polygon.plane(), thickness, faces);
}

std::vector<Index> faces_around(const SkeletonMesh& m, const std::vector<Index>& ribs) {
  std::vector<Index> faces;
  for (Index r : ribs) {
    const Card first = m.rib(r).first_card;
    Card c = first;
    do {
      faces.push_back(face_of_card(c));
      c = m.next_card(c);
    } while (c != first);
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

std::uint8_t Scratch::rib_state(Index r) const {
  const std::uint8_t v = rib_states_[r];
  if (v != kUnset) return v;
  if (!lazy_) return 0;
  // As find_cut_ribs would have found it when the view was set: the mesh has not changed.
  DFN_ASSERT(mesh->rib_count() == ribs_at_view_ && mesh->face_count() == faces_at_view_,
             "lazy rib states are read before the mesh changes");
  const Rib& rb = mesh->rib(r);
  if (!rb.is_youngest() || rb.first_card == kNone) return 0;
  return above(*this, rb.nodes[0]) != above(*this, rb.nodes[1]) ? 1 : 0;
}

void Scratch::lazy_rib_states(const SkeletonMesh& m) {
  rib_states_.clear();
  lazy_ = true;
  ribs_at_view_ = m.rib_count();
  faces_at_view_ = m.face_count();
}

void Scratch::explicit_rib_states() {
  rib_states_.clear();
  lazy_ = false;
}

void Scratch::begin(const SkeletonMesh& m, SkeletonIndex& idx, SnapBackoff* b) {
  backoff = b;
  index = &idx;
  mesh = &m;
  on_counts_above = false;
  explicit_rib_states();
  rib_point.clear();
  rib_new.clear();
  rib_snapped.clear();
  polyhedron_mark.clear();
  face_in_cut_shell.clear();
  rib_listed.clear();
  node_mark.clear();
  candidate_base = Index(m.node_count());
  candidate_point.clear();
  candidate_rib.clear();
  candidate_near_source.clear();
  collapse_targets.clear();
}

// Step 0 (thesis 3.2.2): the side of the nodes, exactly, as they are asked for. The binary
// view counts On as below. A node within the rounding floor of the plane (kRoundingFloor x
// the coordinates' magnitude, decided exactly, NodeSides) is on it: the nodes of an earlier
// fracture in the same plane, constructed and rounded, are then on this one too, where their
// sides would be the noise of rounding (a rib between two of them would be cut within
// rounding of its ends, which the floor takes to the ends anyway).
void classify_nodes(const SkeletonMesh& m, const Fracture& f, Scratch& s) {
  const double magnitude = s.index ? s.index->coordinate_magnitude() : 0;
  s.side.reset(f.polygon.plane(), m, kRoundingFloor * magnitude);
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
// crosses the polygon (exact, from orientation signs only). A rib that crosses the polygon
// meets the plane at a point of the polygon's reach, so only the index's ribs near the plane
// in the reach are tested; the others are straddling or not on demand (Scratch::rib_state),
// and none of them crosses. The count `straddling_ribs` is that of the ribs tested.
void find_cut_ribs(const SkeletonMesh& m, Fracture& f, Scratch& s, std::vector<Index>& in_bounds) {
  s.lazy_rib_states(m);
  s.index->update(m);
  std::vector<Index> ribs;
  // The crossing point of a rib with the polygon lies on the plane and in the reach.
  s.index->ribs_meeting(m, polygon_reach(f.polygon), f.polygon.plane(), 0, ribs);
  for (Index r : ribs) {
    if (s.rib_state(r) == 0) continue;
    const Index a = m.rib(r).nodes[0], b = m.rib(r).nodes[1];
    ++f.straddling_ribs;
    if (rib_crosses_polygon(m, f, s, a, b)) {
      s.set_rib_state(r, 2);
      in_bounds.push_back(r);
    }
  }
  f.in_bounds_ribs = in_bounds.size();
}

void classify_and_find_cut_ribs(SkeletonMesh& m, Fracture& f, Scratch& s, std::vector<Index>& in_bounds) {
  classify_nodes(m, f, s);
  const kernel::PlaneClassifier& plane = f.polygon.plane();
  split_alternating_quads(m, *s.index, plane, [&](Index n) { return above(s, n); });
  find_cut_ribs(m, f, s, in_bounds);
  if (!in_bounds.empty()) return;
  // No rib crosses the polygon. When the plane passes through nodes with none of the mesh
  // above them (a fracture on the mesh's upper boundary, or on a face there), counting On
  // as below leaves it no rib to cut at all, and as above it has: that view is taken when it
  // finds ribs crossing the polygon, or when the first found no straddling rib (anywhere on
  // the plane: the reach first, then the index's ribs near the plane).
  const bool straddling_below = f.straddling_ribs != 0 || any_straddling_rib(f, s);
  s.on_counts_above = true;
  f.straddling_ribs = 0;
  find_cut_ribs(m, f, s, in_bounds);
  if (in_bounds.empty() && straddling_below) {
    s.on_counts_above = false;
    f.straddling_ribs = 0;
    find_cut_ribs(m, f, s, in_bounds);
    return;
  }
  // The quadrilaterals that alternate in this view are split, and their diagonals join.
  split_alternating_quads(m, *s.index, plane, [&](Index n) { return above(s, n); });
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
  s.polyhedron_mark.clear();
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
