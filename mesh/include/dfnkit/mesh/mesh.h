#pragma once
/// \file mesh.h
/// The in-memory mesh every reader fills, every writer takes and the mesher builds: flat arrays
/// of indices, first-order cells of any dimension, physical groups, and the per-cell data that
/// two-scale solvers need (coarse_id). Readers keep the file's node and element tags so that a
/// round trip is exact; writers that need contiguous tags renumber on output.

#include <cstdint>
#include <string>
#include <vector>

#include "dfnkit/kernel/point.h"
#include "dfnkit/mesh/cell_type.h"

namespace dfn {

using dfn::kernel::Point3;

/// A named physical group (Gmsh's "physical name"): dimension, tag, name.
struct PhysicalGroup {
  int dim = 0;
  int tag = 0;
  std::string name;
  friend bool operator==(const PhysicalGroup&, const PhysicalGroup&) = default;
};

/// A mesh as flat arrays. Cell c has type cell_types[c] and nodes
/// cell_nodes[cell_offsets[c] .. cell_offsets[c+1]) as 0-based indices into `nodes`.
struct Mesh {
  std::vector<Point3> nodes;
  /// File tag of each node (Gmsh node tags, not necessarily contiguous). Empty = 1..N.
  std::vector<std::int64_t> node_tags;

  std::vector<CellType> cell_types;
  std::vector<std::int64_t> cell_offsets{0};  ///< size = cell count + 1
  std::vector<std::int64_t> cell_nodes;
  /// File tag of each cell. Empty = 1..M.
  std::vector<std::int64_t> cell_tags;
  /// Physical tag of each cell (0 = none). Always sized like cell_types.
  std::vector<int> cell_physical;
  /// Elementary entity tag of each cell (Gmsh's geometrical entity). Always sized.
  std::vector<int> cell_entity;
  /// Coarse element of each cell (0-based), -1 when unknown. Empty when the mesh has none.
  std::vector<std::int64_t> cell_coarse_id;

  std::vector<PhysicalGroup> physical_groups;

  std::size_t cell_count() const { return cell_types.size(); }
  std::size_t node_count() const { return nodes.size(); }
  /// Nodes of cell c as a pointer and a count.
  const std::int64_t* cell(std::size_t c) const { return cell_nodes.data() + cell_offsets[c]; }
  int cell_size(std::size_t c) const { return int(cell_offsets[c + 1] - cell_offsets[c]); }

  /// Appends a cell; `nodes` has cell_node_count(type) 0-based indices.
  void add_cell(CellType type, const std::int64_t* nodes, int physical = 0, int entity = 0,
                std::int64_t tag = -1, std::int64_t coarse_id = -1);

  /// Tag of node i / cell c, as the file had it or 1-based when the file gave none.
  std::int64_t node_tag(std::size_t i) const { return node_tags.empty() ? std::int64_t(i) + 1 : node_tags[i]; }
  std::int64_t cell_tag(std::size_t c) const { return cell_tags.empty() ? std::int64_t(c) + 1 : cell_tags[c]; }

  /// Consistency of the arrays: sizes agree, offsets increase by cell_node_count(type), node
  /// indices in range, tags unique and positive, coordinates finite, physical groups unique
  /// per (dim, tag). On failure returns false and, when `why` is given, says what is wrong.
  bool is_valid(std::string* why = nullptr) const;

  /// Exact equality of everything (coordinates compared bit for bit via ==).
  friend bool operator==(const Mesh&, const Mesh&) = default;
};

}  // namespace dfn
