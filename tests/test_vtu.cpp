// Tests of the .vtu reader and writer (converters/src/vtu_read.cpp, vtu_write.cpp): exact
// round trips in every encoding (hand-built and RapidCheck meshes), files written by meshio
// and by hand in the styles of VTK and ParaView (tests/data/vtu, made by make_data.py),
// cross-checks with meshio run live on Debian's python3, and bad input with the message and
// location it must give.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dfnkit/io/mesh.h"
#include "dfnkit/io/parse_error.h"
#include "support/parse_error_of.h"
#include "support/test_io.h"
#include "support/vtu_meshes.h"
#include "dfnkit/io/vtu.h"


namespace {

using namespace dfn::io;
namespace fs = std::filesystem;

const std::string kData = std::string(DFNKIT_SOURCE_DIR) + "/tests/data/vtu/";

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(DFNKIT_TEST_SCRATCH) / "vtu";
  fs::create_directories(dir);
  return (dir / name).string();
}

using dfn::test_io::slurp;
using dfn::test_io::spit;
using namespace dfn::test_vtu;

// Runs Debian's python3 (which has meshio) on a script; returns its exit status.
int run_python(const std::string& script, const std::vector<std::string>& args,
               std::string* output = nullptr) {
  return dfn::test_io::run_python(fs::path(scratch("script")).parent_path().string(), script, args,
                                  output);
}

std::string write_to_string(const Mesh& m, VtuEncoding enc) {
  std::ostringstream out;
  VtuWriteOptions opt;
  opt.encoding = enc;
  write_vtu(m, out, opt);
  return out.str();
}

const VtuEncoding kEncodings[] = {VtuEncoding::AppendedRaw, VtuEncoding::Base64, VtuEncoding::Ascii};
const char* name_of(VtuEncoding e) {
  return e == VtuEncoding::AppendedRaw ? "raw" : (e == VtuEncoding::Base64 ? "base64" : "ascii");
}

// The ParseError a call throws (any other outcome fails the test).
using dfn::test_io::parse_error_of;

// ------------------------------------------------------------------------------------------
// Round trips.

TEST_CASE("round trip: the reference mesh, exactly, in every encoding, to a file and to a stream") {
  const Mesh m = reference_mesh();
  REQUIRE(m.is_valid());
  for (VtuEncoding enc : kEncodings) {
    INFO("encoding " << name_of(enc));
    const std::string path = scratch(std::string("reference_") + name_of(enc) + ".vtu");
    VtuWriteOptions opt;
    opt.encoding = enc;
    write_vtu(m, path, opt);
    const Mesh back = read_vtu(path);
    CHECK(back == m);
    CHECK(slurp(path) == write_to_string(m, enc));
    CHECK(read_vtu_buffer(write_to_string(m, enc), "buffer") == m);
  }
}

TEST_CASE("round trip: no tags, coarse ids or groups, and all -1 coarse ids read as none") {
  Mesh m = reference_mesh(false, false);
  for (VtuEncoding enc : kEncodings) {
    INFO("encoding " << name_of(enc));
    CHECK(read_vtu_buffer(write_to_string(m, enc), "b") == m);
  }
  m.cell_coarse_id.assign(m.cell_count(), -1);
  const Mesh back = read_vtu_buffer(write_to_string(m, VtuEncoding::AppendedRaw), "b");
  CHECK(back.cell_coarse_id.empty());
  CHECK(back == canonical(m));
  Mesh empty;
  for (VtuEncoding enc : kEncodings) CHECK(read_vtu_buffer(write_to_string(empty, enc), "b") == empty);
}

TEST_CASE("round trip: random meshes, exactly (RapidCheck)") {
  rc::prop("write, read back, compare exactly", [] {
    const Mesh m = *any_mesh();
    RC_PRE(m.is_valid());
    for (VtuEncoding enc : kEncodings) {
      const std::string text = write_to_string(m, enc);
      const Mesh back = read_vtu_buffer(text, "generated.vtu");
      RC_ASSERT(back == canonical(m));
    }
  });
}

TEST_CASE("write: prisms in VTK wedge order") {
  const Mesh m = reference_mesh();
  std::string text = write_to_string(m, VtuEncoding::Ascii);
  std::replace(text.begin(), text.end(), '\n', ' ');
  // Gmsh prism (1 8 2 5 9 6) is VTK wedge (1 2 8 5 6 9): the hexahedron's 8 nodes first.
  CHECK(text.find("0 1 2 3 4 5 6 7 1 2 8 5 6 9 0 3 2 1 10") != std::string::npos);
}

