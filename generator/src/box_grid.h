#pragma once
// The generator's spatial prefilter: a uniform grid of cells over a box, each cell listing
// the fractures whose (grown) bounding boxes meet it. Boxes reaching beyond the grid are
// clamped to its border cells, which keeps every overlap (clamping is monotone). A box that
// would cover more than kMaxCells cells goes to a short list of large fractures, tested
// against every query, so that a few domain-sized fractures do not fill the grid.

#include <cstdint>
#include <vector>

#include "dfnkit/mesh/fracture_spec.h"

namespace dfn::generator::detail {

class BoxGrid {
 public:
  static constexpr int kMaxCellsPerAxis = 64;
  static constexpr std::int64_t kMaxCells = 64;

  /// A grid over `extent` whose cells are about `cell_size` wide (at least one, at most
  /// kMaxCellsPerAxis per axis).
  BoxGrid(const Box& extent, double cell_size);

  /// Registers box number `id` (ids are 0, 1, 2, ... in insertion order).
  void insert(const Box& box);

  /// Calls visit(id) once for each registered box that may meet `box` (its cells, the large
  /// list), in increasing cell order; the caller applies the exact test. visit returns false
  /// to stop early.
  template <class Visit>
  void query(const Box& box, Visit visit);

 private:
  struct Range {
    int lo[3], hi[3];
    std::int64_t cells() const;
  };
  Range range(const Box& box) const;

  Box extent_;
  int n_[3];
  double cell_[3];
  std::vector<std::vector<std::uint32_t>> cells_;
  std::vector<std::uint32_t> large_;
  std::vector<std::uint64_t> stamp_;  // per box: the last query that visited it (64 bits: never wraps)
  std::uint64_t query_ = 0;
};

template <class Visit>
void BoxGrid::query(const Box& box, Visit visit) {
  ++query_;
  for (std::uint32_t id : large_)
    if (!visit(id)) return;
  const Range r = range(box);
  for (int k = r.lo[2]; k <= r.hi[2]; ++k)
    for (int j = r.lo[1]; j <= r.hi[1]; ++j)
      for (int i = r.lo[0]; i <= r.hi[0]; ++i)
        for (std::uint32_t id : cells_[(std::size_t(k) * n_[1] + j) * n_[0] + i]) {
          if (stamp_[id] == query_) continue;
          stamp_[id] = query_;
          if (!visit(id)) return;
        }
}

/// Do two closed boxes meet?
bool boxes_meet(const Box& a, const Box& b);

}  // namespace dfn::generator::detail
