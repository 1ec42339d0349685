// Fracture-list readers: the thesis' JSON, PorePy CSV, Gmsh .geo, and their error messages.

#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dfnkit/io/fracture_csv.h"
#include "dfnkit/io/fracture_geo.h"
#include "dfnkit/io/fracture_json.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/error.h"
#include "support/parse_error_of.h"

namespace {

namespace fs = std::filesystem;
using namespace dfn::io;
using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using Catch::Matchers::StartsWith;

std::string test_data(const std::string& relative) {
  return std::string(DFNKIT_TEST_DATA) + "/" + relative;
}
std::string data(const std::string& name) {
  return std::string(DFNKIT_SOURCE_DIR) + "/tests/data/fracture_list/" + name;
}
std::string scratch(const std::string& relative) {
  const fs::path p = fs::path(DFNKIT_TEST_SCRATCH) / "fracture_list" / relative;
  fs::create_directories(p.parent_path());
  return p.string();
}
void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

// The ParseError that f throws (nullopt when it throws none; other exceptions propagate and
// fail the test).
using dfn::test_io::parse_error_of;

FractureList csv(const std::string& text, const FractureReadOptions& o = {}) {
  return parse_fractures_csv(text, "t.csv", o);
}
FractureList geo(const std::string& text, const FractureReadOptions& o = {}) {
  return parse_fractures_geo(text, "t.geo", o);
}
FractureList json_list(const std::string& text, const FractureReadOptions& o = {}) {
  return parse_fractures_json(text, "t.json", o);
}

// Same cyclic polygon, up to rotation and reversal, with coordinates within `tolerance` times
// `scale` (0: exactly equal).
bool same_polygon(const std::vector<Point3>& a, const std::vector<Point3>& b, double tolerance = 0,
                  double scale = 1) {
  if (a.size() != b.size()) return false;
  const std::size_t n = a.size();
  auto close = [&](const Point3& p, const Point3& q) {
    if (tolerance == 0) return p == q;
    return std::fabs(p.x - q.x) <= tolerance * scale && std::fabs(p.y - q.y) <= tolerance * scale &&
           std::fabs(p.z - q.z) <= tolerance * scale;
  };
  for (int reversed = 0; reversed < 2; ++reversed)
    for (std::size_t r = 0; r < n; ++r) {
      bool all = true;
      for (std::size_t k = 0; k < n && all; ++k) {
        const std::size_t j = reversed ? (r + n - k) % n : (r + k) % n;
        all = close(a[k], b[j]);
      }
      if (all) return true;
    }
  return false;
}

double largest_coordinate(const std::vector<Point3>& corners) {
  double m = 0;
  for (const Point3& p : corners) m = std::max({m, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  return m;
}

const FractureSpec* by_index(const FractureList& list, int index) {
  for (const FractureSpec& f : list.fractures)
    if (f.index == index) return &f;
  return nullptr;
}

const char* kGeoFiles[] = {"case1_mesh1k.geo", "case2_mesh500.geo", "case3_mesh30k.geo",
                           "case4_mesh242k.geo"};
const std::size_t kCaseFractures[] = {1, 9, 8, 52};

}  // namespace

// -----------------------------------------------------------------------------------------
// Names

TEST_CASE("fracture limits parse with or without the E and in any case") {
  CHECK(parse_fracture_limit("Erecovered") == FractureLimit::Recovered);
  CHECK(parse_fracture_limit("Eextended") == FractureLimit::Extended);
  CHECK(parse_fracture_limit("Etruncated") == FractureLimit::Truncated);
  CHECK(parse_fracture_limit("truncated") == FractureLimit::Truncated);
  CHECK(parse_fracture_limit("RECOVERED") == FractureLimit::Recovered);
  CHECK(parse_fracture_limit("eExTeNdEd") == FractureLimit::Extended);
  CHECK_FALSE(parse_fracture_limit("E"));
  CHECK_FALSE(parse_fracture_limit("Eclipped"));
  CHECK_FALSE(parse_fracture_limit("EErecovered"));
  CHECK_FALSE(parse_fracture_limit(""));
  CHECK(std::string(to_string(FractureLimit::Extended)) == "extended");
  CHECK(default_material_id(7) == 107);
  CHECK(fracture_format_from_path("a/b.GEO") == FractureFormat::Geo);
  CHECK(fracture_format_from_path("x.csv") == FractureFormat::Csv);
  CHECK(fracture_format_from_path("x.json") == FractureFormat::Json);
  CHECK_FALSE(fracture_format_from_path("x.txt"));
}

// -----------------------------------------------------------------------------------------
// The thesis' JSON

TEST_CASE("json: the thesis' Appendix A example") {
  const DfnConfig c = read_dfn_config(data("appendix_a.json"));
  REQUIRE(c.grid);
  CHECK(c.grid->box == Box{{0, 0, 0}, {4, 4, 2}});
  CHECK(c.grid->cells == std::array<int, 3>{4, 4, 2});
  CHECK(c.grid->cell_type == CellType::Hexahedron);
  CHECK(c.grid->line == 3);
  CHECK(c.mesh.empty());
  CHECK(c.tol_dist == 0.09);
  CHECK(c.tol_angle == 0.001);
  CHECK(c.pre_refine == 0);
  CHECK(c.ignored_keys.empty());
  REQUIRE(c.fractures.fractures.size() == 2);
  REQUIRE(c.fractures.domain);
  CHECK(*c.fractures.domain == c.grid->box);
  const FractureSpec& f0 = c.fractures.fractures[0];
  CHECK(f0.index == 0);
  CHECK(f0.limit == FractureLimit::Recovered);
  CHECK(f0.material_id == 10);
  CHECK(f0.line == 12);
  CHECK(f0.file == data("appendix_a.json"));
  CHECK(f0.corners ==
        std::vector<Point3>{{1.5, 1.7, 0.3}, {3.55, 1.7, 0.3}, {3.55, 1.7, 1.5}, {1.5, 1.7, 1.5}});
  const FractureSpec& f1 = c.fractures.fractures[1];
  CHECK(f1.material_id == 11);
  REQUIRE(f1.corners.size() == 8);
  CHECK(f1.corners[3] == Point3{2.38388, 2.38388, 0.7});
}

TEST_CASE("json: every file of the original tool (tests/data/dfnmesh) reads as it is") {
  const std::string dir = test_data("dfnmesh/examples/");
  SECTION("exampleOctagon.json: the Appendix A example") {
    const DfnConfig c = read_dfn_config(dir + "exampleOctagon.json");
    REQUIRE(c.fractures.fractures.size() == 2);
    CHECK(c.fractures.fractures[1].corners[5] == Point3{0.616117, 2.38388, 0.7});
    CHECK(c.grid->cells == std::array<int, 3>{4, 4, 2});
  }
  SECTION("1frac.json: a leading /** */ comment, x0/xf, a commented-out fracture") {
    const DfnConfig c = read_dfn_config(dir + "1frac.json");
    REQUIRE(c.grid);
    CHECK(c.grid->box == Box{{-1, -1, -1}, {1, 1, 1}});
    CHECK(c.grid->cells == std::array<int, 3>{1, 1, 2});
    CHECK(c.tol_dist == 10.0);
    CHECK_FALSE(c.tol_angle);
    REQUIRE(c.fractures.fractures.size() == 1);
    const FractureSpec& f = c.fractures.fractures[0];
    CHECK(f.limit == FractureLimit::Extended);
    CHECK(f.material_id == 10);
    CHECK(f.line == 15);
    CHECK(f.corners[0] == Point3{-0.07, -1.10, 0.0});
  }
  SECTION("fl_case1.json: Mesh relative to the dfnmesh/ folder, extra keys") {
    const DfnConfig c = read_dfn_config(dir + "flemisch_benchmark/fl_case1.json");
    CHECK_FALSE(c.grid);
    CHECK(c.mesh_as_written == "examples/flemisch_benchmark/fl_case1.msh");
    CHECK(fs::equivalent(c.mesh, dir + "flemisch_benchmark/fl_case1.msh"));
    CHECK(c.mesh_line == 3);
    CHECK(c.tol_dist == 5.0);
    REQUIRE(c.fractures.fractures.size() == 1);
    const FractureSpec& f = c.fractures.fractures[0];
    CHECK(f.limit == FractureLimit::Truncated);
    CHECK(f.material_id == 100);  // no MaterialID: 100 + Index
    CHECK(f.corners[1] == Point3{120, -20, 8});
    CHECK_FALSE(c.fractures.domain);
    CHECK(c.ignored_keys == std::vector<std::string>{"Domains", "Boundary", "FractureInitMatId",
                                                     "Fractures[].K", "Fractures[].phi"});
  }
  SECTION("fl_case2.json: nine fractures, comments before the first key") {
    const DfnConfig c = read_dfn_config(dir + "flemisch_benchmark/fl_case2.json");
    REQUIRE(c.fractures.fractures.size() == 9);
    CHECK(c.fractures.fractures[8].corners[2] == Point3{0.760, 0.760, 0.625});
    CHECK(c.fractures.fractures[0].corners[0] == Point3{0.5, -0.01, -0.01});
    CHECK(c.tol_dist == 0.1);
    CHECK(fs::equivalent(c.mesh, dir + "flemisch_benchmark/fl_case2.msh"));
  }
  SECTION("fl_case3.json: indices out of order, MatID, Comment") {
    const DfnConfig c = read_dfn_config(dir + "flemisch_benchmark/fl_case3.json");
    REQUIRE(c.fractures.fractures.size() == 8);
    std::vector<int> indices;
    for (const FractureSpec& f : c.fractures.fractures) indices.push_back(f.index);
    CHECK(indices == std::vector<int>{4, 0, 1, 7, 3, 2, 5, 6});
    CHECK(c.fractures.fractures[0].material_id == 14);
    CHECK(by_index(c.fractures, 7)->corners[0] == Point3{0.05, 0.24, 0.5});  // altered on purpose
    CHECK(c.tol_dist == 0.0022);
    CHECK(c.tol_angle == 0.012);
    CHECK(c.pre_refine == 0);
    CHECK(c.ignored_keys == std::vector<std::string>{"Fractures[].Comment"});
  }
  SECTION("fl_case4.json: its fracture 39 is written with Index 1, a duplicate") {
    const auto e =
        parse_error_of([&] { read_dfn_config(dir + "flemisch_benchmark/fl_case4.json"); });
    REQUIRE(e);
    CHECK(e->line() == 818);
    CHECK_THAT(e->what(),
               Contains("fl_case4.json:818: fracture 1: duplicate index (fracture 1 is also "
                        "defined at line 29)"));
  }
  SECTION("fl_case4.json with renumbering: the repeated index becomes the missing 39") {
    DfnConfigOptions o;
    o.fractures.renumber_duplicate_indices = true;
    const DfnConfig c = read_dfn_config(dir + "flemisch_benchmark/fl_case4.json", o);
    REQUIRE(c.fractures.fractures.size() == 52);
    std::set<int> indices;
    for (const auto& f : c.fractures.fractures) indices.insert(f.index);
    CHECK(indices.size() == 52);
    CHECK(*indices.rbegin() == 51);
    REQUIRE(c.fractures.warnings.size() == 1);
    CHECK_THAT(c.fractures.warnings[0], Contains("fl_case4.json:818: fracture index 1 repeats the one at line 29; "
                                                 "renumbered 39"));
  }
  SECTION("dfn_schema.json is not a configuration with fractures") {
    const DfnConfig c = read_dfn_config(dir + "dfn_schema.json");
    CHECK(c.fractures.fractures.empty());
    CHECK_FALSE(c.grid);
    const auto e = parse_error_of([&] { read_fractures(dir + "dfn_schema.json"); });
    REQUIRE(e);
    CHECK_THAT(e->message(), StartsWith("no fractures"));
  }
}

TEST_CASE("json: fl_case4's grid and fractures once its duplicate index is fixed") {
  std::ifstream in(test_data("dfnmesh/examples/flemisch_benchmark/fl_case4.json"));
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::string second = "\"Index\": 1,";
  const std::size_t first = text.find(second);
  const std::size_t dup = text.find(second, first + 1);
  REQUIRE(dup != std::string::npos);
  text.replace(dup, second.size(), "\"Index\": 39,");
  const DfnConfig c = parse_dfn_config(text, scratch("fl_case4_fixed.json"));
  REQUIRE(c.grid);
  CHECK(c.grid->box == Box{{-500, 100, -100}, {350, 1500, 500}});
  CHECK(c.grid->cells == std::array<int, 3>{5, 5, 5});
  CHECK(c.pre_refine == 1);
  CHECK(c.tol_angle == 0.261799);
  CHECK(c.tol_dist == 5.0);
  REQUIRE(c.fractures.fractures.size() == 52);
  // The same polygons as the published CSV list.
  const FractureList published = read_fractures(test_data("berre2021/csv/case4.csv"));
  for (const FractureSpec& f : c.fractures.fractures) {
    INFO("fracture " << f.index);
    REQUIRE(by_index(published, f.index));
    CHECK(f.corners == by_index(published, f.index)->corners);
  }
}

TEST_CASE("json: the berre2021 list form equals the CSV files") {
  for (int n = 1; n <= 4; ++n) {
    INFO("case " << n);
    const FractureList j =
        read_fractures(test_data("berre2021/case" + std::to_string(n) + ".json"));
    const FractureList c =
        read_fractures(test_data("berre2021/csv/case" + std::to_string(n) + ".csv"));
    REQUIRE(j.fractures.size() == kCaseFractures[n - 1]);
    REQUIRE(j.fractures.size() == c.fractures.size());
    REQUIRE(j.domain);
    CHECK(j.domain == c.domain);
    for (std::size_t k = 0; k < j.fractures.size(); ++k) {
      CHECK(j.fractures[k].index == c.fractures[k].index);
      CHECK(j.fractures[k].corners == c.fractures[k].corners);
    }
  }
}

TEST_CASE("json: Mesh is found in the config's folder or one of its parents") {
  const std::string root = scratch("mesh_search/");
  write_file(root + "coarse.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
  fs::create_directories(root + "a/b");
  write_file(root + "a/b/next.msh", "x");
  const std::string frac = R"("Fractures": [{"Index": 0, "Nodes": [[0,0,0],[1,0,0],[0,1,0]]}])";
  write_file(root + "a/b/up.json", "{\"Mesh\": \"coarse.msh\", " + frac + "}");
  write_file(root + "a/b/here.json", "{\"Mesh\": \"next.msh\", " + frac + "}");
  write_file(root + "a/b/missing.json", "{\n\"Mesh\": \"nowhere.msh\", " + frac + "}");
  CHECK(fs::equivalent(read_dfn_config(root + "a/b/up.json").mesh, root + "coarse.msh"));
  CHECK(fs::equivalent(read_dfn_config(root + "a/b/here.json").mesh, root + "a/b/next.msh"));
  const auto e = parse_error_of([&] { read_dfn_config(root + "a/b/missing.json"); });
  REQUIRE(e);
  CHECK(e->line() == 2);
  CHECK_THAT(e->message(), StartsWith("Mesh file \"nowhere.msh\" not found (looked in"));
  DfnConfigOptions lax;
  lax.require_mesh_file = false;
  const DfnConfig c = read_dfn_config(root + "a/b/missing.json", lax);
  CHECK(c.mesh_as_written == "nowhere.msh");
  CHECK(fs::path(c.mesh).filename() == "nowhere.msh");
  // read_fractures does not look for the mesh at all.
  CHECK(read_fractures(root + "a/b/missing.json").fractures.size() == 1);
}

TEST_CASE("json: grid spellings and element types") {
  auto grid = [](const std::string& body) {
    return parse_dfn_config("{\"PZGenGrid\": {" + body + "}}", "g.json").grid;
  };
  CHECK(grid(R"("x0": [1,2,3], "xf": [2,3,4], "MMeshType": "ETetrahedral", "Nels": [1,2,3])")
            ->cell_type == CellType::Tetrahedron);
  CHECK(
      grid(
          R"("Origin": [1,2,3], "Endpoint": [2,3,4], "MMeshType": "EPrismatic", "nelDiv": [1,2,3])")
          ->box == Box{{1, 2, 3}, {2, 3, 4}});
  CHECK(grid(R"("Dimensions": [1,2,3], "MMeshType": "epyramidal", "Nels": [1,1,1.0])")->box ==
        Box{{0, 0, 0}, {1, 2, 3}});
  CHECK(
      grid(
          R"("minX": [0,0,0], "maxX": [1,1,1], "MMeshType": "EHexahedral", "Nels": [2,2,2], "Foo": 1)")
          ->cell_type == CellType::Hexahedron);
  const DfnConfig c = parse_dfn_config(
      R"({"PZGenGrid": {"minX": [0,0,0], "maxX": [1,1,1], "MMeshType": "EHexahedral",
      "Nels": [2,2,2], "Foo": 1}, "Bar": 2})",
      "g.json");
  CHECK(c.ignored_keys == std::vector<std::string>{"PZGenGrid.Foo", "Bar"});
}

