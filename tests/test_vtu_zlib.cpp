// Tests of zlib-compressed .vtu (converters/src/vtu_zlib.cpp, the compressed paths of
// vtu_read.cpp and vtu_write.cpp): exact round trips, files that meshio and VTK's own writer
// (vtkXMLUnstructuredGridWriter, ParaView's) compress, run live on Debian's python3, and
// corrupt headers, each refused with what is wrong and where before anything is allocated.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "dfnkit/io/mesh.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/io/vtu.h"
#include "dfnkit/kernel/error.h"
#include "support/parse_error_of.h"
#include "support/test_io.h"
#include "support/vtu_meshes.h"

namespace {

using namespace dfn::io;
using namespace dfn::test_vtu;
namespace fs = std::filesystem;
using dfn::test_io::slurp;
using dfn::test_io::spit;

const std::string kData = std::string(DFNKIT_SOURCE_DIR) + "/tests/data/vtu/";

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(DFNKIT_TEST_SCRATCH) / "vtu_zlib";
  fs::create_directories(dir);
  return (dir / name).string();
}

int run_python(const std::string& script, const std::vector<std::string>& args, std::string* output = nullptr) {
  return dfn::test_io::run_python(fs::path(scratch("script")).parent_path().string(), script, args, output);
}

VtuWriteOptions zlib_options(VtuEncoding enc, int level = 6) {
  VtuWriteOptions o;
  o.encoding = enc;
  o.compression = VtuCompression::Zlib;
  o.compression_level = level;
  return o;
}

std::string write_to_string(const Mesh& m, const VtuWriteOptions& o) {
  std::ostringstream out;
  write_vtu(m, out, o);
  return out.str();
}

const VtuEncoding kBinary[] = {VtuEncoding::AppendedRaw, VtuEncoding::Base64};
const char* name_of(VtuEncoding e) { return e == VtuEncoding::AppendedRaw ? "raw" : "base64"; }

using dfn::test_io::parse_error_of;

// ------------------------------------------------------------------------------------------
// Round trips.

TEST_CASE("round trip: zlib, raw appended and base64, to a file and a stream, exactly") {
  const std::vector<std::pair<std::string, Mesh>> meshes = {
      {"reference", reference_mesh()}, {"untagged", reference_mesh(false, false)}, {"box", box_mesh(9, 7, 5)}, {"empty", Mesh{}}};
  for (const auto& [label, m] : meshes)
    for (VtuEncoding enc : kBinary) {
      INFO(label << ", " << name_of(enc));
      const std::string path = scratch("rt_" + label + "_" + name_of(enc) + ".vtu");
      write_vtu(m, path, zlib_options(enc));
      const std::string text = slurp(path);
      CHECK(text.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos);
      CHECK(text == write_to_string(m, zlib_options(enc)));  // the same bytes every time
      CHECK(read_vtu(path) == canonical(m));
    }
}

TEST_CASE("round trip: arrays of many blocks, a full last block and every level") {
  // 16^3 cells: the Int64 cell arrays are exactly one 32 KiB block (the header's last size
  // is 0); the connectivity spans 16 blocks, the points 15 and a part.
  const Mesh box = box_mesh(16, 16, 16);
  REQUIRE(box.cell_count() * 8 == 32768);
  for (VtuEncoding enc : kBinary)
    for (int level : {1, 6, 9}) {
      INFO(name_of(enc) << ", level " << level);
      CHECK(read_vtu_buffer(write_to_string(box, zlib_options(enc, level)), "box.vtu") == box);
    }
  // A regular box compresses: the file is smaller than the uncompressed one.
  VtuWriteOptions raw;
  CHECK(write_to_string(box, zlib_options(VtuEncoding::AppendedRaw)).size() < write_to_string(box, raw).size() / 2);
}

TEST_CASE("round trip: random meshes through zlib, exactly (RapidCheck)") {
  rc::prop("write_vtu(zlib) then read_vtu_buffer gives the mesh back", [] {
    const Mesh m = *any_mesh();
    for (VtuEncoding enc : kBinary) RC_ASSERT(read_vtu_buffer(write_to_string(m, zlib_options(enc)), "rc.vtu") == canonical(m));
  });
}

