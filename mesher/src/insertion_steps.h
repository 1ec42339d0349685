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
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/plane_distance.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"
#include "dfnkit/mesher/fracture_insertion.h"
#include "dfnkit/mesher/skeleton_mesh.h"
#include "skeleton_index.h"
#include "sparse_array.h"

namespace dfn::mesher::detail {

using kernel::Point3;
using kernel::Side;

struct WorkspaceState;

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

/// The exact sides of the nodes against one plane, computed when first asked (thesis 3.2.2
/// classifies every node; only those a fracture reaches are asked). Nodes made after
/// `reset` are not classified.
class NodeSides {
 public:
  /// `floor` >= 0: nodes within that distance of the plane (compared exactly) are On.
  void reset(const kernel::PlaneClassifier& plane, const SkeletonMesh& m, double floor = 0) {
    cache_.clear();
    plane_ = &plane;
    mesh_ = &m;
    limit_ = Index(m.node_count());
    floor_ = floor;
    const Point3 a = plane.a(), u = kernel::sub_inexact(plane.b(), a), v = kernel::sub_inexact(plane.c(), a);
    normal_ = kernel::cross_inexact(u, v);
    norm_ = kernel::norm_inexact(normal_);
  }
  bool classified(Index n) const { return n < limit_; }
  Side operator[](Index n) const {
    DFN_ASSERT(classified(n), "a node made after the classification has no side");
    const std::int8_t c = cache_[n];
    if (c != kUnknown) return Side(c);
    const Side sd = within_floor(mesh_->node(n)) ? Side::On : plane_->classify(mesh_->node(n));
    cache_.set(n, std::int8_t(sd));
    return sd;
  }
  /// Overrides a node's side (the retry counts the fracture's nodes as on it).
  void set(Index n, Side sd) { cache_.set(n, std::int8_t(sd)); }

 private:
  // |orient3d(a, b, c, p)| / |normal| is the distance up to the rounding of doubles: only
  // points it puts within twice the floor go to the exact comparison.
  bool within_floor(const Point3& p) const {
    if (!(floor_ > 0)) return false;
    if (std::fabs(kernel::dot_inexact(normal_, kernel::sub_inexact(p, plane_->a()))) > 2 * floor_ * norm_) return false;
    return kernel::compare_plane_distance(*plane_, p, floor_) != kernel::Comparison::Larger;
  }

  static constexpr std::int8_t kUnknown = 2;
  mutable SparseArray<std::int8_t> cache_{kUnknown};
  double floor_ = 0, norm_ = 0;
  Point3 normal_;
  const kernel::PlaneClassifier* plane_ = nullptr;
  const SkeletonMesh* mesh_ = nullptr;
  Index limit_ = 0;
};

/// Per-insertion scratch, kept from one fracture to the next (InsertionWorkspace) and
/// cleared in proportion to what the last attempt touched.
struct Scratch {
  SnapBackoff* backoff = nullptr;       // null in the retry, which does not snap
  SkeletonIndex* index = nullptr;       // the workspace's index over the skeleton
  const SkeletonMesh* mesh = nullptr;
  NodeSides side;                       // exact side of the nodes, on demand
  // The binary view (thesis 3.2.2) counts On as below, unless that leaves the fracture
  // with no rib to cut while counting it as above does (a plane on the mesh's upper side).
  bool on_counts_above = false;
  // Rib states: 0 not straddling, 1 straddling, 2 crosses the polygon (or is to be cut).
  // Lazy (the fracture's plane): a rib not set is 1 when youngest, in a rolodex and with its
  // ends on both binary sides, else 0 (find_cut_ribs sets every rib that crosses the
  // polygon, all of which meet its box). Explicit (the retry): a rib not set is 0.
  std::uint8_t rib_state(Index r) const;
  void set_rib_state(Index r, std::uint8_t v) { rib_states_.set(r, v); }
  /// Lazy states over the mesh as it is now (asserted unchanged when a state is computed).
  void lazy_rib_states(const SkeletonMesh& m);
  void explicit_rib_states();
  SparseArray<Index> rib_point{kNone};  // intersection node of a rib to split or snap, else kNone
  SparseArray<std::uint8_t> rib_new;    // 1 when rib_point is a new node (the rib is split)
  SparseArray<std::uint8_t> rib_snapped;  // 1 when rib_point is an end it snapped to (TolDist or TolAngle)
  SparseArray<std::uint8_t> polyhedron_mark;
  SparseArray<std::uint8_t> face_in_cut_shell;
  SparseArray<std::uint8_t> rib_listed, node_mark;  // for one step's lists, cleared after it
  // Intersection points not snapped yet: rib_point holds `candidate_base + k` for candidate
  // k until create_intersection_nodes makes them nodes.
  Index candidate_base = 0;
  std::vector<Point3> candidate_point;
  std::vector<Index> candidate_rib;
  std::vector<std::uint8_t> candidate_near_source;  // the nearer rib end (exact, TolDist query)
  // Snap targets of the cuts where a sub-polygon collapsed (snapped to fewer than 3 nodes):
  // blamed when the fracture would end with no surface at all.
  std::vector<Point3> collapse_targets;

  /// Ready for an attempt on mesh m: every array back to its default.
  void begin(const SkeletonMesh& m, SkeletonIndex& idx, SnapBackoff* b);