// -----------------------------------------------------------------------------------------
// CSV

TEST_CASE("csv: the berre2021 files") {
  const Box domains[] = {{{0, 0, 0}, {100, 100, 100}},
                         {{0, 0, 0}, {1, 1, 1}},
                         {{0, 0, 0}, {1, 2.25, 1}},
                         {{-500, 100, -100}, {350, 1500, 500}}};
  for (int n = 1; n <= 4; ++n) {
    INFO("case " << n);
    const FractureList c =
        read_fractures(test_data("berre2021/csv/case" + std::to_string(n) + ".csv"));
    REQUIRE(c.fractures.size() == kCaseFractures[n - 1]);
    CHECK(c.domain == domains[n - 1]);
    for (std::size_t k = 0; k < c.fractures.size(); ++k) {
      CHECK(c.fractures[k].index == int(k));
      CHECK(c.fractures[k].line == int(k) + 2);
      CHECK(c.fractures[k].material_id == 100 + int(k));
      CHECK(c.fractures[k].limit == FractureLimit::Recovered);  // CSV's default
    }
  }
  const FractureList c1 = read_fractures(test_data("berre2021/csv/case1.csv"));
  CHECK(c1.fractures[0].corners ==
        std::vector<Point3>{{0, 0, 80}, {100, 0, 20}, {100, 100, 20}, {0, 100, 80}});
  const FractureList c4 = read_fractures(test_data("berre2021/csv/case4.csv"));
  CHECK(c4.fractures[0].corners[3] ==
        Point3{134.42835716196254, 99.99999999999991, 18.994906386025605});
  CHECK(c4.fractures[51].corners.size() == 21);
}

