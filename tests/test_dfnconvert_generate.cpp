// dfnconvert generate, run as a user would: the options and the parameter file, the same
// bytes for the same seed, the lists it writes read back and mesh with dfnconvert mesh into a
// two-scale mesh that passes dfnconvert check.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/run_dfnconvert.h"

namespace fs = std::filesystem;

namespace {

using dfn::test_cli::Run;
using dfn::test_cli::run;

fs::path scratch() {
  fs::path d = fs::path(DFNKIT_TEST_SCRATCH) / "dfnconvert_generate";
  fs::create_directories(d);
  return d;
}

const std::string kFamily =
    "--family kappa=20,trend=45,plunge=30,alpha=2.5,min_radius=0.05,max_radius=0.5,count=150,aspect_ratio=0.8";

}  // namespace

TEST_CASE("generate: --help shows the options a dfnWorks user looks for, with examples") {
  const Run help = run("generate --help");
  CHECK(help.code == 0);
  CHECK_THAT(help.out, Catch::Contains("--family") && Catch::Contains("--domain") && Catch::Contains("--seed") &&
                           Catch::Contains("--min-distance") && Catch::Contains("kappa") &&
                           Catch::Contains("p32") && Catch::Contains("Examples"));
  CHECK_THAT(run("--help").out, Catch::Contains("generate"));
}

TEST_CASE("generate: the same seed writes the same bytes, another seed others, and the CSV reads back") {
  const fs::path d = scratch();
  const std::string a = (d / "a.csv").string(), b = (d / "b.csv").string(), c = (d / "c.csv").string();
  const std::string common = " --domain 0,0,0,2,2,2 --min-distance 0.01 " + kFamily + " --quiet";
  REQUIRE(run("generate --seed 5 -o " + a + common).code == 0);
  REQUIRE(run("generate --seed 5 -o " + b + common).code == 0);
  REQUIRE(run("generate --seed 6 -o " + c + common).code == 0);
  CHECK(dfn::test_cli::read_file(a) == dfn::test_cli::read_file(b));
  CHECK(dfn::test_cli::read_file(a) != dfn::test_cli::read_file(c));
  CHECK(dfn::test_cli::read_file(a).rfind("0,0,0,2,2,2\n", 0) == 0);  // the domain row
}

TEST_CASE("generate: the shipped parameter file works and the report says what happened") {
  const fs::path d = scratch();
  const std::string out = (d / "families.csv").string(), report = (d / "report.json").string();
  // A --family before the file is one family, not a list that swallows the file's name.
  const Run r = run("generate --family radius=0.1,count=3 " + std::string(DFNKIT_SOURCE_DIR) + "/examples/families.json -o " +
                    out + " --report " + report);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("steep set") && Catch::Contains("flat set") && Catch::Contains("intensity reached") &&
                        Catch::Contains("family 2: 3 accepted of 3"));
  const std::string json = dfn::test_cli::read_file(report);
  CHECK_THAT(json, Catch::Contains("\"p32\"") && Catch::Contains("\"too_close\"") && Catch::Contains("\"complete\": true"));
}

