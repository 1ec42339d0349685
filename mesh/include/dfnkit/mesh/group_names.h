#pragma once
/// \file group_names.h
/// The names of a two-scale mesh's physical groups (docs/mesher.md, output groups), written by
/// the mesher and read back by the checks from this one table: dfnkit's names, or the original
/// tool's (dfnMesh), which its NeoPZ-based consumers read.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dfn {

/// Which names the groups carry.
enum class GroupNames : std::uint8_t {
  Dfnkit,   ///< fracture_<i>, fracture_<i>_boundary, intersection_<i>_<j>, coarse_skeleton
  Dfnmesh,  ///< Fracture<i>, BCfrac<i>, fracIntersection_<i>_<j>, c<k> per coarse element
};

/// "dfnkit" or "dfnmesh".
const char* to_string(GroupNames n);
/// "dfnkit" or "dfnmesh" (exactly), else nullopt.
std::optional<GroupNames> parse_group_names(std::string_view text);

/// Names that both schemes share.
inline constexpr const char* kSkeletonGroup = "coarse_skeleton";      ///< faces between coarse elements
inline constexpr const char* kDomainBoundaryGroup = "domain_boundary";  ///< when the coarse mesh names none
inline constexpr const char* kMatrixGroup = "matrix";                 ///< volumes, when the coarse mesh names none

/// The surface group of fracture `index`.
std::string fracture_surface_name(int index, GroupNames names);
/// The boundary (edge) group of fracture `index`.
std::string fracture_boundary_name(int index, GroupNames names);
/// The intersection group of fractures i < j.
std::string intersection_name(int i, int j, GroupNames names);
/// A volume group of the coarse mesh's tag `tag` when the coarse mesh does not name it.
std::string volume_group_name(int tag);
/// dfnmesh's volume group of coarse element k (0-based).
std::string coarse_element_name(std::int64_t k);

/// What a group name says, in a scheme.
struct GroupKind {
  enum Kind { Other, Surface, Boundary, Intersection, Skeleton } kind = Other;
  int i = -1, j = -1;  ///< the fracture (Surface, Boundary), the pair i < j (Intersection)
};
/// Recognises the names above (indices of 1 to 9 digits); Other for anything else.
GroupKind classify_group(std::string_view name, GroupNames names);

}  // namespace dfn
