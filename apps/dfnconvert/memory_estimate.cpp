#include "memory_estimate.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "dfnkit/io/box.h"
#include "dfnkit/kernel/error.h"

namespace dfnconvert {

namespace {
// The growth of the peak resident memory per coarse cell of `mesh` on the example network
// (two crossing fractures) between two box sizes, rounded up by a quarter:
// docs/benchmarks.md, "Memory per coarse cell", has the command and the measures.
constexpr std::int64_t kMesherBytesPerHexahedron = 2300;   // measured 1830 (40^3 -> 50^3)
constexpr std::int64_t kMesherBytesPerTetrahedron = 900;   // measured 725 (30^3 -> 40^3 x 6)
constexpr std::int64_t kMesherBytesPerPrism = 1600;        // measured 1250
constexpr std::int64_t kMesherBytesPerPyramid = 1300;      // measured 1015
}  // namespace

std::int64_t box_mesh_bytes(std::int64_t hex_cells, dfn::CellType type) {
  const std::int64_t per_hex = dfn::io::box_cells_per_hexahedron(type);
  const std::int64_t corners = dfn::cell_node_count(type);
  // Per cell: type (1), offset (8), corners (8 each), physical and entity (4 + 4), coarse id (8).
  const std::int64_t per_cell = 1 + 8 + 8 * corners + 4 + 4 + 8;
  // About one grid node per hexahedral cell (24 bytes), plus pyramid centres.
  const std::int64_t nodes = hex_cells * (type == dfn::CellType::Pyramid ? 2 : 1);
  return hex_cells * per_hex * per_cell + nodes * 24;
}

std::int64_t mesher_bytes(std::int64_t coarse_cells, dfn::CellType type) {
  // A hexahedron is cut into more tetrahedra than a tetrahedron.
  std::int64_t per_cell = 0;
  switch (type) {
    case dfn::CellType::Hexahedron: per_cell = kMesherBytesPerHexahedron; break;
    case dfn::CellType::Prism: per_cell = kMesherBytesPerPrism; break;
    case dfn::CellType::Pyramid: per_cell = kMesherBytesPerPyramid; break;
    default: per_cell = kMesherBytesPerTetrahedron; break;
  }
  return coarse_cells * per_cell;
}

std::optional<std::int64_t> available_memory() {
  std::ifstream f("/proc/meminfo");
  std::string line;
  while (std::getline(f, line)) {  // bounded: the file's lines
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream s(line.substr(13));
    std::int64_t kb = -1;
    s >> kb;
    if (kb >= 0) return kb * 1024;
  }
  return std::nullopt;
}

std::int64_t parse_memory_size(const std::string& text, const char* option) {
  std::size_t used = 0;
  double v = -1;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  double scale = 1;
  const std::string unit = text.substr(used);
  if (unit == "K" || unit == "k") scale = 1024.0;
  else if (unit == "M") scale = 1024.0 * 1024;
  else if (unit == "G") scale = 1024.0 * 1024 * 1024;
  else if (unit == "T") scale = 1024.0 * 1024 * 1024 * 1024;
  else if (!unit.empty() || used == 0) v = -1;
  if (!(v >= 0) || !std::isfinite(v * scale) || v * scale > 9e18)
    throw CLI::ValidationError(option, "'" + text + "' is not a size (bytes, or a number with K, M, G or T)");
  return std::int64_t(v * scale);
}

std::string memory_text(std::int64_t bytes) {
  const char* units[] = {"bytes", "KB", "MB", "GB", "TB"};
  double v = double(bytes);
  int u = 0;
  while (v >= 1024 && u < 4) {  // bounded: 4 units
    v /= 1024;
    ++u;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", v, units[u]);
  return buf;
}

void check_memory(std::int64_t needed, const std::string& what, const std::string& max_memory) {
  std::int64_t limit = 0;
  std::string source;
  if (!max_memory.empty()) {
    limit = parse_memory_size(max_memory, "--max-memory");
    source = "the --max-memory limit";
  } else if (const auto avail = available_memory()) {
    limit = *avail;
    source = "the memory available (MemAvailable in /proc/meminfo)";
  } else {
    return;
  }
  if (needed <= limit) return;
  throw dfn::kernel::InputError(what + " needs about " + memory_text(needed) + " (an estimate), more than " + source +
                                ", " + memory_text(limit) + "; use fewer cells, or --max-memory SIZE to set the limit");
}

}  // namespace dfnconvert
