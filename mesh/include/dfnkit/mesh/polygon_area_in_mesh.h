#pragma once
/// \file polygon_area_in_mesh.h
/// How much of a fracture polygon lies inside the domain of a mesh (the union of its 3D
/// cells), and how much of a segment: the references a meshed fracture surface and an
/// intersection group are held against.
///
/// Each cell is split into the tetrahedra of volume_tetrahedra (cell_type.h), so a cell with a
/// non-planar quadrilateral face counts as those tetrahedra, and the kernel's
/// polygon_in_tetrahedron gives the area in each. A uniform grid over the cells' bounding
/// boxes (about one cell per grid box) finds the cells near a polygon; grid boxes whose eight
/// corners lie strictly on one side of its plane (exact) are skipped, so a query costs the
/// cells near the plane, not all cells.
///
/// A polygon lying in faces of the cells: its pieces there would be counted by the cells on
/// both sides. The area is defined as the larger of the two areas the polygon has when
/// pushed infinitesimally to either side of its plane (pieces in a face count in the cell
/// on that side). Away from faces both are the area of polygon and domain; in an interior
/// face each counts the piece once; in a boundary face one of them counts it. Only a polygon
/// lying in boundary faces that face both ways (a non-convex domain) is undercounted.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/mesh/mesh.h"

namespace dfn {

/// A polygon's part inside the domain.
struct DomainArea {
  double area = 0;               ///< area of polygon and domain (rounded)
  double area_above = 0;         ///< pushed towards its normal: crossings and faces of cells above
  double area_below = 0;         ///< pushed the other way
  std::size_t cells = 0;         ///< cells with a positive area of the polygon
  /// Largest distance between two corners of one of those cells (a bound on any rib or
  /// segment inside them); 0 when none.
  double largest_cell_diameter = 0;
};

/// The 3D cells of a mesh, indexed for polygon and segment queries. Keeps a reference to the
/// mesh, which must outlive it and not change. Queries are const and thread-safe.
class DomainIndex {
 public:
  explicit DomainIndex(const Mesh& mesh);

  /// The polygon's area inside the domain (see the file comment).
  DomainArea polygon_area(const kernel::FracturePolygon& polygon) const;

  /// Length of the segment [a, b] inside the domain (rounded; pieces lying in a face shared by
  /// two cells count twice). Which cells the segment meets is decided exactly (orient3d of
  /// its ends); where it enters and leaves them is rounded.
  double segment_length(const kernel::Point3& a, const kernel::Point3& b) const;

  /// True when p lies in the closed domain: in one of the cells' tetrahedra (exact
  /// orient3d; a flat tetrahedron contains nothing).
  bool contains(const kernel::Point3& p) const;

  std::size_t cell_count() const { return cells_.size(); }

 private:
  using Box = std::array<double, 6>;  // min x, y, z, max x, y, z
  // Cells whose boxes overlap `box`, each once, in increasing order; grid boxes for which
  // `skip(lo, hi)` is true are left out.
  template <class Skip>
  void candidates(const Box& box, Skip skip, std::vector<std::uint32_t>& out) const;
  std::array<int, 3> grid_cell(const kernel::Point3& p) const;

  const Mesh& mesh_;
  std::vector<std::size_t> cells_;  // 3D cell indices
  std::vector<Box> boxes_;          // per entry of cells_
  Box domain_{};
  std::array<int, 3> n_{1, 1, 1};
  std::array<double, 3> step_{1, 1, 1};
  std::vector<std::uint32_t> offsets_, entries_;  // grid box -> entries of cells_
};

}  // namespace dfn
