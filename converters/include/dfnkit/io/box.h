#pragma once
/// \file box.h
/// The box generator: conforming coarse meshes of an axis-aligned box made of hexahedra,
/// tetrahedra, prisms or pyramids, numbered as docs/mesher.md, output groups says, and the mapping of
/// the thesis' JSON `PZGenGrid` block (Appendix A) onto it.
///
/// Layout of a generated mesh (NX, NY, NZ = spec.cells; m = box_cells_per_hexahedron(type)):
///
/// - **Grid nodes.** Node `i + (NX+1)*(j + (NY+1)*k)` is `(x_i, y_j, z_k)` with
///   `x_i = min.x + ((max.x - min.x) * i) / NX` evaluated in doubles in that order, except
///   `x_NX = max.x` exactly (the formula can miss max by an ulp, and the box must be tiled
///   exactly). Likewise for y and z. With an integer or dyadic box the coordinates are exact;
///   otherwise each is the double that expression gives, and they strictly increase (checked).
/// - **Pyramid centre nodes** (type Pyramid only) follow the grid nodes in cell order: the
///   centre of hexahedral cell c is node `(NX+1)(NY+1)(NZ+1) + c`, at
///   `x_i + (x_{i+1} - x_i) / 2` per axis (strictly inside the cell; checked).
/// - **3D cells first.** Hexahedral cell (i, j, k) is `c = i + NX*(j + NY*k)`; the sub-cells of
///   hexahedral cell c are cells `c*m + local`, local in [0, m). Every cell is positively
///   oriented in Gmsh node order. Local corner b = dx + 2 dy + 4 dz of hexahedral cell c is
///   grid node (i+dx, j+dy, k+dz).
///   - Hexahedron (m = 1): corners 0,1,3,2,4,5,7,6 (Gmsh order: bottom ring, top ring).
///   - Tetrahedron (m = 6): the Kuhn (Freudenthal) split along the diagonal from corner 0 to
///     corner 7, the same in every cell; local l is the axis permutation
///     (xyz, xzy, yxz, yzx, zxy, zyx)[l]. Every quadrilateral face of the grid is split along
///     the diagonal from its lowest corner to its highest, on both sides: conforming.
///   - Prism (m = 2): split by the vertical plane through corners 0, 3, 4, 7 (the bottom
///     diagonal from (x_i, y_j) to (x_{i+1}, y_{j+1})); local 0 = corners (0,1,3, 4,5,7),
///     local 1 = corners (0,3,2, 4,7,6). Axis of the prisms: z.
///   - Pyramid (m = 6): one per face of the hexahedral cell, apex at its centre node; local
///     l is the face on side (xmin, xmax, ymin, ymax, zmin, zmax)[l] of the cell.
/// - **Cell data of the 3D cells.** Physical tag kBoxMatrixTag (group (3, 1, "matrix")),
///   `cell_coarse_id` = the cell's own index (a coarse mesh is its own coarse mesh) and
///   elementary entity tag = coarse id + 1 (docs/mesher.md: entity = coarse id + 1).
/// - **Boundary faces** (when spec.boundary_faces) follow all 3D cells: side by side in
///   BoxSide order; within a side, by the cell they bound, row-major over the two other axes
///   in increasing axis order (x side: j + NY*k; y side: i + NX*k; z side: i + NX*j); a split
///   face gives two triangles in a row. They are faces of the 3D cells: quadrangles for
///   hexahedra and pyramids and on the x/y sides of prisms, triangles for tetrahedra and on
///   the z sides of prisms (split along the same diagonal as the cells). Node order gives the
///   outward normal by the right-hand rule. Side s has physical tag box_side_physical_tag(s)
///   (group (2, tag, to_string(s))), elementary entity tag `n3 + 1 + int(s)` where n3 is the
///   number of 3D cells (so distinct from every volume entity), and cell_coarse_id -1 (a face
///   is not a coarse element).
///
/// Node and cell tags are left implicit (1-based, contiguous).

#include <array>
#include <cstdint>
#include <string_view>

#include "dfnkit/io/mesh.h"