TEST_CASE("write: progress rises to 1 in small steps, and a throw cancels the write cleanly") {
  const Mesh m = box_mesh(40, 40, 40);
  std::vector<double> calls;
  VtuWriteOptions opt;
  opt.progress = [&](double f) { calls.push_back(f); };
  const std::string path = scratch("progress.vtu");
  write_vtu(m, path, opt);
  REQUIRE(calls.size() >= 20);
  CHECK(calls.size() <= 60);
  CHECK(std::is_sorted(calls.begin(), calls.end()));
  CHECK(calls.front() > 0);
  CHECK(calls.front() <= 0.05);
  CHECK(calls.back() == 1.0);
  CHECK(read_vtu(path) == m);

  // A cancelled write leaves the old file as it was and no temporary file beside it.
  const std::string before = slurp(path);
  opt.progress = [](double f) {
    if (f > 0.5) throw std::runtime_error("cancelled");
  };
  CHECK_THROWS_WITH(write_vtu(box_mesh(10, 10, 10), path, opt), "cancelled");
  CHECK(slurp(path) == before);
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    CHECK(e.path().filename().string().find("progress.vtu.tmp") == std::string::npos);
}

TEST_CASE("write: a missing directory is a FileError and creates nothing") {
  const std::string path = scratch("no/such/dir/out.vtu");
  CHECK_THROWS_AS(write_vtu(reference_mesh(), path), FileError);
  CHECK(!fs::exists(path));
}

TEST_CASE("write: an inconsistent mesh is refused before any file is created") {
  Mesh m = reference_mesh();
  m.cell_nodes[3] = 99;  // node index out of range
  const std::string path = scratch("inconsistent.vtu");
  fs::remove(path);
  CHECK_THROWS_AS(write_vtu(m, path), dfn::kernel::InputError);
  CHECK(!fs::exists(path));
  Mesh bad_name = reference_mesh();
  bad_name.physical_groups[0].name = std::string("bell\x07");
  CHECK_THROWS_WITH(write_vtu(bad_name, path), Catch::Contains("control character"));
  CHECK(!fs::exists(path));
}

// ------------------------------------------------------------------------------------------
// Files others write.

// meshio writes ASCII floats with "{:.11e}": 12 significant digits, not an exact round trip.
Mesh as_meshio_ascii(Mesh m) {
  for (Point3& p : m.nodes) {
    double c[3] = {p.x, p.y, p.z};
    for (double& v : c) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.11e", v);
      v = std::strtod(buf, nullptr);
    }
    p = {c[0], c[1], c[2]};
  }
  return m;
}

TEST_CASE("others: files meshio wrote (ascii, binary with UInt32 and UInt64 headers) read as the reference mesh") {
  const Mesh want = reference_mesh(true, false);
  CHECK(read_vtu(kData + "meshio_ascii.vtu") == as_meshio_ascii(want));
  for (const char* f : {"meshio_binary_uint32.vtu", "meshio_binary_uint64.vtu"}) {
    INFO(f);
    CHECK(read_vtu(kData + f) == want);
  }
}

TEST_CASE("others: VTK-style appended base64 (header encoded apart)") {
  Mesh want = reference_mesh(false, false);
  want.cell_entity.assign(want.cell_count(), 0);
  want.cell_coarse_id.clear();
  CHECK(read_vtu(kData + "vtk_appended_base64.vtu") == want);
}

TEST_CASE("others: big-endian raw appended data with UInt32 headers, Float32 points, Int32 indices") {
  Mesh want = reference_mesh(false, false);
  want.cell_entity.assign(want.cell_count(), 0);
  want.cell_physical.assign(want.cell_count(), 0);
  for (Point3& p : want.nodes) p = {double(float(p.x)), double(float(p.y)), double(float(p.z))};
  CHECK(read_vtu(kData + "big_endian_raw.vtu") == want);
}

TEST_CASE("others: ParaView-style ASCII with comments and InformationKey children, gmsh:physical taken") {
  Mesh want = reference_mesh(false, false);
  want.cell_entity.assign(want.cell_count(), 0);
  want.cell_coarse_id.clear();
  CHECK(read_vtu(kData + "paraview_ascii.vtu") == want);
}

