#include "dfnkit/mesh/cell_type.h"

#include "dfnkit/kernel/check.h"

namespace dfn {

namespace {
struct TypeInfo {
  const char* name;
  int dim, nodes, gmsh, vtk;
};
constexpr TypeInfo kInfo[kCellTypeCount] = {
    {"point", 0, 1, 15, 1},       {"line", 1, 2, 1, 3},        {"triangle", 2, 3, 2, 5},
    {"quadrangle", 2, 4, 3, 9},   {"tetrahedron", 3, 4, 4, 10}, {"hexahedron", 3, 8, 5, 12},
    {"prism", 3, 6, 6, 13},       {"pyramid", 3, 5, 7, 14},
};
const TypeInfo& info(CellType t) { return kInfo[static_cast<int>(t)]; }
}  // namespace

int cell_dimension(CellType t) { return info(t).dim; }
int cell_node_count(CellType t) { return info(t).nodes; }
const char* to_string(CellType t) { return info(t).name; }
int gmsh_type(CellType t) { return info(t).gmsh; }
int vtk_type(CellType t) { return info(t).vtk; }

bool from_gmsh_type(int gmsh, CellType& out) {
  for (int i = 0; i < kCellTypeCount; ++i)
    if (kInfo[i].gmsh == gmsh) return out = CellType(i), true;
  return false;
}

bool from_vtk_type(int vtk, CellType& out) {
  for (int i = 0; i < kCellTypeCount; ++i)
    if (kInfo[i].vtk == vtk) return out = CellType(i), true;
  return false;
}

namespace {
// The table of a 3D type among the four given.
template <class T>
const T& of_3d_type(CellType t, const T& tet, const T& hex, const T& prism, const T& pyramid) {
  DFN_PRECONDITION(cell_dimension(t) == 3, "a 3D cell type");
  switch (t) {
    case CellType::Tetrahedron: return tet;
    case CellType::Hexahedron: return hex;
    case CellType::Prism: return prism;
    default: return pyramid;
  }
}
}  // namespace

const FaceTable& outward_faces(CellType t) {
  static const FaceTable tet{4, {{0, 2, 1, -1}, {0, 1, 3, -1}, {0, 3, 2, -1}, {1, 2, 3, -1}}};
  static const FaceTable hex{6, {{0, 3, 2, 1}, {0, 1, 5, 4}, {0, 4, 7, 3}, {1, 2, 6, 5}, {2, 3, 7, 6}, {4, 5, 6, 7}}};
  static const FaceTable prism{5, {{0, 2, 1, -1}, {3, 4, 5, -1}, {0, 1, 4, 3}, {0, 3, 5, 2}, {1, 2, 5, 4}}};
  static const FaceTable pyramid{5, {{0, 3, 2, 1}, {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}}};
  return of_3d_type(t, tet, hex, prism, pyramid);
}

const CornerTetrahedra& corner_tetrahedra(CellType t) {
  static const CornerTetrahedra tet{1, {{0, 1, 2, 3}}};
  static const CornerTetrahedra hex{8, {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                        {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}}};
  static const CornerTetrahedra prism{6, {{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5},
                                          {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}}};
  static const CornerTetrahedra pyramid{4, {{0, 1, 3, 4}, {1, 2, 0, 4}, {2, 3, 1, 4}, {3, 0, 2, 4}}};
  return of_3d_type(t, tet, hex, prism, pyramid);
}

const VolumeTetrahedra& volume_tetrahedra(CellType t) {
  static const VolumeTetrahedra tet{1, {{0, 1, 2, 3}}};
  static const VolumeTetrahedra hex{6, {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}}};
  static const VolumeTetrahedra prism{3, {{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}}};
  static const VolumeTetrahedra pyramid{2, {{0, 1, 2, 4}, {0, 2, 3, 4}}};
  return of_3d_type(t, tet, hex, prism, pyramid);
}

}  // namespace dfn
