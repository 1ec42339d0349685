// dfnWorks' polygon files (converters/src/fracture_dfnworks.cpp): dfnWorks' own example
// files (tests/data/dfnworks), the layout's freedoms, and bad input with its line.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dfnkit/io/fracture_dfnworks.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/parse_error.h"
#include "support/parse_error_of.h"

namespace {

namespace fs = std::filesystem;
using namespace dfn::io;
using Catch::Matchers::Contains;

std::string dfnworks_data(const std::string& name) { return std::string(DFNKIT_TEST_DATA) + "/dfnworks/" + name; }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

using dfn::test_io::parse_error_of;

// The numbers of the line's `{x, y, z}` groups, read independently of the reader (by
// replacing the punctuation with spaces).
std::vector<Point3> corners_of_line(std::string line) {
  for (char& c : line)
    if (c == '{' || c == '}' || c == ',') c = ' ';
  std::istringstream in(line);
  int k = 0;
  in >> k;
  std::vector<Point3> out(static_cast<std::size_t>(k));
  for (Point3& p : out) in >> p.x >> p.y >> p.z;
  return out;
}

}  // namespace

TEST_CASE("dfnWorks' examples/user_polygons/polygons.dat: nine polygons, 1-based, corners as written") {
  const std::string path = dfnworks_data("user_polygons.dat");
  REQUIRE(fracture_format_from_path(path) == FractureFormat::Dfnworks);
  const FractureList list = read_fractures(path);
  REQUIRE(list.fractures.size() == 9);
  CHECK_FALSE(list.domain);
  std::istringstream lines(slurp(path));
  std::string line;
  std::getline(lines, line);  // the header
  for (std::size_t i = 0; i < 9; ++i) {
    INFO("fracture " << i + 1);
    REQUIRE(std::getline(lines, line));
    const FractureSpec& f = list.fractures[i];
    CHECK(f.index == int(i) + 1);
    CHECK(f.line == int(i) + 2);
    CHECK(f.file == path);
    CHECK(f.limit == FractureLimit::Recovered);
    CHECK(f.material_id == default_material_id(int(i) + 1));
    const std::vector<Point3> want = corners_of_line(line);
    // The reader keeps every corner (dfnGen's vertices are neither repeated nor collinear),
    // each parsed to the same double as the C++ stream gives.
    CHECK(f.corners == want);
    // Inside dfnWorks' domain of size 20 centred on the origin (dfnGen truncated them to it).
    for (const Point3& p : f.corners) CHECK((p.x >= -10 && p.x <= 10 && p.y >= -10 && p.y <= 10 && p.z >= -10 && p.z <= 10));
  }
}

TEST_CASE("dfnWorks' documentation example: a header announcing 13 polygons over 12 lines is refused at the header") {
  const std::string path = dfnworks_data("docs_dfngen_example.dat");
  const auto e = parse_error_of([&] { read_fractures(path); });
  REQUIRE(e);
  CHECK(e->line() == 1);
  CHECK_THAT(e->what(), Contains(path + ":1:") && Contains("nPolygons: 13 announces more polygons than the 12 lines"));
  // Told 12, the same polygons read, each with its own line.
  std::string text = slurp(path);
  text.replace(text.find("13"), 2, "12");
  const FractureList list = parse_fractures_dfnworks(text, "fixed.dat");
  REQUIRE(list.fractures.size() == 12);
  CHECK(list.fractures[2].corners.size() == 7);
  CHECK(list.fractures[11].line == 13);
}

