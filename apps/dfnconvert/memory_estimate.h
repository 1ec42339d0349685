#pragma once
// The memory a mesh run will need, estimated before anything large is allocated, and the
// memory the machine has: a run that would exhaust it is refused with a message instead of
// swapping for minutes and being killed.

#include <cstdint>
#include <optional>
#include <string>

#include "dfnkit/mesh/cell_type.h"

namespace dfnconvert {

/// Bytes of a generated box of `hex_cells` hexahedral cells, each split into `type` cells:
/// the Mesh arrays (nodes, connectivity, offsets, tags, coarse ids).
std::int64_t box_mesh_bytes(std::int64_t hex_cells, dfn::CellType type);

/// Bytes the two-scale mesher needs for `coarse_cells` coarse 3D cells of `type` (its
/// skeleton, the polyhedra and the fine mesh), from measured peaks per coarse cell
/// (docs/benchmarks.md, "Memory per coarse cell"); fractures add to it.
std::int64_t mesher_bytes(std::int64_t coarse_cells, dfn::CellType type);

/// MemAvailable of /proc/meminfo in bytes, or nullopt when it cannot be read.
std::optional<std::int64_t> available_memory();

/// "12K", "300M", "8G", "1.5T" or plain bytes (powers of 1024). Throws
/// CLI::ValidationError naming `option` otherwise.
std::int64_t parse_memory_size(const std::string& text, const char* option);

/// "1.2 GB" (powers of 1024, one decimal).
std::string memory_text(std::int64_t bytes);

/// Throws InputError when `needed` exceeds `max_memory` (the --max-memory text; empty: the
/// available memory, unchecked when it cannot be read). `what` says what needs it.
void check_memory(std::int64_t needed, const std::string& what, const std::string& max_memory);

}  // namespace dfnconvert
