#pragma once
// Private to the mesher (not installed): a uniform grid over the skeleton mesh, so that a
// fracture's insertion looks at the ribs, faces and polyhedra it can reach instead of
// passing over the whole skeleton (docs/mesher.md, "The spatial index").
//
// Every rib, face and polyhedron ever made is registered in the cells its bounding box
// overlaps (node coordinates never change, so neither do the boxes; a refined face's
// descendants and a polyhedron's refined shell stay inside the box they were registered
// with). Entries are never removed except by a rollback, which forgets those beyond the
// mesh's restored sizes. Queries return candidates, a superset of the elements that meet the
// query, sorted and without repeats; callers decide with exact predicates.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/mesher/skeleton_mesh.h"

namespace dfn::mesher::detail {

/// A closed axis-aligned box; empty when lo > hi on an axis.
struct Box {
  kernel::Point3 lo{1, 1, 1}, hi{0, 0, 0};
  static Box around(const kernel::Point3& p) { return {p, p}; }
  void add(const kernel::Point3& p);
  void add(const Box& b);
  /// Do the closed boxes share a point (exact comparisons of doubles)?
  bool meets(const Box& b) const {
    return lo.x <= b.hi.x && b.lo.x <= hi.x && lo.y <= b.hi.y && b.lo.y <= hi.y && lo.z <= b.hi.z && b.lo.z <= hi.z;
  }
  bool contains(const kernel::Point3& p) const {
    return lo.x <= p.x && p.x <= hi.x && lo.y <= p.y && p.y <= hi.y && lo.z <= p.z && p.z <= hi.z;
  }
  bool contains(const Box& b) const { return contains(b.lo) && contains(b.hi); }
};

/// Bounding boxes of a rib, of a face's corners and of polyhedron p's youngest shell.
Box rib_box(const SkeletonMesh& m, Index r);
Box face_box(const SkeletonMesh& m, Index g);
Box shell_box(const SkeletonMesh& m, Index p);
Box shell_box(const SkeletonMesh& m, Index p, std::vector<OrientedFace>& scratch);

/// Can the corners of quadrilateral g lie on alternating sides of a plane (binary sides,
/// either way of counting a corner on the plane)? Not when they are exactly coplanar and
/// strictly convex: the diagonals then cross at a point inside both, where the plane's
/// affine side function would be both > 0 (or >= 0) and <= 0 (or < 0). Exact.
bool quad_may_alternate(const SkeletonMesh& m, Index g);

class SkeletonIndex {
 public:
  /// A grid over the bounding box of m's nodes with about `cells_per_element` cells per
  /// coarse element, with everything m holds registered.
  explicit SkeletonIndex(const SkeletonMesh& m, double cells_per_element = 1);

  /// Registers the ribs, faces and polyhedra m made since the last update.
  void update(const SkeletonMesh& m);
  /// Mirrors SkeletonMesh's transactions: after m.rollback(), rollback(m) forgets what was
  /// registered since begin_transaction (the cells it was added to are logged meanwhile).
  void begin_transaction();
  void commit();
  void rollback(const SkeletonMesh& m);

  /// Ribs whose bounding box meets `box` (exactly), sorted.
  void ribs_meeting(const SkeletonMesh& m, const Box& box, std::vector<Index>& out);
  /// Faces (youngest or not) whose bounding box meets `box` (exactly), sorted.
  void faces_meeting(const SkeletonMesh& m, const Box& box, std::vector<Index>& out);
  /// Polyhedra (alive or not) whose registered box contains q, sorted.
  void polyhedra_at(const kernel::Point3& q, std::vector<Index>& out);
  /// The same, among the cells near `plane`: for elements whose common point with the box is
  /// within `thickness` along the plane's height axis of the plane (0: on it).
  void ribs_meeting(const SkeletonMesh& m, const Box& box, const kernel::PlaneClassifier& plane, double thickness,
                    std::vector<Index>& out);
  void faces_meeting(const SkeletonMesh& m, const Box& box, const kernel::PlaneClassifier& plane, double thickness,
                     std::vector<Index>& out);
  /// A thickness for the queries above that holds `points` and the segments between them:
  /// twice their largest offset from the plane along its height axis, plus rounding.
  static double height_offset(const kernel::PlaneClassifier& plane, const std::vector<kernel::Point3>& points);
  /// Candidates among the quadrilaterals that may alternate (quad_may_alternate) and among
  /// the ribs: every one whose box the plane meets is listed (others may be), sorted.
  void quads_near_plane(const kernel::PlaneClassifier& plane, std::vector<Index>& out);
  void ribs_near_plane(const kernel::PlaneClassifier& plane, std::vector<Index>& out);

  const std::array<int, 3>& dims() const { return n_; }
  /// The largest absolute coordinate of the grid's box: no node is farther out (the
  /// skeleton's nodes lie in its coarse elements), the scale of the rounding floor.
  double coordinate_magnitude() const {
    return std::max({std::fabs(lo_.x), std::fabs(lo_.y), std::fabs(lo_.z), std::fabs(hi_.x), std::fabs(hi_.y),
                     std::fabs(hi_.z)});
  }
  std::size_t ribs_indexed() const { return count_[kRibs]; }

 private:
  enum Kind : int { kRibs, kFaces, kPolyhedra, kQuads, kKinds };
  int cell_of(int axis, double x) const;
  std::size_t cell_index(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(n_[1]) + std::size_t(j)) * std::size_t(n_[0]) + std::size_t(i);
  }
  void add(Kind kind, Index id, const Box& b);
  // Appends the ids of `kind` in the cells of `box` to `out`, once each (stamps).
  void gather_box(Kind kind, const Box& box, std::vector<Index>& out);
  using CellRange = std::array<std::array<int, 3>, 2>;  // first and last cell per axis
  CellRange cells_of(const Box& b) const;
  CellRange all_cells() const;
  void gather_plane(Kind kind, const kernel::PlaneClassifier& plane, const CellRange& range, double thickness,
                    std::vector<Index>& out);
  // The cells of `range` a plane may meet (every cell with a point of the plane, or within
  // `thickness` of it along its height axis, in its region).
  void cells_near_plane(const kernel::PlaneClassifier& plane, const CellRange& range, double thickness,
                        std::vector<std::uint32_t>& cells) const;
  bool fresh(Kind kind, Index id);

  kernel::Point3 lo_, hi_;  // the grid's box (the nodes' box, slightly enlarged)
  std::array<double, 3> h_{};
  std::array<int, 3> n_{1, 1, 1};
  std::array<std::vector<std::vector<Index>>, kKinds> cells_;
  std::array<std::vector<Index>, kKinds> outside_;  // boxes not inside the grid's box
  std::array<std::size_t, kKinds> count_{};         // ribs, faces, polyhedra registered (quads: faces)
  std::vector<Box> polyhedron_box_;
  std::array<std::vector<std::uint32_t>, kKinds> stamp_;
  std::uint32_t query_ = 0;
  bool logging_ = false;
  std::vector<std::pair<Kind, std::uint32_t>> log_;  // cells added to in the transaction
  std::vector<std::uint32_t> cell_scratch_;
  mutable std::vector<double> bracket_low_, bracket_high_;
};

}  // namespace dfn::mesher::detail
