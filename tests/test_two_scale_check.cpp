// The two-scale mesh verifier on hand-built meshes: a 2x2x2 hexahedral coarse box and its
// Kuhn-split tetrahedral refinement, with fracture groups found independently (std::map of
// face keys and coordinate tests), then one mutation at a time, each failing as it should.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "dfnkit/io/box.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/mesh_check.h"
#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/kernel/error.h"
#include "support/test_io.h"

using namespace dfn::io;
using dfn::kernel::Point3;
namespace fs = std::filesystem;
using i64 = std::int64_t;

namespace {

constexpr int kF0 = 100, kF1 = 101, kB0 = 200, kB1 = 201, kX01 = 300, kDomain = 400, kSkeleton = 500;

fs::path scratch() {
  fs::path d = fs::path(DFNKIT_TEST_SCRATCH) / "two_scale_check";
  fs::create_directories(d);
  return d;
}

Mesh coarse_box() {
  BoxSpec s;
  s.min = {0, 0, 0};
  s.max = {1, 1, 1};
  s.cells = {2, 2, 2};
  s.type = CellType::Hexahedron;
  s.boundary_faces = true;
  return generate_box(s);
}

using Key = std::array<i64, 3>;
Key key(i64 a, i64 b, i64 c) {
  Key k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

// Every face of the tetrahedra, found with a std::map (independent of the checker's buckets).
std::map<Key, int> tet_faces(const Mesh& m) {
  std::map<Key, int> faces;
  static const int f[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    if (m.cell_types[c] != CellType::Tetrahedron) continue;
    const i64* n = m.cell(c);
    for (const auto& l : f) ++faces[key(n[l[0]], n[l[1]], n[l[2]])];
  }
  return faces;
}

// The fine mesh: the box [0,1]^3 cut into n^3 hexahedral cells (n even), each split into six
// tetrahedra; coarse element = the 2x2x2 coarse cell holding the tetrahedron. Groups:
// fracture 0 = z 0.5, fracture 1 = x 0.5, their perimeters, their intersection (x = z = 0.5),
// the skeleton (planes x, y, z = 0.5) and the domain boundary.
Mesh two_scale_box(int n) {
  BoxSpec s;
  s.min = {0, 0, 0};
  s.max = {1, 1, 1};
  s.cells = {n, n, n};
  s.type = CellType::Tetrahedron;
  s.boundary_faces = false;
  Mesh m = generate_box(s);
  const int h = n / 2;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const int hex = int(c / 6), i = hex % n, j = (hex / n) % n, k = hex / (n * n);
    const int coarse = i / h + 2 * (j / h + 2 * (k / h));
    m.cell_coarse_id[c] = coarse;
    m.cell_entity[c] = coarse + 1;
  }
  const auto& X = m.nodes;
  const auto all = [&](const Key& f, int axis, double v) {
    return X[std::size_t(f[0])][axis] == v && X[std::size_t(f[1])][axis] == v && X[std::size_t(f[2])][axis] == v;
  };
  std::set<std::pair<i64, i64>> edges0, edges1;
  std::vector<Key> tri0, tri1, skeleton, domain;
  for (const auto& [f, count] : tet_faces(m)) {
    if (all(f, 2, 0.5)) tri0.push_back(f);
    if (all(f, 0, 0.5)) tri1.push_back(f);
    if (all(f, 0, 0.5) || all(f, 1, 0.5) || all(f, 2, 0.5)) skeleton.push_back(f);
    for (int a = 0; a < 3; ++a)
      if (all(f, a, 0.0) || all(f, a, 1.0)) domain.push_back(f);
  }
  for (const Key& f : tri0)
    for (int e = 0; e < 3; ++e) edges0.insert({f[std::size_t(e)], f[std::size_t((e + 1) % 3)]} );
  for (const Key& f : tri1)
    for (int e = 0; e < 3; ++e) edges1.insert({f[std::size_t(e)], f[std::size_t((e + 1) % 3)]});
  const auto both = [&](const std::pair<i64, i64>& e, int axis, double v) {
    return X[std::size_t(e.first)][axis] == v && X[std::size_t(e.second)][axis] == v;
  };
  const auto add_tris = [&](const std::vector<Key>& t, int tag) {
    for (const Key& f : t) m.add_cell(CellType::Triangle, f.data(), tag, tag, -1, -1);
  };
  const auto add_line = [&](const std::pair<i64, i64>& e, int tag) {
    const i64 nn[2] = {e.first, e.second};
    m.add_cell(CellType::Line, nn, tag, tag, -1, -1);
  };
  add_tris(tri0, kF0);
  add_tris(tri1, kF1);
  for (const auto& e : edges0)
    if (both(e, 0, 0) || both(e, 0, 1) || both(e, 1, 0) || both(e, 1, 1)) add_line(e, kB0);
  for (const auto& e : edges1)
    if (both(e, 1, 0) || both(e, 1, 1) || both(e, 2, 0) || both(e, 2, 1)) add_line(e, kB1);
  for (const auto& e : edges0)  // sorted by node index: increasing y along x = z = 0.5
    if (both(e, 0, 0.5)) add_line(e, kX01);
  add_tris(domain, kDomain);
  add_tris(skeleton, kSkeleton);
  m.physical_groups = {{3, 1, "matrix"},
                       {2, kF0, "fracture_0"},
                       {2, kF1, "fracture_1"},
                       {1, kB0, "fracture_0_boundary"},
                       {1, kB1, "fracture_1_boundary"},
                       {1, kX01, "intersection_0_1"},
                       {2, kDomain, "domain_boundary"},
                       {2, kSkeleton, "coarse_skeleton"}};
  REQUIRE(m.is_valid());
  return m;
}

FractureList fractures_from_csv() {
  // One file per process: ctest runs the test cases of this program in parallel.
  const fs::path p = scratch() / ("two_fractures_" + std::to_string(::getpid()) + ".csv");
  dfn::test_io::spit(p.string(),
                     "0,0,0.5, 1,0,0.5, 1,1,0.5, 0,1,0.5\n"
                     "0.5,0,0, 0.5,1,0, 0.5,1,1, 0.5,0,1\n");
  FractureReadOptions o;
  o.default_limit = dfn::FractureLimit::Truncated;  // the checks below were written for it
  FractureList f = read_fractures(p.string(), o);
  REQUIRE(f.fractures.size() == 2);
  REQUIRE(f.fractures[0].index == 0);
  REQUIRE(f.fractures[1].index == 1);
  return f;
}

// The mesh without cell c.
Mesh without_cell(const Mesh& m, std::size_t drop) {
  Mesh r;
  r.nodes = m.nodes;
  r.physical_groups = m.physical_groups;
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    if (c != drop)
      r.add_cell(m.cell_types[c], m.cell(c), m.cell_physical[c], m.cell_entity[c], -1,
                 m.cell_coarse_id.empty() ? -1 : m.cell_coarse_id[c]);
  REQUIRE(r.is_valid());
  return r;
}

// Index of the k-th cell with this physical tag.
std::size_t nth_of_group(const Mesh& m, int tag, std::size_t k = 0) {
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    if (m.cell_physical[c] == tag && cell_dimension(m.cell_types[c]) < 3 && k-- == 0) return c;
  FAIL("no such cell");
  return 0;
}

bool has_problem(const TwoScaleCheckReport& r, const std::string& text) {
  return std::any_of(r.problems.begin(), r.problems.end(),
                     [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

struct Fixture {
  Mesh coarse = coarse_box();
  FractureList fractures = fractures_from_csv();
  TwoScaleCheckOptions options() const {
    TwoScaleCheckOptions o;
    o.coarse = &coarse;
    o.fractures = &fractures;
    return o;
  }
};

}  // namespace

TEST_CASE("a hand-built two-scale box passes every check, with the counts known beforehand") {
  Fixture fx;
  for (const int n : {2, 4}) {
    const Mesh fine = two_scale_box(n);
    const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
    INFO("n = " << n << "\n" << format_report(r));
    CHECK(r.ok());
    CHECK(r.problems.empty());
    CHECK(r.tetrahedra == std::size_t(6 * n * n * n));
    CHECK(r.inverted_tetrahedra == 0);
    CHECK(r.boundary_faces == std::size_t(6 * 2 * n * n));  // two triangles per grid square
    CHECK(r.interior_faces == (4 * r.tetrahedra - r.boundary_faces) / 2);
    CHECK(r.coarse_elements == 8);
    CHECK(r.empty_coarse_elements == 0);
    CHECK(r.worst_volume_relative_difference < 1e-12);
    CHECK(r.fine_volume == Approx(1.0));
    CHECK(r.coarse_volume == Approx(1.0));
    CHECK(r.skeleton_expected == std::size_t(3 * 2 * n * n));
    CHECK(r.skeleton_triangles == r.skeleton_expected);
    CHECK(r.boundary_groups == std::vector<std::string>{"domain_boundary"});
    REQUIRE(r.fractures.size() == 2);
    for (const auto& f : r.fractures) {
      CHECK(f.triangles == std::size_t(2 * n * n));
      CHECK(f.vertices == std::size_t((n + 1) * (n + 1)));
      CHECK(f.vertices_on_plane == f.vertices);
      CHECK(f.max_plane_distance == 0);
      CHECK(f.surface_boundary_edges == std::size_t(4 * n));
      CHECK(f.boundary_group_edges == std::size_t(4 * n));
    }
    REQUIRE(r.intersections.size() == 1);
    CHECK(r.intersections[0].edges == std::size_t(n));
    CHECK(r.intersections[0].is_simple_path());
    CHECK(r.unlisted_shared_edges == 0);
    CHECK_THAT(format_report(r), Catch::EndsWith("two-scale check: ok\n"));
    // The mesh-only run (no coarse mesh, no list) passes too.
    CHECK(check_two_scale_mesh(fine).ok());
  }
}

TEST_CASE("a flipped tetrahedron fails as inverted") {
  Fixture fx;
  Mesh fine = two_scale_box(2);
  std::swap(fine.cell_nodes[1], fine.cell_nodes[2]);  // tetrahedron 0
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.inverted_tetrahedra == 1);
  CHECK(has_problem(r, "tetrahedron 1 is inverted"));
  CHECK_THAT(format_report(r), Catch::EndsWith("two-scale check: FAILED\n"));
}

TEST_CASE("a missing tetrahedron (a hole) fails on volume, coarse boundary, skeleton and boundary") {
  Fixture fx;
  // Tetrahedron 0 = (0,0,0) (.5,0,0) (.5,.5,0) (.5,.5,.5): one face on z = 0 (domain boundary),
  // one on x = 0.5 (skeleton), two inside coarse element 0.
  const Mesh fine = without_cell(two_scale_box(2), 0);
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.volume_mismatches == 1);
  CHECK(r.worst_volume_element == 0);
  CHECK(r.worst_volume_relative_difference == Approx(1.0 / 6));
  CHECK(r.boundary_faces_off_coarse_boundary == 3);  // the two inner faces and the x = 0.5 one
  CHECK(r.boundary_missing == 3);
  CHECK(r.boundary_extra == 1);  // the z = 0 triangle bounds no tetrahedron any more
  CHECK(r.skeleton_extra == 1);  // the x = 0.5 face is on the boundary now
  CHECK(has_problem(r, "coarse element 0 has volume"));
  CHECK(has_problem(r, "lies on no boundary face of its coarse element 0"));
  // Without the coarse mesh the groups still see it.
  const TwoScaleCheckReport alone = check_two_scale_mesh(fine);
  CHECK_FALSE(alone.ok());
  CHECK(alone.boundary_missing == 3);
  CHECK(has_problem(alone, "is in no domain boundary group"));
}

TEST_CASE("a fracture vertex 1e-3 off its plane fails beyond tol_dist and passes within") {
  Fixture fx;
  Mesh fine = two_scale_box(2);
  const std::size_t v = 0 + 3 * (0 + 3 * 1);  // grid node (0, 0, 0.5)
  REQUIRE(fine.nodes[v] == Point3{0, 0, 0.5});
  fine.nodes[v].z += 1e-3;
  TwoScaleCheckOptions o;
  o.fractures = &fx.fractures;
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, o);
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  REQUIRE(r.fractures.size() == 2);
  CHECK(r.fractures[0].vertices_beyond_tol == 1);
  CHECK(r.fractures[0].vertices_on_plane == 8);
  CHECK(r.fractures[0].farthest_node == i64(v));
  CHECK(r.fractures[0].max_plane_distance == Approx(1e-3).epsilon(1e-9));
  CHECK(r.fractures[1].ok());
  CHECK(has_problem(r, "from the plane of fracture 0 (tol_dist 1e-04)"));
  o.tol_dist = 1e-2;
  const TwoScaleCheckReport loose = check_two_scale_mesh(fine, o);
  INFO(format_report(loose));
  CHECK(loose.ok());
  CHECK(loose.fractures[0].max_plane_distance == Approx(1e-3).epsilon(1e-9));
  // With the coarse mesh the moved node also leaves its coarse elements below z = 0.5.
  o.coarse = &fx.coarse;
  CHECK(check_two_scale_mesh(fine, o).vertices_outside_coarse > 0);
}