TEST_CASE("others: several Pieces are concatenated") {
  const Mesh m = read_vtu(kData + "two_pieces.vtu");
  REQUIRE(m.node_count() == 24);
  REQUIRE(m.cell_count() == 8);
  const Mesh ref = reference_mesh(false, false);
  for (std::size_t c = 0; c < 8; ++c) {
    CHECK(m.cell_types[c] == ref.cell_types[c]);
    const std::int64_t shift = c < 4 ? 0 : 12;
    for (int k = 0; k < m.cell_size(c); ++k) CHECK(m.cell(c)[k] == ref.cell(c)[k] + shift);
  }
}

// ------------------------------------------------------------------------------------------
// Cross-checks with meshio, live.

const char* kMeshioDump = R"PY(
import sys
import numpy as np
import meshio
m = meshio.read(sys.argv[1], file_format="vtu")
with open(sys.argv[2], "w") as out:
    out.write("points %d\n" % len(m.points))
    for p in m.points:
        out.write(" ".join(float(v).hex() for v in p) + "\n")
    for b in m.cells:
        out.write("block %s %d\n" % (b.type, len(b.data)))
        for row in b.data:
            out.write(" ".join(str(int(v)) for v in row) + "\n")
    for name in sorted(m.cell_data):
        v = np.concatenate(m.cell_data[name])
        out.write("cell_data %s %s %d\n" % (name, v.dtype, len(v)))
        out.write(" ".join(str(int(x)) for x in v) + "\n")
    for name in sorted(m.point_data):
        v = m.point_data[name]
        out.write("point_data %s %s %d\n" % (name, v.dtype, len(v)))
        out.write(" ".join(str(int(x)) for x in v) + "\n")
    for name, v in m.field_data.items():
        out.write("field %s %s\n" % (" ".join(str(int(x)) for x in np.ravel(v)), name.encode().hex()))
)PY";

std::string meshio_type(CellType t) {
  switch (t) {
    case CellType::Point: return "vertex";
    case CellType::Line: return "line";
    case CellType::Triangle: return "triangle";
    case CellType::Quadrangle: return "quad";
    case CellType::Tetrahedron: return "tetra";
    case CellType::Hexahedron: return "hexahedron";
    case CellType::Prism: return "wedge";
    case CellType::Pyramid: return "pyramid";
  }
  return "?";
}

// What our writer's file should look like to meshio, in the dump format above.
std::string expected_dump(const Mesh& m) {
  std::ostringstream o;
  o << "points " << m.node_count() << "\n";
  char buf[64];
  for (const Point3& p : m.nodes) {
    for (int a = 0; a < 3; ++a) {
      // Python's float.hex: 0x1.<13 hex digits>p<exp>, 0x0.0p+0 for zero.
      const double v = p[a];
      std::string s;
      if (v == 0) {
        s = std::signbit(v) ? "-0x0.0p+0" : "0x0.0p+0";
      } else {
        int e;
        const double f = std::frexp(std::fabs(v), &e);  // f in [0.5, 1)
        std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
        const std::uint64_t mant = bits & ((std::uint64_t(1) << 52) - 1);
        const int biased = int((bits >> 52) & 0x7ff);
        const bool sub = biased == 0;
        std::snprintf(buf, sizeof buf, "%s0x%d.%013llxp%+d", v < 0 ? "-" : "", sub ? 0 : 1, (unsigned long long)mant,
                      sub ? -1022 : biased - 1023);
        s = buf;
        (void)f;
        (void)e;
      }
      o << s << (a < 2 ? " " : "\n");
    }
  }
  for (std::size_t c = 0; c < m.cell_count();) {
    std::size_t e = c;
    while (e < m.cell_count() && m.cell_types[e] == m.cell_types[c]) ++e;
    o << "block " << meshio_type(m.cell_types[c]) << " " << e - c << "\n";
    for (; c < e; ++c) {
      for (int k = 0; k < m.cell_size(c); ++k) o << (k ? " " : "") << m.cell(c)[k];
      o << "\n";
    }
  }
  auto row = [&](const char* kind, const char* name, const char* dtype, auto&& values, std::size_t n) {
    o << kind << " " << name << " " << dtype << " " << n << "\n";
    for (std::size_t i = 0; i < n; ++i) o << (i ? " " : "") << values(i);
    o << "\n";
  };
  const std::size_t c = m.cell_count();
  row("cell_data", "coarse_id", "int64", [&](std::size_t i) { return m.cell_coarse_id.empty() ? -1 : m.cell_coarse_id[i]; }, c);
  row("cell_data", "dim", "int8", [&](std::size_t i) { return cell_dimension(m.cell_types[i]); }, c);
  if (!m.cell_tags.empty()) row("cell_data", "element_tag", "int64", [&](std::size_t i) { return m.cell_tags[i]; }, c);
  row("cell_data", "entity", "int32", [&](std::size_t i) { return m.cell_entity[i]; }, c);
  row("cell_data", "physical", "int32", [&](std::size_t i) { return m.cell_physical[i]; }, c);
  if (!m.node_tags.empty()) row("point_data", "node_tag", "int64", [&](std::size_t i) { return m.node_tags[i]; }, m.node_count());
  for (const PhysicalGroup& g : m.physical_groups) {
    o << "field " << g.tag << " " << g.dim << " ";
    for (unsigned char ch : g.name) {
      std::snprintf(buf, sizeof buf, "%02x", ch);
      o << buf;
    }
    o << "\n";
  }
  return o.str();
}

