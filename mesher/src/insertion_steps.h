#pragma once
// Private to the mesher (not installed): the steps of one fracture's insertion (thesis
// Algorithm 3.7.1, the body of its loop), one source file each, and what they share. The
// orchestrator is insert_fracture (fracture_insertion.cpp):
//
//   cut_ribs.cpp             node classification, cut ribs, the polyhedra the fracture
//                            goes through under its limit (thesis 3.2.2-3.2.4, 3.4)
//   intersection_points.cpp  intersection points, TolDist and TolAngle (3.2.6)
//   face_refinement.cpp      split patterns, refinement of the intersected faces (3.2.5)
//   sub_polygons.cpp         sub-polygons: built, simplified, incorporated or triangulated,
//                            checked (Algorithms 3.3.2, 3.3.3)
//   fracture_surface.cpp     the cut of a set of polyhedra meshed (Algorithm 3.3.1)
//   retry_in_tetrahedra.cpp  revert, break down to tetrahedra, retry (3.3.2)
//   boundary_recovery.cpp    the recovered limit (3.4, Recover Fracture Boundaries)
//   overlap_checks.cpp       exact checks of the whole attempt: no polyhedra overlap

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"
#include "dfnkit/mesher/fracture_insertion.h"
#include "dfnkit/mesher/skeleton_mesh.h"

namespace dfn::mesher::detail {

using kernel::Point3;
using kernel::Side;

/// Triangles of a sub-polygon or a shell, as node triples.
using Triangles = std::vector<std::array<Index, 3>>;

/// Throws kernel::InputError "fracture <index>: <what>".
[[noreturn]] void fracture_error(const Fracture& f, const std::string& what);

/// Smallest angle of triangle (a, b, c), in radians; for choosing among valid options only.
double min_angle(const Point3& a, const Point3& b, const Point3& c);

/// Relative to a rib's length: an intersection point nearer than this to an end is that end,
/// at any tolerance, TolDist 0 included (intersection_points.cpp). About 4500 times the
/// rounding of a coordinate, it keeps every new node distinguishable from its neighbours in
/// double arithmetic; the surface moves by at most this times the rib's length.
inline constexpr double kRoundingFloor = 1e-12;

/// Local back-off of snapping (thesis 3.2.6 with exact checks): the snap targets one
/// fracture's insertion may not use, and the targets whose snaps made a cut fail an exact
/// check in the current attempt. A target is a node, named by its coordinates, which a
/// rollback of the attempt keeps (its index may not survive when earlier snaps change).
/// insert_fracture (fracture_insertion.cpp) runs the attempts.
class SnapBackoff {
 public:
  /// May an intersection point snap to a node at `p`?
  bool allows(const Point3& p) const;
  /// No snapping at all: the attempts after those with snapping.
  bool exact() const { return exact_; }
  /// The last attempt, outside a transaction: a failure then takes its old course (retry in
  /// tetrahedra, left out, or an error naming the fracture).
  bool final() const { return final_; }
  /// A cut failed an exact check because of snaps to the nodes at `targets`; an empty list
  /// means it failed with no snap to blame (the next attempt is exact, or final).
  void blame(const std::vector<Point3>& targets);
  /// Without snapping, polyhedron p (one that existed before this fracture) could not be
  /// split: the next attempt breaks it down to tetrahedra first (thesis 3.3.2).
  void blame_polyhedron(Index p);
  bool breaks_down(Index p) const;
  /// Did the current attempt fail an exact check?
  bool failed() const { return failed_; }
  /// Turns the blame of the attempt into the next attempt's policy: the blamed targets
  /// declined; or, when none is new, no snapping; or, without snapping or when `last`, the
  /// final attempt. Each attempt before the final one declines a target or breaks a
  /// polyhedron down that the previous did not, which bounds their number.
  void next_attempt(bool last);
  std::size_t declined_count() const { return declined_.size(); }

