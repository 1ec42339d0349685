// Tests of the Exodus II reader and writer (converters/src/exodus.cpp): exact round trips of
// a hand-built mesh and of RapidCheck meshes (up to what Exodus cannot hold, spelled out in
// exodus_canonical), files meshio writes (tests/data/exodus, made by make_data.py), meshio
// reading our files live, and bad input.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dfnkit/io/exodus.h"
#include "dfnkit/io/mesh.h"
#include "dfnkit/io/parse_error.h"
#include "support/parse_error_of.h"
#include "support/test_io.h"
#include "support/vtu_meshes.h"


namespace {

using namespace dfn::io;
namespace fs = std::filesystem;

const std::string kData = std::string(DFNKIT_SOURCE_DIR) + "/tests/data/exodus/";

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(DFNKIT_TEST_SCRATCH) / "exodus";
  fs::create_directories(dir);
  return (dir / name).string();
}

using dfn::test_io::slurp;
using dfn::test_io::spit;

// Runs Debian's python3 (which has meshio) on a script; returns its exit status.
int run_python(const std::string& script, const std::vector<std::string>& args,
               std::string* output = nullptr) {
  return dfn::test_io::run_python(fs::path(scratch("script")).parent_path().string(), script, args,
                                  output);
}

using dfn::test_io::parse_error_of;

// The readers' reference mesh (support/vtu_meshes.h), with a 210-character name among its
// groups.
Mesh reference_mesh(bool with_tags = true, bool with_groups = true) {
  Mesh m = dfn::test_vtu::reference_mesh(with_tags, false);
  if (with_groups)
    m.physical_groups = {{3, 1, "matrix"},
                         {3, 2, "inclusion & <core> \"q\" 'a'"},
                         {2, 10, "fracture_1"},
                         {2, 11, std::string(200, 'L') + " long name"},
                         {1, 20, "fracture_1_boundary"}};
  return m;
}

// What a round trip through Exodus gives back, as exodus.h documents it.
Mesh exodus_canonical(Mesh m) {
  if (std::all_of(m.cell_coarse_id.begin(), m.cell_coarse_id.end(), [](std::int64_t v) { return v == -1; }))
    m.cell_coarse_id.clear();
  auto identity = [](const std::vector<std::int64_t>& v) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] != std::int64_t(i) + 1) return false;
    return true;
  };
  // Element ids are stored in block order: identity there is what reads back as "none".
  std::vector<std::size_t> block_order;
  {
    std::vector<std::pair<int, int>> keys;
    std::vector<std::vector<std::size_t>> blocks;
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      const std::pair<int, int> k{int(m.cell_types[c]), m.cell_physical[c]};
      auto it = std::find(keys.begin(), keys.end(), k);
      if (it == keys.end()) {
        keys.push_back(k);
        blocks.emplace_back();
        it = keys.end() - 1;
      }
      blocks[std::size_t(it - keys.begin())].push_back(c);
    }
    for (const auto& b : blocks) block_order.insert(block_order.end(), b.begin(), b.end());
    // Groups: those with cells (tag != 0, a name that is not the default), in block order.
    std::vector<PhysicalGroup> groups;
    for (const auto& k : keys) {
      const int dim = cell_dimension(CellType(k.first));
      for (const PhysicalGroup& g : m.physical_groups) {
        std::string name = g.name;
        while (!name.empty() && name.back() == ' ') name.pop_back();
        if (g.dim != dim || g.tag != k.second || g.tag == 0 || name.empty()) continue;
        if (name == "block_" + std::to_string(dim) + "_" + std::to_string(g.tag)) continue;
        const bool known = std::any_of(groups.begin(), groups.end(), [&](const PhysicalGroup& h) { return h.dim == dim && h.tag == g.tag; });
        if (!known) groups.push_back({dim, g.tag, name});
      }
    }
    m.physical_groups = groups;
  }
  if (!m.cell_tags.empty()) {
    std::vector<std::int64_t> in_blocks;
    for (std::size_t c : block_order) in_blocks.push_back(m.cell_tags[c]);
    if (identity(in_blocks)) m.cell_tags.clear();
  }
  if (identity(m.node_tags)) m.node_tags.clear();
  return m;
}

// ------------------------------------------------------------------------------------------
// Round trips.

TEST_CASE("round trip: the reference mesh, exactly (coordinates, cells, tags, groups by name, coarse_id)") {
  const Mesh m = reference_mesh();
  const std::string path = scratch("reference.exo");
  write_exodus(m, path);
  const Mesh back = read_exodus(path);
  CHECK(back == m);
  CHECK(back == exodus_canonical(m));
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    CHECK(e.path().filename().string().find("reference.exo.tmp") == std::string::npos);
}

