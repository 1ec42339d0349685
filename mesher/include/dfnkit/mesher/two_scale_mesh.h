#pragma once
/// \file two_scale_mesh.h
/// Thesis Algorithm 3.7.1 end to end: a coarse mesh and a fracture list in, a conforming
/// two-scale tetrahedral mesh with the groups of docs/mesher.md, output groups out.
///
/// build_two_scale_mesh runs the steps in the thesis' order (mesher/src/two_scale_steps.h),
/// each returning its report:
///   build_skeleton       the skeleton mesh and its polyhedra (3.1; skeleton_mesh.h)
///   insert_fractures     each fracture inserted, in list order (3.2-3.4; fracture_insertion.h)
///   find_intersections   fracture-fracture intersections, Dijkstra on shared edges (3.5)
///   mesh_volumes         the volume mesh per polyhedron: untouched coarse cells by table
///                        (tetrahedral_split.h), the others by cones or TetGen, shells kept (3.7)
///   improve_quality      local flips, smoothing, sliding and splits where gamma is low
///   build_output_groups  the cells and physical groups written (docs/mesher.md)
///   measure_quality      Gmsh's gamma of the tetrahedra
/// TwoScaleStats is those reports together, with the timings and the warnings.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "dfnkit/kernel/quality.h"
#include "dfnkit/mesh/fracture_spec.h"
#include "dfnkit/mesh/mesh.h"
#include "dfnkit/mesher/fracture_insertion.h"
#include "dfnkit/mesher/parameters.h"