TEST_CASE("a fracture triangle removed leaves boundary edges missing and extra") {
  Fixture fx;
  const Mesh base = two_scale_box(2);
  const std::size_t c = nth_of_group(base, kF0, 0);
  // Expected: its edges on the square's perimeter leave the surface (extra in the group), its
  // other edges become boundary edges of the surface (missing from the group).
  const i64* n = base.cell(c);
  std::size_t on_perimeter = 0;
  for (int e = 0; e < 3; ++e) {
    const Point3 &a = base.nodes[std::size_t(n[e])], &b = base.nodes[std::size_t(n[(e + 1) % 3])];
    on_perimeter += (a.x == b.x && (a.x == 0 || a.x == 1)) || (a.y == b.y && (a.y == 0 || a.y == 1));
  }
  const Mesh fine = without_cell(base, c);
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  REQUIRE(r.fractures.size() == 2);
  CHECK(r.fractures[0].triangles == 7);
  CHECK(r.fractures[0].boundary_extra == on_perimeter);
  CHECK(r.fractures[0].boundary_missing == 3 - on_perimeter);
  CHECK(r.fractures[0].boundary_missing > 0);
  CHECK(has_problem(r, "of fracture_0 is not in fracture_0_boundary"));
}

TEST_CASE("a fracture boundary edge removed is reported missing") {
  Fixture fx;
  const Mesh fine = without_cell(two_scale_box(2), nth_of_group(two_scale_box(2), kB0, 3));
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.fractures[0].boundary_group_edges == 7);
  CHECK(r.fractures[0].boundary_missing == 1);
  CHECK(r.fractures[0].boundary_extra == 0);
  CHECK(r.fractures[1].ok());
  CHECK(has_problem(r, "of fracture_0 is not in fracture_0_boundary"));
}