TEST_CASE("round trip: cells interleaved across blocks come back in their order (element order map)") {
  Mesh m;
  m.nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  const std::int64_t tet[] = {0, 1, 2, 3}, tri[] = {0, 1, 2}, tet2[] = {1, 2, 3, 4}, tri2[] = {1, 2, 4};
  m.add_cell(CellType::Tetrahedron, tet, 1, 0, -1, 0);
  m.add_cell(CellType::Triangle, tri, 7, 3, -1, -1);
  m.add_cell(CellType::Tetrahedron, tet2, 2, 0, -1, 1);
  m.add_cell(CellType::Tetrahedron, tet2, 1, 0, -1, 2);
  m.add_cell(CellType::Triangle, tri2, 7, 0, -1, -1);
  m.physical_groups = {{3, 1, "matrix"}, {2, 7, "fracture_7"}, {3, 2, "other"}};
  const std::string path = scratch("interleaved.exo");
  write_exodus(m, path);
  CHECK(read_exodus(path) == m);
}

TEST_CASE("round trip: without tags or coarse ids, with 64-bit tags, nodes only") {
  SECTION("no tags, no coarse ids, no groups") {
    Mesh m = reference_mesh(false, false);
    m.cell_coarse_id.clear();
    const std::string path = scratch("plain.exo");
    write_exodus(m, path);
    CHECK(read_exodus(path) == m);
  }
  SECTION("tags beyond 32 bits (stored as 64-bit integers)") {
    Mesh m = reference_mesh();
    for (auto& t : m.node_tags) t += std::int64_t(1) << 40;
    m.cell_tags[3] = std::int64_t(1) << 50;
    const std::string path = scratch("tags64.exo");
    write_exodus(m, path);
    CHECK(read_exodus(path) == m);
  }
  SECTION("nodes without cells") {
    Mesh m;
    m.nodes = {{1, 2, 3}, {-0.0, 1e300, 5e-324}};
    const std::string path = scratch("nodes_only.exo");
    write_exodus(m, path);
    CHECK(read_exodus(path) == m);
  }
}

rc::Gen<double> any_coordinate() {
  return rc::gen::oneOf(
      rc::gen::map(rc::gen::inRange(-8, 9), [](int k) { return double(k); }),
      rc::gen::map(rc::gen::arbitrary<std::uint64_t>(),
                   [](std::uint64_t bits) {
                     const double d = std::bit_cast<double>(bits);
                     return std::isfinite(d) ? d : 0.5;
                   }),
      rc::gen::element(-0.0, 0.1, 1.0 / 3.0, std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min()));
}

std::vector<std::int64_t> distinct_tags(std::size_t n) {
  std::vector<std::int64_t> t;
  std::int64_t v = *rc::gen::element<std::int64_t>(1, 1000, std::int64_t(1) << 40);
  for (std::size_t i = 0; i < n; ++i) {
    t.push_back(v);
    v += *rc::gen::inRange<std::int64_t>(1, 5);
  }
  for (std::size_t i = t.size(); i > 1; --i) std::swap(t[i - 1], t[*rc::gen::inRange<std::size_t>(0, i)]);
  return t;
}

rc::Gen<Mesh> any_mesh() {
  return rc::gen::exec([] {
    Mesh m;
    const int n = *rc::gen::inRange(1, 20);
    for (int i = 0; i < n; ++i) m.nodes.push_back({*any_coordinate(), *any_coordinate(), *any_coordinate()});
    const int cells = *rc::gen::inRange(0, 25);
    const bool coarse = *rc::gen::arbitrary<bool>();
    for (int c = 0; c < cells; ++c) {
      const CellType t = CellType(*rc::gen::inRange(0, kCellTypeCount));
      std::vector<std::int64_t> nodes;
      for (int k = 0; k < cell_node_count(t); ++k) nodes.push_back(*rc::gen::inRange<std::int64_t>(0, n));
      const int physical = *rc::gen::element(0, 1, 2, 7, 100, -3, std::numeric_limits<int>::max());
      const int entity = *rc::gen::element(0, 0, 1, -4, 99);
      const std::int64_t cid = coarse ? *rc::gen::element<std::int64_t>(-1, 0, 1, 17, std::int64_t(1) << 50) : -1;
      m.add_cell(t, nodes.data(), physical, entity, -1, cid);
    }
    if (*rc::gen::arbitrary<bool>()) m.cell_tags = distinct_tags(m.cell_count());
    if (*rc::gen::arbitrary<bool>()) m.node_tags = distinct_tags(m.node_count());
    std::set<std::pair<int, int>> used;
    const int groups = *rc::gen::inRange(0, 5);
    const std::string chars = "abcXYZ019 _-.&<>\"'/";
    for (int g = 0; g < groups; ++g) {
      const int dim = *rc::gen::inRange(0, 4);
      const int tag = *rc::gen::element(0, 1, 2, 7, 100, -3);
      std::string name;
      for (int k = *rc::gen::inRange(0, 10); k > 0; --k) name += chars[*rc::gen::inRange<std::size_t>(0, chars.size())];
      if (used.insert({dim, tag}).second) m.physical_groups.push_back({dim, tag, name});
    }
    return m;
  });
}