TEST_CASE("the default limit is the format's: recovered for CSV and .geo, truncated for JSON") {
  CHECK(default_limit(FractureFormat::Csv) == FractureLimit::Recovered);
  CHECK(default_limit(FractureFormat::Geo) == FractureLimit::Recovered);
  CHECK(default_limit(FractureFormat::Json) == FractureLimit::Truncated);
  const std::string row = "0,0,0.5,1,0,0.5,1,1,0.5,0,1,0.5\n";
  CHECK(csv(row).fractures[0].limit == FractureLimit::Recovered);
  const FractureList g = read_fractures(test_data("berre2021/geo/case1_mesh1k.geo"));
  REQUIRE_FALSE(g.fractures.empty());
  for (const auto& f : g.fractures) CHECK(f.limit == FractureLimit::Recovered);
  const std::string list_form = R"({"fractures": [{"id": 0, "points": [[0,0,0.5],[1,0,0.5],[1,1,0.5]]}]})";
  CHECK(parse_fractures(list_form, FractureFormat::Json, "t.json").fractures[0].limit == FractureLimit::Truncated);
  const std::string thesis = R"({"Fractures": [{"Index": 0, "Nodes": [[0,0,0.5],[1,0,0.5],[1,1,0.5]]},
    {"Index": 1, "Limit": "Erecovered", "Nodes": [[0,0,0.2],[1,0,0.2],[1,1,0.2]]}]})";
  const FractureList t = parse_fractures(thesis, FractureFormat::Json, "t.json");
  REQUIRE(t.fractures.size() == 2);
  CHECK(t.fractures[0].limit == FractureLimit::Truncated);
  CHECK(t.fractures[1].limit == FractureLimit::Recovered);
  // An explicit default applies to every format, and a JSON fracture's Limit still wins.
  FractureReadOptions o;
  o.default_limit = FractureLimit::Extended;
  CHECK(parse_fractures(row, FractureFormat::Csv, "t.csv", o).fractures[0].limit == FractureLimit::Extended);
  const FractureList te = parse_fractures(thesis, FractureFormat::Json, "t.json", o);
  CHECK(te.fractures[0].limit == FractureLimit::Extended);
  CHECK(te.fractures[1].limit == FractureLimit::Recovered);
  CHECK(o.limit_for(FractureFormat::Geo) == FractureLimit::Extended);
  CHECK(FractureReadOptions{}.limit_for(FractureFormat::Json) == FractureLimit::Truncated);
}