TEST_CASE("an intersection with a gap is not one simple path") {
  Fixture fx;
  const Mesh base = two_scale_box(4);
  const Mesh fine = without_cell(base, nth_of_group(base, kX01, 1));  // the second of four edges
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  REQUIRE(r.intersections.size() == 1);
  CHECK(r.intersections[0].edges == 3);
  CHECK(r.intersections[0].pieces == 2);
  CHECK(r.intersections[0].end_nodes == 4);
  CHECK_FALSE(r.intersections[0].is_simple_path());
  CHECK(r.unlisted_shared_edges == 1);  // the removed edge is still on both surfaces
  CHECK(has_problem(r, "intersection_0_1 is not one simple path: 3 edges in 2 pieces"));
}

TEST_CASE("an intersection edge off one surface is reported") {
  Fixture fx;
  Mesh fine = two_scale_box(2);
  // A line on fracture 0 only: (0, 0, .5) - (.5, 0, .5).
  const i64 nn[2] = {9, 10};
  fine.add_cell(CellType::Line, nn, kX01, kX01);
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.intersections[0].not_on_i == 0);
  CHECK(r.intersections[0].not_on_j == 1);
  // It extends the path at its end (.5, 0, .5): still one simple path, so only the surface
  // test catches it.
  CHECK(r.intersections[0].is_simple_path());
  CHECK(has_problem(r, "is an edge of no triangle of fracture 1"));
}

