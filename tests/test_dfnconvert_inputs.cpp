// dfnconvert's input checks: --cells that overflow, a memory estimate before allocating,
// unknown JSON keys, empty fracture lists, the CSV domain row, nearly planar fractures,
// duplicate fractures, and hints that name the option answering an error.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "support/run_dfnconvert.h"

namespace fs = std::filesystem;
using namespace dfn::test_cli;

namespace {
const char* kOneFracture = "0.1,0.1,0.5,0.9,0.1,0.5,0.9,0.9,0.5,0.1,0.9,0.5\n";
const std::string kData = DFNKIT_TEST_DATA;
}  // namespace

TEST_CASE("dfnconvert mesh --cells refuses values that do not fit, naming the option") {
  const fs::path d = scratch("in_cells");
  write_file(d / "f.csv", kOneFracture);
  const std::string args = "mesh --box 0,0,0,1,1,1 --fractures " + q(d / "f.csv") + " -o " + q(d / "m.msh");
  const Run r = run(args + " --cells 4294967298,2,2");  // 2^32 + 2: wrapped to 2 before
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("--cells") && Catch::Contains("4294967298") && Catch::Contains("out of range"));
  CHECK_FALSE(fs::exists(d / "m.msh"));
  CHECK(run(args + " --cells 2,-1,2").code == 1);  // the box generator's own check
  const Run junk = run(args + " --cells 2,2x,2");
  CHECK(junk.code == 2);
  CHECK_THAT(junk.out, Catch::Contains("--cells") && Catch::Contains("not an integer"));
  // --cells applies to a box only.
  write_file(d / "coarse.msh", read_file(kData + "/dfnmesh/examples/flemisch_benchmark/fl_case4_coarse.msh"));
  const Run coarse = run("mesh --coarse " + q(d / "coarse.msh") + " --cells 2,2,2 --fractures " + q(d / "f.csv") +
                         " -o " + q(d / "m.msh"));
  CHECK(coarse.code == 2);
  CHECK_THAT(coarse.out, Catch::Contains("--cells"));
}

TEST_CASE("dfnconvert mesh estimates its memory and refuses a run that would not fit") {
  const fs::path d = scratch("in_memory");
  write_file(d / "f.csv", kOneFracture);
  const std::string args = "mesh --box 0,0,0,1,1,1 --fractures " + q(d / "f.csv") + " -o " + q(d / "m.msh");
  // 10^8 cells, within the box generator's limit: refused before any allocation.
  const Run big = run(args + " --cells 1000,1000,100 --max-memory 64G");
  INFO(big.out);
  CHECK(big.code == 1);
  CHECK_THAT(big.out, Catch::Contains("100000000 coarse hexahedron cells needs about") &&
                          Catch::Contains("--max-memory limit, 64.0 GB"));
  // Against the machine: MemAvailable is named (no machine here has the ~100 GB it needs).
  const Run avail = run(args + " --cells 1000,1000,100");
  CHECK(avail.code == 1);
  CHECK_THAT(avail.out, Catch::Contains("MemAvailable"));
  // The limit applies to small runs too, and pre-refinement counts.
  const Run tiny = run(args + " --cells 2,2,2 --max-memory 1K");
  CHECK(tiny.code == 1);
  CHECK(run(args + " --cells 2,2,2 --max-memory 1G").code == 0);
  const Run refined = run(args + " --cells 2,2,2 --pre-refine 6 --max-memory 1G");
  CHECK(refined.code == 1);
  CHECK_THAT(refined.out, Catch::Contains("2097152 coarse hexahedron cells"));
  CHECK(run(args + " --cells 2,2,2 --max-memory lots").code == 2);
  // A coarse mesh from a file is estimated once read (the original tool's fl_case4 grid).
  const std::string coarse = kData + "/dfnmesh/examples/flemisch_benchmark/fl_case4_coarse.msh";
  const Run file = run("mesh --coarse " + coarse + " --fractures " + q(d / "f.csv") + " --allow-partial-fractures "
                       "--max-memory 100K -o " + q(d / "c.msh"));
  INFO(file.out);
  CHECK(file.code == 1);
  CHECK_THAT(file.out, Catch::Contains("coarse cells needs about") && Catch::Contains("100.0 KB"));
  CHECK_FALSE(fs::exists(d / "c.msh"));
  CHECK_FALSE(fs::exists(d / "m.msh.never"));
}

