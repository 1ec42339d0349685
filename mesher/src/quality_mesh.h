#pragma once
// The quality pass's working mesh (quality_pass.cpp): the tetrahedra near the ones to
// improve, with their vertex stars, the constrained triangles at their vertices and what
// each vertex may do. Private to the mesher.
//
// The region. A tetrahedron below the target gamma marks its vertices (ring 0); every
// tetrahedron touching a marked vertex marks its vertices with the next ring, up to
// kCompleteRings - 1. The region is every tetrahedron touching a vertex of those rings, so
// such a vertex is *complete*: its star in the region is its whole star. Every vertex of a
// region tetrahedron has an incidence list, which stays complete for complete vertices as
// tetrahedra are killed and added (a new tetrahedron is listed at all its vertices). An
// operation needs complete vertices where it looks up a star (each says which).
//
// Tetrahedra are never changed in place: an operation kills some and adds others, so a star
// is its incidence list filtered by `dead`. At the end the region is written back to the
// state (write_back).
#include <array>
#include <cstdint>
#include <vector>

#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/point.h"
#include "two_scale_steps.h"

namespace dfn::mesher::quality {

using Node = std::int32_t;   // a node of state.mesh.nodes
using Local = std::int32_t;  // a tetrahedron of the working mesh
using Tet = std::array<Node, 4>;

/// Rings of complete vertices around the tetrahedra to improve (see above).
inline constexpr int kCompleteRings = 2;

/// What a vertex may do. Fixed: coarse nodes, nodes on several constraints, on a constraint's
/// border, on a non-planar face. Free: on no constrained triangle (smoothing). Sliding: on
/// exactly one planar constraint, inside it (its constrained triangles close a fan).
enum class Mobility : std::uint8_t { Fixed, Free, Sliding };

/// A constrained triangle: a fracture surface's (source = fracture position >= 0) or a coarse
/// skeleton / domain boundary face's (source = -1 - its coarse face).
struct ConstrainedTri {
  std::array<Node, 3> nodes;
  std::int32_t source;
};

/// A plane a vertex slides in, and the axis it is lifted along (kernel/plane_lift.h).
struct SlidePlane {
  kernel::PlaneClassifier plane;
  int axis = 2;
  kernel::Point3 unit_normal;  // rounded, to project moves into the plane
};

struct VertexData {
  Node node = -1;
  std::int32_t inc_begin = 0, inc_end = 0;  // original incidence (CSR)
  std::int32_t extra = -1;                  // head of the added tetrahedra's list
  std::int32_t cons_begin = 0, cons_end = 0;
  bool complete = false;
  bool coarse_node = false;
  Mobility mobility = Mobility::Fixed;
  std::int32_t plane = -1;  // into QualityMesh::planes when Sliding
};

class QualityMesh {
 public:
  /// The region of state's tetrahedra below `target` gamma (see above). `gamma` holds every
  /// tetrahedron's gamma (kernel::tetrahedron_gamma_gmsh), computed by the caller.
  QualityMesh(TwoScaleState& state, const std::vector<double>& gamma, double target);

  std::vector<kernel::Point3>& nodes;  // state.mesh.nodes: moved and appended in place
  /// The pass' target gamma (Parameters::optimize_gamma).
  double target() const { return target_; }

  // --- tetrahedra ---------------------------------------------------------------------
  std::size_t tet_count() const { return tets_.size(); }
  const Tet& tet(Local t) const { return tets_[std::size_t(t)]; }
  Index coarse(Local t) const { return coarse_[std::size_t(t)]; }
  double gamma(Local t) const { return gamma_[std::size_t(t)]; }
  void set_gamma(Local t, double g) { gamma_[std::size_t(t)] = g; }
  bool dead(Local t) const { return dead_[std::size_t(t)] != 0; }
  /// Adds a tetrahedron (listed at all its vertices) with its gamma; returns it.
  Local add(const Tet& t, Index coarse, double gamma);
  void kill(Local t) { dead_[std::size_t(t)] = 1; }
  /// The first original_count() tetrahedra are the region's, origin(t) their state.tets index.
  std::size_t original_count() const { return origin_.size(); }
  std::int64_t origin(Local t) const { return origin_[std::size_t(t)]; }

  // --- vertices -----------------------------------------------------------------------
  /// The working vertex of a node, -1 when the node is in no region tetrahedron.
  std::int32_t vertex_of(Node n) const { return local_of_node_[std::size_t(n)]; }
  const VertexData& vertex(std::int32_t v) const { return vertices_[std::size_t(v)]; }
  bool complete(Node n) const {
    const std::int32_t v = vertex_of(n);
    return v >= 0 && vertices_[std::size_t(v)].complete;
  }
  /// A new node at p, complete and free (its star is made of added tetrahedra only).
  Node add_node(const kernel::Point3& p);
  /// The alive tetrahedra at node n into `out` (cleared first); complete only for complete n.
  void star(Node n, std::vector<Local>& out) const;
  /// The constrained triangles at node n (a region vertex).
  const ConstrainedTri* constraints_begin(Node n) const;
  const ConstrainedTri* constraints_end(Node n) const;
  /// Is the triangle {a, b, c} (any order) constrained? Is the edge {a, b} an edge of one?
  bool face_constrained(Node a, Node b, Node c) const;
  bool edge_constrained(Node a, Node b) const;
  std::size_t vertex_count() const { return vertices_.size(); }
  /// Planes: one per fracture (its position), then the coarse faces' that nodes slide in.
  const std::vector<SlidePlane>& planes() const { return planes_; }
  std::size_t fracture_plane_count() const { return fracture_planes_; }

  /// The working mesh into the state: dead originals replaced by added tetrahedra in order,
  /// the rest of the added appended, the dead left over removed (order kept).
  void write_back(TwoScaleState& state) const;

 private:
  void build_region(const TwoScaleState& state, const std::vector<double>& gamma, double target);
  void build_incidence();
  void collect_constraints(const TwoScaleState& state);
  void classify_vertices(const TwoScaleState& state);
  std::int32_t add_vertex(Node n);

  double target_ = 0;
  std::vector<Tet> tets_;
  std::vector<Index> coarse_;
  std::vector<double> gamma_;
  std::vector<std::uint8_t> dead_;
  std::vector<std::int64_t> origin_;  // state.tets index of each original region tetrahedron

  std::vector<std::int32_t> local_of_node_;
  std::vector<VertexData> vertices_;
  std::vector<Local> incidence_;
  std::vector<Local> extra_tet_;
  std::vector<std::int32_t> extra_next_;
  std::vector<ConstrainedTri> constraints_;  // grouped by vertex (CSR ranges)
  std::vector<SlidePlane> planes_;
  std::size_t fracture_planes_ = 0;
};

}  // namespace dfn::mesher::quality