TEST_CASE("one tetrahedron given the wrong coarse id fails on volumes, containment and skeleton") {
  Fixture fx;
  Mesh fine = two_scale_box(2);
  fine.cell_coarse_id[0] = 1;  // tetrahedron 0 lies in coarse element 0
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.volume_mismatches == 2);  // elements 0 and 1
  CHECK(r.worst_volume_relative_difference == Approx(1.0 / 6));
  CHECK(r.vertices_outside_coarse == 1);  // (0, 0, 0); its other corners are on element 1
  CHECK(r.boundary_faces_off_coarse_boundary == 1);  // its face on z = 0
  CHECK(r.skeleton_extra == 1);    // its x = 0.5 face now lies inside element 1
  CHECK(r.skeleton_missing == 2);  // its two inner faces now separate elements 0 and 1
  CHECK(has_problem(r, "coarse element 1 has volume 0.12"));
  CHECK(has_problem(r, "lies outside its coarse element 1"));
  CHECK(has_problem(r, "between coarse elements"));
  // The coarse id also travels as the entity tag: without cell_coarse_id the same is seen.
  fine.cell_coarse_id.clear();
  fine.cell_entity[0] = 2;
  const TwoScaleCheckReport e = check_two_scale_mesh(fine, fx.options());
  CHECK(e.volume_mismatches == 2);
  CHECK(e.skeleton_missing == 2);
}

