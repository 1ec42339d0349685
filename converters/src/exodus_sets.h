#pragma once
// The side sets and node sets of an Exodus II file, computed from a mesh's physical groups
// (which groups get which set: dfnkit/io/exodus.h). Private to dfnkit::converters.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dfnkit/io/mesh.h"

namespace dfn::io::detail {

/// One side set or node set. Side sets: `entries` are 1-based Exodus element numbers and
/// `sides` their 1-based Exodus side numbers; node sets: `entries` are 1-based node numbers
/// (ascending) and `sides` is empty.
struct ExodusSet {
  std::int64_t id = 0;
  std::string name;
  std::vector<std::int64_t> entries;
  std::vector<std::int64_t> sides;
};

struct ExodusSets {
  std::vector<ExodusSet> side_sets;
  std::vector<ExodusSet> node_sets;
};

/// The sets of `m`, for its named groups (a name that is not only spaces, not the group's
/// default_block_name, with a nonzero tag: the groups the reader takes back from the blocks).
/// `element_number[c]` is the 1-based Exodus number of cell c (the writer
/// numbers cells block after block). Linear in the cells: the faces the side sets need are
/// found by hashing their sorted nodes, then every face of every volume cell is looked up once.
ExodusSets make_exodus_sets(const Mesh& m, const std::vector<std::int64_t>& element_number);

/// The name of a block whose physical tag has no named group; the reader takes no group from
/// it.
std::string default_block_name(int dim, int tag);

/// Exodus' side numbering: the local corners (0-based, in Exodus' order) of side `side`
/// (1-based) of a volume cell type, empty for a side it does not have or another type.
std::span<const std::uint8_t> exodus_side_corners(CellType t, int side);

}  // namespace dfn::io::detail