TEST_CASE("round trip: random meshes, up to what Exodus cannot hold (RapidCheck)") {
  const std::string path = scratch("random.exo");
  rc::prop("write, read back, compare with exodus_canonical", [&] {
    const Mesh m = *any_mesh();
    RC_PRE(m.is_valid());
    write_exodus(m, path);
    const Mesh back = read_exodus(path);
    RC_ASSERT(back == exodus_canonical(m));
  });
}

TEST_CASE("write: failures leave nothing behind") {
  SECTION("a missing directory is a FileError naming the call and the file") {
    const std::string path = scratch("no/such/dir/out.exo");
    try {
      write_exodus(reference_mesh(), path);
      FAIL("written to a missing directory");
    } catch (const FileError& e) {
      CHECK_THAT(e.what(), Catch::Contains(path) && Catch::Contains("ex_create failed"));
    }
    CHECK(!fs::exists(fs::path(path).parent_path()));
  }
  SECTION("a group name longer than Exodus holds is refused before any file is made") {
    Mesh m = reference_mesh();
    m.physical_groups[0].name = std::string(300, 'x');
    const std::string path = scratch("long_name.exo");
    fs::remove(path);
    CHECK_THROWS_WITH(write_exodus(m, path), Catch::Contains("longer than Exodus' 255 characters"));
    CHECK(!fs::exists(path));
  }
  SECTION("an existing file is replaced only on success") {
    const std::string path = scratch("replace.exo");
    spit(path, "old content");
    Mesh bad = reference_mesh();
    bad.cell_nodes[0] = 1000;
    CHECK_THROWS_AS(write_exodus(bad, path), dfn::kernel::InputError);
    CHECK(slurp(path) == "old content");
    write_exodus(reference_mesh(), path);
    CHECK(read_exodus(path) == reference_mesh());
  }
}

// ------------------------------------------------------------------------------------------
// Files others write, and meshio reading ours.

TEST_CASE("meshio: a file it wrote (netCDF-4, block ids from 0, no names or maps) reads as its cells") {
  const Mesh m = read_exodus(kData + "meshio_reference.exo");
  const Mesh ref = reference_mesh(false, false);
  CHECK(m.nodes == ref.nodes);
  CHECK(m.cell_types == ref.cell_types);
  CHECK(m.cell_nodes == ref.cell_nodes);
  CHECK(m.cell_offsets == ref.cell_offsets);
  // No PHYSICAL property: the physical tag is the block id (meshio numbers them from 0).
  CHECK(m.cell_physical == std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7});
  CHECK(m.cell_coarse_id.empty());
  CHECK(m.cell_tags.empty());
  CHECK(m.node_tags.empty());
  CHECK(m.physical_groups.empty());
}

const char* kMeshioDump = R"PY(
import sys
import numpy as np
import meshio
m = meshio.read(sys.argv[1], file_format="exodus")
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
        out.write("cell_data %s %d\n" % (name, len(v)))
        out.write(" ".join(str(int(x)) if x == int(x) else repr(float(x)) for x in v) + "\n")
    for name in sorted(m.point_sets):
        out.write("point_set %s %s\n" % (name, " ".join(str(int(v)) for v in m.point_sets[name])))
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

std::string python_hex(double v) {
  if (v == 0) return std::signbit(v) ? "-0x0.0p+0" : "0x0.0p+0";
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
  const int biased = int((bits >> 52) & 0x7ff);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s0x%d.%013llxp%+d", v < 0 ? "-" : "", biased == 0 ? 0 : 1,
                (unsigned long long)(bits & ((std::uint64_t(1) << 52) - 1)), biased == 0 ? -1022 : biased - 1023);
  return buf;
}

