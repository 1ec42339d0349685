#pragma once
/// \file two_scale_check_detail.h
/// Private to check_two_scale_mesh (two_scale_check*.cpp): the fine mesh indexed once (its
/// tetrahedra, their faces, the coarse cells, the groups by kind) and one function per clause
/// of the two-scale contract. check_two_scale_mesh runs the clauses in the order declared here;
/// the problem lines keep that order.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/point_in_cell.h"
#include "dfnkit/mesh/cell_type.h"
#include "dfnkit/mesh/group_names.h"
#include "dfnkit/mesh/mesh.h"
#include "dfnkit/mesh/polygon_area_in_mesh.h"

namespace dfn::io::detail {

using dfn::kernel::Point3;
using i64 = std::int64_t;
using u32 = std::uint32_t;
using Edge = std::pair<i64, i64>;  // sorted node indices

inline constexpr u32 kNoNeighbour = 0xFFFFFFFFu;     // a boundary face
inline constexpr u32 kManyNeighbours = 0xFFFFFFFEu;  // a face of three or more tetrahedra

/// The edges of a tetrahedron (local corners).
inline constexpr int kTetEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

/// Shortest round-trip form of a double; a point as "(x, y, z)".
std::string num(double v);
std::string pt(const Point3& p);

inline std::array<i64, 3> sorted3(i64 a, i64 b, i64 c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}
inline Edge edge(i64 a, i64 b) { return a < b ? Edge{a, b} : Edge{b, a}; }

/// The report being written: its fields, and its problem lines, at most
/// options.max_messages_per_kind per kind (the counts live in the fields).
class Report {
 public:
  Report(TwoScaleCheckReport& report, std::size_t limit) : r(report), limit_(limit) {}
  void problem(const std::string& kind, const std::string& message) {
    if (seen_[kind]++ < limit_) r.problems.push_back(message);
  }
  TwoScaleCheckReport& r;

 private:
  std::size_t limit_;
  std::unordered_map<std::string, std::size_t> seen_;
};

/// Every face of the tetrahedra, bucketed by its smallest node and sorted within buckets by
/// the other two: a lookup is a binary search in one small bucket, and building it is linear
/// plus tiny sorts (no hash map of tens of millions of keys).
struct FaceIndex {
  struct Rec {
    u32 b, c, face;  // face = 4 * tet + local face
  };
  std::vector<std::uint64_t> offsets;  // bucket of node a: [offsets[a], offsets[a+1])
  std::vector<Rec> recs;
  std::vector<u32> neighbour;  // per tet face: the other tet face, kNoNeighbour or kManyNeighbours

  /// Records of the face with sorted nodes a < b < c, as [first, last).
  std::pair<std::size_t, std::size_t> find(i64 a, i64 b, i64 c) const;
  /// A tet face id of the face (the lowest), or kNoNeighbour when it is no face.
  u32 face_of(i64 a, i64 b, i64 c) const;
};

/// One face of a coarse cell, prepared for exact containment and on-face tests.
struct CoarseFace {
  std::array<i64, 4> corners{-1, -1, -1, -1};  // outward cyclic order
  int count = 0;                               // 3 or 4
  bool planar = true;
  bool boundary = false;
  // Planes whose inner closed half-spaces bound the cell here: one (triangles, planar quads)
  // or two (a non-planar quad's triangles on its outward-bulging diagonal).
  std::array<std::array<i64, 3>, 2> planes{};
  int plane_count = 1;
};

/// The coarse mesh's 3D cells as convex cells: faces, bounding planes, volumes.
struct CoarseCells {
  std::vector<i64> cells;                 // 3D cell index of coarse element k
  std::vector<std::size_t> face_offsets;  // faces of element k: [face_offsets[k], face_offsets[k+1])
  std::vector<CoarseFace> faces;
  std::vector<std::size_t> facet_offsets;  // bounding planes of element k, likewise
  std::vector<dfn::kernel::CellFacet> facets;
  std::vector<double> volume;
  std::vector<char> nonplanar;  // element has a non-planar face

  std::span<const dfn::kernel::CellFacet> facets_of(std::size_t k) const {
    return {facets.data() + facet_offsets[k], facets.data() + facet_offsets[k + 1]};
  }
};

/// The physical groups by kind, with their cells.
struct Groups {
  std::vector<GroupKind> kinds;              // per group; Other when misnamed
  std::vector<std::vector<i64>> cells;       // per group of a recognised kind: its cells
  std::vector<i64> boundary_cells;           // 2D cells in no fracture or skeleton group
};

/// The fine mesh indexed once, shared by the clauses.
struct CheckData {
  CheckData(const Mesh& mesh, const TwoScaleCheckOptions& opts) : fine(mesh), options(opts) {}
  const Mesh& fine;
  const TwoScaleCheckOptions& options;
  const FaceTable& tet_faces = outward_faces(CellType::Tetrahedron);
  std::vector<i64> tets;       // cell index of each tetrahedron
  std::vector<i64> coarse_id;  // per tetrahedron, -1 when unknown
  FaceIndex faces;
  std::optional<CoarseCells> coarse;  // when options.coarse
  Groups groups;
  /// The domain, for areas, lengths and containment: the coarse mesh's cells when given,
  /// else the fine tetrahedra (built by check_fracture_fidelity).
  std::optional<DomainIndex> domain;

