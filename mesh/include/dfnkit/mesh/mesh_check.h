#pragma once
/// \file mesh_check.h
/// Verification of a volume mesh, as `dfnconvert check` prints it: every 3D cell positively
/// oriented, no duplicate nodes, and conformity (no face shared by more than two cells, and a
/// boundary that is a closed surface with no faces folded onto each other — which is how a
/// hanging node or a quadrilateral face met by two triangles shows up). All geometric
/// decisions are exact (the kernel's orient3d and dihedral predicates).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "dfnkit/mesh/mesh.h"

namespace dfn {

/// What check_mesh found. Counts are exact; the volume is a rounded sum, for reports.
struct MeshCheckReport {
  std::size_t nodes = 0;
  std::array<std::size_t, kCellTypeCount> cells_by_type{};
  std::size_t duplicate_nodes = 0;     ///< nodes whose coordinates equal an earlier node's
  std::size_t unused_nodes = 0;        ///< nodes no cell refers to (reported, not an error)
  std::size_t inverted_cells = 0;      ///< 3D cells with a corner tetrahedron of volume <= 0
  std::size_t interior_faces = 0;      ///< faces shared by exactly two 3D cells
  std::size_t boundary_faces = 0;      ///< faces of exactly one 3D cell
  std::size_t overshared_faces = 0;    ///< faces of three or more 3D cells
  std::size_t open_boundary_edges = 0; ///< boundary edges not shared by exactly two boundary faces
  std::size_t folded_boundary_edges = 0;  ///< boundary edges whose two faces overlap (angle 0)
  double volume_inexact = 0;           ///< sum of the 3D cells' volumes
  std::vector<std::string> problems;   ///< the first messages, one line each

  /// True when no error was found (unused nodes are not an error).
  bool ok() const {
    return duplicate_nodes == 0 && inverted_cells == 0 && overshared_faces == 0 &&
           open_boundary_edges == 0 && folded_boundary_edges == 0;
  }
};

/// Checks the mesh's 3D cells (lower-dimensional cells are counted, not checked). Keeps at
/// most `max_messages` problem lines. Precondition: mesh.is_valid().
MeshCheckReport check_mesh(const Mesh& mesh, std::size_t max_messages = 20);

/// The report as human-readable lines (what `dfnconvert check` prints).
std::string format_report(const MeshCheckReport& report);

}  // namespace dfn
