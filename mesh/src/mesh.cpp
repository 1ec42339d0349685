#include "dfnkit/mesh/mesh.h"

#include <cmath>
#include <set>
#include <unordered_set>
#include <utility>

namespace dfn {

void Mesh::add_cell(CellType type, const std::int64_t* n, int physical, int entity,
                    std::int64_t tag, std::int64_t coarse_id) {
  const std::size_t c = cell_types.size();
  cell_types.push_back(type);
  cell_nodes.insert(cell_nodes.end(), n, n + cell_node_count(type));
  cell_offsets.push_back(std::int64_t(cell_nodes.size()));
  cell_physical.push_back(physical);
  cell_entity.push_back(entity);
  if (tag > 0 || !cell_tags.empty()) {
    if (cell_tags.empty())
      for (std::size_t i = 0; i < c; ++i) cell_tags.push_back(std::int64_t(i) + 1);
    cell_tags.push_back(tag > 0 ? tag : std::int64_t(c) + 1);
  }
  if (coarse_id >= 0 || !cell_coarse_id.empty()) {
    if (cell_coarse_id.empty()) cell_coarse_id.assign(c, -1);
    cell_coarse_id.push_back(coarse_id);
  }
}

bool Mesh::is_valid(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  const std::size_t n = nodes.size(), m = cell_types.size();
  if (!node_tags.empty() && node_tags.size() != n) return fail("node_tags size differs from node count");
  if (cell_offsets.size() != m + 1 || cell_offsets[0] != 0) return fail("cell_offsets size or start is wrong");
  if (cell_physical.size() != m || cell_entity.size() != m) return fail("cell_physical/cell_entity size differs from cell count");
  if (!cell_tags.empty() && cell_tags.size() != m) return fail("cell_tags size differs from cell count");
  if (!cell_coarse_id.empty() && cell_coarse_id.size() != m) return fail("cell_coarse_id size differs from cell count");
  for (std::size_t i = 0; i < n; ++i)
    if (!dfn::kernel::is_finite(nodes[i])) return fail("node " + std::to_string(node_tag(i)) + " has a non-finite coordinate");
  for (std::size_t c = 0; c < m; ++c) {
    if (cell_offsets[c + 1] - cell_offsets[c] != cell_node_count(cell_types[c]))
      return fail("cell " + std::to_string(cell_tag(c)) + " has the wrong number of nodes");
    for (const std::int64_t* p = cell(c); p != cell(c) + cell_size(c); ++p)
      if (*p < 0 || std::size_t(*p) >= n) return fail("cell " + std::to_string(cell_tag(c)) + " refers to a node index out of range");
  }
  if (cell_offsets[m] != std::int64_t(cell_nodes.size())) return fail("cell_nodes size differs from the last offset");
  {
    std::unordered_set<std::int64_t> seen;
    seen.reserve(node_tags.size());
    for (std::int64_t t : node_tags)
      if (t <= 0 || !seen.insert(t).second) return fail("node tag " + std::to_string(t) + " is not positive or not unique");
    seen.clear();
    for (std::int64_t t : cell_tags)
      if (t <= 0 || !seen.insert(t).second) return fail("element tag " + std::to_string(t) + " is not positive or not unique");
  }
  std::set<std::pair<int, int>> groups;
  for (const PhysicalGroup& g : physical_groups)
    if (g.dim < 0 || g.dim > 3 || !groups.insert({g.dim, g.tag}).second)
      return fail("physical group (" + std::to_string(g.dim) + ", " + std::to_string(g.tag) + ") is duplicated or has a bad dimension");
  return true;
}

}  // namespace dfn
