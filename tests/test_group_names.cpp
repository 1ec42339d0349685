// The group-name table (group_names.h) that the mesher writes and the checks read back.
#include <catch2/catch.hpp>

#include "dfnkit/mesh/group_names.h"

using namespace dfn;

TEST_CASE("every name a scheme writes is recognised by the same scheme, and only by it") {
  for (GroupNames n : {GroupNames::Dfnkit, GroupNames::Dfnmesh}) {
    INFO(to_string(n));
    const GroupNames other = n == GroupNames::Dfnkit ? GroupNames::Dfnmesh : GroupNames::Dfnkit;
    for (int i : {0, 7, 123456789}) {
      GroupKind g = classify_group(fracture_surface_name(i, n), n);
      CHECK(g.kind == GroupKind::Surface);
      CHECK(g.i == i);
      g = classify_group(fracture_boundary_name(i, n), n);
      CHECK(g.kind == GroupKind::Boundary);
      CHECK(g.i == i);
      CHECK(classify_group(fracture_surface_name(i, n), other).kind == GroupKind::Other);
      CHECK(classify_group(fracture_boundary_name(i, n), other).kind == GroupKind::Other);
    }
    const GroupKind x = classify_group(intersection_name(3, 12, n), n);
    CHECK(x.kind == GroupKind::Intersection);
    CHECK(x.i == 3);
    CHECK(x.j == 12);
    CHECK(classify_group(kSkeletonGroup, n).kind == GroupKind::Skeleton);
    CHECK(parse_group_names(to_string(n)) == n);
  }
}

TEST_CASE("the names are those of docs/mesher.md") {
  CHECK(fracture_surface_name(4, GroupNames::Dfnkit) == "fracture_4");
  CHECK(fracture_boundary_name(4, GroupNames::Dfnkit) == "fracture_4_boundary");
  CHECK(intersection_name(1, 2, GroupNames::Dfnkit) == "intersection_1_2");
  CHECK(fracture_surface_name(4, GroupNames::Dfnmesh) == "Fracture4");
  CHECK(fracture_boundary_name(4, GroupNames::Dfnmesh) == "BCfrac4");
  CHECK(intersection_name(1, 2, GroupNames::Dfnmesh) == "fracIntersection_1_2");
  CHECK(coarse_element_name(0) == "c0");
  CHECK(volume_group_name(1) == "matrix");
  CHECK(volume_group_name(5) == "volume_5");
}

TEST_CASE("names that only look like groups are Other") {
  for (const char* s : {"fracture_", "fracture__boundary", "fracture_x", "fracture_1_boundaryx", "fracture_1234567890",
                        "intersection_1", "intersection_a_2", "intersection_1_", "coarse_skeleton2", "matrix", ""})
    CHECK(classify_group(s, GroupNames::Dfnkit).kind == GroupKind::Other);
  for (const char* s : {"Fracture", "BCfrac", "BCfrac1x", "fracIntersection_1", "fracture_1"})
    CHECK(classify_group(s, GroupNames::Dfnmesh).kind == GroupKind::Other);
  // Ordered pair, whichever way round the name writes it.
  const GroupKind g = classify_group("intersection_9_2", GroupNames::Dfnkit);
  CHECK(g.kind == GroupKind::Intersection);
  CHECK(g.i == 2);
  CHECK(g.j == 9);
  CHECK_FALSE(parse_group_names("DFNKIT").has_value());
}