TEST_CASE("a skeleton face missing from coarse_skeleton is reported") {
  Fixture fx;
  const Mesh base = two_scale_box(2);
  const Mesh fine = without_cell(base, nth_of_group(base, kSkeleton, 5));
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.skeleton_missing == 1);
  CHECK(r.skeleton_extra == 0);
  CHECK(r.skeleton_triangles == 23);
  CHECK(has_problem(r, "is not in coarse_skeleton"));
}

TEST_CASE("a coarse element without fine tetrahedra and coarse ids out of range are errors") {
  Fixture fx;
  Mesh fine = two_scale_box(2);
  for (std::size_t c = 0; c < 48; ++c)
    if (fine.cell_coarse_id[c] == 7) fine.cell_coarse_id[c] = 8;  // the coarse mesh has 0..7
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.empty_coarse_elements == 1);
  CHECK(r.coarse_id_out_of_range == 6);
  CHECK(has_problem(r, "coarse element 7 has no fine tetrahedra"));
}

TEST_CASE("fracture groups are compared with the fracture list") {
  Fixture fx;
  Mesh fine = two_scale_box(2);
  // A third fracture in the list, without a group: an error naming its index.
  FractureList three = fx.fractures;
  FractureSpec extra;
  extra.index = 2;
  extra.corners = {{0, 0.25, 0}, {1, 0.25, 0}, {1, 0.25, 1}, {0, 0.25, 1}};
  three.fractures.push_back(extra);
  TwoScaleCheckOptions o = fx.options();
  o.fractures = &three;
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, o);
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.fractures_without_group == std::vector<int>{2});
  CHECK(has_problem(r, "fracture 2"));
  // A group for a fracture the list lacks: reported as a note, not an error.
  fine.physical_groups.push_back({2, 107, "fracture_7"});
  const TwoScaleCheckReport g = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(g));
  CHECK(g.ok());
  CHECK(g.groups_not_in_list == std::vector<int>{7});
  CHECK_THAT(format_report(g), Catch::Contains("note: group fracture_7 names fracture 7"));
}

TEST_CASE("the dfnmesh names are read with GroupNames::Dfnmesh") {
  Fixture fx;
  Mesh fine = two_scale_box(2);
  for (auto& g : fine.physical_groups) {
    if (g.name == "fracture_0") g.name = "Fracture0";
    else if (g.name == "fracture_1") g.name = "Fracture1";
    else if (g.name == "fracture_0_boundary") g.name = "BCfrac0";
    else if (g.name == "fracture_1_boundary") g.name = "BCfrac1";
    else if (g.name == "intersection_0_1") g.name = "fracIntersection_0_1";
  }
  TwoScaleCheckOptions o = fx.options();
  o.names = GroupNames::Dfnmesh;
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, o);
  INFO(format_report(r));
  CHECK(r.ok());
  CHECK(r.fractures.size() == 2);
  CHECK(r.intersections.size() == 1);
  // Read with dfnkit's names, Fracture0 and Fracture1 are just more 2D groups: taken as domain
  // boundary, whose triangles are then no boundary faces; and no fracture has a group.
  const TwoScaleCheckReport wrong = check_two_scale_mesh(fine, fx.options());
  CHECK_FALSE(wrong.ok());
  CHECK(wrong.boundary_extra == 16);
  CHECK(wrong.fractures_without_group == std::vector<int>{0, 1});
}