TEST_CASE("dfnconvert mesh lists unknown JSON keys, and refuses them with --strict") {
  const fs::path d = scratch("in_json_keys");
  write_file(d / "cfg.json",
             "{\n  \"PZGenGrid\": {\"minX\": [0,0,0], \"maxX\": [1,1,1], \"Nels\": [2,2,2], \"MMeshType\": \"EHexahedral\"},\n"
             "  \"TolDistance\": 0.01,\n"
             "  \"Fractures\": [{\"Index\": 0, \"Nodes\": [[0.1,0.1,0.5],[0.9,0.1,0.5],[0.9,0.9,0.5],[0.1,0.9,0.5]],\n"
             "                  \"Limit\": \"Erecovered\", \"Limt\": \"Erecovered\"}]\n}\n");
  const Run r = run("mesh " + q(d / "cfg.json") + " -o " + q(d / "m.msh"));
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("warning: " + (d / "cfg.json").string() + ": unknown keys ignored: \"TolDistance\" (line 3), "
                                    "\"Fractures[].Limt\" (line 5)"));
  const Run s = run("mesh " + q(d / "cfg.json") + " --strict -o " + q(d / "m2.msh"));
  CHECK(s.code == 1);
  CHECK_THAT(s.out, Catch::Contains("cfg.json:3: unknown key \"TolDistance\""));
  CHECK_FALSE(fs::exists(d / "m2.msh"));
  // "Fracture" for "Fractures": no fractures, refused, and the key is named.
  write_file(d / "typo.json",
             "{\"PZGenGrid\": {\"minX\": [0,0,0], \"maxX\": [1,1,1], \"Nels\": [2,2,2], \"MMeshType\": \"EHexahedral\"},\n"
             " \"Fracture\": []}\n");
  const Run t = run("mesh " + q(d / "typo.json") + " -o " + q(d / "t.msh"));
  CHECK(t.code == 1);
  CHECK_THAT(t.out, Catch::Contains("\"Fracture\" (line 2)") && Catch::Contains("no fractures"));
  CHECK_FALSE(fs::exists(d / "t.msh"));
}

TEST_CASE("dfnconvert mesh refuses an empty fracture list unless --allow-no-fractures") {
  const fs::path d = scratch("in_empty");
  write_file(d / "empty.csv", "# nothing here\n\n");
  const std::string args = "mesh --box 0,0,0,1,1,1 --cells 2,2,2 --fractures " + q(d / "empty.csv") + " -o " + q(d / "m.msh");
  const Run r = run(args);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("empty.csv: no fractures in the list") && Catch::Contains("--allow-no-fractures"));
  CHECK_FALSE(fs::exists(d / "m.msh"));
  const Run a = run(args + " --allow-no-fractures");
  INFO(a.out);
  CHECK(a.code == 0);
  CHECK(run("check " + q(d / "m.msh")).code == 0);
}

TEST_CASE("dfnconvert mesh uses the CSV domain row without --box and warns when --box differs") {
  const fs::path d = scratch("in_domain");
  const std::string csv = kData + "/berre2021/csv/case2.csv";  // first row 0,0,0,1,1,1
  const Run r = run("mesh --fractures " + csv + " --cells 3,3,3 --tol-dist 0.1 -o " + q(d / "m.msh"));
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("the domain of " + csv) && Catch::Contains("27 coarse elements"));
  CHECK(run("check " + q(d / "m.msh") + " --fractures " + csv + " --tol-dist 0.1").code == 0);
  const Run w = run("mesh --fractures " + csv + " --box 0,0,0,1,1,2 --cells 2,2,2 --tol-dist 0.1 -o " + q(d / "w.msh"));
  INFO(w.out);
  CHECK(w.code == 0);
  CHECK_THAT(w.out, Catch::Contains("warning: --box 0,0,0,1,1,2 differs from the domain of " + csv + " (0,0,0,1,1,1)"));
  const Run same = run("mesh --fractures " + csv + " --box 0,0,0,1,1,1 --cells 2,2,2 --tol-dist 0.1 -o " + q(d / "s.msh"));
  CHECK(same.code == 0);
  CHECK_THAT(same.out, !Catch::Contains("differs from the domain"));
  // Without a domain row and without --box: still a usage error that says what to give.
  write_file(d / "f.csv", kOneFracture);
  const Run none = run("mesh --fractures " + q(d / "f.csv") + " -o " + q(d / "n.msh"));
  CHECK(none.code == 2);
  CHECK_THAT(none.out, Catch::Contains("no coarse mesh") && Catch::Contains("domain"));
}

