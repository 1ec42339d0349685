#include "dfnkit/io/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>

#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/exodus.h"
#include "dfnkit/io/msh.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/io/vtk_legacy.h"
#include "dfnkit/io/vtu.h"

namespace dfn::io {

const char* to_string(MeshFormat f) {
  switch (f) {
    case MeshFormat::Msh22: return "msh22";
    case MeshFormat::Msh41: return "msh41";
    case MeshFormat::Vtu: return "vtu";
    case MeshFormat::Exodus: return "exo";
    case MeshFormat::VtkLegacy: return "vtk";
  }
  return "?";
}

std::optional<MeshFormat> parse_mesh_format(std::string_view name) {
  if (name == "msh22") return MeshFormat::Msh22;
  if (name == "msh41" || name == "msh") return MeshFormat::Msh41;
  if (name == "vtu") return MeshFormat::Vtu;
  if (name == "exo" || name == "exodus") return MeshFormat::Exodus;
  if (name == "vtk") return MeshFormat::VtkLegacy;
  return std::nullopt;
}

MeshFormat format_from_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == "msh") return MeshFormat::Msh41;
  if (ext == "vtu") return MeshFormat::Vtu;
  if (ext == "exo" || ext == "e" || ext == "ex2") return MeshFormat::Exodus;
  if (ext == "vtk") return MeshFormat::VtkLegacy;
  throw dfn::kernel::InputError(path + ": unknown mesh file extension '." + ext +
                                "' (use .msh, .vtu, .vtk or .exo, or give --format)");
}

MeshFormat detect_format(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path + ": cannot open: " + std::strerror(errno));
  char head[512] = {};
  in.read(head, sizeof head);
  const std::string_view h(head, std::size_t(in.gcount()));
  if (h.substr(0, 4) == "CDF\x01" || h.substr(0, 4) == "CDF\x02" || h.substr(0, 4) == "CDF\x05" ||
      h.substr(0, 4) == "\x89HDF")
    return MeshFormat::Exodus;
  std::size_t i = h.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 byte order mark, as read_msh accepts
  while (i < h.size() && std::isspace(static_cast<unsigned char>(h[i]))) ++i;
  const std::string_view rest = h.substr(i);
  if (rest.substr(0, 11) == "$MeshFormat") {
    // The version decides the flavour; the reader reads both, so either answer reads right.
    const std::string_view v = rest.substr(11, 8);
    return v.find("2.") != std::string_view::npos ? MeshFormat::Msh22 : MeshFormat::Msh41;
  }
  if (rest.substr(0, 5) == "<?xml" || rest.substr(0, 8) == "<VTKFile") return MeshFormat::Vtu;
  if (rest.substr(0, 14) == "# vtk DataFile")
    throw ParseError(path, 1, "a legacy VTK (.vtk) file: dfnkit writes these but reads .vtu (convert it with "
                              "ParaView or meshio)");
  throw ParseError(path, 0, "not a mesh file dfnkit reads (expected Gmsh .msh, VTK .vtu or Exodus II)");
}

Mesh read_mesh(const std::string& path, const std::function<void(double)>& progress) {
  switch (detect_format(path)) {
    case MeshFormat::Msh22:
    case MeshFormat::Msh41: {
      MshReadOptions o;
      o.progress = progress;
      return read_msh(path, o);
    }
    case MeshFormat::Vtu: return read_vtu(path);
    case MeshFormat::Exodus: return read_exodus(path);
    case MeshFormat::VtkLegacy: break;  // detect_format refuses it
  }
  throw FileError(path + ": unreachable format");
}

void write_mesh(const Mesh& mesh, const std::string& path, const MeshWriteOptions& options) {
  switch (options.format) {
    case MeshFormat::Msh22:
    case MeshFormat::Msh41: {
      MshWriteOptions o;
      o.version = options.format == MeshFormat::Msh22 ? MshVersion::V22 : MshVersion::V41;
      o.binary = options.binary;
      o.progress = options.progress;
      o.threads = options.threads;
      write_msh(mesh, path, o);
      return;
    }
    case MeshFormat::Vtu: {
      VtuWriteOptions o;
      o.encoding = options.ascii ? VtuEncoding::Ascii : VtuEncoding::AppendedRaw;
      o.compression = options.vtu_compression;
      o.progress = options.progress;
      write_vtu(mesh, path, o);
      return;
    }
    case MeshFormat::VtkLegacy: {
      VtkLegacyWriteOptions o;
      o.binary = !options.ascii;
      o.progress = options.progress;
      write_vtk_legacy(mesh, path, o);
      return;
    }
    case MeshFormat::Exodus: {
      // netCDF writes a seekable file: staged, then renamed onto the target (through a link)
      // or copied to "-" or a device.
      StagedOutput staged(path, true);
      write_exodus(mesh, staged.write_path());
      staged.commit();
      return;
    }
  }
}

}  // namespace dfn::io