TEST_CASE("a fracture triangle that is no face of the tetrahedra, and one listed twice") {
  Fixture fx;
  Mesh fine = two_scale_box(2);
  const std::size_t c = nth_of_group(fine, kF0, 0);
  const std::vector<i64> nodes(fine.cell(c), fine.cell(c) + 3);
  fine.add_cell(CellType::Triangle, nodes.data(), kF0, kF0);  // twice
  const TwoScaleCheckReport twice = check_two_scale_mesh(fine, fx.options());
  INFO(format_report(twice));
  CHECK(twice.fractures[0].duplicate_triangles == 1);
  CHECK_FALSE(twice.ok());
  CHECK(has_problem(twice, "repeats"));
  // A triangle across a tetrahedron: (0,0,0) (1,0,0) (0,1,0) spans two grid squares' corners.
  Mesh across = two_scale_box(2);
  const i64 t[3] = {0, 2, 6};
  across.add_cell(CellType::Triangle, t, kF0, kF0);
  const TwoScaleCheckReport r = check_two_scale_mesh(across, fx.options());
  INFO(format_report(r));
  CHECK(r.fractures[0].not_tet_faces == 1);
  CHECK(has_problem(r, "is not a face of the tetrahedra"));
}

TEST_CASE("a non-planar coarse face is taken as its convex hull, and said so") {
  // One hexahedron with its corner (1,1,1) moved to z: the top face is not planar. The fine
  // mesh is its split into six tetrahedra around the 0-6 diagonal, which splits the top face
  // along 4-6: the outward-bulging diagonal when z > 1, the inward one when z < 1.
  for (const double z : {1.25, 0.75}) {
    Mesh coarse;
    coarse.nodes = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, z}, {0, 1, 1}};
    const i64 hex[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    coarse.add_cell(CellType::Hexahedron, hex, 1, 1, -1, 0);
    Mesh fine;
    fine.nodes = coarse.nodes;
    static const i64 tets[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
    for (const auto& t : tets) fine.add_cell(CellType::Tetrahedron, t, 1, 1, -1, 0);
    REQUIRE(check_mesh(fine).ok());
    TwoScaleCheckOptions o;
    o.coarse = &coarse;
    const TwoScaleCheckReport r = check_two_scale_mesh(fine, o);
    INFO("z = " << z << "\n" << format_report(r));
    CHECK(r.coarse_nonplanar_faces == 1);  // the top (the sides x = 1, y = 1 stay planar)
    CHECK(r.vertices_outside_coarse == 0);
    CHECK(r.boundary_faces_off_coarse_boundary == 0);
    CHECK(r.coarse_nonconvex_elements == 0);
    CHECK(r.volume_mismatches == 0);
    // The convex hull's volume is the fine volume only when the fine mesh bulges too.
    CHECK(r.volume_mismatches_nonplanar == (z > 1 ? 0u : 1u));
    CHECK_THAT(format_report(r), Catch::Contains("not planar"));
    // No groups: every boundary face is missing from the (absent) boundary group.
    CHECK(r.boundary_missing == 12);
  }
}

// ---- Fidelity and quality clauses, on meshes from the pipeline broken one way each ----------
#include "dfnkit/mesher/two_scale_mesh.h"