  const Point3& P(i64 i) const { return fine.nodes[std::size_t(i)]; }
  const i64* tet(std::size_t t) const { return fine.cell(std::size_t(tets[t])); }
  /// Nodes of tet face f (4 * tet + local face), outward.
  std::array<i64, 3> face_nodes(std::size_t f) const {
    const i64* n = tet(f / 4);
    const int* l = tet_faces.nodes[f % 4];
    return {n[l[0]], n[l[1]], n[l[2]]};
  }
  // Names for messages.
  std::string node_name(i64 i) const;
  std::string cell_name(i64 c) const;
  std::string face_name(i64 a, i64 b, i64 c) const;
  std::string face_name(const std::array<i64, 3>& f) const { return face_name(f[0], f[1], f[2]); }
  std::string edge_name(const Edge& e) const;
};

/// The fracture groups' edges, from the surface clause to those after it.
struct FractureEdges {
  std::map<int, std::size_t> surface_of;               // fracture index -> its report
  std::vector<std::vector<Edge>> surface_edges;        // per report: all edges, sorted unique
  std::vector<std::vector<Edge>> surface_boundary;     // per report: edges of one triangle
  std::vector<std::vector<Edge>> listed_boundary;      // per report: its boundary group's lines
  std::map<std::pair<int, int>, std::vector<Edge>> intersection_edges;  // sorted per pair
};

// two_scale_check_volume.cpp: the tetrahedra and their faces.
/// Throws InputError beyond the size limits. Fills tets and coarse_id; counts other 3D cells.
void collect_tetrahedra(CheckData& d, Report& out);
/// (a) every tetrahedron positive, with a coarse id; sums the fine volume.
void check_tetrahedra(const CheckData& d, Report& out);
/// Fills d.faces.
void build_face_index(CheckData& d);
/// (b) conformity: every face of one or two tetrahedra.
void check_face_sharing(const CheckData& d, Report& out);
/// (b) the boundary faces form a closed, consistently oriented surface without folds.
void check_boundary_surface(const CheckData& d, Report& out);

// two_scale_check_coarse.cpp: against the coarse mesh.
/// Fills d.coarse from options.coarse (faces, bounding planes, volumes, boundary faces).
void build_coarse_mesh(CheckData& d);
/// Coarse cells convex (else containment cannot be checked); notes non-planar faces.
void check_coarse_cells(const CheckData& d, Report& out);
/// (c) every fine vertex inside the coarse element of each of its tetrahedra.
void check_containment(const CheckData& d, Report& out);
/// (c) every coarse element has fine tetrahedra that sum to its volume.
void check_volumes(const CheckData& d, Report& out);
/// (b) every fine boundary face on a boundary face of its coarse element.
void check_boundary_on_coarse_boundary(const CheckData& d, Report& out);

// two_scale_check_groups.cpp: the lower-dimensional groups.
/// Fills d.groups; counts names of the wrong dimension.
void classify_groups(CheckData& d, Report& out);
/// (d) fracture surfaces: triangles that are tet faces, near their fracture's plane.
FractureEdges check_fracture_surfaces(const CheckData& d, Report& out);
/// (e) each fracture's boundary group is its surface's boundary.
void check_fracture_boundaries(const CheckData& d, FractureEdges& fe, Report& out);
/// (f) each intersection group is one simple path on both surfaces.
void check_intersections(const CheckData& d, FractureEdges& fe, Report& out);
/// Edges shared by two surfaces in no intersection group (notes).
void note_unlisted_shared_edges(const CheckData& d, const FractureEdges& fe, Report& out);
/// (e, f) every boundary and intersection edge is an edge of the tetrahedra.
void check_group_edges_are_tet_edges(const CheckData& d, const FractureEdges& fe, Report& out);
/// (g) the coarse skeleton group and the domain boundary groups.
void check_skeleton_and_domain_boundary(const CheckData& d, Report& out);
/// (h) the surface groups against the fracture list.
void check_against_fracture_list(const CheckData& d, const FractureEdges& fe, Report& out);

// two_scale_check_fidelity.cpp: the surfaces against the polygons.
/// (i) recovered and extended fractures: area against the polygon inside the domain, and
/// boundary edges inside the polygon away from its edges and the domain boundary (holes).
void check_fracture_fidelity(CheckData& d, const FractureEdges& fe, Report& out);
/// (j) every listed pair of recovered or extended fractures in contact within tol_dist
/// along a segment in the domain has an intersection group.
void check_contacts(const CheckData& d, const FractureEdges& fe, Report& out);

// two_scale_check_quality.cpp
/// (k) near-degenerate tetrahedra (gamma below min_gamma), and the quality histograms.
void check_quality(const CheckData& d, Report& out);

/// The farthest the mesher's snapping may move a point off its place, as the check allows
/// it: tol_dist + 2 tan(tol_angle) x `edge` (a rib length, or the longest edge near it).
double snap_allowance(const TwoScaleCheckOptions& options, double edge);

}  // namespace dfn::io::detail