// meshio's view of our file: blocks per (type, physical) in first-appearance order.
std::string expected_dump(const Mesh& m) {
  std::ostringstream o;
  o << "points " << m.node_count() << "\n";
  for (const Point3& p : m.nodes) o << python_hex(p.x) << " " << python_hex(p.y) << " " << python_hex(p.z) << "\n";
  std::vector<std::pair<int, int>> keys;
  std::vector<std::vector<std::size_t>> blocks;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const std::pair<int, int> k{int(m.cell_types[c]), m.cell_physical[c]};
    auto it = std::find(keys.begin(), keys.end(), k);
    if (it == keys.end()) {
      keys.push_back(k);
      blocks.emplace_back();
      it = keys.end() - 1;
    }
    blocks[std::size_t(it - keys.begin())].push_back(c);
  }
  std::vector<std::size_t> order;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    o << "block " << meshio_type(CellType(keys[b].first)) << " " << blocks[b].size() << "\n";
    for (std::size_t c : blocks[b]) {
      for (int k = 0; k < m.cell_size(c); ++k) o << (k ? " " : "") << m.cell(c)[k];
      o << "\n";
      order.push_back(c);
    }
  }
  // Element variables, by name: coarse_id, dim, entity (when any is nonzero), physical.
  o << "cell_data coarse_id " << order.size() << "\n";
  for (std::size_t i = 0; i < order.size(); ++i)
    o << (i ? " " : "") << (m.cell_coarse_id.empty() ? -1 : m.cell_coarse_id[order[i]]);
  o << "\n";
  o << "cell_data dim " << order.size() << "\n";
  for (std::size_t i = 0; i < order.size(); ++i) o << (i ? " " : "") << cell_dimension(m.cell_types[order[i]]);
  o << "\n";
  if (std::any_of(m.cell_entity.begin(), m.cell_entity.end(), [](int e) { return e != 0; })) {
    o << "cell_data entity " << order.size() << "\n";
    for (std::size_t i = 0; i < order.size(); ++i) o << (i ? " " : "") << m.cell_entity[order[i]];
    o << "\n";
  }
  o << "cell_data physical " << order.size() << "\n";
  for (std::size_t i = 0; i < order.size(); ++i) o << (i ? " " : "") << m.cell_physical[order[i]];
  o << "\n";
  // Node sets (meshio's point sets): named groups of lines and points, and fracture surfaces.
  std::map<std::string, std::set<std::int64_t>> sets;
  for (const PhysicalGroup& g : m.physical_groups) {
    const bool fracture = g.name.rfind("fracture_", 0) == 0 && g.name.find("_boundary") == std::string::npos;
    if (g.name.empty() || g.dim > 2 || (g.dim == 2 && !fracture)) continue;
    for (std::size_t c = 0; c < m.cell_count(); ++c)
      if (cell_dimension(m.cell_types[c]) == g.dim && m.cell_physical[c] == g.tag)
        sets[g.name].insert(m.cell(c), m.cell(c) + m.cell_size(c));
  }
  for (const auto& [name, nodes] : sets) {
    o << "point_set " << name;
    for (std::int64_t v : nodes) o << " " << v;
    o << "\n";
  }
  return o.str();
}

TEST_CASE("meshio: reads our files with the same points, blocks, cells and coarse_id") {
  Mesh interleaved = reference_mesh();
  {
    const std::int64_t tet[] = {0, 1, 3, 4};
    interleaved.add_cell(CellType::Tetrahedron, tet, 2, 0, 99, 5);  // joins the (tetra, 2) block: reordered
  }
  const std::vector<std::pair<std::string, Mesh>> meshes = {
      {"reference", reference_mesh()}, {"interleaved", interleaved}, {"plain", reference_mesh(false, false)}};
  for (const auto& [label, m] : meshes) {
    INFO(label);
    const std::string path = scratch("for_meshio_" + label + ".exo");
    write_exodus(m, path);
    const std::string dump = path + ".dump";
    std::string out;
    REQUIRE(run_python(kMeshioDump, {path, dump}, &out) == 0);
    INFO(out);
    CHECK(slurp(dump) == expected_dump(m));
  }
}

// ------------------------------------------------------------------------------------------
// Bad input.

TEST_CASE("bad input: a ParseError naming the file and the block") {
  struct Case {
    const char* file;
    const char* says;
  };
  const Case cases[] = {
      {"bad_hex20.exo", "element block 0 has element type \"HEX20\" with 20 nodes per element; dfnkit reads only first-order hexahedron"},
      {"bad_nsided.exo", "element block 2 has element type \"NSIDED\"; dfnkit reads TETRA, HEX"},
      {"bad_node_index.exo", "element block 3 refers to node 13; the file has 12 nodes"},
      {"bad_nan.exo", "node 6 has a non-finite coordinate"},
      {"not_exodus.exo", "not an Exodus II file (ex_open failed"},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    const std::string path = kData + c.file;
    const auto e = parse_error_of([&] { read_exodus(path); });
    REQUIRE(e);
    CHECK(e->file() == path);
    CHECK_THAT(e->message(), Catch::Contains(c.says));
    CHECK(std::string(e->what()).find(path + ": ") == 0);
  }
}

