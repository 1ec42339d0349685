#include "dfnkit/mesh/group_names.h"

#include <algorithm>
#include <charconv>

namespace dfn {

namespace {

std::optional<int> parse_index(std::string_view s) {
  if (s.empty() || s.size() > 9) return std::nullopt;
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// The prefixes and suffix of each scheme.
struct Scheme {
  std::string_view surface, boundary_prefix, boundary_suffix, intersection;
};
constexpr Scheme kDfnkit{"fracture_", "fracture_", "_boundary", "intersection_"};
constexpr Scheme kDfnmesh{"Fracture", "BCfrac", "", "fracIntersection_"};
const Scheme& scheme(GroupNames n) { return n == GroupNames::Dfnmesh ? kDfnmesh : kDfnkit; }

}  // namespace

const char* to_string(GroupNames n) { return n == GroupNames::Dfnmesh ? "dfnmesh" : "dfnkit"; }

std::optional<GroupNames> parse_group_names(std::string_view text) {
  if (text == "dfnkit") return GroupNames::Dfnkit;
  if (text == "dfnmesh") return GroupNames::Dfnmesh;
  return std::nullopt;
}

std::string fracture_surface_name(int index, GroupNames names) {
  return std::string(scheme(names).surface) + std::to_string(index);
}

std::string fracture_boundary_name(int index, GroupNames names) {
  const Scheme& s = scheme(names);
  return std::string(s.boundary_prefix) + std::to_string(index) + std::string(s.boundary_suffix);
}

std::string intersection_name(int i, int j, GroupNames names) {
  return std::string(scheme(names).intersection) + std::to_string(i) + "_" + std::to_string(j);
}

std::string volume_group_name(int tag) { return tag == 1 ? kMatrixGroup : "volume_" + std::to_string(tag); }

std::string coarse_element_name(std::int64_t k) { return "c" + std::to_string(k); }

GroupKind classify_group(std::string_view name, GroupNames names) {
  if (name == kSkeletonGroup) return {GroupKind::Skeleton, -1, -1};
  const Scheme& s = scheme(names);
  const auto starts = [&](std::string_view p) { return name.substr(0, p.size()) == p; };
  const auto ends = [&](std::string_view p) {
    return name.size() >= p.size() && name.substr(name.size() - p.size()) == p;
  };
  // dfnkit's surface prefix is also its boundary prefix: test the boundary (longer) first.
  const std::size_t bp = s.boundary_prefix.size(), bs = s.boundary_suffix.size();
  if (starts(s.boundary_prefix) && ends(s.boundary_suffix) && name.size() > bp + bs &&
      (bs > 0 || s.boundary_prefix != s.surface)) {
    if (auto i = parse_index(name.substr(bp, name.size() - bp - bs))) return {GroupKind::Boundary, *i, -1};
    if (bs > 0) return {};
  }
  if (starts(s.surface)) {
    if (auto i = parse_index(name.substr(s.surface.size()))) return {GroupKind::Surface, *i, -1};
    return {};
  }
  if (starts(s.intersection)) {
    const std::string_view rest = name.substr(s.intersection.size());
    const std::size_t u = rest.find('_');
    if (u == std::string_view::npos) return {};
    const auto a = parse_index(rest.substr(0, u)), b = parse_index(rest.substr(u + 1));
    if (!a || !b) return {};
    return {GroupKind::Intersection, std::min(*a, *b), std::max(*a, *b)};
  }
  return {};
}

}  // namespace dfn
