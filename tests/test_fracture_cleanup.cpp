// What every fracture reader adds after reading: nearly planar polygons projected onto
// their plane when asked, warnings for duplicate fractures, and unknown JSON keys listed
// (or refused in strict mode).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "dfnkit/io/fracture_json.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/parse_error.h"

using namespace dfn::io;

namespace {

// A pentagon on z = 0.3 + 0.1234567 x + 0.0765432 y with z rounded to 4 decimals: corner 3 is
// 2.6e-5 off the plane of corners 0, 1, 2 (the default tolerance allows 1.1e-6).
const char* kRounded = "0.1,0.1,0.32,0.9,0.13,0.4211,0.85,0.9,0.4738,0.2,0.8,0.3859,0.05,0.45,0.3406\n";

bool contains(const std::vector<std::string>& v, const std::string& part) {
  for (const auto& s : v)
    if (s.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("fracture readers: a nearly planar polygon is refused unless projected onto its plane") {
  CHECK_THROWS_WITH(parse_fractures(kRounded, FractureFormat::Csv, "r.csv"), Catch::Contains("off the plane"));
  FractureReadOptions o;
  o.project_to_plane = 1e-3;
  const FractureList list = parse_fractures(kRounded, FractureFormat::Csv, "r.csv", o);
  REQUIRE(list.fractures.size() == 1);
  const FractureSpec& f = list.fractures[0];
  REQUIRE(f.corners.size() == 5);
  REQUIRE(f.polygon);  // validated again, with the default planarity tolerance
  CHECK(f.polygon->max_corner_offset_inexact() <= 1e-12 * f.polygon->diameter_inexact());
  CHECK(contains(list.warnings, "fracture 0 (r.csv:1) is not planar: projected onto its best-fit plane"));
  // Each corner moved by less than the input's largest offset.
  const double z[5] = {0.32, 0.4211, 0.4738, 0.3859, 0.3406};
  for (std::size_t k = 0; k < 5; ++k) CHECK(std::fabs(f.corners[k].z - z[k]) < 3e-5);
  // Beyond the projection tolerance: still refused.
  o.project_to_plane = 1e-6;
  CHECK_THROWS_WITH(parse_fractures(kRounded, FractureFormat::Csv, "r.csv", o), Catch::Contains("off the plane"));
  // A larger planarity tolerance accepts it as it is, without a warning.
  FractureReadOptions loose;
  loose.planarity_tolerance = 1e-3;
  const FractureList as_is = parse_fractures(kRounded, FractureFormat::Csv, "r.csv", loose);
  CHECK(as_is.warnings.empty());
  CHECK(as_is.fractures[0].corners[3].z == 0.3859);
}

TEST_CASE("fracture readers: the same polygon twice, in any order, is a warning") {
  const std::string a = "0,0,0.5,1,0,0.5,1,1,0.5,0,1,0.5\n";
  const std::string rotated_reversed = "1,1,0.5,1,0,0.5,0,0,0.5,0,1,0.5\n";
  const std::string other = "0,0,0.6,1,0,0.6,1,1,0.6,0,1,0.6\n";
  const FractureList list = parse_fractures(a + other + rotated_reversed + a, FractureFormat::Csv, "d.csv");
  REQUIRE(list.fractures.size() == 4);
  REQUIRE(list.warnings.size() == 2);
  CHECK_THAT(list.warnings[0], Catch::Contains("fracture 2 (d.csv:3) has the same corners as fracture 0 (d.csv:1)"));
  CHECK_THAT(list.warnings[1], Catch::Contains("fracture 3 (d.csv:4) has the same corners as fracture 0 (d.csv:1)"));
  CHECK(parse_fractures(a + other, FractureFormat::Csv, "d.csv").warnings.empty());
  // The JSON reader too.
  const std::string json = "{\"fractures\": [{\"id\": 0, \"points\": [[0,0,0],[1,0,0],[1,1,0]]},\n"
                           "{\"id\": 1, \"points\": [[1,1,0],[0,0,0],[1,0,0]]}]}";
  CHECK(contains(parse_fractures(json, FractureFormat::Json, "d.json").warnings, "has the same corners as fracture 0"));
}

TEST_CASE("fracture readers: unknown JSON keys are listed with their lines, or refused when strict") {
  const std::string text =
      "{\n  \"TolDistance\": 0.1,\n  \"Fractures\": [{\"Index\": 0, \"Nodes\": [[0,0,0],[1,0,0],[1,1,0]],\n"
      "    \"Limt\": \"Erecovered\"}]\n}\n";
  const FractureList list = parse_fractures(text, FractureFormat::Json, "k.json");
  REQUIRE(list.warnings.size() == 1);
  CHECK(list.warnings[0] == "k.json: unknown keys ignored: \"TolDistance\" (line 2), \"Fractures[].Limt\" (line 4)");
  DfnConfigOptions co;
  co.require_mesh_file = false;
  CHECK(contains(parse_dfn_config(text, "k.json", co).fractures.warnings, "\"TolDistance\" (line 2)"));
  FractureReadOptions strict;
  strict.strict_keys = true;
  try {
    (void)parse_fractures(text, FractureFormat::Json, "k.json", strict);
    FAIL("strict mode accepted an unknown key");
  } catch (const ParseError& e) {
    CHECK(e.line() == 2);
    CHECK_THAT(e.message(), Catch::Contains("unknown key \"TolDistance\""));
  }
  // Known keys only: nothing to say.
  const std::string clean = "{\"Fractures\": [{\"Index\": 0, \"Nodes\": [[0,0,0],[1,0,0],[1,1,0]]}]}";
  CHECK(parse_fractures(clean, FractureFormat::Json, "c.json", strict).warnings.empty());
}
