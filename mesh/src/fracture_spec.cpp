#include "dfnkit/mesh/fracture_spec.h"

#include <algorithm>
#include <cctype>

#include "dfnkit/kernel/check.h"

namespace dfn {

const char* to_string(FractureLimit limit) {
  switch (limit) {
    case FractureLimit::Recovered:
      return "recovered";
    case FractureLimit::Extended:
      return "extended";
    case FractureLimit::Truncated:
      return "truncated";
  }
  return "?";
}

std::optional<FractureLimit> parse_fracture_limit(std::string_view text) {
  std::string s(text);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  // The thesis spells them with a leading E ("Erecovered").
  if (s.size() > 1 && s[0] == 'e') {
    const std::string rest = s.substr(1);
    if (rest == "recovered" || rest == "extended" || rest == "truncated") s = rest;
  }
  if (s == "recovered") return FractureLimit::Recovered;
  if (s == "extended") return FractureLimit::Extended;
  if (s == "truncated") return FractureLimit::Truncated;
  return std::nullopt;
}

int default_material_id(int index) {
  DFN_PRECONDITION(index >= 0 && index <= kMaxFractureIndex, "fracture index in range");
  return 100 + index;
}

kernel::FracturePolygon validated_polygon(const FractureSpec& spec) {
  if (spec.polygon) return *spec.polygon;
  return kernel::FracturePolygon(spec.corners);
}

}  // namespace dfn