namespace dfn::io {

/// Physical tag of the 3D cells of a generated box (docs/mesher.md: `matrix`, tag 1).
constexpr int kBoxMatrixTag = 1;

/// Most 3D cells a generated box may have (10^8: about 6 GB as a Mesh of tetrahedra). Larger
/// requests are rejected as input errors instead of failing deep inside an allocation.
constexpr std::int64_t kMaxBoxCells = 100'000'000;

/// The six sides of the box, in the order their boundary faces and groups appear.
enum class BoxSide : std::uint8_t {
  XMin,  ///< x = min.x
  XMax,  ///< x = max.x
  YMin,  ///< y = min.y
  YMax,  ///< y = max.y
  ZMin,  ///< z = min.z
  ZMax,  ///< z = max.z
};

/// Group name of a side: "xmin", "xmax", "ymin", "ymax", "zmin", "zmax".
const char* to_string(BoxSide s);

/// Physical tag of a side's boundary group: 2 + int(s), i.e. xmin 2, xmax 3, ymin 4, ymax 5,
/// zmin 6, zmax 7 (distinct from kBoxMatrixTag, so readers that drop dimensions keep them apart).
constexpr int box_side_physical_tag(BoxSide s) { return 2 + static_cast<int>(s); }

/// What to generate: the box [min, max] cut into cells[0] x cells[1] x cells[2] hexahedral
/// cells, each kept as one hexahedron or split into `type` cells.
struct BoxSpec {
  Point3 min;                         ///< lowest corner
  Point3 max;                         ///< highest corner; max[a] > min[a] on every axis a
  std::array<int, 3> cells{1, 1, 1};  ///< hexahedral cells along x, y, z; each >= 1
  /// Hexahedron, Tetrahedron, Prism or Pyramid.
  CellType type = CellType::Hexahedron;
  /// Also emit the boundary faces as 2D cells in six groups, one per side.
  bool boundary_faces = true;
};

/// 3D cells per hexahedral cell for a box of this type: 1 (hexahedron), 6 (tetrahedron),
/// 2 (prism), 6 (pyramid); 0 for any other type (not a box cell type).
int box_cells_per_hexahedron(CellType t);

/// Throws dfn::kernel::InputError, with one line naming the offending value, unless `spec`
/// can be generated: a box cell type; each cell count in [1, kMaxBoxCells] and at most
/// kMaxBoxCells 3D cells in all; finite corners with min < max on every axis and a finite
/// extent max - min; grid coordinates that strictly increase in doubles (a box too thin for
/// its cell count would make nodes coincide); for pyramids, cell centres strictly inside
/// their cells. generate_box calls it first; callers may call it to fail before other work.
void check_box_spec(const BoxSpec& spec);

/// Generates the box mesh described in this file's comment. Throws InputError as
/// check_box_spec does. The result satisfies Mesh::is_valid(). Cost: linear in the cell
/// count, with every array sized once up front.
Mesh generate_box(const BoxSpec& spec);

/// The 3D cell type named by a PZGenGrid `MMeshType` (the thesis' JSON schema spellings):
/// "EHexahedral", "ETetrahedral", "EPrismatic", "EPyramidal" (case-sensitive). Throws
/// InputError for the schema's 2D types ("EQuadrilateral", "ETriangular"), for
/// "EHexaPyrMixed" (not supported) and for any other string.
CellType cell_type_from_mmesh_type(std::string_view mmesh_type);

/// The 3D cell type named on the command line (`--cell-type`): "hex", "tet", "prism",
/// "pyramid"; the full names "hexahedron", "tetrahedron" are accepted too. Throws InputError
/// otherwise.
CellType cell_type_from_box_name(std::string_view name);

/// How the second array of a PZGenGrid block is meant.
enum class PzGenGridExtent : std::uint8_t {
  Endpoint,    ///< the highest corner: keys "xf", "maxX" or "Endpoint"
  Dimensions,  ///< the box's lengths [Lx, Ly, Lz]: key "Dimensions"
};

/// The BoxSpec a thesis JSON `PZGenGrid` block describes, from its plain values (so this does
/// not depend on any JSON reader):
/// \param origin      "x0", "minX" or "Origin": the lowest corner
/// \param extent      "xf"/"maxX"/"Endpoint" (the highest corner) or "Dimensions" (lengths),
///                    as `kind` says; with Dimensions, max = origin + extent rounded once to
///                    the nearest double per axis (give an endpoint to pin max exactly)
/// \param mmesh_type  "MMeshType", see cell_type_from_mmesh_type
/// \param nels        "Nels" or "nelDiv": cells along x, y, z (the reader must reject
///                    non-integers; values are range-checked here)
/// \return a spec with boundary_faces = true, already passed through check_box_spec.
/// Throws InputError, with a message starting "PZGenGrid:", for any value that cannot be used.
BoxSpec box_from_pzgengrid(const std::array<double, 3>& origin, const std::array<double, 3>& extent,
                           PzGenGridExtent kind, std::string_view mmesh_type,
                           const std::array<std::int64_t, 3>& nels);

}  // namespace dfn::io