namespace {

// A 3x3x3 hexahedral box with two recovered fractures: 0 = z 0.45 beyond the box on every
// side (inside: area 1), 1 = x 0.55 inside it (area 0.8 x 0.8), crossing along x = 0.55,
// z = 0.45. Exact insertion (TolAngle 0), so the check's bounds are tight.
struct Pipeline {
  Mesh coarse;
  FractureList list;
  Mesh fine;
  TwoScaleCheckOptions options() const {
    TwoScaleCheckOptions o;
    o.coarse = &coarse;
    o.fractures = &list;
    o.tol_dist = 1e-4;
    o.tol_angle = 0;
    return o;
  }
};

Pipeline pipeline() {
  Pipeline p;
  BoxSpec s;
  s.min = {0, 0, 0};
  s.max = {1, 1, 1};
  s.cells = {3, 3, 3};
  p.coarse = generate_box(s);
  const auto spec = [](int index, std::vector<Point3> corners) {
    FractureSpec f;
    f.index = index;
    f.material_id = 100 + index;
    f.limit = dfn::FractureLimit::Recovered;
    f.corners = std::move(corners);
    return f;
  };
  p.list.fractures = {spec(0, {{-0.2, -0.2, 0.45}, {1.2, -0.2, 0.45}, {1.2, 1.2, 0.45}, {-0.2, 1.2, 0.45}}),
                      spec(1, {{0.55, 0.1, 0.1}, {0.55, 0.9, 0.1}, {0.55, 0.9, 0.9}, {0.55, 0.1, 0.9}})};
  dfn::mesher::Parameters prm;
  prm.tol_dist = 1e-4;
  prm.tol_angle = 0;
  p.fine = dfn::mesher::build_two_scale_mesh(p.coarse, p.list, prm).mesh;
  return p;
}

int group_tag(const Mesh& m, const std::string& name) {
  for (const auto& g : m.physical_groups)
    if (g.name == name) return g.tag;
  FAIL("no group " << name);
  return 0;
}

// A triangle of the group whose corners are all at least `margin` inside the square
// [lo, hi]^2 of the two coordinates other than `axis`.
std::size_t interior_triangle(const Mesh& m, int tag, int axis, double lo, double hi, double margin) {
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    if (m.cell_physical[c] != tag || m.cell_types[c] != CellType::Triangle) continue;
    bool inside = true;
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a)
        if (a != axis) {
          const double x = m.nodes[std::size_t(m.cell(c)[k])][a];
          inside = inside && x > lo + margin && x < hi - margin;
        }
    if (inside) return c;
  }
  FAIL("no interior triangle");
  return 0;
}

}  // namespace

TEST_CASE("the pipeline's mesh of two recovered fractures passes the fidelity clauses, areas known") {
  const Pipeline p = pipeline();
  const TwoScaleCheckReport r = check_two_scale_mesh(p.fine, p.options());
  INFO(format_report(r));
  CHECK(r.ok());
  REQUIRE(r.fractures.size() == 2);
  CHECK(r.fractures[0].area_checked);
  CHECK(r.fractures[0].allowed_area == Approx(1).epsilon(1e-12));
  CHECK(r.fractures[0].surface_area == Approx(1).epsilon(1e-9));
  CHECK(r.fractures[1].allowed_area == Approx(0.64).epsilon(1e-12));
  CHECK(r.fractures[1].surface_area == Approx(0.64).epsilon(1e-9));
  CHECK(r.fractures[0].hole_rim_edges == 0);
  CHECK(r.contacts == 1);
  CHECK(r.missing_intersections == 0);
  CHECK(r.degenerate_tetrahedra == 0);
  // The quality split covers every tetrahedron once.
  CHECK(r.gamma.count() == r.tetrahedra);
  CHECK(r.gamma_at_fractures.count() + r.gamma_elsewhere.count() == r.tetrahedra);
  CHECK(r.sicn_at_fractures.count() + r.sicn_elsewhere.count() == r.tetrahedra);
  CHECK(r.gamma_at_fractures.count() > 0);
  CHECK(r.sicn.min() > 0);
  CHECK_THAT(format_report(r), Catch::Contains("SICN at fractures:"));
  // Without the coarse mesh the domain is the fine tetrahedra: the same areas.
  TwoScaleCheckOptions o = p.options();
  o.coarse = nullptr;
  const TwoScaleCheckReport alone = check_two_scale_mesh(p.fine, o);
  INFO(format_report(alone));
  CHECK(alone.ok());
  CHECK(alone.fractures[1].allowed_area == Approx(0.64).epsilon(1e-12));
}

TEST_CASE("a fracture triangle removed from inside the polygon is a partial surface with a hole rim") {
  const Pipeline p = pipeline();
  const std::size_t c = interior_triangle(p.fine, group_tag(p.fine, "fracture_1"), 0, 0.1, 0.9, 0.05);
  const Mesh fine = without_cell(p.fine, c);
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, p.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  REQUIRE(r.fractures.size() == 2);
  CHECK(r.fractures[1].partial);
  CHECK(r.fractures[1].hole_rim_edges == 3);
  CHECK_FALSE(r.fractures[0].partial);
  CHECK(has_problem(r, "fracture_1 (limit recovered) is partial: area"));
  CHECK(has_problem(r, "a hole"));
  // Truncated, the same surface is not compared (only emptiness counts for it).
  TwoScaleCheckOptions o = p.options();
  o.limit = dfn::FractureLimit::Truncated;
  const TwoScaleCheckReport t = check_two_scale_mesh(fine, o);
  CHECK_FALSE(t.fractures[1].partial);
  CHECK(t.fractures[1].hole_rim_edges == 0);
}