TEST_CASE("csv: comments and blank lines and spaces and padding and options") {
  FractureReadOptions o;
  o.default_limit = FractureLimit::Recovered;
  const FractureList c = read_fractures(data("two_fractures.csv"), o);
  REQUIRE(c.fractures.size() == 2);
  CHECK(c.domain == Box{{0, 0, 0}, {1, 1, 1}});
  CHECK(c.fractures[0].line == 3);
  CHECK(c.fractures[1].line == 5);
  CHECK(c.fractures[1].index == 1);
  CHECK(c.fractures[1].limit == FractureLimit::Recovered);
  CHECK(c.fractures[1].corners[2] == Point3{1, 0.5, 1});
  // No domain row: the first row is a fracture; a later row of six numbers is two corners.
  const FractureList nodomain = csv("0,0,0,1,0,0,0,1,0\n");
  CHECK_FALSE(nodomain.domain);
  CHECK(nodomain.fractures.size() == 1);
  const auto e = parse_error_of([] { csv("0,0,0,1,0,0,0,1,0\n0,0,0,1,1,1\n"); });
  REQUIRE(e);
  CHECK(e->line() == 2);
  CHECK_THAT(e->message(), StartsWith("fracture 1: has 2 corner(s); at least 3 are needed"));
  // Exactly collinear corners (a split edge) and repeated corners are removed.
  const FractureList split = csv("0,0,0, 0.5,0,0, 1,0,0, 1,1,0, 1,1,0, 0,1,0, 0,0,0\n");
  CHECK(split.fractures[0].corners ==
        std::vector<Point3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
}

// -----------------------------------------------------------------------------------------
// .geo

TEST_CASE("geo: the benchmark's .geo files give the same polygons as its CSV files") {
  // Cases 1-3 print their corners as the CSV does: equal exactly. Case 4's .geo corners were
  // recomputed by PorePy when it split the edges: within 1e-12 of the largest coordinate.
  for (int n = 1; n <= 4; ++n) {
    INFO("case " << n);
    const FractureList g =
        read_fractures(test_data(std::string("berre2021/geo/") + kGeoFiles[n - 1]));
    const FractureList c =
        read_fractures(test_data("berre2021/csv/case" + std::to_string(n) + ".csv"));
    REQUIRE(g.fractures.size() == c.fractures.size());
    REQUIRE(g.domain);
    CHECK(g.domain == c.domain);
    int exact = 0;
    for (const FractureSpec& f : g.fractures) {
      INFO("fracture " << f.index << " (line " << f.line << ")");
      const FractureSpec* same = by_index(c, f.index);
      REQUIRE(same);
      if (same_polygon(f.corners, same->corners)) {
        ++exact;
        continue;
      }
      CHECK(n == 4);
      CHECK(same_polygon(f.corners, same->corners, 1e-12, largest_coordinate(same->corners)));
      // Not equal only because of rounding: a tighter bound than 1e-12 holds (measured 3.9e-14).
      CHECK(same_polygon(f.corners, same->corners, 1e-13, largest_coordinate(same->corners)));
    }
    if (n < 4) CHECK(exact == int(g.fractures.size()));
    // And each .geo polygon equals some CSV polygon, whatever their indices.
    for (const FractureSpec& f : g.fractures)
      CHECK(std::any_of(c.fractures.begin(), c.fractures.end(), [&](const FractureSpec& h) {
        return same_polygon(f.corners, h.corners, 1e-12, largest_coordinate(h.corners));
      }));
  }
}

TEST_CASE("geo: cases 3 and 4 need the split-edge tolerance as exact removal alone is not enough") {
  FractureReadOptions exact_only;
  exact_only.geo_split_tolerance = 0;
  const auto e = parse_error_of(
      [&] { read_fractures(test_data("berre2021/geo/case4_mesh242k.geo"), exact_only); });
  REQUIRE(e);
  CHECK_THAT(e->message(), StartsWith("fracture "));
  const auto e3 = parse_error_of(
      [&] { read_fractures(test_data("berre2021/geo/case3_mesh30k.geo"), exact_only); });
  REQUIRE(e3);
  CHECK_THAT(e3->what(),
             Contains("case3_mesh30k.geo:427: fracture 4: corner 2 lies on the line through its "
                      "neighbours 1 and 3 in the polygon's plane"));
  CHECK_THAT(e3->what(), EndsWith("corner 2 is Point(51)"));
  // Cases 1 and 2 split their edges at exactly collinear points.
  CHECK(read_fractures(test_data("berre2021/geo/case1_mesh1k.geo"), exact_only)
            .fractures.size() == 1);
  CHECK(read_fractures(test_data("berre2021/geo/case2_mesh500.geo"), exact_only)
            .fractures.size() == 9);
}

TEST_CASE("geo: expressions and newp ids and loops and options and mesh-only statements") {
  const FractureList g = read_fractures(data("expressions.geo"));
  REQUIRE(g.fractures.size() == 1);
  const FractureSpec& f = g.fractures[0];
  CHECK(f.index == 7);
  CHECK(f.material_id == 107);
  CHECK(f.line == 44);
  CHECK(f.corners == std::vector<Point3>{{-1, 0, 0}, {1, -1, 0}, {1, 1, 0}});
  CHECK(g.domain == Box{{-2, -2, -2}, {2, 2, 2}});
}

TEST_CASE("geo: without fracture names the plane surfaces off the domain box are the fractures") {
  const std::string box = R"(
    Point(1) = {0,0,0}; Point(2) = {1,0,0}; Point(3) = {1,1,0}; Point(4) = {0,1,0};
    Point(5) = {0,0,1}; Point(6) = {1,0,1}; Point(7) = {1,1,1}; Point(8) = {0,1,1};
    Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};
    Line(5) = {5,6}; Line(6) = {6,7}; Line(7) = {7,8}; Line(8) = {8,5};
    Line(9) = {1,5}; Line(10) = {2,6}; Line(11) = {3,7}; Line(12) = {4,8};
    Line Loop(1) = {1,2,3,4}; Plane Surface(1) = {1};
    Line Loop(2) = {5,6,7,8}; Plane Surface(2) = {2};
    Line Loop(3) = {1,10,-5,-9}; Plane Surface(3) = {3};
    Line Loop(4) = {2,11,-6,-10}; Plane Surface(4) = {4};
    Line Loop(5) = {3,12,-7,-11}; Plane Surface(5) = {5};
    Line Loop(6) = {4,9,-8,-12}; Plane Surface(6) = {6};
  )";
  const std::string fracs = R"(
    Point(20) = {0.5,0,0}; Point(21) = {0.5,1,0}; Point(22) = {0.5,1,1}; Point(23) = {0.5,0,1};
    Line(20) = {20,21}; Line(21) = {21,22}; Line(22) = {22,23}; Line(23) = {23,20};
    Curve Loop(20) = {20,21,22,23}; Plane Surface(20) = {20};
    Point(30) = {0.2,0.2,0.5}; Point(31) = {0.8,0.2,0.5}; Point(32) = {0.5,0.8,0.5};
    Line(30) = {30,31}; Line(31) = {31,32}; Line(32) = {32,30};
    Curve Loop(30) = {-32,-31,-30}; Plane Surface(30) = {30};
  )";
  const FractureList g = geo(box + fracs);
  REQUIRE(g.fractures.size() == 2);
  CHECK(g.fractures[0].index == 0);
  CHECK(g.fractures[1].index == 1);
  CHECK(g.fractures[1].corners ==
        std::vector<Point3>{{0.2, 0.2, 0.5}, {0.5, 0.8, 0.5}, {0.8, 0.2, 0.5}});
  CHECK(g.domain == Box{{0, 0, 0}, {1, 1, 1}});
  // A name pattern that matches chooses those groups only; numbering follows their order
  // when a group holds several surfaces.
  FractureReadOptions o;
  o.geo_fracture_pattern = "^faults?$";
  const FractureList named = geo(box + fracs + "Physical Surface(\"Faults\") = {30, 20};\n", o);
  REQUIRE(named.fractures.size() == 2);
  CHECK(named.fractures[0].corners.size() == 3);
  CHECK(named.fractures[1].index == 1);
  // Without the box faces, there is no domain.
  CHECK_FALSE(geo(fracs).domain);
  o.geo_fracture_pattern = "(";
  CHECK_THROWS_AS(geo(box + fracs, o), dfn::kernel::InputError);
}

