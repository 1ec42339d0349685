#pragma once
/// \file mesh_io.h
/// One entry point for every mesh format: detect, read, write.

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "dfnkit/io/mesh.h"
#include "dfnkit/io/vtu.h"

namespace dfn::io {

/// The mesh file formats dfnkit reads and writes.
enum class MeshFormat {
  Msh22,
  Msh41,
  Vtu,
  Exodus,
  VtkLegacy,  ///< legacy .vtk: written only (vtk_legacy.h)
};

const char* to_string(MeshFormat f);

/// The format named by a --format value: "msh22", "msh41" (or "msh"), "vtu", "exo", "vtk".
/// Returns nullopt for anything else.
std::optional<MeshFormat> parse_mesh_format(std::string_view name);

/// The format an output file name asks for: .msh -> Msh41, .vtu -> Vtu, .exo/.e/.ex2 ->
/// Exodus, .vtk -> VtkLegacy. Throws InputError naming the file for any other extension.
MeshFormat format_from_extension(const std::string& path);

/// The format of an existing file, from its first bytes ($MeshFormat, an XML VTKFile, a
/// netCDF or HDF5 signature). Throws FileError when unreadable, ParseError when unknown
/// (a legacy .vtk too: it is written, not read).
MeshFormat detect_format(const std::string& path);

/// Options of write_mesh. `binary` selects binary .msh; `ascii` selects ASCII VTU and ASCII
/// legacy .vtk (both are binary by default: VTU raw appended, .vtk big-endian BINARY).
/// `vtu_compression` applies to binary VTU. Exodus is always binary (netCDF).
struct MeshWriteOptions {
  MeshFormat format = MeshFormat::Msh41;
  bool binary = false;
  bool ascii = false;
  VtuCompression vtu_compression = VtuCompression::None;
  std::function<void(double)> progress;
  /// Threads of the .msh writer (0: all cores); the bytes are the same for any.
  int threads = 0;
};

/// Reads a mesh in any supported format (detected from the content).
Mesh read_mesh(const std::string& path, const std::function<void(double)>& progress = {});

/// Writes a mesh; the file appears whole or not at all.
void write_mesh(const Mesh& mesh, const std::string& path, const MeshWriteOptions& options);

}  // namespace dfn::io