TEST_CASE("write: zlib with ASCII, or a level outside 1..9, is refused before any file is created") {
  const Mesh m = reference_mesh();
  const std::string path = scratch("refused.vtu");
  fs::remove(path);
  VtuWriteOptions ascii = zlib_options(VtuEncoding::Ascii);
  CHECK_THROWS_WITH(write_vtu(m, path, ascii), Catch::Contains("not to ASCII"));
  CHECK_THROWS_AS(write_vtu(m, path, ascii), dfn::kernel::InputError);
  CHECK_THROWS_WITH(write_vtu(m, path, zlib_options(VtuEncoding::AppendedRaw, 0)), Catch::Contains("level 0 is not in 1..9"));
  CHECK_THROWS_WITH(write_vtu(m, path, zlib_options(VtuEncoding::Base64, 10)), Catch::Contains("level 10"));
  CHECK_FALSE(fs::exists(path));
}

TEST_CASE("write: progress rises to 1 when compressing") {
  const Mesh box = box_mesh(20, 20, 20);
  for (VtuEncoding enc : kBinary) {
    VtuWriteOptions o = zlib_options(enc);
    std::vector<double> seen;
    o.progress = [&](double f) { seen.push_back(f); };
    (void)write_to_string(box, o);
    REQUIRE(seen.size() > 10);
    CHECK(std::is_sorted(seen.begin(), seen.end()));
    CHECK(seen.back() == 1.0);
  }
}

// ------------------------------------------------------------------------------------------
// Files others compress.

TEST_CASE("others: meshio's zlib file of tests/data/vtu reads as the reference mesh") {
  CHECK(read_vtu(kData + "meshio_zlib.vtu") == reference_mesh(true, false));
}

// meshio reads our uncompressed file and writes it zlib-compressed with the header type asked.
const char* kMeshioCompress = R"PY(
import sys
import meshio
src, dst, header = sys.argv[1:4]
m = meshio.read(src, file_format="vtu")
meshio.write(dst, m, file_format="vtu", binary=True, compression="zlib", header_type=header)
)PY";

TEST_CASE("others: files meshio compresses now (zlib, UInt32 and UInt64 headers) read identically") {
  Mesh box = box_mesh(12, 11, 10);  // several blocks per array
  for (std::size_t i = 0; i < box.node_count(); ++i) box.node_tags.push_back(std::int64_t(3 * i + 1));
  const std::vector<std::pair<std::string, Mesh>> meshes = {{"reference", reference_mesh()}, {"box", box}};
  for (const auto& [label, m] : meshes)
    for (const char* header : {"UInt32", "UInt64"}) {
      INFO(label << ", header " << header);
      const std::string src = scratch("meshio_src_" + label + ".vtu");
      const std::string dst = scratch("meshio_zlib_" + label + "_" + header + ".vtu");
      write_vtu(m, src);
      std::string out;
      REQUIRE(run_python(kMeshioCompress, {src, dst, header}, &out) == 0);
      INFO(out);
      const std::string text = slurp(dst);
      REQUIRE(text.find("vtkZLibDataCompressor") != std::string::npos);
      REQUIRE(text.find(std::string("header_type=\"") + header + "\"") != std::string::npos);
      // meshio 5.0 drops field data when it writes a .vtu: the groups do not come back.
      Mesh want = canonical(m);
      want.physical_groups.clear();
      CHECK(read_vtu(dst) == want);
    }
}

// VTK's XML writer (ParaView's) reads our uncompressed file and writes it compressed: data
// mode appended (raw or base64) or inline binary, header UInt32 or UInt64, its own block
// layout (a full last block's size written as 0).
const char* kVtkCompress = R"PY(
import sys
import vtk
src, dst, mode, header = sys.argv[1:5]
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(src)
r.Update()
w = vtk.vtkXMLUnstructuredGridWriter()
w.SetInputData(r.GetOutput())
w.SetFileName(dst)
w.SetCompressorTypeToZLib()
if header == "UInt64":
    w.SetHeaderTypeToUInt64()
else:
    w.SetHeaderTypeToUInt32()
if mode == "binary":
    w.SetDataModeToBinary()
else:
    w.SetDataModeToAppended()
    w.SetEncodeAppendedData(mode == "appended_base64")
if w.Write() != 1:
    sys.exit("vtkXMLUnstructuredGridWriter failed")
)PY";

TEST_CASE("others: files VTK's XML writer compresses (appended raw and base64, inline binary, both headers)") {
  // VTK 9.1 writes array names into attributes unescaped ('&', '<', '"' and all), which is
  // not XML: the groups here have plain names.
  Mesh reference = reference_mesh();
  for (std::size_t g = 0; g < reference.physical_groups.size(); ++g)
    reference.physical_groups[g].name = "group_" + std::to_string(g) + "-\xC3\xA9";
  const std::vector<std::pair<std::string, Mesh>> meshes = {{"reference", reference}, {"box", box_mesh(16, 16, 16)}};
  for (const auto& [label, m] : meshes)
    for (const char* mode : {"appended_raw", "appended_base64", "binary"})
      for (const char* header : {"UInt32", "UInt64"}) {
        INFO(label << ", " << mode << ", header " << header);
        const std::string src = scratch("vtk_src_" + label + ".vtu");
        const std::string dst = scratch("vtk_zlib_" + label + "_" + mode + "_" + header + ".vtu");
        write_vtu(m, src);
        std::string out;
        REQUIRE(run_python(kVtkCompress, {src, dst, mode, header}, &out) == 0);
        INFO(out);
        REQUIRE(slurp(dst).find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos);
        CHECK(read_vtu(dst) == canonical(m));
      }
}