TEST_CASE("meshio: reads our files with the same points, cells, cell data and groups") {
  std::vector<std::pair<std::string, Mesh>> meshes = {{"reference", reference_mesh()}, {"box", box_mesh(3, 2, 2)}};
  Mesh no_tags = reference_mesh(false, true);
  no_tags.cell_coarse_id.clear();
  meshes.emplace_back("untagged", no_tags);
  for (const auto& [label, m] : meshes)
    for (VtuEncoding enc : kEncodings) {
      INFO(label << ", encoding " << name_of(enc));
      const std::string path = scratch("for_meshio_" + label + "_" + name_of(enc) + ".vtu");
      VtuWriteOptions opt;
      opt.encoding = enc;
      write_vtu(m, path, opt);
      const std::string dump = path + ".dump";
      std::string out;
      REQUIRE(run_python(kMeshioDump, {path, dump}, &out) == 0);
      INFO(out);
      CHECK(slurp(dump) == expected_dump(m));
    }
}

const char* kMeshioWrite = R"PY(
import sys
import numpy as np
import meshio
src, dst, mode = sys.argv[1], sys.argv[2], sys.argv[3]
lines = open(src).read().split("\n")
n = int(lines[0])
points = np.array([[float.fromhex(v) for v in lines[1 + i].split()] for i in range(n)], dtype=np.float64)
m = int(lines[1 + n])
rows = [lines[2 + n + c].split() for c in range(m)]
fields = {}
for line in lines[2 + n + m:]:
    if line:
        k, *v = line.split()
        fields[k] = [int(x) for x in v]
blocks, data = [], {"coarse_id": [], "physical": [], "entity": [], "element_tag": []}
dtypes = {"coarse_id": np.int64, "physical": np.int32, "entity": np.int32, "element_tag": np.int64}
c = 0
while c < m:
    e = c
    while e < m and rows[e][0] == rows[c][0]:
        e += 1
    blocks.append((rows[c][0], np.array([[int(x) for x in r[1:]] for r in rows[c:e]], dtype=np.int64)))
    for k in data:
        data[k].append(np.array(fields[k][c:e], dtype=dtypes[k]))
    c = e
mesh = meshio.Mesh(points, blocks, cell_data=data, point_data={"node_tag": np.array(fields["node_tag"], dtype=np.int64)})
kw = {"ascii": dict(binary=False), "binary32": dict(binary=True, compression=None),
      "binary64": dict(binary=True, compression=None, header_type="UInt64"), "zlib": dict(binary=True),
      "lzma": dict(binary=True, compression="lzma")}[mode]
meshio.write(dst, mesh, file_format="vtu", **kw)
)PY";

std::string meshio_input(const Mesh& m) {
  std::ostringstream o;
  o << m.node_count() << "\n";
  char buf[40];
  for (const Point3& p : m.nodes) {
    for (int a = 0; a < 3; ++a) {
      std::snprintf(buf, sizeof buf, "%a", p[a]);
      o << buf << (a < 2 ? " " : "\n");
    }
  }
  o << m.cell_count() << "\n";
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    o << meshio_type(m.cell_types[c]);
    for (int k = 0; k < m.cell_size(c); ++k) o << " " << m.cell(c)[k];
    o << "\n";
  }
  auto field = [&](const char* name, auto get, std::size_t n) {
    o << name;
    for (std::size_t i = 0; i < n; ++i) o << " " << get(i);
    o << "\n";
  };
  const std::size_t c = m.cell_count();
  field("coarse_id", [&](std::size_t i) { return m.cell_coarse_id[i]; }, c);
  field("physical", [&](std::size_t i) { return m.cell_physical[i]; }, c);
  field("entity", [&](std::size_t i) { return m.cell_entity[i]; }, c);
  field("element_tag", [&](std::size_t i) { return m.cell_tag(i); }, c);
  field("node_tag", [&](std::size_t i) { return m.node_tag(i); }, m.node_count());
  return o.str();
}

