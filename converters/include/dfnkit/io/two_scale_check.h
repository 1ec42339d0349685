#pragma once
/// \file two_scale_check.h
/// Verification of a two-scale mesh (docs/mesher.md, output groups): the fine tetrahedral mesh, its
/// coarse ids, and its lower-dimensional groups (fracture surfaces, fracture boundaries,
/// fracture intersections, the coarse skeleton and the domain boundary), optionally against the
/// coarse mesh it refines and the fracture list it was made from. `dfnconvert check MESH
/// --fractures F [--coarse C]` prints this report; every test of the mesher runs it.
///
/// Every topological or geometric decision is exact (kernel orient3d / orient2d on the stored
/// doubles). Rounded quantities appear only as reported measures: distances of fracture
/// vertices to their planes (compared with the user's tol_dist) and volume sums (compared
/// with a relative 1e-9).
///
/// Conventions:
/// - The coarse id of a fine cell is Mesh::cell_coarse_id when present and >= 0, else its
///   elementary entity tag - 1 when that is positive (how .msh carries it), else unknown.
/// - Coarse element k is the k-th 3D cell of the coarse mesh, in cell order (box meshes and
///   dfnkit's outputs put 3D cells first, so it is also the cell index there).
/// - Coarse cells must be convex. A non-planar quadrilateral face (exactly: its four corners
///   not coplanar) is taken, for containment and volume, as the two triangles on its
///   outward-bulging diagonal (so the cell is the convex hull of its corners near that face,
///   which accepts either diagonal in the fine mesh); fine boundary faces on it may lie on the
///   triangles of either diagonal. Volume mismatches of such cells are notes, not errors,
///   since their volume depends on the diagonal the mesher chose.
/// - A 2D cell that belongs to no fracture group and not to the skeleton is a domain
///   boundary face, whatever its group (coarse boundary names, `domain_boundary`, unnamed).
///
/// Cost: linear passes plus sorts of small buckets (faces are bucketed by their smallest node),
/// about 17 bytes per tetrahedron face of working memory. Limits: fewer than 2^32 nodes and
/// fewer than 2^30 tetrahedra (an InputError otherwise).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/mesh.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/mesh/group_names.h"
#include "dfnkit/mesh/tolerances.h"

