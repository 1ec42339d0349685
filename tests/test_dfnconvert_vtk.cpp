// dfnconvert's VTK outputs: --vtu-compression on convert and mesh, legacy .vtk by extension
// and by --format, and the usage errors of an option that would otherwise be ignored.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "support/run_dfnconvert.h"

namespace fs = std::filesystem;
using namespace dfn::test_cli;

namespace {

const std::string kCoarse = std::string(DFNKIT_SOURCE_DIR) + "/examples/coarse.msh";

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

TEST_CASE("vtk outputs: convert --vtu-compression zlib writes a compressed .vtu that reads back as the mesh") {
  const fs::path d = scratch("vtk_zlib");
  REQUIRE(run("convert " + q(kCoarse) + " " + q(d / "plain.vtu")).code == 0);
  REQUIRE(run("convert " + q(kCoarse) + " " + q(d / "zlib.vtu") + " --vtu-compression zlib").code == 0);
  REQUIRE(run("convert " + q(kCoarse) + " " + q(d / "none.vtu") + " --vtu-compression none").code == 0);
  CHECK(has(read_file(d / "zlib.vtu").substr(0, 300), "compressor=\"vtkZLibDataCompressor\""));
  CHECK_FALSE(has(read_file(d / "plain.vtu"), "compressor="));
  CHECK(read_file(d / "none.vtu") == read_file(d / "plain.vtu"));
  // Back to .msh from each: the same file.
  REQUIRE(run("convert " + q(d / "zlib.vtu") + " " + q(d / "from_zlib.msh")).code == 0);
  REQUIRE(run("convert " + q(d / "plain.vtu") + " " + q(d / "from_plain.msh")).code == 0);
  CHECK(read_file(d / "from_zlib.msh") == read_file(d / "from_plain.msh"));
  const Run info = run("info " + q(d / "zlib.vtu"));
  CHECK(info.code == 0);
  CHECK(has(info.out, "vtu"));
}

TEST_CASE("vtk outputs: .vtk by extension or --format vtk, BINARY unless --ascii, and refused as input") {
  const fs::path d = scratch("vtk_legacy");
  REQUIRE(run("convert " + q(kCoarse) + " " + q(d / "coarse.vtk")).code == 0);
  REQUIRE(run("convert " + q(kCoarse) + " " + q(d / "coarse_ascii.vtk") + " --ascii").code == 0);
  REQUIRE(run("convert " + q(kCoarse) + " " + q(d / "coarse.data") + " --format vtk").code == 0);
  CHECK(read_file(d / "coarse.vtk").rfind("# vtk DataFile Version 4.2\ndfnkit mesh\nBINARY\n", 0) == 0);
  CHECK(read_file(d / "coarse_ascii.vtk").rfind("# vtk DataFile Version 4.2\ndfnkit mesh\nASCII\n", 0) == 0);
  CHECK(read_file(d / "coarse.data") == read_file(d / "coarse.vtk"));
  const Run back = run("info " + q(d / "coarse.vtk"));
  CHECK(back.code == 1);
  CHECK(has(back.out, "a legacy VTK (.vtk) file: dfnkit writes these but reads .vtu"));
}

TEST_CASE("vtk outputs: mesh -o OUT.vtk and --vtu-compression zlib") {
  const fs::path d = scratch("vtk_mesh");
  write_file(d / "f.csv", "0.1,0.1,0.5,0.9,0.1,0.5,0.9,0.9,0.5,0.1,0.9,0.5\n");
  const std::string mesh = "-q mesh --box 0,0,0,1,1,1 --cells 2,2,2 --fractures " + q(d / "f.csv");
  REQUIRE(run(mesh + " -o " + q(d / "m.vtk")).code == 0);
  REQUIRE(run(mesh + " -o " + q(d / "m.vtu") + " --vtu-compression zlib").code == 0);
  REQUIRE(run(mesh + " -o " + q(d / "m_plain.vtu")).code == 0);
  const std::string vtk = read_file(d / "m.vtk");
  CHECK(vtk.rfind("# vtk DataFile Version 4.2\n", 0) == 0);
  CHECK(has(vtk, "\nfracture_0 2 1 int\n"));
  CHECK(has(read_file(d / "m.vtu").substr(0, 300), "vtkZLibDataCompressor"));
  REQUIRE(run("convert " + q(d / "m.vtu") + " " + q(d / "a.msh")).code == 0);
  REQUIRE(run("convert " + q(d / "m_plain.vtu") + " " + q(d / "b.msh")).code == 0);
  CHECK(read_file(d / "a.msh") == read_file(d / "b.msh"));
}

TEST_CASE("vtk outputs: --vtu-compression for another output, with --ascii, or unknown is a usage error (2)") {
  const fs::path d = scratch("vtk_usage");
  const Run msh = run("convert " + q(kCoarse) + " " + q(d / "x.msh") + " --vtu-compression zlib");
  CHECK(msh.code == 2);
  CHECK(has(msh.out, "--vtu-compression: applies to .vtu output only (the output is msh41)"));
  const Run vtk = run("convert " + q(kCoarse) + " " + q(d / "x.vtk") + " --vtu-compression none");
  CHECK(vtk.code == 2);
  const Run ascii = run("convert " + q(kCoarse) + " " + q(d / "x.vtu") + " --ascii --vtu-compression zlib");
  CHECK(ascii.code == 2);
  CHECK(has(ascii.out, "zlib applies to binary .vtu, not to --ascii"));
  const Run lz4 = run("convert " + q(kCoarse) + " " + q(d / "x.vtu") + " --vtu-compression lz4");
  CHECK(lz4.code == 2);
  CHECK(fs::is_empty(d));
}

}  // namespace
