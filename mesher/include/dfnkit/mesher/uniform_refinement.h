#pragma once
/// \file uniform_refinement.h
/// Uniform refinement of a coarse mesh: the thesis JSON's `PreRefine: n` (section 2.4.3,
/// "edges are split in 2 and higher-dimensional sides follow correspondingly"), with NeoPZ's
/// uniform patterns, in Gmsh corner order (mesh.h's CellType):
///
/// | parent        | children                                                        |
/// |---------------|-----------------------------------------------------------------|
/// | point         | 1 point                                                         |
/// | line          | 2 lines                                                         |
/// | triangle      | 4 triangles (3 corner triangles + the medial one)               |
/// | quadrilateral | 4 quadrilaterals around the face centre                         |
/// | tetrahedron   | 8 tetrahedra: 4 corner tets + the inner octahedron cut into 4   |
/// |               | along its shortest diagonal                                     |
/// | hexahedron    | 8 hexahedra (edge midpoints, face centres, cell centre)         |
/// | prism         | 8 prisms: 2 layers of the triangle's 4 children                 |
/// | pyramid       | 6 pyramids (4 at the base corners, 1 at the apex, 1 upside down |
/// |               | with its apex at the base centre) + 4 tetrahedra                |
///
/// New nodes, shared between neighbours: one per edge (keyed by its sorted node pair), one
/// per quadrilateral face (keyed by its sorted four nodes), one per hexahedron (its centre).
/// Triangular faces get no node. Coordinates are computed from the sorted node ids by
/// pairwise halving (`(a + b) * 0.5`, face centre = mean of two such means, hexahedron
/// centre = mean of its two quadrilateral-ring means), so both neighbours get bit-identical
/// doubles and a node on a plane `x = c` stays exactly on it. Every child of a positively
/// oriented affine cell is positively oriented (each child is the image of a positive
/// reference child under the cell's map).
///
/// The octahedron's diagonal: of the three segments joining midpoints of opposite edges,
/// the shortest in the parent's exact geometry (|m01 - m23|^2 - |m02 - m13|^2 =
/// (v1 - v2).(v0 - v3), and likewise, evaluated exactly on the corners); exact ties, which
/// every Kuhn tetrahedron has, go to the first of (m01-m23, m02-m13, m03-m12) in local corner
/// numbers, so the choice is deterministic and independent of rounding.
/// The choice only affects shape, never conformity: every diagonal is interior.

#include <cstdint>
#include <vector>

#include "dfnkit/mesh/mesh.h"

namespace dfn::mesher {

/// Most cells refine_uniformly will produce (10^8, like the box generator's kMaxBoxCells); a larger request
/// is an InputError instead of an allocation failure.
constexpr std::int64_t kMaxRefinedCells = 100'000'000;

/// Number of children of a cell of type `t` in one uniform refinement step: 1, 2, 4, 4, 8,
/// 8, 8, 10 for point, line, triangle, quadrangle, tetrahedron, hexahedron, prism, pyramid.
int uniform_children_count(CellType t);

/// Refines every cell of `mesh` uniformly `levels` times (see the file comment).
///
/// The result:
/// - **Nodes.** The input's nodes first, same order and coordinates; then each level's new
///   nodes in order of first use (cells in order; within a cell its edges, quadrilateral
///   faces, centre). Node tags: implicit (1..N) when the input's were, else the input's tags
///   followed by max tag + 1, + 2, ...
/// - **Cells.** The children of each cell are contiguous and in the order of their parents,
///   so the input's cell order (e.g. 3D cells first) is kept. Cell tags are implicit (1..M).
///   Children inherit the physical tag. physical_groups are copied.
/// - **The refined level counts as coarse**: the refined 3D cells ARE the coarse elements
///   of the mesher. 3D cell number e (0-based, counting only 3D cells, first to last) gets
///   cell_coarse_id = e and elementary entity tag e + 1 (docs/mesher.md: entity = coarse id + 1).
///   Lower-dimensional cells get cell_coarse_id -1 and keep their parent's entity tag.
/// - Lower-dimensional cells (boundary faces, lines, points) are split with the same shared
///   nodes as the volumes, so a boundary group covers exactly the refined faces it covered
///   before (4 faces per face per level).
/// With levels == 0 the result is an exact copy of `mesh`.
///
/// \param mesh   any valid mesh (Mesh::is_valid()), cells of any type and dimension
/// \param levels number of refinement steps, >= 0
/// \param parent_of_cell when not null, set to one entry per output cell: the index of the
///   input cell it descends from (over all levels)
/// \throws dfn::kernel::InputError when the mesh is not valid (with is_valid's reason),
///   levels < 0, or the result would have more than kMaxRefinedCells cells.
Mesh refine_uniformly(const Mesh& mesh, int levels,
                          std::vector<std::int64_t>* parent_of_cell = nullptr);

}  // namespace dfn::mesher
