#pragma once
// Private to the mesher (not installed): an array indexed by node, rib, face or polyhedron
// whose entries default to one value and are reset in time proportional to the entries set,
// so that per-fracture scratch costs what the fracture touches, not the skeleton's size.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "dfnkit/mesher/skeleton_mesh.h"

namespace dfn::mesher::detail {

template <class T>
class SparseArray {
 public:
  explicit SparseArray(T fallback = T{}) : fallback_(fallback) {}
  /// The value at i (the default when never set since the last clear, or beyond the size).
  T operator[](Index i) const { return std::size_t(i) < values_.size() ? values_[std::size_t(i)] : fallback_; }
  void set(Index i, T x) {
    const std::size_t k = std::size_t(i);
    if (k >= values_.size()) {
      if (x == fallback_) return;
      values_.resize(std::max(k + 1, 2 * values_.size()), fallback_);  // amortised growth
    }
    if (values_[k] == fallback_ && x != fallback_) touched_.push_back(i);
    values_[k] = x;
  }
  /// Every entry back to the default, in time proportional to the entries set.
  void clear() {
    for (Index i : touched_) values_[std::size_t(i)] = fallback_;
    touched_.clear();
  }
  const T& fallback() const { return fallback_; }

 private:
  std::vector<T> values_;
  std::vector<Index> touched_;
  T fallback_;
};

}  // namespace dfn::mesher::detail