// -----------------------------------------------------------------------------------------
// Bad input: each message names the file, the line, the fracture and the value.

TEST_CASE("bad input: NaN and infinite coordinates") {
  auto e = parse_error_of([] { csv("0,0,0, nan,0,0, 0,1,0\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "t.csv:1: fracture 0: corner 1 has a non-finite coordinate (nan, 0, 0)");
  e = parse_error_of([] { csv("0,0,0,1,1,1\n0,0,0, 1,0,0, 0,-inf,0\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "t.csv:2: fracture 0: corner 2 has a non-finite coordinate (0, -inf, 0)");
  e = parse_error_of([] {
    json_list(
        "{\"Fractures\": [\n {\"Index\": 4, \"Nodes\": [\n [0,0,0],\n [1e999,0,0],\n [0,1,0]]}]}");
  });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.json:4: number out of the double range (\"1e999\")");
  e = parse_error_of([] { geo("x = 1/0;\nPoint(1) = {x, 0, 0};\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.geo:2: Point 1: x is not finite (inf)");
}

TEST_CASE("bad input: a non-planar polygon") {
  const auto e = parse_error_of([] {
    json_list(R"({"Fractures": [{"Index": 2,
      "Nodes": [[0,0,0], [1,0,0], [1,1,0.1], [0,1,0]]}]})");
  });
  REQUIRE(e);
  CHECK(e->line() == 2);
  CHECK_THAT(e->what(), StartsWith("t.json:2: fracture 2: corner "));
  CHECK_THAT(e->what(), Contains("off the plane of corners"));
}

TEST_CASE("bad input: a non-convex polygon") {
  const auto e = parse_error_of([] { csv("0,0,0, 2,0,0, 1,0.5,0, 2,2,0, 0,2,0\n"); });
  REQUIRE(e);
  CHECK_THAT(e->what(), StartsWith("t.csv:1: fracture 0: not convex: corner "));
}

TEST_CASE("bad input: a degenerate (collinear) polygon") {
  auto e = parse_error_of([] { csv("0,0,0, 1,1,1, 3,3,3\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.csv:1: fracture 0: all corners lie on one line");
  // Four corners on a line: the two between are removed first, the message says so.
  e = parse_error_of([] { csv("0,0,0, 1,0,0, 2,0,0, 3,0,0, 5,0,0\n"); });
  REQUIRE(e);
  CHECK_THAT(e->what(), StartsWith("t.csv:1: fracture 0: "));
  CHECK_THAT(e->what(),
             Contains("(corners numbered after removing 2 repeated or collinear corner(s) of 5)"));
}

TEST_CASE("bad input: fewer than three corners") {
  auto e = parse_error_of(
      [] { json_list("{\"fractures\": [{\"id\": 3, \"points\": [[0,0,0], [1,0,0]]}]}"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.json:1: fracture 3: has 2 corner(s); at least 3 are needed");
  e = parse_error_of([] { csv("0,0,0,1,0,0,0,1,0\n1,2,3\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.csv:2: fracture 1: has 1 corner(s); at least 3 are needed");
  e = parse_error_of([] { csv("1,2,3,4,5,6,7,8,9,10\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "t.csv:1: fracture 0: 10 numbers do not make whole corners (3 coordinates each)");
}

TEST_CASE("bad input: duplicate fracture indices") {
  auto e = parse_error_of([] {
    json_list(R"({"Fractures": [
      {"Index": 5, "Nodes": [[0,0,0],[1,0,0],[0,1,0]]},
      {"Index": 5, "Nodes": [[0,0,1],[1,0,1],[0,1,1]]}]})");
  });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "t.json:3: fracture 5: duplicate index (fracture 5 is also defined at line 2)");
  e = parse_error_of([] {
    json_list(R"({"fractures": [{"id": 0, "points": [[0,0,0],[1,0,0],[0,1,0]]},
                                {"id": 0, "points": [[0,0,1],[1,0,1],[0,1,1]]}]})");
  });
  REQUIRE(e);
  CHECK_THAT(e->message(), StartsWith("fracture 0: duplicate index"));
  e = parse_error_of([] {
    geo("Point(1) = {0,0,0}; Point(2) = {1,0,0}; Point(3) = {0,1,0};\n"
        "Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,1};\n"
        "Curve Loop(1) = {1,2,3}; Plane Surface(1) = {1};\n"
        "Curve Loop(2) = {-3,-2,-1};\nPlane Surface(2) = {2};\n"
        "Physical Surface(\"FRACTURE_1\") = {1};\nPhysical Surface(\"FRACTURE_1b1\") = {2};\n");
  });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "t.geo:5: fracture 1: duplicate index (fracture 1 is also defined at line 3)");
}

TEST_CASE("bad input: JSON syntax errors name their line") {
  auto e = parse_error_of([] {
    json_list(
        "{\n  \"Fractures\": [\n    {\"Index\": 0,\n     \"Nodes\": [[0,0,0] [1,0,0], [0,1,0]]}\n  "
        "]\n}\n");
  });
  REQUIRE(e);
  CHECK(e->line() == 4);
  CHECK_THAT(e->what(), StartsWith("t.json:4: invalid JSON: syntax error while parsing array"));
  e = parse_error_of([] { json_list("// comment\n{\"Fractures\": [\n]\n"); });
  REQUIRE(e);
  CHECK(e->line() == 3);
  CHECK_THAT(e->message(), Contains("unexpected end of input"));
  e = parse_error_of([] { json_list(""); });
  REQUIRE(e);
  CHECK(e->line() == 1);
}

TEST_CASE("bad input: unknown Limit and other wrong JSON values") {
  auto e = parse_error_of([] {
    json_list(
        "{\"Fractures\": [{\"Index\": 0,\n \"Limit\": \"Eclipped\", \"Nodes\": "
        "[[0,0,0],[1,0,0],[0,1,0]]}]}");
  });
  REQUIRE(e);
  CHECK(
      std::string(e->what()) ==
      "t.json:2: fracture 0: unknown Limit \"Eclipped\" (use Erecovered, Eextended or Etruncated)");
  auto message = [](const std::string& text) {
    const auto err = parse_error_of([&] { parse_dfn_config(text, "c.json"); });
    return err ? std::string(err->what()) : std::string("no error");
  };
  CHECK(message(R"({"Fractures": [{"Index": -1, "Nodes": []}]})") ==
        "c.json:1: Fractures[0]: Index must be an integer from 0 to 999999999 (got -1)");
  CHECK(message(R"({"Fractures": [{"Index": 1.5, "Nodes": []}]})") ==
        "c.json:1: Fractures[0]: Index must be an integer from 0 to 999999999 (got 1.5)");
  CHECK(message(R"({"Fractures": [{"Nodes": []}]})") == "c.json:1: Fractures[0] has no \"Index\"");
  CHECK(message("{\"Fractures\": [{\"Index\": 2, \"Nodes\": [[0,0,0],\n[1,\"0\",0]]}]}") ==
        "c.json:2: fracture 2: corner 1: y must be a number (got \"0\")");
  CHECK(message(R"({"Fractures": [{"Index": 2, "Nodes": [[0,0,0],[1,0]]}]})") ==
        "c.json:1: fracture 2: corner 1 must be [x, y, z] (got [1,0])");
  CHECK(message(R"({"Fractures": [{"Index": 2, "MatID": 1, "MaterialID": 2, "Nodes": []}]})") ==
        "c.json:1: both \"MaterialID\" and \"MatID\" are given; give one");
  CHECK(message(R"({"Fractures": [{"Index": 2, "MatID": 0, "Nodes": []}]})") ==
        "c.json:1: fracture 2: MatID must be an integer from 1 to 2147483647 (got 0)");
  CHECK(message(R"({"TolDist": -1})") == "c.json:1: TolDist must be >= 0 (got -1)");
  CHECK(message(R"({"TolAngle": 2})") ==
        "c.json:1: TolAngle must be an angle in radians from 0 to pi/2 (got 2)");
  CHECK(
      message(
          R"({"PZGenGrid": {"Dimensions": [1,1,1], "MMeshType": "EQuadrilateral", "Nels": [1,1,1]}})") ==
      "c.json:1: MMeshType \"EQuadrilateral\" is a 2D element type; dfnkit meshes 3D domains (use "
      "EHexahedral, ETetrahedral, EPrismatic or EPyramidal)");
  CHECK(message("{\"PZGenGrid\": {\"Dimensions\": [1,0,1],\n\"MMeshType\": \"EHexahedral\", "
                "\"Nels\": [1,1,1]}}") ==
        "c.json:1: PZGenGrid: the box is empty along y (from 0 to 0)");
  CHECK(
      message(
          R"({"PZGenGrid": {"Dimensions": [1,1,1], "MMeshType": "EHexahedral", "Nels": [1,0,1]}})") ==
      "c.json:1: PZGenGrid Nels[1] must be an integer from 1 to 2147483647 (got 0)");
  CHECK(
      message(R"({"PZGenGrid": {"Dimensions": [1,1,1], "MMeshType": "EHexahedral", "Nels": [1,1,1]},
                    "Mesh": "x.msh"})") ==
      "c.json:2: both \"PZGenGrid\" and \"Mesh\" are given; give one coarse mesh");
  CHECK(
      message(
          R"({"PZGenGrid": {"maxX": [1,1,1], "xf": [1,1,1], "MMeshType": "EHexahedral", "Nels": [1,1,1]}})") ==
      "c.json:1: both \"maxX\" and \"xf\" are given; give one");
  CHECK(message("[1, 2]") == "c.json:1: the top level must be an object {...} (got [1,2])");
  CHECK(message(R"({"Fractures": {"Index": 0}})") ==
        "c.json:1: Fractures must be an array [...] (got {\"Index\":0})");
  CHECK(message(R"({"fractures": [], "Fractures": []})") ==
        "c.json:1: both \"Fractures\" and \"fractures\" are given; give one");
  CHECK(message(R"({"domain": {"min": [0,0,0], "max": [1,-1,1]}, "fractures": []})") ==
        "c.json:1: domain: min must be below max on every axis (y: 0 >= -1)");
}

TEST_CASE("bad input: .geo references to undefined points or lines or loops or surfaces") {
  auto e =
      parse_error_of([] { geo("Point(1) = {0,0,0};\nPoint(2) = {1,0,0};\nLine(1) = {1, 3};\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.geo:3: Line 1: undefined point 3");
  e = parse_error_of([] {
    geo("Point(1) = {0,0,0};\nPoint(2) = {1,0,0};\nLine(1) = {1,2};\nLine Loop(1) = {1, -7};\n");
  });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.geo:4: Line Loop 1: undefined line 7");
  e = parse_error_of([] { geo("Plane Surface(1) = {3};\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.geo:1: Plane Surface 1: undefined curve loop 3");
  e = parse_error_of([] { geo("Point(1) = {0,0,0}; Physical Surface(\"FRACTURE_0\") = {9};\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "t.geo:1: Physical Surface \"FRACTURE_0\" refers to surface 9, which is not a Plane "
        "Surface of this file");
  e = parse_error_of([] { geo("Point(1) = {0, 0, zz};\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.geo:1: undefined variable \"zz\" in Point 1");
  e = parse_error_of([] { geo("Point(1) = {0,0,0};\nPoint(1) = {1,0,0};\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) == "t.geo:2: Point 1 is defined twice (first at line 1)");
}

TEST_CASE("bad input: a .geo curve loop that does not close") {
  const std::string pts =
      "Point(1) = {0,0,0}; Point(2) = {1,0,0}; Point(3) = {1,1,0}; Point(4) = {0,1,0};\n"
      "Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};\n";
  auto e = parse_error_of([&] { geo(pts + "Curve Loop(1) = {1, 2, 3};\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "t.geo:3: Curve Loop 1 does not close: line 3 ends at point 4 but the first, line 1, "
        "starts at point 1");
  e = parse_error_of([&] { geo(pts + "\nLine Loop(1) = {1, -2, 3, 4};\n"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "t.geo:4: Line Loop 1 does not close: no line of it starts at point 2, where line 1 ends");
  e = parse_error_of([&] {
    geo(pts +
        "Point(5) = {2,0,0}; Line(5) = {2,5}; Line(6) = {5,2};\nCurve Loop(1) = {1,2,3,4,5,6};\n");
  });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "t.geo:4: Curve Loop 1 is not one loop: it closes at point 1 before line 5 is used");
  // Lines out of order (as case1_mesh1k.geo's Line Loop 59) are sorted as Gmsh does.
  const FractureList sorted = geo(pts +
                                  "Curve Loop(1) = {1, 3, 2, 4};\nPlane Surface(1) = "
                                  "{1};\nPhysical Surface(\"FRACTURE_0\") = {1};\n");
  CHECK(sorted.fractures[0].corners ==
        std::vector<Point3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
}

TEST_CASE("bad input: .geo statements outside the subset and holes and syntax") {
  const std::string square =
      "Point(1) = {0,0,0}; Point(2) = {1,0,0}; Point(3) = {1,1,0}; Point(4) = {0,1,0};\n"
      "Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};\n"
      "Curve Loop(1) = {1,2,3,4};\n";
  auto message = [](const std::string& text) {
    const auto err = parse_error_of([&] { geo(text); });
    return err ? std::string(err->what()) : std::string("no error");
  };
  CHECK(message("a = 1;\nExtrude {0,0,1} { Surface{1}; }\n") ==
        "t.geo:2: unsupported statement \"Extrude {0,0,1} { Surface{1}\"");
  CHECK(message("Circle(1) = {1, 2, 3};") ==
        "t.geo:1: unsupported statement \"Circle(1) = {1, 2, 3}\"");
  CHECK(message("Foo.Bar = 1;") == "t.geo:1: unsupported statement \"Foo.Bar = 1\"");
  CHECK(message("Surface(1) = {1};") ==
        "t.geo:1: Surface(...) (a surface filling) is not supported: fractures must be Plane "
        "Surface");
  CHECK(message(square +
                "Point(5) = {0.2,0.2,0}; Point(6) = {0.4,0.2,0}; Point(7) = {0.3,0.4,0};\n"
                "Line(5) = {5,6}; Line(6) = {6,7}; Line(7) = {7,5}; Curve Loop(2) = {5,6,7};\n"
                "Plane Surface(1) = {1, 2};\nPhysical Surface(\"FRACTURE_3\") = {1};\n") ==
        "t.geo:6: fracture 3: Plane Surface 1 has a hole (curve loop 2); a fracture with a hole is "
        "not convex");
  CHECK(message("Point(1) = {0,0,0}") ==
        "t.geo:1: expected \";\" in Point 1, got the end of the file");
  CHECK(message("Point(0) = {0,0,0};") == "t.geo:1: Point tag must be a positive integer (got 0)");
  CHECK(message("Point(1.5) = {0,0,0};") ==
        "t.geo:1: Point tag must be a positive integer (got 1.5)");
  CHECK(message("Point(1) = {0,0};") ==
        "t.geo:1: Point 1 needs {x, y, z} or {x, y, z, size} (got 2 values)");
  CHECK(message("x = Foo(1);") == "t.geo:1: unknown function \"Foo\" in the assignment to \"x\"");
  CHECK(message("x = Atan2(1);") == "t.geo:1: \"Atan2\" takes 2 argument(s), got 1");
  CHECK(message("s = \"text\";") == "t.geo:1: string variables are not supported (\"s\")");
  CHECK(message("x = 1;\n/* never closed\n") == "t.geo:2: unterminated /* comment");
  CHECK(message("x = 1 @ 2;") == "t.geo:1: unexpected character \"@\"");
  CHECK(message("x = " + std::string(300, '(') + "1" + std::string(300, ')') + ";") ==
        "t.geo:1: expression nested too deeply in the assignment to \"x\"");
  CHECK(message("newp = 3;") == "t.geo:1: cannot assign to \"newp\"");
  CHECK(message("x += 1;") == "t.geo:1: undefined variable \"x\"");
  CHECK(message("// nothing\n") == "t.geo: no fractures: the file defines no points");
  CHECK(message(square + "Plane Surface(1) = {1};\n") ==
        "t.geo: no fractures: no Physical Surface name matches \"FRACTURE\" and every plane "
        "surface lies on "
        "a face of the domain box");
  // A polygon error names the .geo point of the offending corner.
  CHECK(
      message(
          "Point(1) = {0,0,0}; Point(2) = {2,0,0}; Point(3) = {1,0.5,0}; Point(4) = {2,2,0};"
          "Point(5) = {0,2,0};\nLine(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,5};"
          "Line(5) = {5,1};\nCurve Loop(1) = {1:5};\nPlane Surface(1) = {1};\n"
          "Physical Surface(\"FRACTURE_0\") = {1};\n")
          .find("t.geo:4: fracture 0: not convex: corner ") == 0);
}

TEST_CASE("bad input: CSV fields and files") {
  auto message = [](const std::string& text) {
    const auto err = parse_error_of([&] { csv(text); });
    return err ? std::string(err->what()) : std::string("no error");
  };
  CHECK(message("0,0,0,1,1,1\n0,0,0,1,x,0,0,1,0\n") ==
        "t.csv:2: fracture 0: field 5 is not a number (\"x\")");
  CHECK(message("0,0,0,1,,0,0,1,0\n") == "t.csv:1: fracture 0: field 5 is empty");
  CHECK(message("0,0,0,1,1,nan\n") == "t.csv:1: domain row: field 6 is not finite (nan)");
  CHECK(message("0,0,0,1,0,1\n") ==
        "t.csv:1: domain row: min must be below max on every axis (y: 0 >= 0)");
  CHECK(message("\xEF\xBB\xBF# BOM and comment\r\n0,0,0,1,0,0,0,1,0\r\n") == "no error");
  CHECK(message("1e999,0,0,1,0,0,0,1,0\n") ==
        "t.csv:1: fracture 0: corner 0 has a non-finite coordinate (inf, 0, 0)");
  const auto e = parse_error_of([] { read_fractures("list.txt"); });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "list.txt: unknown fracture list format \".txt\" (expected .json, .csv, .geo or .dat for dfnWorks polygons; or name the format)");
  CHECK_THROWS_AS(read_fractures(scratch("does_not_exist.csv")), FileError);
  CHECK_THROWS_AS(read_dfn_config(scratch("does_not_exist.json")), FileError);
}

// -----------------------------------------------------------------------------------------
// Properties

namespace {

// A convex polygon with integer coordinates in the plane z = a*x + b*y + c (exactly
// representable), from random lattice points (their strict convex hull).
std::vector<Point3> lattice_polygon(const std::vector<std::pair<int, int>>& uv, int a, int b,
                                    int c) {
  std::vector<std::pair<long, long>> p(uv.begin(), uv.end());
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return {};
  auto cross = [](std::pair<long, long> o, std::pair<long, long> s, std::pair<long, long> t) {
    return (s.first - o.first) * (t.second - o.second) -
           (s.second - o.second) * (t.first - o.first);
  };
  std::vector<std::pair<long, long>> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  if (hull.size() < 3) return {};
  std::vector<Point3> out;
  for (const auto& [u, v] : hull) out.push_back({double(u), double(v), double(a * u + b * v + c)});
  return out;
}

rc::Gen<std::vector<Point3>> gen_polygon() {
  return rc::gen::suchThat(
      rc::gen::apply(lattice_polygon,
                     rc::gen::container<std::vector<std::pair<int, int>>>(
                         rc::gen::pair(rc::gen::inRange(-50, 51), rc::gen::inRange(-50, 51))),
                     rc::gen::inRange(-3, 4), rc::gen::inRange(-3, 4), rc::gen::inRange(-100, 101)),
      [](const std::vector<Point3>& p) { return p.size() >= 3; });
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string as_csv(const std::vector<std::vector<Point3>>& polys) {
  std::string s;
  for (const auto& p : polys) {
    for (std::size_t k = 0; k < p.size(); ++k)
      s += (k ? "," : "") + num(p[k].x) + "," + num(p[k].y) + "," + num(p[k].z);
    s += "\n";
  }
  return s;
}

std::string as_json(const std::vector<std::vector<Point3>>& polys) {
  std::string s = "{\"Fractures\": [\n";
  for (std::size_t i = 0; i < polys.size(); ++i) {
    s += std::string(i ? "," : "") + "{\"Index\": " + std::to_string(i) + ", \"Nodes\": [";
    for (std::size_t k = 0; k < polys[i].size(); ++k)
      s += std::string(k ? "," : "") + "[" + num(polys[i][k].x) + "," + num(polys[i][k].y) + "," +
           num(polys[i][k].z) + "]";
    s += "]}\n";
  }
  return s + "]}\n";
}

// Each polygon as a .geo loop; edges whose midpoint is exactly representable get split there
// (as PorePy splits edges at intersections), which the reader must undo.
std::string as_geo(const std::vector<std::vector<Point3>>& polys, bool split) {
  std::string s = "h = 0.1;\n";
  int point = 0, line = 0;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    std::vector<Point3> loop;
    const auto& p = polys[i];
    for (std::size_t k = 0; k < p.size(); ++k) {
      loop.push_back(p[k]);
      const Point3& q = p[(k + 1) % p.size()];
      if (split && k % 2 == 0)
        loop.push_back({(p[k].x + q.x) / 2, (p[k].y + q.y) / 2, (p[k].z + q.z) / 2});
    }
    const int first_point = point + 1, first_line = line + 1;
    for (const Point3& c : loop)
      s += "p = newp; Point(p) = {" + num(c.x) + ", " + num(c.y) + ", " + num(c.z) + ", h};\n",
          ++point;
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const int a = first_point + int(k), b = first_point + int((k + 1) % loop.size());
      s += "l = newl; Line(l) = {" + std::to_string(a) + ", " + std::to_string(b) + "};\n", ++line;
    }
    s += "ll = newll; Curve Loop(ll) = {" + std::to_string(first_line) + ":" +
         std::to_string(line) + "};\n";
    s += "s = news; Plane Surface(s) = {ll};\nPhysical Surface(\"FRACTURE_" + std::to_string(i) +
         "\") = {s};\n";
  }
  return s;
}

}  // namespace

TEST_CASE("property: CSV and JSON and .geo of the same polygons read back to the same corners") {
  rc::prop("round trip", [] {
    const std::size_t count = *rc::gen::inRange<std::size_t>(1, 5);
    const auto polys = *rc::gen::container<std::vector<std::vector<Point3>>>(count, gen_polygon());
    const bool split = *rc::gen::arbitrary<bool>();
    const FractureList c = csv(as_csv(polys));
    const FractureList j = json_list(as_json(polys));
    const FractureList g = geo(as_geo(polys, split));
    RC_ASSERT(c.fractures.size() == polys.size());
    RC_ASSERT(j.fractures.size() == polys.size());
    RC_ASSERT(g.fractures.size() == polys.size());
    for (std::size_t i = 0; i < polys.size(); ++i) {
      RC_ASSERT(c.fractures[i].corners == polys[i]);
      RC_ASSERT(j.fractures[i].corners == polys[i]);
      RC_ASSERT(g.fractures[i].corners == polys[i]);
      RC_ASSERT(g.fractures[i].index == int(i));
    }
  });
}

TEST_CASE("property: acceptance does not depend on where the corner list starts or its direction") {
  rc::prop("rotation and reversal", [] {
    // Lattice points in a plane, not necessarily convex or in order.
    const std::size_t count =
        *rc::gen::inRange<std::size_t>(3, 8);  // 2 corners would be a domain row
    const auto uv = *rc::gen::container<std::vector<std::pair<int, int>>>(
        count, rc::gen::pair(rc::gen::inRange(-5, 6), rc::gen::inRange(-5, 6)));
    std::vector<Point3> p;
    for (const auto& [u, v] : uv) p.push_back({double(u), double(v), double(u - v)});
    const std::size_t r = *rc::gen::inRange<std::size_t>(0, p.size());
    std::vector<Point3> q(p.begin() + std::ptrdiff_t(r), p.end());
    q.insert(q.end(), p.begin(), p.begin() + std::ptrdiff_t(r));
    if (*rc::gen::arbitrary<bool>()) std::reverse(q.begin(), q.end());
    std::optional<FractureList> a, b;
    try {
      a = csv(as_csv({p}));
    } catch (const ParseError&) {
    }
    try {
      b = csv(as_csv({q}));
    } catch (const ParseError&) {
    }
    RC_ASSERT(a.has_value() == b.has_value());
    if (a) {
      RC_ASSERT(a->fractures.size() == 1u);
      RC_ASSERT(b->fractures.size() == 1u);
      RC_ASSERT(same_polygon(a->fractures[0].corners, b->fractures[0].corners));
    }
  });
}

TEST_CASE("property: random text gives fractures or an InputError and nothing else") {
  rc::prop("robust readers", [] {
    static const std::vector<std::string> pieces = {"Point(",
                                                    "Line(",
                                                    "Curve Loop(",
                                                    "Plane Surface(",
                                                    "Physical Surface(\"FRACTURE_",
                                                    ")",
                                                    "=",
                                                    "{",
                                                    "}",
                                                    ",",
                                                    ";",
                                                    "1",
                                                    "2",
                                                    "3",
                                                    "-1",
                                                    "0.5",
                                                    "1e999",
                                                    "nan",
                                                    "x",
                                                    "newp",
                                                    "newl",
                                                    "news",
                                                    "newll",
                                                    ":",
                                                    "^",
                                                    "(",
                                                    "/*",
                                                    "*/",
                                                    "//",
                                                    "\n",
                                                    "\"",
                                                    "[",
                                                    "]",
                                                    "{\"Fractures\":",
                                                    "\"Index\":",
                                                    "\"Nodes\":",
                                                    "\"fractures\":",
                                                    "\"id\":",
                                                    "\"points\":",
                                                    "[0,0,0]",
                                                    "[1,0,0]",
                                                    "[0,1,0]",
                                                    "0,0,0,1,0,0,0,1,0"};
    const auto parts = *rc::gen::container<std::vector<std::size_t>>(
        rc::gen::inRange<std::size_t>(0, pieces.size()));
    std::string text;
    for (std::size_t k : parts) text += pieces[k];
    for (FractureFormat f : {FractureFormat::Csv, FractureFormat::Json, FractureFormat::Geo}) {
      try {
        const FractureList l = parse_fractures(text, f, "r");
        for (const FractureSpec& s : l.fractures) RC_ASSERT(s.corners.size() >= 3);
      } catch (const dfn::kernel::InputError&) {
      }
    }
  });
}

TEST_CASE("fuzz regressions: every input gives fractures or an InputError") {
  // Files as fuzz/fractures_fuzz.cpp reads them: the first byte chooses the reader (modulo 4:
  // CSV, JSON list, .geo, configuration; bit 2 turns the .geo split tolerance off).
  const fs::path dir = data("fuzz_regressions");
  REQUIRE(fs::is_directory(dir));
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    const std::string bytes = s.str();
    INFO(entry.path().string());
    REQUIRE(!bytes.empty());
    FractureReadOptions options;
    if (bytes[0] & 4) options.geo_split_tolerance = 0;
    const std::string text = bytes.substr(1);
    try {
      switch (static_cast<unsigned char>(bytes[0]) % 4) {
        case 0:
          parse_fractures_csv(text, "r.csv", options);
          break;
        case 1:
          parse_fractures_json(text, "r.json", options);
          break;
        case 2:
          parse_fractures_geo(text, "r.geo", options);
          break;
        default: {
          DfnConfigOptions c;
          c.require_mesh_file = false;
          c.fractures = options;
          parse_dfn_config(text, "r/config.json", c);
        }
      }
    } catch (const dfn::kernel::InputError& e) {
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
    }
    ++count;
  }
  CHECK(count > 0);
}