TEST_CASE("dfnWorks layout: comments, blank lines, spaces and signs are free, and the format by name") {
  const std::string text =
      "// a dfnWorks polygon file\n"
      "\n"
      "nPolygons:2   // two\n"
      "3 {0,0,0.5}{1, 0, 0.5}   {  0 , 1 , +0.5 }\n"
      "\r\n"
      "4 {-1e-1, 0.25, 0.25} {0.5, 0.25, 0.25} {0.5, 0.25, 0.75} {-0.1, 0.25, 0.75} // last\r\n";
  const FractureList list = parse_fractures(text, FractureFormat::Dfnworks, "t.txt");
  REQUIRE(list.fractures.size() == 2);
  CHECK(list.fractures[0].corners == std::vector<Point3>{{0, 0, 0.5}, {1, 0, 0.5}, {0, 1, 0.5}});
  CHECK(list.fractures[1].corners[0] == Point3{-0.1, 0.25, 0.25});
  CHECK(list.fractures[1].line == 6);
  CHECK(parse_fracture_format("dfnworks") == FractureFormat::Dfnworks);
  CHECK(std::string(to_string(FractureFormat::Dfnworks)) == "dfnworks");
  CHECK_FALSE(parse_fracture_format("DFNWORKS"));
  CHECK(parse_fractures_dfnworks("nPolygons: 0\n", "empty.dat").fractures.empty());
}

TEST_CASE("dfnWorks bad input: a ParseError with the file, the line and what is wrong") {
  const std::string ok = "3 {0,0,0} {1,0,0} {0,1,0}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "t.dat: no \"nPolygons: N\" header"},
      {"nPolygon: 1\n" + ok, "t.dat:1: expected the dfnWorks header \"nPolygons: N\""},
      {"nPolygons: x\n" + ok, "t.dat:1: nPolygons: expected a number of polygons"},
      {"nPolygons: -1\n" + ok, "t.dat:1: nPolygons: expected a number of polygons"},
      {"nPolygons: 1 2\n" + ok, "t.dat:1: nPolygons: expected a number of polygons"},
      {"nPolygons: 1\n" + ok + ok, "t.dat:3: fracture 2: more polygons than the header's nPolygons: 1 (line 1)"},
      {"nPolygons: 2\n" + ok, "t.dat:1: nPolygons: 2 announces more polygons than the 1 lines"},
      {"nPolygons: 1\n2.5 {0,0,0} {1,0,0} {0,1,0}\n", "t.dat:2: fracture 1: the vertex count is not a non-negative integer (\"2.5\")"},
      {"nPolygons: 1\n2 {0,0,0} {1,0,0}\n", "t.dat:2: fracture 1: 2 vertices; a polygon has at least 3"},
      {"nPolygons: 1\n4 {0,0,0} {1,0,0} {0,1,0}\n", "t.dat:2: fracture 1: the line announces 4 vertices but has 3"},
      {"nPolygons: 1\n3 {0,0,0} {1,0,0} {0,1,0} {1,1,0}\n", "t.dat:2: fracture 1: more than the 3 vertices the line announces"},
      {"nPolygons: 1\n3 {0,0,0} {1,0} {0,1,0}\n", "t.dat:2: fracture 1, vertex 2: expected ','"},
      {"nPolygons: 1\n3 {0,0,0} (1,0,0) {0,1,0}\n", "t.dat:2: fracture 1, vertex 2: expected '{', found \"(1"},
      {"nPolygons: 1\n3 {0,0,0} {1,0,0 {0,1,0}\n", "t.dat:2: fracture 1, vertex 2: expected '}'"},
      {"nPolygons: 1\n3 {0,0,0} {1,zero,0} {0,1,0}\n", "t.dat:2: fracture 1, vertex 2: coordinate y is not a number (\"zero\")"},
      {"nPolygons: 1\n3 {0,0,0} {1,0,0} {2,0,0}\n", "t.dat:2: fracture 1"},  // collinear: the kernel refuses it
      {"nPolygons: 1\n3 {0,0,0} {1,0,0} {0,1,nan}\n", "t.dat:2: fracture 1"},
  };
  for (const auto& [text, want] : cases) {
    INFO(text);
    const auto e = parse_error_of([&] { parse_fractures_dfnworks(text, "t.dat"); });
    REQUIRE(e);
    CHECK_THAT(e->what(), Contains(want));
  }
}