TEST_CASE("an intersection group deleted is a missing intersection naming the pair") {
  Pipeline p = pipeline();
  const int tag = group_tag(p.fine, "intersection_0_1");
  Mesh fine;
  fine.nodes = p.fine.nodes;
  for (const auto& g : p.fine.physical_groups)
    if (g.name != "intersection_0_1") fine.physical_groups.push_back(g);
  for (std::size_t c = 0; c < p.fine.cell_count(); ++c)
    if (!(p.fine.cell_physical[c] == tag && p.fine.cell_types[c] == CellType::Line))
      fine.add_cell(p.fine.cell_types[c], p.fine.cell(c), p.fine.cell_physical[c], p.fine.cell_entity[c], -1,
                    p.fine.cell_coarse_id.empty() ? -1 : p.fine.cell_coarse_id[c]);
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, p.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.contacts == 1);
  CHECK(r.missing_intersections == 1);
  CHECK(has_problem(r, "fractures 0 and 1 meet (intersecting) along"));
  CHECK(has_problem(r, "there is no group intersection_0_1"));
}

namespace {

// One tetrahedron (0,0,0) (1,0,0) (0,1,0) (0,0,1) as the star of a point P at height h above
// its bottom face: three tetrahedra to the top vertex and the flat one under P, with its
// four boundary faces as domain_boundary.
Mesh star_with_flat_tetrahedron(double h) {
  Mesh m;
  m.nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.3, 0.3, h}};
  const i64 tets[4][4] = {{0, 1, 2, 4}, {0, 1, 4, 3}, {1, 2, 4, 3}, {2, 0, 4, 3}};
  for (const auto& t : tets) m.add_cell(CellType::Tetrahedron, t, 1, 1, -1, 0);
  const i64 faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  for (const auto& f : faces) m.add_cell(CellType::Triangle, f, 2, 2, -1, -1);
  m.physical_groups = {{3, 1, "matrix"}, {2, 2, "domain_boundary"}};
  REQUIRE(m.is_valid());
  return m;
}

}  // namespace

TEST_CASE("a flattened tetrahedron is near-degenerate, a thin one is not") {
  TwoScaleCheckOptions o;  // the mesh alone (--two-scale)
  const TwoScaleCheckReport flat = check_two_scale_mesh(star_with_flat_tetrahedron(1e-15), o);
  INFO(format_report(flat));
  CHECK(flat.inverted_tetrahedra == 0);  // exactly positive, and still useless
  CHECK(flat.degenerate_tetrahedra == 1);
  CHECK_FALSE(flat.ok());
  CHECK(has_problem(flat, "is near-degenerate: gamma"));
  const TwoScaleCheckReport thin = check_two_scale_mesh(star_with_flat_tetrahedron(1e-4), o);
  INFO(format_report(thin));
  CHECK(thin.gamma.min() > 1e-5);
  CHECK(thin.gamma.min() < 1e-3);
  CHECK(thin.degenerate_tetrahedra == 0);
  CHECK(thin.ok());
  // The threshold is an option.
  o.min_gamma = 1e-3;
  CHECK(check_two_scale_mesh(star_with_flat_tetrahedron(1e-4), o).degenerate_tetrahedra == 1);
}

TEST_CASE("a fracture vertex of the pipeline's mesh moved off its plane fails the plane clause") {
  Pipeline p = pipeline();
  const std::size_t c = interior_triangle(p.fine, group_tag(p.fine, "fracture_1"), 0, 0.1, 0.9, 0.05);
  Mesh fine = p.fine;
  fine.nodes[std::size_t(fine.cell(c)[0])].x += 1e-3;  // beyond tol_dist 1e-4, TolAngle 0
  const TwoScaleCheckReport r = check_two_scale_mesh(fine, p.options());
  INFO(format_report(r));
  CHECK_FALSE(r.ok());
  CHECK(r.fractures[1].vertices_beyond_tol == 1);
  CHECK(has_problem(r, "from the plane of fracture 1"));
}
