#pragma once
/// \file vtu.h
/// VTK XML unstructured grids (.vtu): the format ParaView and VisIt open, written fast (raw
/// appended binary, uncompressed, by default; zlib on request) and read from what VTK,
/// ParaView and meshio write.
///
/// Arrays dfnkit writes, and reads back for an exact round trip:
///
/// | where     | name          | type    | content                                              |
/// |-----------|---------------|---------|------------------------------------------------------|
/// | Points    | Points        | Float64 | coordinates, 3 components                            |
/// | Cells     | connectivity  | Int64   | 0-based node indices (VTK node order, see below)     |
/// | Cells     | offsets       | Int64   | end of each cell in connectivity                     |
/// | Cells     | types         | UInt8   | VTK cell type                                        |
/// | CellData  | coarse_id     | Int64   | Mesh::cell_coarse_id, -1 everywhere when it is empty |
/// | CellData  | physical      | Int32   | Mesh::cell_physical (0 = none)                       |
/// | CellData  | dim           | Int8    | topological dimension of the cell (for filtering)    |
/// | CellData  | entity        | Int32   | Mesh::cell_entity (Gmsh elementary entity)           |
/// | CellData  | element_tag   | Int64   | Mesh::cell_tags; written only when not empty         |
/// | PointData | node_tag      | Int64   | Mesh::node_tags; written only when not empty         |
/// | FieldData | one per group | Int32   | Mesh::physical_groups: Name = group name, the two   |
/// |           |               |         | values are (tag, dim), meshio's field_data convention|
///
/// Node order is Gmsh's (mesh.h) except for prisms: a VTK wedge lists its first triangle the
/// other way round (its normal points away from the second triangle), so prism nodes
/// (0 1 2 3 4 5) are written and read as VTK (0 2 1 3 5 4), as meshio does.
///
/// Reading: ASCII, inline base64 ("binary", UInt32 or UInt64 headers, header and data encoded
/// together or apart), appended raw and appended base64 data, either byte order; several
/// Pieces are concatenated. Points may be Float32 or Float64, index arrays any integer type.
/// Cell fields are taken from the arrays above when present (meshio's "gmsh:physical" and
/// "gmsh:geometrical" are accepted for physical and entity); other arrays are ignored.
/// A coarse_id array that is -1 everywhere reads as an empty Mesh::cell_coarse_id (the same
/// meaning). `dim` is not read back: the dimension follows from the cell type.
/// zlib-compressed files (compressor="vtkZLibDataCompressor", vtu_zlib.h's layout) are read
/// in all those encodings; every size their headers give is checked against the data
/// present before anything is allocated.
/// Not read (ParseError that says so): other compressors (LZ4, LZMA), cell types other than
/// mesh.h's.

#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

#include "dfnkit/io/mesh.h"

namespace dfn::io {

/// How the arrays of a written .vtu are stored.
enum class VtuEncoding {
  AppendedRaw,  ///< `<AppendedData encoding="raw">`: smallest and fastest (the default)
  Base64,       ///< inline `format="binary"` (base64 text inside each DataArray)
  Ascii,        ///< inline `format="ascii"`: human-readable, exact (shortest round-trip digits)
};

/// Whether binary arrays are compressed (VTK's `compressor` attribute).
enum class VtuCompression {
  None,  ///< no compressor: the fastest to write and read (the default)
  Zlib,  ///< vtkZLibDataCompressor: blocks of 32 KiB deflated apart (VTK's and meshio's layout)
};

/// Options of write_vtu.
struct VtuWriteOptions {
  VtuEncoding encoding = VtuEncoding::AppendedRaw;
  /// Zlib applies to AppendedRaw and Base64; with Ascii it is refused (InputError).
  VtuCompression compression = VtuCompression::None;
  /// zlib's level, 1 (fastest) to 9 (smallest).
  int compression_level = 1;
  /// Called with the fraction written so far, in [0, 1], every few percent and at the end.
  /// May throw to cancel the write (the target file is then left untouched).
  std::function<void(double)> progress;
};

/// Writes `mesh` to `path` as a .vtu (header_type UInt64, native byte order). The file
/// appears whole or not at all (AtomicOutputFile). Throws FileError when the file cannot be
/// written, dfn::kernel::InputError when the mesh's arrays are inconsistent (sizes, offsets).
void write_vtu(const Mesh& mesh, const std::string& path, const VtuWriteOptions& options = {});

/// Writes the same bytes as write_vtu to a stream (for in-memory round trips). Throws
/// FileError when the stream fails.
void write_vtu(const Mesh& mesh, std::ostream& out, const VtuWriteOptions& options = {});

/// Reads a .vtu file. Throws FileError when it cannot be opened, ParseError (file, line or byte
/// offset, what is wrong) when its content is not a .vtu dfnkit can read. The result
/// satisfies Mesh::is_valid().
Mesh read_vtu(const std::string& path);

/// Reads a .vtu held in memory; `name` is the file name used in error messages.
Mesh read_vtu_buffer(std::string_view data, const std::string& name);

}  // namespace dfn::io
