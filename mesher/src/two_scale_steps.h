#pragma once
// The steps of thesis Algorithm 3.7.1 that build_two_scale_mesh (two_scale_mesh.cpp) runs,
// in order, over one TwoScaleState; each returns its report (two_scale_mesh.h). Private to
// the mesher: the state's surfaces, paths and tetrahedra are intermediate forms.
//
//   build_skeleton       3.1   two_scale_mesh.cpp   the skeleton mesh and its polyhedra
//   insert_fractures     3.2-3.4 two_scale_mesh.cpp each fracture, then the final surfaces
//   find_intersections   3.5   intersections.cpp    contacts, Dijkstra on shared edges
//   mesh_volumes         3.7   volume_mesh.cpp      tables, cone stars, TetGen
//   improve_quality            quality_pass.cpp     flips, smoothing, sliding, splits
//   build_output_groups        output_groups.cpp    cells and physical groups
//   measure_quality            stats.cpp            Gmsh's gamma of the tetrahedra

#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dfnkit/mesh/fracture_spec.h"
#include "dfnkit/mesh/mesh.h"
#include "dfnkit/mesher/fracture_insertion.h"
#include "dfnkit/mesher/parameters.h"
#include "dfnkit/mesher/skeleton_mesh.h"
#include "dfnkit/mesher/two_scale_mesh.h"

namespace dfn::mesher {

using Tri = std::array<Index, 3>;

/// An undirected edge as one number: the smaller node in the high half.
using EdgeKey = std::uint64_t;
inline EdgeKey edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}
/// The edge's two nodes, smaller first.
inline std::array<Index, 2> edge_nodes(EdgeKey k) { return {Index(k >> 32), Index(k & 0xffffffffu)}; }

/// A fracture's final surface: its youngest faces as triangles (quadrilaterals split by the
/// id rule, face_triangles), and how many of them use each edge (1: a boundary edge).
struct FractureSurface {
  std::vector<Tri> triangles;
  std::unordered_map<EdgeKey, int> edge_uses;
};

/// An intersection to write: fractures i and j (positions in the list) and the path of
/// edges both surfaces share that approximates it.
struct IntersectionPath {
  std::size_t i, j;
  std::vector<std::array<Index, 2>> edges;
};

/// What the steps hand on to each other.
struct TwoScaleState {
  SkeletonMesh skeleton;                   ///< build_skeleton; refined by insert_fractures
  std::vector<Fracture> fractures;         ///< insert_fractures, in list order
  std::vector<FractureSurface> surfaces;   ///< insert_fractures, one per fracture
  std::vector<IntersectionPath> paths;     ///< find_intersections
  Mesh mesh;                               ///< mesh_volumes: nodes; build_output_groups: cells, groups
  std::vector<std::array<std::int64_t, 4>> tets;  ///< mesh_volumes: the tetrahedra ...
  std::vector<std::int64_t> tet_coarse;           ///< ... and the coarse element of each
  std::vector<std::string> warnings;       ///< every step's, in step order
};

/// Calls parameters.progress with `line`, when there is one.
inline void report_progress(const Parameters& parameters, const std::string& line) {
  if (parameters.progress) parameters.progress(line);
}

/// Thesis 3.1: the skeleton mesh of `coarse` with one polyhedron per coarse element.
SkeletonReport build_skeleton(const Mesh& coarse, TwoScaleState& state);

/// Thesis 3.2-3.4, the loop of Algorithm 3.7.1: each fracture of `list` inserted in list
/// order (insert_fracture), then every fracture's final surface as triangles.
InsertionReport insert_fractures(const FractureList& list, TwoScaleState& state, const Parameters& parameters);

/// After insert_fractures: each fracture's surface area, the area its limit allows (its
/// polygon inside `coarse`'s domain, for recovered and extended), the deficit snapping
/// explains, and the largest distance of its vertices to its plane, into report.fractures.
void measure_fracture_areas(const Mesh& coarse, const TwoScaleState& state, const Parameters& parameters,
                            InsertionReport& report);
/// The farthest a snap moves a point: max(tol_dist, tan(tol_angle) x rib_length).
double largest_snap_distance(const Parameters& parameters, double rib_length);

/// Thesis 3.5: every pair of fractures in contact within tol_dist (find_polygon_contact),
/// and for each a shortest path (Boost.Graph Dijkstra) over the edges both surfaces share,
/// between the nodes nearest to the contact segment's ends.
IntersectionReport find_intersections(TwoScaleState& state, const Parameters& parameters);

/// Thesis 3.7: the tetrahedra of every alive polyhedron, its shell kept: untouched coarse
/// cells by table (tetrahedral_split.h), the others by the best cone tiling or TetGen.
VolumeReport mesh_volumes(TwoScaleState& state, const Parameters& parameters);

/// The quality pass (docs/mesher.md): local flips, smoothing, sliding and sliver splits of
/// the tetrahedra below parameters.optimize_gamma and their neighbourhoods, each accepted only
/// when every tetrahedron it makes is positive (exact orient3d) and the worst gamma of those
/// it replaces strictly improves. Constrained triangles (fracture surfaces, coarse skeleton,
/// domain boundary) stay faces of the mesh, coarse nodes stay where they are, and every
/// tetrahedron stays in its coarse element. Does nothing unless parameters.optimize.
QualityPassReport improve_quality(TwoScaleState& state, const Parameters& parameters);

/// The cells and physical groups of docs/mesher.md (output groups) into state.mesh: the
/// volumes, fracture surfaces, domain boundary, coarse skeleton, fracture boundaries and
/// intersections, each group with a unique tag.
OutputReport build_output_groups(const Mesh& coarse, TwoScaleState& state, const Parameters& parameters);

/// Gmsh's gamma of every tetrahedron (as the thesis' tables): min, mean and histogram.
QualityReport measure_quality(const TwoScaleState& state);

}  // namespace dfn::mesher
