// The dfnconvert command line, run as a user would: exit codes, messages, no partial output.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Run {
  int code;
  std::string out;  // stdout and stderr together
};

Run run(const std::string& args) {
  const std::string cmd = std::string(DFNCONVERT) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

fs::path scratch() {
  fs::path d = fs::path(DFNKIT_TEST_SCRATCH) / "dfnconvert";
  fs::create_directories(d);
  return d;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Two hexahedra sharing a face, as Gmsh 2.2 ASCII.
const char* kTwoHexes =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$Nodes\n12\n"
    "1 0 0 0\n2 1 0 0\n3 2 0 0\n4 0 1 0\n5 1 1 0\n6 2 1 0\n"
    "7 0 0 1\n8 1 0 1\n9 2 0 1\n10 0 1 1\n11 1 1 1\n12 2 1 1\n"
    "$EndNodes\n$Elements\n2\n"
    "1 5 2 1 1 1 2 5 4 7 8 11 10\n"
    "2 5 2 1 2 2 3 6 5 8 9 12 11\n"
    "$EndElements\n";

}  // namespace

TEST_CASE("dfnconvert --help and --version tell the truth") {
  const Run help = run("--help");
  CHECK(help.code == 0);
  CHECK_THAT(help.out, Catch::Contains("convert") && Catch::Contains("check") &&
                           Catch::Contains("Exit codes"));
  CHECK_THAT(help.out, !Catch::Contains("mesh CONFIG"));  // no stub of the mesher
  const Run conv = run("convert --help");
  CHECK(conv.code == 0);
  CHECK_THAT(conv.out, Catch::Contains("--format") && Catch::Contains("--binary") &&
                           Catch::Contains("msh41"));
  const Run version = run("--version");
  CHECK(version.code == 0);
  CHECK_THAT(version.out, Catch::Contains("dfnkit"));
}

TEST_CASE("dfnconvert usage errors exit 2") {
  CHECK(run("").code == 2);
  CHECK(run("frobnicate").code == 2);
  CHECK(run("convert").code == 2);
  CHECK(run("convert /nonexistent/file.msh out.msh").code == 2);  // IN must exist
  const fs::path in = scratch() / "two_hexes_usage.msh";
  write_file(in, kTwoHexes);
  CHECK(run("convert " + in.string() + " out.vtu --binary --ascii").code == 2);
  CHECK(run("convert " + in.string() + " out.vtu --format stl").code == 2);
}

TEST_CASE("dfnconvert convert writes every format and check accepts the result") {
  const fs::path in = scratch() / "two_hexes.msh";
  write_file(in, kTwoHexes);
  for (const std::string& out : {"two_hexes_41.msh", "two_hexes.vtu", "two_hexes.exo"}) {
    const fs::path o = scratch() / out;
    fs::remove(o);
    const Run r = run("convert " + in.string() + " " + o.string());
    INFO(r.out);
    REQUIRE(r.code == 0);
    REQUIRE(fs::exists(o));
    const Run c = run("check " + o.string());
    INFO(c.out);
    CHECK(c.code == 0);
    CHECK_THAT(c.out, Catch::Contains("2 hexahedron") && Catch::Contains("check: ok"));
  }
  const fs::path bin = scratch() / "two_hexes_22b.msh";
  REQUIRE(run("convert " + in.string() + " " + bin.string() + " --format msh22 --binary").code == 0);
  CHECK(run("check " + bin.string()).code == 0);
}

TEST_CASE("dfnconvert bad input exits 1 with the file and line, and writes nothing") {
  const fs::path in = scratch() / "truncated.msh";
  std::string text = kTwoHexes;
  text = text.substr(0, text.find("$EndNodes"));  // cut inside $Nodes
  write_file(in, text);
  const fs::path out = scratch() / "never_written.vtu";
  fs::remove(out);
  const Run r = run("convert " + in.string() + " " + out.string());
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::StartsWith("dfnconvert: ") && Catch::Contains("truncated.msh"));
  CHECK_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(scratch()))  // no temporary left behind
    CHECK(e.path().filename().string().find("never_written.vtu.tmp") == std::string::npos);

  const fs::path junk = scratch() / "junk.msh";
  write_file(junk, "hello\n");
  const Run j = run("check " + junk.string());
  CHECK(j.code == 1);
  CHECK_THAT(j.out, Catch::Contains("junk.msh") && Catch::Contains("not a mesh file"));

  const Run ext = run("convert " + (scratch() / "two_hexes.msh").string() + " out.stl");
  CHECK(ext.code == 1);
  CHECK_THAT(ext.out, Catch::Contains("unknown mesh file extension"));
}

TEST_CASE("dfnconvert check exits 1 on a non-conforming mesh and says why") {
  // The second hexahedron is inverted (its bottom and top swapped).
  std::string text = kTwoHexes;
  text.replace(text.find("2 5 2 1 2 2 3 6 5 8 9 12 11"), 27, "2 5 2 1 2 8 9 12 11 2 3 6 5");
  const fs::path in = scratch() / "inverted.msh";
  write_file(in, text);
  const Run r = run("check " + in.string());
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("inverted") && Catch::Contains("check: FAILED"));
}
