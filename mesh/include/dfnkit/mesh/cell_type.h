#pragma once
/// \file cell_type.h
/// The first-order cell types of the mesh model and their reference tables: dimension, node
/// count, the numbers Gmsh and VTK give them, the outward faces and corner tetrahedra of the
/// 3D types. The original tool's side numbering (NeoPZ) is in sides.h. Every layer that needs
/// a table takes it from here, so there is one copy of each.

#include <array>
#include <cstdint>

namespace dfn {

/// First-order cell types. Node order is Gmsh's. VTK agrees for every type but the prism:
/// a VTK wedge lists its first triangle the other way round (Gmsh 0 1 2 3 4 5 = VTK 0 2 1 3 5 4),
/// which the VTU reader and writer permute.
enum class CellType : std::uint8_t {
  Point,        ///< 1 node   (Gmsh 15, VTK 1)
  Line,         ///< 2 nodes  (Gmsh 1, VTK 3)
  Triangle,     ///< 3 nodes  (Gmsh 2, VTK 5)
  Quadrangle,   ///< 4 nodes  (Gmsh 3, VTK 9)
  Tetrahedron,  ///< 4 nodes  (Gmsh 4, VTK 10)
  Hexahedron,   ///< 8 nodes  (Gmsh 5, VTK 12)
  Prism,        ///< 6 nodes  (Gmsh 6, VTK 13 "wedge")
  Pyramid,      ///< 5 nodes  (Gmsh 7, VTK 14)
};
constexpr int kCellTypeCount = 8;

/// Topological dimension: 0, 1, 2 or 3.
int cell_dimension(CellType t);
/// Number of nodes of a cell of this type.
int cell_node_count(CellType t);
/// Lower-case name ("tetrahedron", ...), for messages.
const char* to_string(CellType t);
/// Gmsh element type number, and back (returns false for types we do not take).
int gmsh_type(CellType t);
bool from_gmsh_type(int gmsh, CellType& out);
/// VTK cell type number, and back.
int vtk_type(CellType t);
bool from_vtk_type(int vtk, CellType& out);

/// The Gmsh corner of a hexahedron at reference position x + 2y + 4z (x, y, z in {0, 1}), and
/// back: the permutation is its own inverse, since Gmsh runs each ring 0, 1, 3, 2 in bit order.
inline constexpr std::array<int, 8> kHexCornerOfBits = {0, 1, 3, 2, 4, 5, 7, 6};
/// The same for a quadrangle (position x + 2y).
inline constexpr std::array<int, 4> kQuadCornerOfBits = {0, 1, 3, 2};

/// Local faces of a 3D cell type, each a cyclic list of local corners (Gmsh order) whose
/// normal (right-hand rule) points out of a positively oriented cell; -1 pads triangles.
struct FaceTable {
  int count;
  int nodes[6][4];
  /// Number of corners of face f (3 or 4).
  int size(int f) const { return nodes[f][3] < 0 ? 3 : 4; }
};
/// The outward faces of a 3D type (tetrahedron, hexahedron, prism, pyramid).
/// Precondition: cell_dimension(t) == 3.
const FaceTable& outward_faces(CellType t);

/// Corner tetrahedra of a 3D type: each corner with its three edge neighbours, ordered so that
/// the tetrahedron is positive in a positively oriented cell. A cell with planar faces is
/// positively oriented and convex exactly when all its corner tetrahedra are positive.
struct CornerTetrahedra {
  int count;
  int tets[8][4];
};
/// Precondition: cell_dimension(t) == 3.
const CornerTetrahedra& corner_tetrahedra(CellType t);

/// A fixed decomposition of a 3D type into tetrahedra (positive in a positive convex cell), for
/// rounded volume sums; not a conforming split (tetrahedral_split.h in the mesher makes those).
struct VolumeTetrahedra {
  int count;
  int tets[6][4];
};
/// Precondition: cell_dimension(t) == 3.
const VolumeTetrahedra& volume_tetrahedra(CellType t);

}  // namespace dfn