TEST_CASE("others: compressors other than zlib are refused, naming the one that is read") {
  const std::string text = "<VTKFile type=\"UnstructuredGrid\" compressor=\"vtkLZMADataCompressor\"><UnstructuredGrid/></VTKFile>";
  const auto e = parse_error_of([&] { read_vtu_buffer(text, "lzma.vtu"); });
  REQUIRE(e);
  CHECK(e->line() == 1);
  CHECK_THAT(e->message(), Catch::Contains("\"vtkLZMADataCompressor\"") && Catch::Contains("not supported") &&
                               Catch::Contains("vtkZLibDataCompressor"));
}

// ------------------------------------------------------------------------------------------
// Corrupt headers.

// The reference mesh, zlib raw appended; its first appended array is node_tag (12 Int64 = 96
// bytes, one block): header [1, 32768, 96, c] as UInt64, then c bytes of deflate data.
struct Patched {
  std::string text;
  std::size_t data;  // offset of the appended data (after the '_')
};

Patched reference_zlib_raw() {
  Patched p{write_to_string(reference_mesh(), zlib_options(VtuEncoding::AppendedRaw)), 0};
  p.data = p.text.find('_', p.text.find("<AppendedData")) + 1;
  return p;
}

std::uint64_t get_u64(const std::string& s, std::size_t at) {
  std::uint64_t v;
  std::memcpy(&v, s.data() + at, 8);
  return v;
}
void set_u64(std::string& s, std::size_t at, std::uint64_t v) { std::memcpy(s.data() + at, &v, 8); }

TEST_CASE("bad input: the header as written is the documented layout") {
  const Patched p = reference_zlib_raw();
  CHECK(get_u64(p.text, p.data) == 1);
  CHECK(get_u64(p.text, p.data + 8) == 32768);
  CHECK(get_u64(p.text, p.data + 16) == 96);
  CHECK(get_u64(p.text, p.data + 24) > 8);
}

TEST_CASE("bad input: corrupt compressed headers are ParseErrors naming the array, at its byte offset") {
  struct Case {
    const char* label;
    // Header values to set: 0 blocks, 1 block size, 2 last size, 3 first compressed size.
    std::vector<std::pair<std::size_t, std::uint64_t>> set;
    const char* says;
  };
  const std::uint64_t huge = std::uint64_t(1) << 62;
  const Case cases[] = {
      {"block count huge", {{0, huge}}, "more blocks than the data left could describe"},
      {"two blocks", {{0, 2}}, "inflates to more bytes, expected 96"},
      {"two blocks of a huge size", {{0, 2}, {1, huge}}, "inflates to more bytes, expected 96"},
      {"one full block of a huge size", {{1, huge}, {2, 0}}, "inflates to more bytes, expected 96"},
      {"no blocks", {{0, 0}}, "holds no data, expected 96 bytes"},
      {"block size 0", {{1, 0}}, "blocks of 0 bytes"},
      {"last block larger", {{2, 40000}}, "the last block is larger than a block"},
      {"last block short", {{2, 95}}, "inflates to 95 bytes, expected 96"},
      {"compressed size huge", {{3, huge}}, "run past the end of the data"},
      {"compressed size 0", {{3, 0}}, "cannot inflate to 96"},
  };
  for (const Case& c : cases) {
    INFO(c.label);
    Patched p = reference_zlib_raw();
    for (const auto& [field, value] : c.set) set_u64(p.text, p.data + 8 * field, value);
    const auto e = parse_error_of([&] { read_vtu_buffer(p.text, "corrupt.vtu"); });
    REQUIRE(e);
    CHECK(e->file() == "corrupt.vtu");
    CHECK(e->byte_offset() == std::int64_t(p.data));
    CHECK_THAT(e->message(), Catch::Contains("DataArray \"node_tag\"") && Catch::Contains(c.says));
  }
}