TEST_CASE("dfnconvert mesh: a fracture rounded to 4 decimals, --planarity-tol and --project-to-plane") {
  const fs::path d = scratch("in_planarity");
  // A pentagon on the plane z = 0.3 + 0.1234567 x + 0.0765432 y, z rounded to 4 decimals:
  // corner 3 is 2.6e-5 off the plane of corners 0, 1, 2 (allowed by default: 1.1e-6).
  write_file(d / "rounded.csv", "0.1,0.1,0.32,0.9,0.13,0.4211,0.85,0.9,0.4738,0.2,0.8,0.3859,0.05,0.45,0.3406\n");
  const std::string args = "mesh --box 0,0,0,1,1,1 --cells 2,2,2 --fractures " + q(d / "rounded.csv");
  const Run r = run(args + " -o " + q(d / "m.msh"));
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("off the plane") && Catch::Contains("hint: --planarity-tol") &&
                        Catch::Contains("--project-to-plane"));
  CHECK_FALSE(fs::exists(d / "m.msh"));
  const Run tol = run(args + " --planarity-tol 1e-3 -o " + q(d / "tol.msh"));
  INFO(tol.out);
  CHECK(tol.code == 0);
  const Run p = run(args + " --project-to-plane -o " + q(d / "p.msh"));
  INFO(p.out);
  CHECK(p.code == 0);
  CHECK_THAT(p.out, Catch::Contains("warning: fracture 0 (") && Catch::Contains("projected onto its best-fit plane"));
  // check reads the list with the same options.
  CHECK(run("check " + q(d / "p.msh") + " --fractures " + q(d / "rounded.csv")).code == 1);
  const Run c = run("check " + q(d / "p.msh") + " --fractures " + q(d / "rounded.csv") + " --project-to-plane");
  INFO(c.out);
  CHECK(c.code == 0);
  CHECK(run("check " + q(d / "tol.msh") + " --fractures " + q(d / "rounded.csv") + " --planarity-tol 1e-3").code == 0);
  // The projection is within 1e-3 x the diameter, no more: a bent polygon is still refused.
  write_file(d / "bent.csv", "0.1,0.1,0.3,0.9,0.1,0.3,0.9,0.9,0.35,0.1,0.9,0.3\n");
  const Run bent = run("mesh --box 0,0,0,1,1,1 --fractures " + q(d / "bent.csv") + " --project-to-plane -o " + q(d / "b.msh"));
  CHECK(bent.code == 1);
  CHECK_THAT(bent.out, Catch::Contains("off the plane"));
}

TEST_CASE("dfnconvert mesh warns about duplicate fractures") {
  const fs::path d = scratch("in_duplicates");
  write_file(d / "dup.csv", std::string(kOneFracture) + kOneFracture +
                                // the same square from another corner, the other way round
                                "0.9,0.9,0.5,0.9,0.1,0.5,0.1,0.1,0.5,0.1,0.9,0.5\n");
  const Run r = run("mesh --box 0,0,0,1,1,1 --cells 2,2,2 --fractures " + q(d / "dup.csv") + " -o " + q(d / "m.msh"));
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("warning: fracture 1 (" + (d / "dup.csv").string() + ":2) has the same corners as fracture 0") &&
                        Catch::Contains("warning: fracture 2 (" + (d / "dup.csv").string() + ":3) has the same corners as fracture 0"));
}

TEST_CASE("dfnconvert: the duplicate index of the original tool's fl_case4.json names --renumber-duplicates") {
  const fs::path d = scratch("in_fl_case4");
  const std::string cfg = kData + "/dfnmesh/examples/flemisch_benchmark/fl_case4.json";
  const Run r = run("mesh " + cfg + " -o " + q(d / "m.msh"));
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("duplicate index") && Catch::Contains("hint: --renumber-duplicates"));
  const Run c = run("check " + kData + "/dfnmesh/examples/flemisch_benchmark/fl_case4_coarse.msh --fractures " + cfg);
  CHECK(c.code == 1);
  CHECK_THAT(c.out, Catch::Contains("duplicate index") && Catch::Contains("hint: --renumber-duplicates"));

}
