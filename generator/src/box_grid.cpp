#include "box_grid.h"

#include <algorithm>
#include <cmath>

namespace dfn::generator::detail {

BoxGrid::BoxGrid(const Box& extent, double cell_size) : extent_(extent) {
  std::size_t total = 1;
  for (int a = 0; a < 3; ++a) {
    const double width = extent.max[a] - extent.min[a];
    const double cells = cell_size > 0 ? std::floor(width / cell_size) : 1.0;
    n_[a] = int(std::clamp(cells, 1.0, double(kMaxCellsPerAxis)));
    cell_[a] = width / n_[a];
    total *= std::size_t(n_[a]);
  }
  cells_.resize(total);
}

std::int64_t BoxGrid::Range::cells() const {
  std::int64_t n = 1;
  for (int a = 0; a < 3; ++a) n *= hi[a] - lo[a] + 1;
  return n;
}

BoxGrid::Range BoxGrid::range(const Box& box) const {
  Range r{};
  for (int a = 0; a < 3; ++a) {
    const double lo = std::floor((box.min[a] - extent_.min[a]) / cell_[a]);
    const double hi = std::floor((box.max[a] - extent_.min[a]) / cell_[a]);
    r.lo[a] = int(std::clamp(lo, 0.0, double(n_[a] - 1)));
    r.hi[a] = int(std::clamp(hi, 0.0, double(n_[a] - 1)));
  }
  return r;
}

void BoxGrid::insert(const Box& box) {
  const auto id = std::uint32_t(stamp_.size());
  stamp_.push_back(0);
  const Range r = range(box);
  if (r.cells() > kMaxCells) {
    large_.push_back(id);
    return;
  }
  for (int k = r.lo[2]; k <= r.hi[2]; ++k)
    for (int j = r.lo[1]; j <= r.hi[1]; ++j)
      for (int i = r.lo[0]; i <= r.hi[0]; ++i) cells_[(std::size_t(k) * n_[1] + j) * n_[0] + i].push_back(id);
}

bool boxes_meet(const Box& a, const Box& b) {
  for (int k = 0; k < 3; ++k)
    if (a.max[k] < b.min[k] || b.max[k] < a.min[k]) return false;
  return true;
}

}  // namespace dfn::generator::detail
