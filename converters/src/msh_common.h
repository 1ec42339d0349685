#pragma once
// What the .msh reader and writer share. Private to dfnkit::converters.

#include <cstdint>
#include <limits>
#include <string>

#include "dfnkit/io/mesh.h"

namespace dfn::io::detail {

using i64 = std::int64_t;
using u64 = std::uint64_t;
using i32 = std::int32_t;
using u32 = std::uint32_t;

static_assert(sizeof(Point3) == 3 * sizeof(double), "Point3 must be three packed doubles");
static_assert(std::numeric_limits<double>::is_iec559, "IEEE doubles are assumed");

constexpr i64 kInt32Max = std::numeric_limits<i32>::max();
constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53

/// One key per Gmsh entity (dimension, tag).
inline u64 entity_key(int dim, int tag) { return (u64(u32(dim)) << 32) | u64(u32(tag)); }

/// "(dim, tag)", for messages. (Appended piece by piece: "(" + ... draws a false -Wrestrict
/// warning from GCC 12 once inlined.)
inline std::string dim_tag(int dim, i64 tag) {
  std::string s = "(";
  s += std::to_string(dim);
  s += ", ";
  s += std::to_string(tag);
  s += ")";
  return s;
}

}  // namespace dfn::io::detail
