#pragma once
/// \file two_scale_mesh.h
/// Thesis Algorithm 3.7.1 end to end: a coarse mesh and a fracture list in, a conforming
/// two-scale tetrahedral mesh with the groups of docs/mesher.md, output groups out.
///
/// Steps and where they live: skeleton and polyhedra (skeleton_mesh.h), each fracture
/// inserted (fracture_insertion.h), fracture-fracture intersections (here), the volume
/// mesh per polyhedron (here: untouched coarse cells by tetrahedral_split.h, all others by
/// TetGen keeping their shells), and the output groups (here).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "dfnkit/mesh/fracture_spec.h"
#include "dfnkit/mesh/mesh.h"
#include "dfnkit/mesher/parameters.h"

namespace dfn::mesher {

/// The mesher's parameters (parameters.h), under the name build_two_scale_mesh had for them.
using TwoScaleOptions = Parameters;

/// One fracture's figures, for --stats.
struct FractureStats {
  int index = 0;
  std::string limit;  ///< the limit applied
  double seconds = 0;
  std::size_t straddling_ribs = 0, in_bounds_ribs = 0, cut_polyhedra = 0, split_ribs = 0,
              snapped_points = 0, angle_snaps = 0, refined_faces = 0, sub_polygons = 0, collapsed_sub_polygons = 0,
              incorporated_faces = 0, new_triangles = 0, surface_triangles = 0, boundary_edges = 0,
              retried_polyhedra = 0, retried_for_angle = 0;
  bool no_rib_crossing = false;  ///< crossed no rib: meshed in the polyhedra it lies in (small_fracture.h)
};

/// A pair of fractures and how their contact was decided (exactly, then within TolDist).
struct IntersectionStats {
  int i = 0, j = 0;  ///< fracture indices, i < j
  std::string contact;  ///< "intersecting", "within tolerance"
  double distance = 0;  ///< closest approach of the polygons (0 when intersecting)
  std::size_t edges = 0;  ///< edges of the shortest path written
  std::string problem;   ///< empty, or why no path was found
};

struct TwoScaleStats {
  double seconds_skeleton = 0, seconds_fractures = 0, seconds_intersections = 0, seconds_volumes = 0,
         seconds_output = 0;
  std::size_t coarse_elements = 0, coarse_nodes = 0;
  /// Final polyhedra: untouched coarse cells (split by table), star-shaped from a vertex
  /// (cones), from their centroid (cones to one new node), and the rest (TetGen).
  std::size_t polyhedra = 0, untouched_elements = 0, star_polyhedra = 0, centre_star_polyhedra = 0,
              tetgen_polyhedra = 0, steiner_points = 0,
              non_convex_polyhedra = 0;
  std::size_t nodes = 0, tetrahedra = 0, fracture_triangles = 0, boundary_edges = 0,
              intersection_edges = 0, skeleton_triangles = 0, domain_boundary_triangles = 0;
  double gamma_min = 0, gamma_mean = 0;
  std::array<std::size_t, 20> gamma_histogram{};  ///< bins of 0.05
  std::vector<FractureStats> fractures;
  std::vector<IntersectionStats> intersections;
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

/// The stats as JSON text (what `--stats FILE.json` writes).
std::string stats_to_json(const TwoScaleStats& stats);

}  // namespace dfn::mesher