namespace dfn::mesher {

/// The mesher's parameters (parameters.h), under the name build_two_scale_mesh had for them.
using TwoScaleOptions = Parameters;

/// One fracture's figures, for --stats.
struct FractureStats : InsertionCounts {
  int index = 0;
  std::string limit;  ///< the limit applied
  double seconds = 0;
  std::size_t surface_triangles = 0, boundary_edges = 0;  ///< of the final surface
  std::vector<std::string> warnings;  ///< the insertion's warnings about this fracture
  // Fidelity (measure_fracture_areas, fracture_areas.cpp; docs/mesher.md, "partial fractures").
  double surface_area = 0;   ///< sum of the final surface's triangle areas
  /// The polygon's area inside the domain (DomainIndex::polygon_area): what the recovered
  /// limit should give and the extended one at least; not compared for truncated.
  double allowed_area = 0;
  double area_ratio = 1;     ///< surface_area / allowed_area (1 when allowed_area is 0)
  /// Largest deficit snapping explains: perimeter x s + pi s^2 (s: largest snap distance).
  double area_deficit_bound = 0;
  double max_plane_distance = 0;  ///< largest distance of a surface vertex to the plane
};

/// A pair of fractures and how their contact was decided (exactly, then within TolDist).
struct IntersectionStats {
  int i = 0, j = 0;  ///< fracture indices, i < j
  std::string contact;  ///< "intersecting", "within tolerance"
  double distance = 0;  ///< closest approach of the polygons (0 when intersecting)
  std::size_t edges = 0;  ///< edges of the shortest path written
  std::string problem;   ///< empty, or why no path was found
};

/// build_skeleton: the coarse mesh the skeleton was built from.
struct SkeletonReport {
  std::size_t coarse_elements = 0, coarse_nodes = 0;
};

/// insert_fractures: what each fracture's insertion did, in list order.
struct InsertionReport {
  std::vector<FractureStats> fractures;
};

/// find_intersections: every pair of fractures in contact, in pair order.
struct IntersectionReport {
  std::vector<IntersectionStats> intersections;
};

/// mesh_volumes: the final polyhedra and how each was meshed: untouched coarse cells (split
/// by table), star-shaped from a vertex (cones), from their centroid (cones to one new
/// node), and the rest (TetGen, with its Steiner points).
struct VolumeReport {
  std::size_t polyhedra = 0, untouched_elements = 0, star_polyhedra = 0, centre_star_polyhedra = 0,
              tetgen_polyhedra = 0, steiner_points = 0, non_convex_polyhedra = 0;
};

/// How often an operation of the quality pass was done, and how often it was tried and
/// refused (a tetrahedron would not be positive, or the worst gamma would not improve).
struct OperationCount {
  std::size_t accepted = 0, rejected = 0;
};

/// improve_quality: the quality pass after the volume mesh (docs/mesher.md), with Gmsh's
/// gamma (kernel::tetrahedron_gamma_gmsh) of every tetrahedron before and after it.
struct QualityPassReport {
  bool optimized = false;  ///< the pass ran (Parameters::optimize)
  double gamma_min_before = 0, gamma_mean_before = 0, gamma_min_after = 0, gamma_mean_after = 0;
  /// Tetrahedra below Parameters::optimize_gamma, and below 0.1.
  std::size_t below_target_before = 0, below_target_after = 0, below_0_1_before = 0, below_0_1_after = 0;
  std::size_t region_tetrahedra = 0;  ///< the working region: tetrahedra near those below target
  std::size_t passes_run = 0;         ///< sweeps that found work
  OperationCount flips_2_3, flips_3_2, flips_4_4;
  OperationCount smoothing, fracture_sliding, face_sliding, edge_splits;
  double seconds_quality = 0;  ///< wall seconds of the step
};

/// build_output_groups: the cells written, by group kind.
struct OutputReport {
  std::size_t nodes = 0, tetrahedra = 0, fracture_triangles = 0, boundary_edges = 0, intersection_edges = 0,
              skeleton_triangles = 0, domain_boundary_triangles = 0;
};

/// measure_quality: Gmsh's gamma (thesis eq. 2.3.6) and SICN of the tetrahedra.
struct QualityReport {
  double gamma_min = 0, gamma_mean = 0;  ///< of all tetrahedra
  std::array<std::size_t, 20> gamma_histogram{};  ///< bins of 0.05
  /// The same split by where: tetrahedra with a vertex on a fracture surface, and the rest;
  /// and Gmsh's SICN (kernel::tetrahedron_sicn_gmsh), all and split likewise.
  kernel::QualityHistogram gamma_at_fractures, gamma_elsewhere, sicn, sicn_at_fractures, sicn_elsewhere;
};

/// The steps' reports (as bases, so that their fields read stats.untouched_elements), the
/// wall seconds of each step, and the warnings of all steps in step order.
struct TwoScaleStats : SkeletonReport,
                       InsertionReport,
                       IntersectionReport,
                       VolumeReport,
                       QualityPassReport,
                       OutputReport,
                       QualityReport {
  /// seconds_output covers build_output_groups and measure_quality.
  double seconds_skeleton = 0, seconds_fractures = 0, seconds_intersections = 0, seconds_volumes = 0,
         seconds_output = 0;
  /// The process's peak resident memory (getrusage's ru_maxrss, in bytes) at the end of each
  /// step: skeleton, fractures, intersections, volumes, quality pass, output. The peak only
  /// grows, so the step that raised it is the first with the final value; it includes what
  /// the process held before (the inputs read).
  std::array<std::size_t, 6> peak_memory_bytes{};
  std::vector<std::string> warnings;
};

struct TwoScaleResult {
  Mesh mesh;
  TwoScaleStats stats;
};

/// Builds the two-scale mesh of `coarse` (its 3D cells are the coarse elements, numbered in
/// order; it must satisfy prepare_coarse_mesh's checks) with `fractures` inserted one at a
/// time in list order. Throws kernel::InputError naming the fracture when one cannot be
/// inserted.
TwoScaleResult build_two_scale_mesh(const Mesh& coarse, const FractureList& fractures,
                                    const Parameters& parameters = {});

/// A fracture that ended with no surface (FractureStats::surface_triangles == 0), or, from
/// incomplete_fractures, with only part of it (`partial`).
struct EmptyFracture {
  std::size_t position = 0;  ///< in the fracture list
  int index = 0;             ///< the user's index
  bool partial = false;      ///< it has a surface, but a partial one
  /// One line: "fracture 3 (case3.csv:5, limit truncated) has no surface: WHY", WHY being the
  /// mesher's warnings about it, else what its counts show ("crosses no coarse cell",
  /// "truncated: no coarse cell is covered", ...).
  std::string message;
};

/// The fractures of `fractures` whose final surface in `stats` (build_two_scale_mesh's on
/// that list) has no triangle, in list order. A mesh with any of them lost a fracture the
/// user gave: `dfnconvert mesh` fails on them unless told --allow-empty-fractures (then they
/// are warnings). Partial surfaces are not looked for.
std::vector<EmptyFracture> empty_fractures(const FractureList& fractures, const TwoScaleStats& stats);

/// The empty fractures (as empty_fractures) and the partial ones, in list order. A fracture
/// is partial when sub-polygons were left out (skipped_sub_polygons > 0), or, for the
/// recovered and extended limits, when its surface_area is below allowed_area by more than
/// area_deficit_bound. Its message: "fracture 3 (case3.csv:5, limit recovered) is partial:
/// area 0.71 of 0.98 allowed (ratio 0.72, bound 0.01); 2 sub-polygons left out".
std::vector<EmptyFracture> incomplete_fractures(const FractureList& fractures, const TwoScaleStats& stats);

/// The stats as JSON text: stats_json (stats_json.h) as `--stats FILE.json` holds it,
/// without dfnconvert's read and write times.
std::string stats_to_json(const TwoScaleStats& stats);

}  // namespace dfn::mesher
