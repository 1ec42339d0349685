#pragma once
// What the .vtu reader and writer share: DataArray scalar types, VTK's wedge order, the
// quoting of values in messages. Private to dfnkit::converters.

#include <array>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>

namespace dfn::io::detail {

// A VTK wedge lists its first triangle the other way round from a Gmsh prism (mesh.h's
// order); the permutation is its own inverse.
inline constexpr std::array<int, 6> kPrismVtk = {0, 2, 1, 3, 5, 4};

// Scalar types of DataArrays.

enum class Scalar : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

struct ScalarInfo {
  const char* name;
  int size;
  bool is_float;
};
inline constexpr ScalarInfo kScalar[] = {
    {"Int8", 1, false},   {"UInt8", 1, false},  {"Int16", 2, false},   {"UInt16", 2, false},
    {"Int32", 4, false},  {"UInt32", 4, false}, {"Int64", 8, false},   {"UInt64", 8, false},
    {"Float32", 4, true}, {"Float64", 8, true},
};
inline const ScalarInfo& info(Scalar s) { return kScalar[int(s)]; }

inline bool scalar_from_name(std::string_view name, Scalar& out) {
  for (int i = 0; i < int(std::size(kScalar)); ++i)
    if (name == kScalar[i].name) return out = Scalar(i), true;
  return false;
}

// A value from a file, quoted for a message: at most 40 characters, non-printables as '?'.
inline std::string quoted(std::string_view s) {
  std::string q = "\"";
  for (std::size_t i = 0; i < s.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    q += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
  }
  if (s.size() > 40) q += "...";
  return q + "\"";
}

// XML's whitespace.
inline bool is_xml_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

}  // namespace dfn::io::detail