TEST_CASE("meshio: files it writes now (ascii, binary UInt32/UInt64 headers) read identically") {
  std::vector<std::pair<std::string, Mesh>> meshes = {{"reference", reference_mesh(true, false)}};
  Mesh box = box_mesh(4, 3, 2);
  box.physical_groups.clear();
  for (std::size_t i = 0; i < box.node_count(); ++i) box.node_tags.push_back(std::int64_t(7 * i + 3));
  for (std::size_t c = 0; c < box.cell_count(); ++c) box.cell_tags.push_back(std::int64_t(1000 - c));
  meshes.emplace_back("box", box);
  for (const auto& [label, m] : meshes)
    for (const char* mode : {"ascii", "binary32", "binary64"}) {
      INFO(label << ", meshio " << mode);
      const std::string in = scratch("meshio_in_" + label + ".txt");
      const std::string path = scratch("meshio_" + label + "_" + mode + ".vtu");
      spit(in, meshio_input(m));
      std::string out;
      REQUIRE(run_python(kMeshioWrite, {in, path, mode}, &out) == 0);
      INFO(out);
      CHECK(read_vtu(path) == (std::string(mode) == "ascii" ? as_meshio_ascii(m) : m));
    }
}

TEST_CASE("meshio: its zlib files read identically, its lzma ones are refused with advice (test_vtu_zlib.cpp has more)") {
  const std::string in = scratch("meshio_in_compressed.txt");
  spit(in, meshio_input(reference_mesh(true, false)));
  const std::string zlib = scratch("meshio_zlib.vtu"), lzma = scratch("meshio_lzma.vtu");
  REQUIRE(run_python(kMeshioWrite, {in, zlib, "zlib"}) == 0);
  CHECK(read_vtu(zlib) == reference_mesh(true, false));
  REQUIRE(run_python(kMeshioWrite, {in, lzma, "lzma"}) == 0);
  const auto e = parse_error_of([&] { read_vtu(lzma); });
  REQUIRE(e);
  CHECK(e->file() == lzma);
  CHECK(e->line() == 2);
  CHECK_THAT(e->message(), Catch::Contains("\"vtkLZMADataCompressor\") is not supported") &&
                               Catch::Contains("compression=\"zlib\" or None"));
}

// ------------------------------------------------------------------------------------------
// Bad input: each must be a ParseError naming the file and where, with a message to act on.

struct BadCase {
  const char* file;
  std::int64_t line;  // expected line, or 0 when located by byte offset
  const char* says;
};

TEST_CASE("bad input: one clear ParseError with the file and the line") {
  const BadCase cases[] = {
      {"bad_celltype.vtu", 29, "VTK type 24 (quadratic tetra)"},
      {"bad_nan.vtu", 12, "point 5 has a non-finite coordinate"},
      {"bad_sizes.vtu", 6, "36 values, expected 39"},
      {"bad_index.vtu", 23, "refers to point 12 but the piece has 12 points"},
      {"bad_polydata.vtu", 2, "VTK PolyData file"},
      {"bad_offsets.vtu", 26, "has 7 nodes by its offsets, expected 8"},
  };
  for (const BadCase& c : cases) {
    INFO(c.file);
    const std::string path = kData + c.file;
    const auto e = parse_error_of([&] { read_vtu(path); });
    REQUIRE(e);
    CHECK(e->file() == path);
    CHECK(e->line() == c.line);
    CHECK_THAT(e->message(), Catch::Contains(c.says));
    CHECK(std::string(e->what()).find(path + ":" + std::to_string(c.line) + ": ") == 0);
  }
}

TEST_CASE("bad input: bad base64 is located by byte offset") {
  const std::string path = kData + "bad_base64.vtu";
  const auto e = parse_error_of([&] { read_vtu(path); });
  REQUIRE(e);
  const std::string text = slurp(path);
  CHECK(e->byte_offset() == std::int64_t(text.find('!', text.find("Name=\"Points\""))));
  CHECK_THAT(e->message(), Catch::Contains("\"!\" is not base64") && Catch::Contains("Points"));
}

