#pragma once
/// \file coarse_mesh.h
/// The mesher's input: a coarse volume mesh checked once at the boundary, so that the
/// mesher's steps may assume it (hexahedra, tetrahedra, prisms,
/// pyramids, conforming). Every geometric decision is exact (orient3d).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dfnkit/mesh/mesh.h"

namespace dfn::mesher {

/// A coarse mesh that passed prepare_coarse_mesh. Plain data.
struct CoarseMesh {
  /// The input mesh, unchanged.
  Mesh mesh;
  /// Indices (into mesh cells) of the 3D cells, in mesh order: coarse element e is cell
  /// volume_cells[e] (docs/mesher.md: 3D cells numbered first to last; entity tag = e + 1).
  std::vector<std::int64_t> volume_cells;
  /// Indices of the 2D cells, in mesh order; each is a face of at least one 3D cell (the
  /// domain boundary or an interface the input names).
  std::vector<std::int64_t> boundary_cells;
  /// One group per distinct nonzero physical tag of the 3D cells, by increasing tag, named
  /// from mesh.physical_groups (dimension 3); the name is empty when the file gave none.
  std::vector<PhysicalGroup> volume_groups;
  /// The same for the 2D cells' physical tags (dimension 2 names).
  std::vector<PhysicalGroup> boundary_groups;
  /// Distinct quadrilateral faces of 3D cells whose four corners are not coplanar (exact
  /// orient3d). Common in real meshes and accepted: a warning, not an error.
  std::size_t non_planar_faces = 0;
  /// Human-readable warnings (the first few non-planar faces, ...), one line each.
  std::vector<std::string> warnings;
};

/// Checks `mesh` as mesher input and returns it with its volume and boundary cells sorted
/// out. Lower-dimensional (1D, 0D) cells are kept and otherwise ignored.
///
/// Errors (dfn::kernel::InputError, one line starting "coarse mesh: " that names the cell
/// by type, file tag and 0-based index, and what is wrong):
/// - the arrays are inconsistent (Mesh::is_valid fails; its reason is given);
/// - there is no 3D cell;
/// - a 3D cell is inverted or degenerate: a corner tetrahedron (a corner and its three
///   neighbours along edges, in positive order) has orient3d <= 0; the message names the
///   corner (local number and node tag);
/// - a face is shared by three or more 3D cells (the message names them);
/// - a 2D cell is not a face of any 3D cell;
/// - two nodes have the same coordinates, or the boundary is not a closed conforming
///   surface (hanging nodes, faces met by non-matching faces), as check_mesh finds.
/// Non-planar quadrilateral faces are counted in CoarseMesh::non_planar_faces.
///
/// Cost: O(n log n) in the number of cells (faces are sorted).
CoarseMesh prepare_coarse_mesh(const Mesh& mesh);

}  // namespace dfn::mesher