namespace dfn::io {

/// Which names the groups carry: the model's table (dfnkit/mesh/group_names.h).
using dfn::GroupNames;
using dfn::to_string;

/// Default tolerance on the distance of fracture vertices to their plane when neither the
/// user nor a JSON configuration gives one (the original tool's TolDist default).
constexpr double kDefaultCheckTolDist = dfn::kDefaultTolDist;

/// Largest accepted relative difference between a coarse element's volume and the sum of
/// its fine elements' volumes (a rounding allowance: both are rounded sums).
constexpr double kVolumeRelativeTolerance = 1e-9;

/// Default of TwoScaleCheckOptions::min_gamma: a tetrahedron whose gamma (Gmsh's, thesis eq.
/// 2.3.6) is below it is near-degenerate. Flat and zero-volume tetrahedra that rounding
/// leaves positive have gamma about 1e-15; thin but usable ones down to about 1e-4.
constexpr double kDefaultCheckMinGamma = 1e-6;

/// What to check the fine mesh against. Pointers are not owned and may be null.
struct TwoScaleCheckOptions {
  /// The coarse mesh the fine mesh refines; null skips the checks that need it.
  const Mesh* coarse = nullptr;
  /// The fracture list; null skips plane distances and the group-versus-list comparison.
  const FractureList* fractures = nullptr;
  /// Largest accepted distance (length units) of a fracture group's vertex to the plane of
  /// its fracture (FracturePolygon::plane). >= 0.
  double tol_dist = kDefaultCheckTolDist;
  /// TolAngle (radians) the mesh was made with. A TolAngle snap moves a point along its rib,
  /// so a vertex farther than tol_dist from the plane is still accepted (and counted as a
  /// note) when within tol_dist + 2 tan(tol_angle) x the longest surface or tetrahedron edge
  /// at it (the mesher moves a point by at most tan(tol_angle) x the length of its rib, and
  /// the rib, or its first piece, is such an edge).
  double tol_angle = dfn::kDefaultTolAngle;
  /// The naming scheme of the groups.
  GroupNames names = GroupNames::Dfnkit;
  /// Tetrahedra with gamma (kernel::tetrahedron_gamma_gmsh) below this are errors. >= 0.
  double min_gamma = kDefaultCheckMinGamma;
  /// The limit every fracture was meshed with (`dfnconvert mesh --limit`); unset: each
  /// fracture's own (FractureSpec::limit). Decides which fractures get the area and hole-rim
  /// clauses (recovered and extended; not truncated).
  std::optional<FractureLimit> limit;
  /// Problem lines kept per kind of problem (each count stays exact).
  std::size_t max_messages_per_kind = 5;
};

/// One fracture surface group and its boundary group.
struct FractureSurfaceReport {
  int index = 0;                       ///< fracture index from the group's name
  std::string name;                    ///< the surface group's name
  int tag = 0;                         ///< its physical tag
  std::size_t triangles = 0;           ///< triangles in the group
  std::size_t non_triangles = 0;       ///< other 2D cells in the group (errors)
  std::size_t not_tet_faces = 0;       ///< triangles that are no face of the tetrahedra
  std::size_t duplicate_triangles = 0; ///< triangles listed more than once (same nodes)
  std::size_t nonmanifold_edges = 0;   ///< edges of three or more of its triangles
  std::size_t vertices = 0;            ///< distinct vertices
  bool plane_known = false;            ///< the fracture list has this fracture
  std::size_t vertices_on_plane = 0;   ///< vertices exactly on the plane (exact)
  std::size_t vertices_beyond_tol = 0; ///< vertices farther than the tolerances allow (errors)
  std::size_t vertices_angle_snapped = 0;  ///< beyond tol_dist, within the TolAngle allowance (notes)
  double max_plane_distance = 0;       ///< largest vertex distance to the plane (rounded)
  std::int64_t farthest_node = -1;     ///< node index of that vertex (-1: none)
  std::size_t surface_boundary_edges = 0;  ///< edges of exactly one of its triangles
  bool has_boundary_group = false;         ///< its fracture_<i>_boundary group exists
  std::size_t boundary_group_edges = 0;    ///< lines in the boundary group
  std::size_t boundary_non_lines = 0;      ///< other 1D-group cells (errors)
  std::size_t boundary_duplicates = 0;     ///< lines listed twice
  std::size_t boundary_missing = 0;        ///< surface boundary edges not in the group
  std::size_t boundary_extra = 0;          ///< group edges that are no surface boundary edge
  std::size_t boundary_not_tet_edges = 0;  ///< group edges that are no edge of the tetrahedra
  // Fidelity, for fractures of the list (docs/dfnconvert.md, "check clauses").
  std::string limit;                   ///< the limit it was checked with ("" when not listed)
  bool area_checked = false;           ///< recovered or extended: the area clauses ran
  double surface_area = 0;             ///< sum of its triangles' areas
  double allowed_area = 0;             ///< its polygon inside the domain
  double area_ratio = 1;               ///< surface_area / allowed_area (1 when that is 0)
  double area_deficit_bound = 0;       ///< the largest deficit snapping explains
  bool partial = false;                ///< surface_area below allowed_area by more (an error)
  std::size_t hole_rim_edges = 0;      ///< boundary edges inside the polygon, away from its edges (errors)
  /// True when none of the counts above is an error (a missing boundary group counts its
  /// surface's boundary edges as missing).
  bool ok() const;
};

/// One intersection group.
struct IntersectionReport {
  int i = 0, j = 0;                  ///< the two fracture indices from the name
  std::string name;
  int tag = 0;
  std::size_t edges = 0;             ///< lines in the group
  std::size_t non_lines = 0;         ///< other cells in the group (errors)
  std::size_t duplicates = 0;        ///< lines listed twice
  std::size_t not_on_i = 0;          ///< edges of no triangle of fracture i's surface
  std::size_t not_on_j = 0;          ///< edges of no triangle of fracture j's surface
  std::size_t not_tet_edges = 0;     ///< edges that are no edge of the tetrahedra
  std::size_t pieces = 0;            ///< connected components of the edges
  std::size_t end_nodes = 0;         ///< nodes of degree 1
  std::size_t branch_nodes = 0;      ///< nodes of degree 3 or more
  /// One simple open path: one piece, two end nodes, no branch (and at least one edge).
  bool is_simple_path() const { return pieces == 1 && end_nodes == 2 && branch_nodes == 0 && edges > 0; }
  /// True when every edge lies on both surfaces and the tetrahedra, and they form one path.
  bool ok() const;
};

/// What check_two_scale_mesh found. Counts are exact; volumes and distances are rounded.
struct TwoScaleCheckReport {
  // (a) cells
  std::size_t tetrahedra = 0;             ///< 3D cells that are tetrahedra
  std::size_t degenerate_tetrahedra = 0;  ///< positive, but gamma below min_gamma (errors)
  double min_gamma = 0;                   ///< the threshold used
  std::size_t non_tetrahedra = 0;         ///< other 3D cells (errors)
  std::size_t inverted_tetrahedra = 0;    ///< exact orientation <= 0
  std::size_t unknown_coarse_id = 0;      ///< tetrahedra without a coarse id
  // (b) conformity
  std::size_t interior_faces = 0;         ///< faces of exactly two tetrahedra
  std::size_t boundary_faces = 0;         ///< faces of exactly one
  std::size_t overshared_faces = 0;       ///< faces of three or more (errors)
  std::size_t open_boundary_edges = 0;    ///< boundary edges not on exactly two boundary faces
  std::size_t misoriented_boundary_edges = 0;  ///< two boundary faces running an edge the same way
  std::size_t folded_boundary_edges = 0;  ///< two boundary faces overlapping along an edge
  // (b, c) against the coarse mesh
  bool coarse_checked = false;            ///< a coarse mesh was given
  std::size_t coarse_elements = 0;        ///< 3D cells of the coarse mesh
  std::size_t coarse_nonplanar_faces = 0; ///< quadrilateral faces not exactly planar (notes)
  std::size_t coarse_nonconvex_elements = 0;   ///< coarse cells found not convex (errors)
  std::size_t coarse_id_out_of_range = 0;      ///< fine coarse ids >= coarse_elements
  std::size_t empty_coarse_elements = 0;       ///< coarse elements without fine tetrahedra
  std::size_t vertices_outside_coarse = 0;     ///< (tet, vertex) pairs outside the tet's coarse cell
  /// (tet, vertex) pairs outside the coarse cell by no more than the rounding of a node
  /// constructed on its boundary (64 ulps of the coordinates): notes, not errors. Points
  /// where a fracture crosses a slanted coarse rib or face are rounded once and cannot lie
  /// exactly on it.
  std::size_t vertices_within_rounding = 0;
  std::size_t boundary_faces_off_coarse_boundary = 0;  ///< fine boundary faces on no coarse boundary face
  /// Fine boundary faces on a coarse boundary face only up to that rounding (notes).
  std::size_t boundary_faces_within_rounding = 0;
  std::size_t volume_mismatches = 0;      ///< coarse elements whose fine volume differs (errors)
  std::size_t volume_mismatches_nonplanar = 0;  ///< same, for cells with non-planar faces (notes)
  double worst_volume_relative_difference = 0;  ///< largest |fine - coarse| / |coarse|
  std::int64_t worst_volume_element = -1;       ///< its coarse element
  double fine_volume = 0;                 ///< sum of the tetrahedra's volumes
  double coarse_volume = 0;               ///< sum of the coarse elements' volumes
  // (d, e) fractures
  std::vector<FractureSurfaceReport> fractures;
  std::size_t orphan_boundary_groups = 0; ///< fracture_<i>_boundary without fracture_<i> (errors)
  /// Edges shared by two fracture surfaces in no intersection group: notes, not errors
  /// (extended limits and snapping can make surfaces touch away from the polygons' contact).
  std::size_t unlisted_shared_edges = 0;
  // (f)
  std::vector<IntersectionReport> intersections;
  std::size_t intersections_with_missing_fracture = 0;  ///< intersection_<i>_<j> without fracture_<i> or _<j>
  std::size_t contacts = 0;               ///< listed pairs in contact within tol_dist, along a segment in the domain
  std::size_t missing_intersections = 0;  ///< of those, pairs without an intersection group (errors)
  // Quality: gamma (kernel::tetrahedron_gamma_gmsh) and Gmsh's SICN (tetrahedron_sicn_gmsh)
  // of all tetrahedra, and split into those with a vertex on a fracture surface and the rest.
  kernel::QualityHistogram gamma, gamma_at_fractures, gamma_elsewhere, sicn, sicn_at_fractures, sicn_elsewhere;
  // (g) skeleton and domain boundary
  bool has_skeleton_group = false;
  std::size_t skeleton_expected = 0;      ///< faces between tetrahedra of different coarse ids
  std::size_t skeleton_triangles = 0;     ///< triangles in the skeleton group
  std::size_t skeleton_missing = 0;
  std::size_t skeleton_extra = 0;         ///< group triangles that are no such face (incl. non-faces)
  std::size_t skeleton_duplicates = 0;
  std::vector<std::string> boundary_groups;  ///< names of the 2D groups taken as domain boundary
  std::size_t boundary_triangles = 0;     ///< 2D cells in them
  std::size_t boundary_missing = 0;       ///< tet boundary faces in no boundary group
  std::size_t boundary_extra = 0;         ///< boundary-group cells that are no tet boundary face
  std::size_t boundary_duplicates = 0;
  // (h) groups against the fracture list
  bool fractures_checked = false;         ///< a fracture list was given
  std::vector<int> fractures_without_group;  ///< indices in the list with no surface group (errors)
  std::vector<int> groups_not_in_list;       ///< surface groups whose index the list lacks (notes)
  std::size_t misnamed_groups = 0;        ///< groups with a recognised name but the wrong dimension
  double tol_dist = 0;                    ///< the tolerance used

  std::vector<std::string> problems;      ///< errors, the first few of each kind
  std::vector<std::string> notes;         ///< not errors, worth knowing

  /// True when no error was found (notes are not errors).
  bool ok() const;
};

/// Checks a two-scale mesh as this file's comment says. Precondition: fine.is_valid() (and
/// coarse->is_valid()). Throws InputError when the mesh is beyond the limits above or a
/// fracture of the list fails validation.
TwoScaleCheckReport check_two_scale_mesh(const Mesh& fine, const TwoScaleCheckOptions& options = {});

/// The report as human-readable lines, ending with "two-scale check: ok" or
/// "two-scale check: FAILED".
std::string format_report(const TwoScaleCheckReport& report);

/// The quality section of format_report: near-degenerate tetrahedra, then gamma and SICN
/// (count, min, mean, tetrahedra below 0.1, histogram), all and split by where.
std::string format_quality(const TwoScaleCheckReport& report);

}  // namespace dfn::io
