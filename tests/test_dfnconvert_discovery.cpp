// What a new user finds: info, -q and -v, progress lines in a batch log, and examples in
// every --help.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "support/run_dfnconvert.h"

namespace fs = std::filesystem;
using namespace dfn::test_cli;

namespace {
const std::string kData = DFNKIT_TEST_DATA;
const std::string kSource = DFNKIT_SOURCE_DIR;

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("dfnconvert info summarises a mesh: cells by type, groups with sizes, bounding box, quality") {
  const fs::path d = scratch("info");
  // The Berre case 3 fractures (not written for this test), tetrahedral box cells.
  const std::string csv = kData + "/berre2021/csv/case3.csv";
  const Run m = run("-q mesh --box 0,0,0,1,2.25,1 --cells 2,4,2 --cell-type tet --fractures " + csv + " -o " + q(d / "m.vtu"));
  INFO(m.out);
  REQUIRE(m.code == 0);
  const Run r = run("info " + q(d / "m.vtu"));
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains(": vtu, ") && Catch::Contains(" tetrahedron\n") && Catch::Contains(" triangle\n"));
  CHECK_THAT(r.out, Catch::Contains("\"fracture_0\": ") && Catch::Contains("\"fracture_7\": ") &&
                        Catch::Contains("3D 1 \"matrix\": "));
  CHECK_THAT(r.out, Catch::Contains("bounding box: 0,0,0,1,2.25,1"));
  CHECK_THAT(r.out, Catch::Contains("coarse elements: 96"));  // 2 x 4 x 2 hexahedra x 6
  CHECK_THAT(r.out, Catch::Contains("tetrahedron gamma (Gmsh): min "));
  // A coarse mesh of hexahedra: no gamma line.
  const Run h = run("info " + kSource + "/examples/coarse.msh");
  CHECK(h.code == 0);
  CHECK_THAT(h.out, Catch::Contains("27 hexahedron") && Catch::Contains("\"matrix\": 27 cells") &&
                        !Catch::Contains("gamma"));
  CHECK(run("info /nonexistent.msh").code == 2);
}

TEST_CASE("dfnconvert -q prints no summary, -v every stage, and a batch log gets one line per stage") {
  const fs::path d = scratch("verbosity");
  const std::string args = "mesh --fractures " + kSource + "/examples/two_fractures.csv --cells 3,3,3 -o " + q(d / "m.msh");
  // Here stderr is a pipe, not a terminal: stage lines with the seconds since the start.
  const Run normal = run(args);
  INFO(normal.out);
  REQUIRE(normal.code == 0);
  CHECK_THAT(normal.out, Catch::Contains("s] skeleton\n") && Catch::Contains("s] volumes\n") &&
                             Catch::Contains("s] output\n") && Catch::Contains("tetrahedra in 27 coarse elements"));
  CHECK(count(normal.out, "s] fracture ") >= 1);
  const Run quiet = run("-q " + args);
  CHECK(quiet.code == 0);
  CHECK(quiet.out.empty());
  const Run quiet_after = run(args + " --quiet");
  CHECK(quiet_after.out.empty());
  const Run verbose = run(args + " -v");
  INFO(verbose.out);
  CHECK(verbose.code == 0);
  CHECK(count(verbose.out, "s] fracture ") == 2);  // every report, one per fracture
  CHECK(run("-q -v " + args).code == 2);
  // Warnings stay with -q.
  write_file(d / "dup.csv", "0,0,0,1,1,1\n0.1,0.1,0.5,0.9,0.1,0.5,0.9,0.9,0.5\n0.1,0.1,0.5,0.9,0.1,0.5,0.9,0.9,0.5\n");
  const Run w = run("-q mesh --fractures " + q(d / "dup.csv") + " -o " + q(d / "w.msh"));
  CHECK_THAT(w.out, Catch::Contains("warning: fracture 1") && !Catch::Contains("tetrahedra in"));
}

TEST_CASE("dfnconvert: every --help has examples and says the defaults") {
  for (const std::string sub : {"", "convert ", "check ", "mesh ", "info "}) {
    const Run h = run(sub + "--help");
    INFO(sub << h.out);
    CHECK(h.code == 0);
    CHECK_THAT(h.out, Catch::Contains("Examples:\n  dfnconvert "));
  }
  const Run mesh = run("mesh --help");
  CHECK_THAT(mesh.out, Catch::Contains("Defaults: limit recovered for CSV and .geo") &&
                           Catch::Contains("TolDist 1e-4") && Catch::Contains("the fracture list's domain"));
}