TEST_CASE("bad input: corrupt deflate data and wrong compressed sizes are refused") {
  const Patched good = reference_zlib_raw();
  const std::uint64_t c = get_u64(good.text, good.data + 24);
  {
    Patched p = good;
    p.text[p.data + 32 + 2] ^= 0x5a;  // inside the deflate stream, past its two-byte header
    const auto e = parse_error_of([&] { read_vtu_buffer(p.text, "corrupt.vtu"); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("compressed block 0 of 1"));
  }
  {
    Patched p = good;
    p.text[p.data + 32] = 0;  // the zlib header itself
    const auto e = parse_error_of([&] { read_vtu_buffer(p.text, "corrupt.vtu"); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("is not valid zlib data"));
  }
  {
    Patched p = good;
    set_u64(p.text, p.data + 24, c - 1);  // the stream's last byte left out
    const auto e = parse_error_of([&] { read_vtu_buffer(p.text, "corrupt.vtu"); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("ends before its zlib stream does (truncated block)"));
  }
  {
    Patched p = good;
    set_u64(p.text, p.data + 24, c + 1);  // one byte of the next array taken in
    const auto e = parse_error_of([&] { read_vtu_buffer(p.text, "corrupt.vtu"); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("1 bytes follow the end of its zlib stream"));
  }
}

TEST_CASE("bad input: a block that claims more than zlib can inflate is refused before allocating") {
  // 2^27 points (3 GiB of Float64) announced, one block of 3 GiB made of 8 compressed bytes.
  const std::uint64_t points = std::uint64_t(1) << 27, bytes = points * 24;
  std::string head = "<VTKFile type=\"UnstructuredGrid\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">"
                     "<UnstructuredGrid><Piece NumberOfPoints=\"" + std::to_string(points) +
                     "\" NumberOfCells=\"0\"><Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" "
                     "offset=\"0\"/></Points></Piece></UnstructuredGrid><AppendedData encoding=\"raw\">_";
  std::string text = head + std::string(32 + 8, '\0') + "</AppendedData></VTKFile>";
  const std::size_t at = head.size();
  set_u64(text, at, 1);
  set_u64(text, at + 8, bytes);
  set_u64(text, at + 16, 0);
  set_u64(text, at + 24, 8);
  const auto e = parse_error_of([&] { read_vtu_buffer(text, "bomb.vtu"); });
  REQUIRE(e);
  CHECK_THAT(e->message(), Catch::Contains("compressed block 0 of 8 bytes cannot inflate to " + std::to_string(bytes)));
}

TEST_CASE("bad input: every truncation of a compressed file is a ParseError, never a crash or a partial mesh") {
  const Mesh m = reference_mesh();
  for (VtuEncoding enc : kBinary) {
    INFO(name_of(enc));
    const std::string text = write_to_string(m, zlib_options(enc));
    const std::size_t end = text.rfind("</VTKFile>");
    REQUIRE(end != std::string::npos);
    std::size_t failures = 0;
    for (std::size_t len = 0; len < end + 10; ++len) {
      try {
        read_vtu_buffer(std::string_view(text).substr(0, len), "cut.vtu");
      } catch (const ParseError& e) {
        ++failures;
        if (e.file() != "cut.vtu") FAIL("wrong file in " << e.what());
        continue;
      }
      FAIL("file cut at " << len << " of " << text.size() << " bytes was accepted");
    }
    CHECK(failures == end + 10);
  }
}

const char* kMeshioQuadratic = R"PY(
import sys
import numpy as np
import meshio
pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [.5, 0, 0], [.5, .5, 0], [0, .5, 0], [0, 0, .5], [.5, 0, .5], [0, .5, .5]], dtype=float)
meshio.write(sys.argv[1], meshio.Mesh(pts, [("tetra10", np.arange(10).reshape(1, 10))]), file_format="vtu", binary=True,
             compression="zlib")
)PY";

TEST_CASE("bad input: a value refused inside compressed data is located at its array's data") {
  const std::string path = scratch("meshio_tetra10_zlib.vtu");
  std::string out;
  REQUIRE(run_python(kMeshioQuadratic, {path}, &out) == 0);
  INFO(out);
  const auto e = parse_error_of([&] { read_vtu(path); });
  REQUIRE(e);
  CHECK_THAT(e->message(), Catch::Contains("VTK type 24 (quadratic tetra)") && Catch::Contains("(in compressed data)"));
  const std::string text = slurp(path);
  // meshio writes inline base64: located at the text of the "types" DataArray.
  const std::size_t types = text.find("Name=\"types\"");
  REQUIRE(types != std::string::npos);
  CHECK(e->byte_offset() > std::int64_t(types));
  CHECK(e->byte_offset() < std::int64_t(text.find("</DataArray>", types)));
}

}  // namespace