TEST_CASE("generate: bad parameters exit 1 or 2 naming what is wrong, and write nothing") {
  const fs::path d = scratch();
  const std::string out = (d / "bad.csv").string();
  fs::remove(out);
  const Run kappa = run("generate --family kappa=-1,radius=1,count=3 -o " + out);
  CHECK(kappa.code == 1);
  CHECK_THAT(kappa.out, Catch::Contains("kappa"));
  const Run key = run("generate --family colour=red,radius=1,count=3 -o " + out);
  CHECK(key.code == 1);
  CHECK_THAT(key.out, Catch::Contains("unknown key \"colour\""));
  const Run two = run("generate --family radius=1,count=3,p32=0.1 -o " + out);
  CHECK(two.code == 1);
  CHECK_THAT(two.out, Catch::Contains("exactly one intensity"));
  CHECK(run("generate --domain 0,0,0,1,1 --family radius=1,count=3 -o " + out).code == 2);
  CHECK(run("generate --seed -1 --family radius=1,count=3 -o " + out).code == 2);
  const Run ext = run("generate --family radius=1,count=3 -o " + (d / "bad.geo").string());
  CHECK(ext.code == 1);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("generate: a small network meshes with dfnconvert mesh and passes dfnconvert check (CSV and JSON)") {
  const fs::path d = scratch();
  const std::string csv = (d / "small.csv").string(), json = (d / "small.json").string();
  const std::string family =
      " --family kappa=5,trend=10,plunge=60,radius=0.3,count=3 --family radius=0.25,shape=rectangle,count=2";
  REQUIRE(run("generate --domain 0,0,0,1,1,1 --seed 3 --min-distance 0.1 -o " + csv + family).code == 0);
  const std::string msh = (d / "small.msh").string();
  const Run m = run("mesh --box 0,0,0,1,1,1 --cells 4,4,4 --fractures " + csv + " --tol-dist 0.01 -o " + msh);
  INFO(m.out);
  REQUIRE(m.code == 0);
  const Run c = run("check " + msh + " --fractures " + csv + " --tol-dist 0.01");
  INFO(c.out);
  CHECK(c.code == 0);
  CHECK_THAT(c.out, Catch::Contains("fracture_4"));
  // The JSON form with its PZGenGrid is a complete configuration for dfnconvert mesh.
  REQUIRE(run("generate --domain 0,0,0,1,1,1 --seed 3 --min-distance 0.1 --cells 4,4,4 --tol-dist 0.01 -o " + json +
              family)
              .code == 0);
  const std::string msh2 = (d / "small_json.msh").string();
  const Run m2 = run("mesh " + json + " -o " + msh2);
  INFO(m2.out);
  REQUIRE(m2.code == 0);
  const Run c2 = run("check " + msh2 + " --fractures " + json + " --tol-dist 0.01");
  INFO(c2.out);
  CHECK(c2.code == 0);
}

namespace {

// The largest spread of coordinate `axis` within one fracture row of a generated CSV.
double largest_spread(const std::string& csv, int axis) {
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // the domain row
  double worst = 0;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string field;
    double lo = 1e300, hi = -1e300;
    for (int k = 0; std::getline(fields, field, ','); ++k)
      if (k % 3 == axis) lo = std::min(lo, std::stod(field)), hi = std::max(hi, std::stod(field));
    worst = std::max(worst, hi - lo);
  }
  return worst;
}

}  // namespace

TEST_CASE("generate: theta/phi, trend/plunge and strike/dip name the poles as dfnWorks users mean them") {
  const fs::path d = scratch();
  const std::string out = (d / "poles.csv").string();
  const std::string tail = ",kappa=1e6,radius=0.2,count=30,shape=rectangle -o " + out + " --quiet";
  // A pole along +z (theta 0), or plunging 90 degrees: horizontal fractures, z constant.
  for (const std::string pole : {"theta=0,phi=0", "trend=0,plunge=90"}) {
    REQUIRE(run("generate --family " + pole + tail).code == 0);
    CHECK(largest_spread(dfn::test_cli::read_file(out), 2) < 0.01);
    CHECK(largest_spread(dfn::test_cli::read_file(out), 0) > 0.3);
  }
  // Vertical planes striking north (strike 0, dip 90), or a pole along x (theta 90, phi 0;
  // trend 90, plunge 0): x constant.
  for (const std::string pole : {"strike=0,dip=90", "theta=90,phi=0", "trend=90,plunge=0"}) {
    REQUIRE(run("generate --family " + pole + tail).code == 0);
    CHECK(largest_spread(dfn::test_cli::read_file(out), 0) < 0.01);
    CHECK(largest_spread(dfn::test_cli::read_file(out), 2) > 0.3);
  }
  // A pole along y (trend 0, plunge 0; theta 90, phi 90): y constant.
  for (const std::string pole : {"trend=0,plunge=0", "theta=90,phi=90", "strike=90,dip=90"}) {
    REQUIRE(run("generate --family " + pole + tail).code == 0);
    CHECK(largest_spread(dfn::test_cli::read_file(out), 1) < 0.01);
  }
}