 private:
  SparseArray<std::uint8_t> rib_states_{kUnset};
  static constexpr std::uint8_t kUnset = 255;
  bool lazy_ = false;
  std::size_t ribs_at_view_ = 0, faces_at_view_ = 0;
};

/// Flags of nodes (the fracture's nodes on a retried shell), set by the caller.
using NodeFlags = SparseArray<std::uint8_t>;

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
/// Has youngest face fc a straddling rib (Scratch::rib_state != 0)?
bool has_straddling_rib(const Scratch& s, const Face& fc);
/// The faces around `ribs` (every card of their rolodexes), once each, sorted.
std::vector<Index> faces_around(const SkeletonMesh& m, const std::vector<Index>& ribs);
/// The fracture's reach: a box that holds the polygon (its corners and their lifts onto the
/// canonical plane, exactly enclosed). Every rib that crosses the polygon and every face a
/// polygon edge meets has a bounding box that meets it.
Box polygon_reach(const kernel::FracturePolygon& polygon);
/// The youngest and older faces the polygon's edges can meet, from the index (a superset of
/// those with a straddling rib that an edge meets), sorted.
void reach_faces(const SkeletonMesh& m, const Fracture& f, Scratch& s, std::vector<Index>& faces);
/// Thesis chapter 5's small fractures (small_fracture.h): the polyhedra the surface goes
/// through when no straddling rib crosses the polygon; their straddling ribs set to 2.
std::vector<Index> small_fracture_polyhedra(const SkeletonMesh& m, Fracture& f, Scratch& s);
/// Does a polygon edge meet face fc (exactly; a quadrilateral as triangles 012 and 023)?
bool polygon_edge_crosses_face(const SkeletonMesh& m, const kernel::FracturePolygon& poly, const Face& fc);
/// The polyhedra the surface goes through under the fracture's limit, sorted.
std::vector<Index> select_intersected_polyhedra(const SkeletonMesh& m, const Fracture& f, Scratch& s,
                                                const std::vector<Index>& in_bounds);

// --- face_refinement.cpp: split patterns (thesis 3.2.5, Figure 3.2.7).

/// Youngest quadrilaterals whose corners alternate sides (`is_above`) are split first into
/// two triangles along the smallest-id diagonal: no cut pattern covers four straddling ribs.
/// Only the quadrilaterals that may alternate (quad_may_alternate) near `plane` are looked
/// at (the index's plane query); `is_above` is a binary side against that plane.
void split_alternating_quads(SkeletonMesh& m, SkeletonIndex& index, const kernel::PlaneClassifier& plane,
                             const std::function<bool(Index)>& is_above);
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
                     const NodeFlags* on_surface, const NodeSides* sides = nullptr);
/// The youngest rib joining u and v among the descendants of face g (g included), or kNone.
Index rib_in_face(const SkeletonMesh& m, Index g, Index u, Index v);

// --- intersection_points.cpp: thesis 3.2.6.

/// TolDist: what the intersection point of each rib becomes (an end, or a candidate point).
/// A rib with an end flagged in `on_surface`, or On in `sides` (the nodes' sides of this
/// plane, classify_nodes), is cut at that end.
void decide_intersection_points(SkeletonMesh& m, const kernel::PlaneClassifier& plane, Scratch& s,
                                const std::vector<Index>& ribs, double tol,
                                const NodeFlags* on_surface = nullptr, const NodeSides* sides = nullptr);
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
void retry_in_tetrahedra(SkeletonMesh& m, Fracture& f, const Retry& retry, const InsertionOptions& options,
                         WorkspaceState& ws);

// --- fracture_surface.cpp: Algorithm 3.3.1 (with 3.2.3-3.2.6 before it).

/// Meshes the fracture's cut through the polyhedra `cut` (their straddling shell ribs marked
/// in s.rib_state). See fracture_surface.cpp.
void mesh_cut(SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& cut, const InsertionOptions& options,
              const NodeFlags* on_surface, Retry* retry);

// --- boundary_recovery.cpp: thesis 3.4.

/// The recovered limit: the extended surface cut back along the polygon's edges.
void recover_boundaries(SkeletonMesh& m, Fracture& f, Scratch& s, const InsertionOptions& options);

// --- overlap_checks.cpp: what no single cut's check sees.

/// What InsertionWorkspace keeps from one fracture to the next.
struct WorkspaceState {
  explicit WorkspaceState(const SkeletonMesh& m) : mesh(&m), index(m) {}
  const SkeletonMesh* mesh;
  SkeletonIndex index;
  Scratch scratch, retry;  // the attempt's, and the retry in tetrahedra's inside it
  NodeFlags on_surface;    // the retry's nodes on the fracture
};

/// Refuses the attempt (AttemptRefused, with the snaps to the nodes there blamed) when the
/// faces it made from `first_face` on, or the shells of the polyhedra it made from
/// `first_polyhedron` on, overlap: faces around a rib ordered against who owns them, or a
/// new shell that meets itself. On the final attempt, an error names the fracture.
void refuse_overlaps(SkeletonMesh& m, const Fracture& f, Index first_face, Index first_polyhedron,
                     SnapBackoff& backoff);

}  // namespace dfn::mesher::detail
