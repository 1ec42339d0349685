// Fracture-list writers: what they write reads back as the same list (CSV and thesis JSON),
// on generated networks, on the Berre et al. benchmark fractures and on hand-made lists.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "dfnkit/generator/generate_network.h"
#include "dfnkit/io/fracture_csv.h"
#include "dfnkit/io/fracture_json.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/fracture_write.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/error.h"

using namespace dfn;
using namespace dfn::io;

namespace {

FractureList generated(std::uint64_t seed, int count) {
  generator::FamilySpec f;
  f.count = count;
  f.size.law = generator::SizeLaw::PowerLaw;
  f.size.alpha = 2;
  f.size.r_min = 0.01;
  f.size.r_max = 0.3;
  generator::FamilySpec g;
  g.count = count / 2;
  g.shape.kind = generator::ShapeKind::Rectangle;
  g.size.r_min = g.size.r_max = 0.1;
  generator::GeneratorParameters p;
  p.domain = {{-1, 0, 2.5}, {1, 1e-3, 3}};
  p.families = {f, g};
  p.seed = seed;
  return generator::generate_network(p).fractures;
}

void same_fractures(const FractureList& a, const FractureList& b, bool indices_limits_materials) {
  REQUIRE(a.fractures.size() == b.fractures.size());
  for (std::size_t k = 0; k < a.fractures.size(); ++k) {
    INFO("fracture " << k);
    CHECK(a.fractures[k].corners == b.fractures[k].corners);
    if (!indices_limits_materials) continue;
    CHECK(a.fractures[k].index == b.fractures[k].index);
    CHECK(a.fractures[k].limit == b.fractures[k].limit);
    CHECK(a.fractures[k].material_id == b.fractures[k].material_id);
  }
}

}  // namespace

TEST_CASE("csv: a generated network reads back with the same doubles and its domain") {
  const FractureList list = generated(5, 400);
  const std::string text = format_fractures_csv(list);
  const FractureList back = parse_fractures_csv(text, "g.csv");
  REQUIRE(back.domain == list.domain);
  same_fractures(list, back, false);
  for (std::size_t k = 0; k < back.fractures.size(); ++k) CHECK(back.fractures[k].index == int(k));
  // And writing what was read gives the same text.
  CHECK(format_fractures_csv(back) == text);
}

TEST_CASE("json: a list reads back with indices, limits, materials, tolerances and its grid") {
  FractureList list = generated(9, 100);
  list.fractures[3].limit = FractureLimit::Truncated;
  list.fractures[4].limit = FractureLimit::Extended;
  list.fractures[5].material_id = 7;
  list.fractures[6].index = 999;
  FractureJsonWriteOptions o;
  o.grid = GridSpec{*list.domain, {3, 1, 2}, CellType::Tetrahedron, 0};
  o.tol_dist = 1e-3;
  o.tol_angle = 0.05;
  const std::string text = format_fractures_json(list, o);
  const DfnConfig c = parse_dfn_config(text, "g.json");
  REQUIRE(c.grid);
  CHECK(c.grid->box == *list.domain);
  CHECK(c.grid->cells == std::array<int, 3>{3, 1, 2});
  CHECK(c.grid->cell_type == CellType::Tetrahedron);
  CHECK(c.tol_dist == 1e-3);
  CHECK(c.tol_angle == 0.05);
  CHECK(c.ignored_keys.empty());
  same_fractures(list, c.fractures, true);
  // Without a grid: the fractures only.
  const FractureList bare = parse_fractures_json(format_fractures_json(list), "b.json");
  CHECK_FALSE(bare.domain);
  same_fractures(list, bare, true);
}

TEST_CASE("the Berre et al. benchmark fractures round-trip through both writers") {
  for (const char* name : {"csv/case2.csv", "csv/case3.csv", "csv/case4.csv"}) {
    INFO(name);
    const std::string path = std::string(DFNKIT_TEST_DATA) + "/berre2021/" + name;
    if (!std::filesystem::exists(path)) FAIL("missing " << path);
    const FractureList list = read_fractures(path);
    const FractureList csv = parse_fractures_csv(format_fractures_csv(list), "r.csv");
    CHECK(csv.domain == list.domain);
    same_fractures(list, csv, false);
    const FractureList json = parse_fractures_json(format_fractures_json(list), "r.json");
    same_fractures(list, json, true);
  }
}

TEST_CASE("write_fractures chooses the format by extension, writes atomically, refuses others") {
  const std::filesystem::path dir = std::filesystem::path(DFNKIT_TEST_SCRATCH) / "fracture_write";
  std::filesystem::create_directories(dir);
  const FractureList list = generated(2, 20);
  write_fractures(list, (dir / "n.csv").string());
  write_fractures(list, (dir / "n.json").string());
  same_fractures(list, read_fractures((dir / "n.csv").string()), false);
  same_fractures(list, read_fractures((dir / "n.json").string()), true);
  CHECK_THROWS_AS(write_fractures(list, (dir / "n.geo").string()), kernel::InputError);
  CHECK_THROWS_AS(write_fractures(list, (dir / "n.txt").string()), kernel::InputError);
  CHECK_FALSE(std::filesystem::exists(dir / "n.txt"));
  CHECK_THROWS_AS(write_fractures(list, (dir / "no_such_dir" / "n.csv").string()), FileError);
}

TEST_CASE("an empty list and a list without a domain are written as such") {
  FractureList empty;
  CHECK(format_fractures_csv(empty).empty());
  CHECK(parse_fractures_json(format_fractures_json(empty), "e.json").fractures.empty());
  FractureList one;
  FractureSpec f;
  f.corners = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.fractures.push_back(f);
  CHECK(format_fractures_csv(one) == "0,0,0,1,0,0,0,1,0\n");
  one.fractures[0].corners[1].x = std::nan("");
  CHECK_THROWS_AS(format_fractures_csv(one), kernel::InputError);
}
