#pragma once
// The .msh reader's tag containers, and the huge-page hint for its large arrays. Private to
// dfnkit::converters.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <sys/mman.h>

#include "msh_common.h"

namespace dfn::io::detail {

// Large arrays about to be filled: ask Linux for transparent huge pages, which cuts the page
// faults of their first touch (the main system-time cost of reading a large mesh) about
// 500-fold. A hint; nothing changes where it is not supported.

template <class T>
void advise_huge_pages(const std::vector<T>& v) {
#if defined(MADV_HUGEPAGE)
  const std::size_t bytes = v.capacity() * sizeof(T);
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  if (bytes < 4 * kHuge) return;
  const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t b = (start + kHuge - 1) & ~(kHuge - 1), e = (start + bytes) & ~(kHuge - 1);
  if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)v;
#endif
}

template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v);
}

// Tag -> 0-based index. Tags below a bound proportional to the count live in a dense array;
// larger ones in an open-addressing hash table. No allocation per insert (amortized).

class TagIndex {
 public:
  /// count: expected number of tags; max_hint: the largest tag the file's header claims
  /// (0 when unknown). Both only size the dense part; any tag works.
  void reset(u64 count, u64 max_hint) {
    u64 cap = 2 * count + 1024;
    if (max_hint > 0 && max_hint < cap) cap = max_hint + 1;
    if (count >= std::numeric_limits<u32>::max()) cap = 0;  // indices would not fit: hash only
    dense_.clear();
    reserve_huge(dense_, std::size_t(cap));
    dense_.resize(std::size_t(cap), 0);
    keys_.clear();
    vals_.clear();
    used_ = 0;
  }

  /// False when `tag` is already present. Precondition: tag >= 1, index >= 0.
  bool insert(i64 tag, i64 index) {
    if (u64(tag) < dense_.size()) {
      u32& slot = dense_[std::size_t(tag)];
      if (slot != 0) return false;
      slot = u32(index + 1);
      return true;
    }
    if (2 * (used_ + 1) > keys_.size()) grow();
    std::size_t h = slot_of(tag);
    while (keys_[h] != 0) {
      if (keys_[h] == tag) return false;
      h = (h + 1) & (keys_.size() - 1);
    }
    keys_[h] = tag;
    vals_[h] = index;
    ++used_;
    return true;
  }

  /// The index of `tag`, or -1.
  i64 find(i64 tag) const {
    if (u64(tag) < dense_.size()) return i64(dense_[std::size_t(tag)]) - 1;
    if (keys_.empty() || tag <= 0) return -1;
    std::size_t h = slot_of(tag);
    while (keys_[h] != 0) {
      if (keys_[h] == tag) return vals_[h];
      h = (h + 1) & (keys_.size() - 1);
    }
    return -1;
  }

 private:
  std::size_t slot_of(i64 tag) const {
    return std::size_t((u64(tag) * 0x9E3779B97F4A7C15ull) >> (64 - shift_));
  }
  void grow() {
    std::vector<i64> old_keys = std::move(keys_), old_vals = std::move(vals_);
    const std::size_t cap = old_keys.empty() ? 64 : 2 * old_keys.size();
    shift_ = std::countr_zero(cap);
    keys_.assign(cap, 0);
    vals_.assign(cap, -1);
    for (std::size_t i = 0; i < old_keys.size(); ++i) {
      if (old_keys[i] == 0) continue;
      std::size_t h = slot_of(old_keys[i]);
      while (keys_[h] != 0) h = (h + 1) & (cap - 1);
      keys_[h] = old_keys[i];
      vals_[h] = old_vals[i];
    }
  }

  std::vector<u32> dense_;        // index + 1 of tag t at [t]; 0 = absent
  std::vector<i64> keys_, vals_;  // key 0 = empty slot (tags are >= 1)
  std::size_t used_ = 0;
  int shift_ = 6;
};

// Tags in file order, stored only once they stop being 1, 2, 3, ... (the common case needs
// no array at all, and Mesh wants "empty" for exactly that case).
class TagList {
 public:
  void reserve(u64 n) { reserve_ = n; }
  void push_back(i64 tag) {
    if (identity_ && tag == i64(size_) + 1) {
      ++size_;
      return;
    }
    if (identity_) {  // materialize 1..size_ first
      identity_ = false;
      reserve_huge(tags_, std::max<u64>(reserve_, size_ + 1));
      for (u64 i = 0; i < size_; ++i) tags_.push_back(i64(i) + 1);
    }
    tags_.push_back(tag);
    ++size_;
  }
  u64 size() const { return size_; }
  i64 operator[](u64 i) const { return identity_ ? i64(i) + 1 : tags_[std::size_t(i)]; }
  /// The Mesh form: empty when the tags are 1..N.
  std::vector<i64> take() { return std::move(tags_); }

 private:
  std::vector<i64> tags_;
  u64 size_ = 0, reserve_ = 0;
  bool identity_ = true;
};

}  // namespace dfn::io::detail