TEST_CASE("bad input: truncated files are ParseErrors, never crashes") {
  const std::string full = scratch("to_truncate.exo");
  write_exodus(reference_mesh(), full);
  const std::string bytes = slurp(full);
  REQUIRE(bytes.size() > 100);
  const std::string cut = scratch("truncated.exo");
  for (std::size_t len : {std::size_t(0), std::size_t(3), std::size_t(64), bytes.size() / 4, bytes.size() / 2,
                          bytes.size() * 3 / 4, bytes.size() - 8, bytes.size() - 1}) {
    INFO("cut at " << len << " of " << bytes.size());
    spit(cut, bytes.substr(0, len));
    const auto e = parse_error_of([&] { read_exodus(cut); });
    CHECK(e);
  }
}

// fuzz/exodus_fuzz found that the libraries trust a classic header: libnetcdf allocates what
// it announces (a variable of rank 0x14141414: 2.7 GB), ex_open reads multi-valued global
// attributes into one int on its stack. The reader checks the header first.
TEST_CASE("bad input: a corrupt netCDF header is refused before the library allocates for it") {
  const std::string full = scratch("to_corrupt.exo");
  write_exodus(reference_mesh(), full);
  std::string bytes = slurp(full);
  REQUIRE(bytes.compare(0, 4, std::string("CDF\x02", 4)) == 0);  // 64-bit offset: 4-byte counts
  // A variable entry is: name length, name padded to 4 bytes, rank, ...
  const std::size_t at = bytes.find("connect1");
  REQUIRE(at != std::string::npos);
  const std::string path = scratch("huge_rank.exo");
  SECTION("a variable of rank 0x14141414") {
    bytes.replace(at + 8, 4, "\x14\x14\x14\x14");
    spit(path, bytes);
    const auto e = parse_error_of([&] { read_exodus(path); });
    REQUIRE(e);
    CHECK(e->file() == path);
    CHECK_THAT(e->message(), Catch::Contains("classic header is corrupt") &&
                                 Catch::Contains("a variable has 336860180 dimensions (netCDF allows 1024)"));
  }
  SECTION("a name longer than the file") {
    bytes.replace(at - 4, 4, std::string("\x7f\xff\xff\xff", 4));
    spit(path, bytes);
    const auto e = parse_error_of([&] { read_exodus(path); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("a name length 2147483647 exceeds the file's size"));
  }
  SECTION("the fuzzer's input (fuzz/corpus/exodus/crash-fuzz_netcdf_huge_rank)") {
    const std::string found = std::string(DFNKIT_SOURCE_DIR) + "/fuzz/corpus/exodus/crash-fuzz_netcdf_huge_rank";
    const auto e = parse_error_of([&] { read_exodus(found); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("classic header is corrupt"));
  }
  SECTION("a scalar global attribute with two values (ex_open reads it into one int on its stack)") {
    // int64_status: name length, name padded to 12, type, value count, the value.
    const std::size_t name_at = bytes.find("int64_status");
    REQUIRE(name_at != std::string::npos);
    bytes.replace(name_at + 16, 4, std::string("\0\0\0\x02", 4));
    bytes.insert(name_at + 24, 4, '\0');
    spit(path, bytes);
    const auto e = parse_error_of([&] { read_exodus(path); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("the global attribute int64_status has 2 values, not 1"));
  }
  SECTION("the fuzzer's stack smash (fuzz/corpus/exodus/crash-fuzz_ex_open_stack_smash)") {
    const std::string found = std::string(DFNKIT_SOURCE_DIR) + "/fuzz/corpus/exodus/crash-fuzz_ex_open_stack_smash";
    const auto e = parse_error_of([&] { read_exodus(found); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("int64_status has 215 values"));
  }
  SECTION("a file that ends inside its header") {
    spit(path, bytes.substr(0, at));
    const auto e = parse_error_of([&] { read_exodus(path); });
    REQUIRE(e);
    CHECK_THAT(e->message(), Catch::Contains("it ends inside its netCDF header"));
  }
}

TEST_CASE("bad input: a missing file is a FileError naming it") {
  const std::string path = scratch("does_not_exist.exo");
  CHECK_THROWS_AS(read_exodus(path), FileError);
  CHECK_THROWS_WITH(read_exodus(path), Catch::Contains(path));
}

}  // namespace