TEST_CASE("bad input: every truncation of a file is a ParseError, never a crash or a partial mesh") {
  const Mesh m = reference_mesh();
  for (VtuEncoding enc : kEncodings) {
    const std::string text = write_to_string(m, enc);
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
      FAIL(name_of(enc) << " file cut at " << len << " of " << text.size() << " bytes was accepted");
    }
    CHECK(failures == end + 10);
    const auto e = parse_error_of([&] { read_vtu_buffer(std::string_view(text).substr(0, text.size() / 2), "cut.vtu"); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("truncated"));
  }
}

TEST_CASE("bad input: wrong block sizes in binary data are located by byte offset") {
  const Mesh m = reference_mesh();
  std::string text = write_to_string(m, VtuEncoding::AppendedRaw);
  // One point more than the data holds.
  const std::string from = "NumberOfPoints=\"12\"", to = "NumberOfPoints=\"13\"";
  text.replace(text.find(from), from.size(), to);
  const auto e = parse_error_of([&] { read_vtu_buffer(text, "sizes.vtu"); });
  REQUIRE(e);
  CHECK(e->byte_offset() > 0);
  CHECK_THAT(e->message(), Catch::Contains("holds 288 bytes, expected 312"));
}

TEST_CASE("bad input: other malformed input") {
  struct Case {
    std::string text, says;
  };
  const std::string head = "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\"><UnstructuredGrid><Piece NumberOfPoints=\"1\" NumberOfCells=\"0\"><Points>";
  const std::string tail = "</Points></Piece></UnstructuredGrid></VTKFile>";
  const Case cases[] = {
      {"", "no XML element"},
      {"\x89PNG\r\n\x1a\n binary junk", "not a .vtu"},
      {"<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid></VTKFile>", "does not match <UnstructuredGrid>"},
      {head + "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">1 2 zz</DataArray>" + tail, "\"zz\" is not a number"},
      {head + "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">1 2 3 4</DataArray>" + tail, "more values than the expected 3"},
      {head + "<DataArray type=\"String\" NumberOfComponents=\"3\" format=\"ascii\">1 2 3</DataArray>" + tail, "not a numeric VTK type"},
      {head + "<DataArray type=\"Float64\" NumberOfComponents=\"2\" format=\"ascii\">1 2</DataArray>" + tail, "2 components, not 3"},
      {head + "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\"/>" + tail, "has no <AppendedData>"},
      {head + "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">1 2 1e999</DataArray>" + tail, "out of range"},
      {"<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid><Piece NumberOfPoints=\"99999999999999999999\" NumberOfCells=\"0\"/></UnstructuredGrid></VTKFile>",
       "is not a non-negative integer"},
      {"<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid><Piece NumberOfPoints=\"1099511627777\" NumberOfCells=\"0\"/></UnstructuredGrid></VTKFile>",
       "absurdly large"},
      {"<VTKFile type=\"UnstructuredGrid\" header_type=\"UInt16\"/>", "neither UInt32 nor UInt64"},
      {"<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid/></VTKFile>", "has no <Piece>"},
      {"<VTKFile type=\"UnstructuredGrid\" a=\"&bogus;\"/>", "unknown entity"},
      // Found by vtu_fuzz: a group name the writer could not write back (fuzz/corpus/vtu/regress_control_char_name.vtu).
      {"<VTKFile type=\"UnstructuredGrid\" a=\"x\x1dy\"/>", "control character 29 in an attribute value"},
      {"<VTKFile type=\"UnstructuredGrid\" a=\"x&#1;y\"/>", "&#1; is a control character"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    const auto e = parse_error_of([&] { read_vtu_buffer(c.text, "m.vtu"); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains(c.says));
  }
}

TEST_CASE("bad input: fuzzing regressions are rejected cleanly") {
  const std::string dir = std::string(DFNKIT_SOURCE_DIR) + "/fuzz/corpus/vtu/";
  struct Case {
    const char* file;
    const char* says;
  };
  const Case cases[] = {
      {"regress_control_char_name.vtu", "control character 29 in an attribute value"},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    const auto e = parse_error_of([&] { read_vtu(dir + c.file); });
    REQUIRE(e);
    CHECK(e->line() > 0);
    CHECK_THAT(e->message(), Catch::Contains(c.says));
  }
}

TEST_CASE("bad input: a missing file is a FileError naming it") {
  const std::string path = scratch("does_not_exist.vtu");
  CHECK_THROWS_AS(read_vtu(path), FileError);
  CHECK_THROWS_WITH(read_vtu(path), Catch::Contains(path));
}

}  // namespace