 private:
  std::vector<Point3> declined_;  // sorted lexicographically
  std::vector<Point3> blamed_;
  std::vector<Index> broken_down_, blamed_polyhedra_;  // broken_down_ sorted
  bool failed_ = false, blame_all_ = false, exact_ = false, final_ = false;
};

/// Per-insertion scratch, sized to the mesh once per fracture.
struct Scratch {
  SnapBackoff* backoff = nullptr;       // null in the retry, which does not snap
  std::vector<Side> side;               // exact side of every node
  // The binary view (thesis 3.2.2) counts On as below, unless that leaves the fracture
  // with no rib to cut while counting it as above does (a plane on the mesh's upper side).
  bool on_counts_above = false;
  std::vector<std::uint8_t> rib_state;  // 0: not straddling, 1: straddling, 2: crosses the polygon
  std::vector<Index> rib_point;         // intersection node of a rib to split or snap, else kNone
  std::vector<std::uint8_t> rib_new;    // 1 when rib_point is a new node (the rib is split)
  std::vector<std::uint8_t> rib_snapped;  // 1 when rib_point is an end it snapped to (TolDist or TolAngle)
  std::vector<std::uint8_t> polyhedron_mark;
  std::vector<std::uint8_t> face_in_cut_shell;
  // Intersection points not snapped yet: rib_point holds `candidate_base + k` for candidate
  // k until create_intersection_nodes makes them nodes.
  Index candidate_base = 0;
  std::vector<Point3> candidate_point;
  std::vector<Index> candidate_rib;
  std::vector<std::uint8_t> candidate_near_source;  // the nearer rib end (exact, TolDist query)
  // Snap targets of the cuts where a sub-polygon collapsed (snapped to fewer than 3 nodes):
  // blamed when the fracture would end with no surface at all.
  std::vector<Point3> collapse_targets;
};

/// Coordinates of a node, or (with a scratch) of a candidate intersection point.
struct PointAt {
  const SkeletonMesh& m;
  const Scratch* s = nullptr;
  const Point3& operator()(Index id) const {
    return !s || id < s->candidate_base ? m.node(id) : s->candidate_point[std::size_t(id - s->candidate_base)];
  }
};

/// The binary side of an exact side (thesis 3.2.2): On counts as below, or as above when
/// the scratch says so.
inline bool above(const Scratch& s, Side side) {
  return side == Side::Above || (s.on_counts_above && side == Side::On);
}
/// The binary side of node n.
inline bool above(const Scratch& s, Index n) { return above(s, s.side[n]); }

// --- cut_ribs.cpp: Steps 0 and 1 (thesis 3.2.2-3.2.4) and the limits' selection (3.4).

/// Step 0: the exact side of every node.
void classify_nodes(const SkeletonMesh& m, const Fracture& f, Scratch& s);
/// Steps 0 and 1 together: the sides of the nodes, the quadrilaterals whose corners
/// alternate split, the ribs cut and those that cross the polygon (`in_bounds`), in the
/// binary view that gives the fracture ribs to cut.
void classify_and_find_cut_ribs(SkeletonMesh& m, Fracture& f, Scratch& s, std::vector<Index>& in_bounds);
/// Step 1: the youngest ribs with ends on both sides (rib_state 1), and those of them that
/// cross the polygon (rib_state 2, appended to `in_bounds`).
void find_cut_ribs(const SkeletonMesh& m, Fracture& f, Scratch& s, std::vector<Index>& in_bounds);
/// The ribs r with rib_state[r] != 0 (straddling), in increasing order.
std::vector<Index> straddling_ribs(const std::vector<std::uint8_t>& rib_state);
/// The faces around `ribs` (every card of their rolodexes), once each, in the order met.
std::vector<Index> faces_around(const SkeletonMesh& m, const std::vector<Index>& ribs);
/// Does a polygon edge meet face fc (exactly; a quadrilateral as triangles 012 and 023)?
bool polygon_edge_crosses_face(const SkeletonMesh& m, const kernel::FracturePolygon& poly, const Face& fc);
/// The polyhedra the surface goes through under the fracture's limit, sorted.
std::vector<Index> select_intersected_polyhedra(const SkeletonMesh& m, const Fracture& f, Scratch& s,
                                                const std::vector<Index>& in_bounds);

// --- face_refinement.cpp: split patterns (thesis 3.2.5, Figure 3.2.7).

/// Youngest quadrilaterals whose corners alternate sides (`is_above`) are split first into
/// two triangles along the smallest-id diagonal: no cut pattern covers four straddling ribs.
void split_alternating_quads(SkeletonMesh& m, const std::function<bool(Index)>& is_above);
/// split_face with coordinates from `at` (candidate points included).
std::vector<FaceChild> split_face_with(const PointAt& at, const std::vector<Index>& loop,
                                       const std::vector<std::uint8_t>& on_edge, int chord_a, int chord_b);
/// Face g's loop with its ribs' new points and the chord of its cut; whether to refine it.
bool face_cut_loop(const SkeletonMesh& m, const Scratch& s, Index g, std::vector<Index>& loop,
                   std::vector<std::uint8_t>& on_edge, int& ca, int& cb);
/// The youngest faces around `ribs`: the faces the cut intersects, sorted.
std::vector<Index> intersected_faces(const SkeletonMesh& m, const std::vector<Index>& ribs);
/// Refines every face of `faces` that has a new node on a rib or a chord.
void refine_intersected_faces(SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& faces);
/// Thesis 3.2.5-3.2.6 along one cut (the fracture's plane, or a recovery plane): the
/// intersection points of `ribs` with TolDist and TolAngle, the new nodes, the intersected
/// faces refined. Returns the node count before the new nodes (the first new node). `sides`:
/// as for decide_intersection_points.
Index conform_to_cut(SkeletonMesh& m, Fracture& f, Scratch& s, const kernel::PlaneClassifier& plane,
                     const std::vector<Index>& ribs, const InsertionOptions& options,
                     const std::vector<std::uint8_t>* on_surface, const std::vector<Side>* sides = nullptr);
/// The youngest rib joining u and v among the descendants of face g (g included), or kNone.
Index rib_in_face(const SkeletonMesh& m, Index g, Index u, Index v);

// --- intersection_points.cpp: thesis 3.2.6.

/// TolDist: what the intersection point of each rib becomes (an end, or a candidate point).
/// A rib with an end flagged in `on_surface`, or On in `sides` (the nodes' sides of this
/// plane, classify_nodes), is cut at that end.
void decide_intersection_points(SkeletonMesh& m, const kernel::PlaneClassifier& plane, Scratch& s,
                                const std::vector<Index>& ribs, double tol,
                                const std::vector<std::uint8_t>* on_surface = nullptr,
                                const std::vector<Side>* sides = nullptr);
/// TolAngle: candidates that would make a small angle in a child of `faces` snap to an end.
void impose_tol_angle(const SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& faces,
                      double tol_angle);
/// The candidates still standing become nodes and split their ribs.
void create_intersection_nodes(SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& ribs);

// --- sub_polygons.cpp: Algorithms 3.3.2 and 3.3.3, and the checks of a triangulated piece.

/// What a face of an intersected polyhedron's shell contributes to the sub-polygon.
struct CutFace {
  Index face;
  Index rib_in, rib_out;  // its two ribs to split or snap
};

/// A meshable piece of a polyhedron's cut: a simple loop (ribs[j] joins nodes[j] and
/// nodes[j + 1]) and its triangles.
struct Piece {
  std::vector<Index> nodes, ribs;
  Triangles tris;
};

/// The cut of one polyhedron as sub-polygons: pieces to triangulate, faces to incorporate,
/// and why it cannot be meshed as it is (empty when it can).
struct PolyhedronCut {
  std::vector<Piece> pieces;
  std::vector<Index> incorporated;
  std::string failure;
  double smallest_dihedral = 10;  // radians, over the pieces (when options.min_dihedral > 0)
};

/// The sub-polygons of polyhedron P's cut (its shell's cut faces `cfs`, after refinement):
/// built, split into simple loops, incorporated or triangulated and checked. Nodes below
/// `first_new_node` existed before this cut.
PolyhedronCut cut_sub_polygons(SkeletonMesh& m, Fracture& f, const Scratch& s, Index P,
                               const std::vector<CutFace>& cfs, Index first_new_node,
                               const InsertionOptions& options);
/// The corner opposite edge (a, b) in the triangle of `tris` that has that edge, or kNone.
/// --- region_incorporation.cpp: Algorithm 3.3.3 over several faces. Does the loop (nodes,
/// ribs[j] joining nodes[j] and nodes[j + 1]) bound a region of P's shell whose faces lie on
/// the fracture (every corner, the loop's included, within rounding of the plane, decided
/// exactly: kRoundingFloor x the loop's extent)? Its faces, sorted, in `faces`.
bool try_region_incorporation(const SkeletonMesh& m, const Fracture& f, Index P, const std::vector<Index>& nodes,
                              const std::vector<Index>& ribs, std::vector<Index>& faces);
Index apex_at_edge(const Triangles& tris, Index a, Index b);

// --- snap_backoff.cpp: snapping backed off where exact checks refuse it.

/// The nodes that the snapped ribs among cut faces `cfs` snapped to.
std::vector<Point3> snap_targets(const SkeletonMesh& m, const Scratch& s, const std::vector<CutFace>& cfs);
/// When the attempt snaps with a back-off and the ribs of `cfs` snapped: blames their
/// targets (the attempt will be rolled back and tried without them) and returns true.
bool blame_snaps(const SkeletonMesh& m, Scratch& s, const std::vector<CutFace>& cfs);

/// Thrown inside an attempt that exact checks refused after it changed the mesh: the
/// attempt is rolled back (insert_fracture) and tried with the blamed snaps declined.
struct AttemptRefused {};

// --- retry_in_tetrahedra.cpp: thesis 3.3.2.

/// Where to break a polyhedron down to tetrahedra from: a shell vertex, or a new point.
struct Apex {
  bool found = false;
  Index vertex = kNone;  // a shell vertex, or kNone for the new point
  Point3 point;
};

/// What the first meshing of a cut asks for: polyhedra to break down to tetrahedra and mesh
/// again (their cut left unmeshed), and the fracture's nodes on their shells.
struct Retry {
  std::vector<Index> polyhedra;
  std::vector<Apex> apex;
  std::vector<std::uint8_t> retried_for_angle;
  std::vector<Index> surface_nodes;
  bool on_counts_above = false;  // the binary view of the attempt (Scratch)
};

/// Plans the retry of polyhedron P (its cut faces `cfs`, intersection points decided) in
/// `retry`, when it can be broken down; returns whether it was.
bool plan_retry(const SkeletonMesh& m, const Fracture& f, const Scratch& s, Index P, const std::vector<CutFace>& cfs,
                bool for_angle, const InsertionOptions& options, Retry& retry);
/// Breaks the planned polyhedra down to tetrahedra and meshes the cut again inside them.
void retry_in_tetrahedra(SkeletonMesh& m, Fracture& f, const Retry& retry, const InsertionOptions& options);

// --- fracture_surface.cpp: Algorithm 3.3.1 (with 3.2.3-3.2.6 before it).

/// Meshes the fracture's cut through the polyhedra `cut` (their straddling shell ribs marked
/// in s.rib_state). See fracture_surface.cpp.
void mesh_cut(SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& cut, const InsertionOptions& options,
              const std::vector<std::uint8_t>& on_surface, Retry* retry);

// --- boundary_recovery.cpp: thesis 3.4.

/// The recovered limit: the extended surface cut back along the polygon's edges.
void recover_boundaries(SkeletonMesh& m, Fracture& f, Scratch& s, const InsertionOptions& options);

// --- overlap_checks.cpp: what no single cut's check sees.

/// Refuses the attempt (AttemptRefused, with the snaps to the nodes there blamed) when the
/// faces it made from `first_face` on, or the shells of the polyhedra it made from
/// `first_polyhedron` on, overlap: faces around a rib ordered against who owns them, or a
/// new shell that meets itself. On the final attempt, an error names the fracture.
void refuse_overlaps(SkeletonMesh& m, const Fracture& f, Index first_face, Index first_polyhedron,
                     SnapBackoff& backoff);

}  // namespace dfn::mesher::detail
