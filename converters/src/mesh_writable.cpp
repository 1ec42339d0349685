#include "mesh_writable.h"

#include <cstdint>

#include "dfnkit/kernel/error.h"

namespace dfn::io::detail {

void reject_unwritable(const char* format, const std::string& why) {
  throw dfn::kernel::InputError(std::string("cannot write the mesh as ") + format + ": " + why);
}

void check_writable(const Mesh& m, const char* format) {
  const std::size_t n = m.node_count(), c = m.cell_count();
  auto bad = [format](const std::string& why) { reject_unwritable(format, why); };
  if (m.cell_offsets.size() != c + 1 || m.cell_offsets[0] != 0) bad("cell_offsets does not have cell count + 1 entries starting at 0");
  if (m.cell_physical.size() != c || m.cell_entity.size() != c) bad("cell_physical or cell_entity is not sized like the cells");
  if (!m.cell_tags.empty() && m.cell_tags.size() != c) bad("cell_tags is not sized like the cells");
  if (!m.cell_coarse_id.empty() && m.cell_coarse_id.size() != c) bad("cell_coarse_id is not sized like the cells");
  if (!m.node_tags.empty() && m.node_tags.size() != n) bad("node_tags is not sized like the nodes");
  if (std::int64_t(m.cell_nodes.size()) != m.cell_offsets[c]) bad("cell_nodes does not end at the last offset");
  for (std::size_t i = 0; i < c; ++i)
    if (m.cell_offsets[i + 1] - m.cell_offsets[i] != cell_node_count(m.cell_types[i]))
      bad("cell " + std::to_string(i) + " does not have the node count of its type");
  for (std::int64_t v : m.cell_nodes)
    if (v < 0 || std::uint64_t(v) >= n) bad("a cell refers to node index " + std::to_string(v) + " (" + std::to_string(n) + " nodes)");
}

}  // namespace dfn::io::detail
