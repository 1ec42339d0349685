#pragma once
/// \file fracture_insertion.h
/// One fracture inserted into the skeleton mesh as a refinement (thesis 3.2 and 3.3): node
/// classification, cut ribs, the polyhedra the fracture goes through (with its limit), the
/// intersection points snapped by TolDist, the faces refined along the cut, one sub-polygon
/// per intersected polyhedron, incorporated or triangulated, and the polyhedra split.
///
/// Topology is decided by exact predicates only: the side of every node (binary: a node on
/// the plane counts as below, as in thesis 3.2.2), whether a rib crosses the polygon, the
/// dihedral order around ribs. TolDist only decides whether an intersection point becomes
/// a new node or coincides with the nearer end of its rib.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "dfnkit/mesh/fracture_spec.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/mesher/parameters.h"
#include "dfnkit/mesher/skeleton_mesh.h"

namespace dfn::mesher {

/// The mesher's parameters (parameters.h): insertion reads tol_dist, tol_angle and
/// min_dihedral, and its retry min_apex_gamma.
using InsertionOptions = Parameters;

/// What one fracture's insertion counted: the report of insert_fracture, which the stats
/// embed as they are (FractureStats derives from it).
struct InsertionCounts {
  /// Youngest ribs with ends on both sides of the plane that the insertion tested: those near
  /// the plane within the polygon's box (the spatial index's reach), not every one.
  std::size_t straddling_ribs = 0;
  std::size_t in_bounds_ribs = 0;    ///< of those, ribs that cross the polygon itself
  /// No straddling rib crosses the polygon (thesis chapter 5's first limitation): the
  /// polyhedra it goes through were found by small_fracture_polyhedra (small_fracture.h).
  bool no_rib_crossing = false;
  std::size_t cut_polyhedra = 0;     ///< polyhedra the surface goes through
  std::size_t split_ribs = 0;        ///< ribs that got a new node
  std::size_t snapped_points = 0;    ///< intersection points that snapped to a rib end
  std::size_t angle_snaps = 0;       ///< of those, snapped by TolAngle
  std::size_t refined_faces = 0;
  std::size_t sub_polygons = 0;      ///< non-degenerate sub-polygons
  std::size_t collapsed_sub_polygons = 0;  ///< sub-polygons snapped to fewer than 3 nodes
  std::size_t skipped_sub_polygons = 0;    ///< left out: they would overlap an existing face
  std::size_t incorporated_faces = 0;      ///< existing faces taken into the surface
  std::size_t new_triangles = 0;
  /// Polyhedra broken down into tetrahedra to mesh their cut again (thesis 3.3.2), and
  /// how many of those retries were for a small dihedral angle (the others could not be
  /// meshed).
  std::size_t retried_polyhedra = 0;
  std::size_t retried_for_angle = 0;
  /// Snapping backed off (docs/mesher.md): attempts refused by the exact checks and rolled
  /// back, the snap targets (nodes) declined after them, and whether the fracture was in
  /// the end inserted without snapping.
  std::size_t snap_attempts = 0;
  std::size_t declined_snaps = 0;
  bool snapping_abandoned = false;
};

/// A fracture and what its insertion did.
struct Fracture : InsertionCounts {
  int index = 0;  ///< the user's fracture index
  FractureLimit limit = FractureLimit::Truncated;
  int material_id = 100;
  kernel::FracturePolygon polygon;
  /// Faces making up the fracture surface (youngest when added; expand with
  /// SkeletonMesh::youngest_faces when they have been refined since).
  std::vector<Index> surface;

  std::vector<std::string> warnings;

  explicit Fracture(kernel::FracturePolygon p) : polygon(std::move(p)) {}
};

namespace detail {
struct WorkspaceState;
}

/// What insert_fracture keeps from one fracture to the next on one mesh: a spatial index over
/// the skeleton (a uniform grid of its ribs, faces and polyhedra, updated as insertion adds
/// them) and scratch arrays that are cleared in proportion to what each insertion touched.
/// With it, a fracture's insertion costs what the fracture reaches, not the skeleton's size
/// (docs/mesher.md, "The spatial index"). Built over `mesh` as it is; use it only with that
/// mesh and only through insert_fracture from then on.
class InsertionWorkspace {
 public:
  explicit InsertionWorkspace(const SkeletonMesh& mesh);
  ~InsertionWorkspace();
  InsertionWorkspace(InsertionWorkspace&&) noexcept;
  InsertionWorkspace& operator=(InsertionWorkspace&&) noexcept;
  detail::WorkspaceState& state() { return *state_; }

 private:
  std::unique_ptr<detail::WorkspaceState> state_;
};

/// Inserts `fracture` into `mesh` (thesis Algorithm 3.7.1, the body of its loop) with its
/// limit: truncated, extended, or recovered (extended, then cut back along planes through
/// the polygon's edges orthogonal to it, thesis 3.4). A fracture that crosses no rib of the
/// mesh (small, inside one polyhedron or a few neighbours; thesis chapter 5) goes through
/// the polyhedra its edges enter or that contain it (small_fracture.h): extended, their
/// whole cross-sections; recovered, those cut back to the polygon; truncated, it is left
/// out with a warning, as is one outside the mesh. A polyhedron whose cut cannot be meshed
/// (snapping laid a piece onto an existing face, or bent it past any projection), or whose
/// cut is sharper than options.min_dihedral, is broken down to tetrahedra and the fracture
/// inserted again there (thesis 3.3.2); when it cannot be broken down, a failed cut is left
/// out with a warning (a hole) and a sharp one is kept.
/// This overload builds a workspace for the one insertion (a pass over the skeleton).
void insert_fracture(SkeletonMesh& mesh, Fracture& fracture, const InsertionOptions& options);
/// Inserts `fracture` with a workspace built over `mesh` (the same mesh, changed since only
/// by insert_fracture with this workspace).
void insert_fracture(SkeletonMesh& mesh, Fracture& fracture, const InsertionOptions& options,
                     InsertionWorkspace& workspace);

/// The children a face is refined into: the generic form of the split patterns of thesis
/// Figure 3.2.7. `loop` lists the face's corners in its order with the new nodes of its
/// split ribs inserted (`on_edge` marks those); positions `chord_a` < `chord_b` of `loop`
/// (or -1) are joined by an interior edge, the fracture's cut through the face. The chord
/// splits the face in two convex parts; a part with a node inside an edge is fanned from
/// it (patterns 4 and 8), a triangle or quadrilateral is kept, a larger part loses its best
/// ears (largest smallest angle) until a quadrilateral remains. Children keep the face's
/// orientation.
std::vector<FaceChild> split_face(const SkeletonMesh& mesh, const std::vector<Index>& loop,
                                  const std::vector<std::uint8_t>& on_edge, int chord_a, int chord_b);

}  // namespace dfn::mesher
