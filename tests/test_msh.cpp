// Gmsh .msh 2.2 / 4.1 reader and writer: round trips, files Gmsh and meshio write, files we
// write read by Gmsh (its Python API) and meshio, the benchmark's coarse meshes, bad input.
//
// Cross-checks run Debian's python3 (DFNKIT_PYTHON) with tests/data/msh/{gmsh,meshio}_dump.py
// and the gmsh command line; they need the Debian packages gmsh, python3-gmsh, python3-meshio.
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dfnkit/io/mesh.h"
#include "dfnkit/io/box.h"
#include "dfnkit/io/mesh_io.h"
#include "dfnkit/io/msh.h"
#include "dfnkit/io/parse_error.h"

namespace fs = std::filesystem;
using namespace dfn::io;
using dfn::kernel::Point3;
using i64 = std::int64_t;

namespace dfn::io {
// RapidCheck and Catch print counterexamples with this.
inline std::ostream& operator<<(std::ostream& os, const Mesh& m) {
  const auto old = os.precision(17);
  os << "Mesh{nodes:";
  for (std::size_t i = 0; i < m.node_count(); ++i)
    os << ' ' << m.node_tag(i) << "=(" << m.nodes[i].x << ',' << m.nodes[i].y << ',' << m.nodes[i].z << ')';
  os << "; cells:";
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    os << ' ' << m.cell_tag(c) << ':' << to_string(m.cell_types[c]) << '[';
    for (int v = 0; v < m.cell_size(c); ++v) os << (v ? "," : "") << m.cell(c)[v];
    os << "] p" << m.cell_physical[c] << " e" << m.cell_entity[c];
    if (!m.cell_coarse_id.empty()) os << " k" << m.cell_coarse_id[c];
  }
  os << "; groups:";
  for (const PhysicalGroup& g : m.physical_groups) os << " (" << g.dim << ',' << g.tag << ",\"" << g.name << "\")";
  os << "; node_tags " << (m.node_tags.empty() ? "implicit" : "explicit") << ", cell_tags "
     << (m.cell_tags.empty() ? "implicit" : "explicit") << '}';
  os.precision(old);
  return os;
}
void showValue(const Mesh& m, std::ostream& os) { os << m; }
}  // namespace dfn::io

namespace {

// ----------------------------------------------------------------------------------------
// Files and processes.

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(DFNKIT_TEST_SCRATCH) / "msh";
  fs::create_directories(dir);
  return dir / name;
}

fs::path data_file(const std::string& name) {
  return fs::path(DFNKIT_SOURCE_DIR) / "tests" / "data" / "msh" / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  REQUIRE(in);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
  REQUIRE(out.good());
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// Runs a shell command; returns its standard output; the test fails when it exits non-zero.
std::string run(const std::string& command) {
  std::FILE* f = ::popen((command + " 2>&1").c_str(), "r");
  REQUIRE(f != nullptr);
  std::string out;
  char buf[1 << 16];
  std::size_t k;
  while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, k);
  const int status = ::pclose(f);
  INFO("command: " << command << "\noutput (start): " << out.substr(0, 2000));
  REQUIRE(status == 0);
  return out;
}

std::string python(const std::string& script, const std::string& args) {
  return run(std::string(DFNKIT_PYTHON) + " " + quoted(data_file(script)) + " " + args);
}

// Meshes a .geo file of tests/data/msh with the gmsh command line into the scratch dir.
// `who` keeps the files of tests that run in parallel apart.
fs::path gmsh_mesh(const std::string& who, const std::string& geo, const std::string& format, bool binary) {
  const std::string stem = fs::path(geo).stem().string();
  const fs::path out = scratch(who + "_gmsh_" + stem + "_" + format + (binary ? "_bin" : "_ascii") + ".msh");
  run("gmsh -3 -v 1 " + quoted(data_file(geo)) + " -format " + format + (binary ? " -bin" : "") +
      " -o " + quoted(out));
  return out;
}

// ----------------------------------------------------------------------------------------
// What an independent reader saw (the dump scripts' output).

struct GmshElement {
  int type = 0, dim = 0, entity = 0;
  std::vector<int> physicals;
  std::vector<i64> nodes;
};

struct GmshView {
  std::map<i64, Point3> nodes;
  std::map<i64, GmshElement> elements;
  std::set<std::tuple<int, int, std::string>> groups;
  std::map<i64, double> coarse;
};

double parse_double(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  REQUIRE(end != s.c_str());
  return v;
}

GmshView parse_gmsh_dump(const std::string& text) {
  std::istringstream in(text);
  GmshView v;
  std::string word;
  std::size_t n = 0;
  in >> word >> n;
  REQUIRE(word == "nodes");
  for (std::size_t i = 0; i < n; ++i) {
    i64 tag;
    std::string x, y, z;
    in >> tag >> x >> y >> z;
    v.nodes[tag] = Point3{parse_double(x), parse_double(y), parse_double(z)};
  }
  in >> word >> n;
  REQUIRE(word == "elements");
  std::string line;
  std::getline(in, line);
  for (std::size_t i = 0; i < n; ++i) {
    std::getline(in, line);
    std::istringstream ls(line);
    i64 tag;
    GmshElement e;
    std::string phys;
    ls >> tag >> e.type >> e.dim >> e.entity >> phys;
    if (phys != "-") {
      std::istringstream ps(phys);
      std::string p;
      while (std::getline(ps, p, ',')) e.physicals.push_back(std::stoi(p));
    }
    i64 node;
    while (ls >> node) e.nodes.push_back(node);
    v.elements[tag] = e;
  }
  in >> word >> n;
  REQUIRE(word == "groups");
  for (std::size_t i = 0; i < n; ++i) {
    int dim, tag;
    in >> dim >> tag;
    std::getline(in, line);
    v.groups.insert({dim, tag, line.substr(1)});
  }
  in >> word >> n;
  REQUIRE(word == "data");
  for (std::size_t i = 0; i < n; ++i) {
    i64 tag;
    std::string val;
    in >> tag >> val;
    v.coarse[tag] = parse_double(val);
  }
  return v;
}

GmshView gmsh_view(const fs::path& file) { return parse_gmsh_dump(python("gmsh_dump.py", quoted(file))); }

// Our mesh against what Gmsh's API read from the same file. `v22` relaxes the physical tag
// check where Gmsh cannot say which copy of a multi-group element has which group.
void check_same_as_gmsh(const Mesh& m, const GmshView& g, bool v22) {
  REQUIRE(m.node_count() == g.nodes.size());
  for (std::size_t i = 0; i < m.node_count(); ++i) {
    const auto it = g.nodes.find(m.node_tag(i));
    REQUIRE(it != g.nodes.end());
    INFO("node " << m.node_tag(i));
    REQUIRE(it->second == m.nodes[i]);
  }
  REQUIRE(m.cell_count() == g.elements.size());
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const auto it = g.elements.find(m.cell_tag(c));
    INFO("element " << m.cell_tag(c));
    REQUIRE(it != g.elements.end());
    const GmshElement& e = it->second;
    REQUIRE(e.type == gmsh_type(m.cell_types[c]));
    REQUIRE(e.entity == m.cell_entity[c]);
    REQUIRE(e.nodes.size() == std::size_t(m.cell_size(c)));
    for (int v = 0; v < m.cell_size(c); ++v) REQUIRE(e.nodes[v] == m.node_tag(std::size_t(m.cell(c)[v])));
    if (e.physicals.empty()) REQUIRE(m.cell_physical[c] == 0);
    else if (!v22 || e.physicals.size() == 1) REQUIRE(m.cell_physical[c] == e.physicals.front());
    else REQUIRE(std::count(e.physicals.begin(), e.physicals.end(), m.cell_physical[c]) == 1);
  }
  std::set<std::tuple<int, int, std::string>> ours;
  for (const PhysicalGroup& p : m.physical_groups) ours.insert({p.dim, p.tag, p.name});
  REQUIRE(ours == g.groups);
  if (m.cell_coarse_id.empty()) {
    REQUIRE(g.coarse.empty());
  } else {
    REQUIRE(g.coarse.size() == m.cell_count());
    for (std::size_t c = 0; c < m.cell_count(); ++c) REQUIRE(g.coarse.at(m.cell_tag(c)) == double(m.cell_coarse_id[c]));
  }
}

struct MeshioView {
  std::vector<Point3> points;
  struct Cell {
    int type;
    std::string physical, entity;
    std::vector<i64> nodes;
  };
  std::vector<Cell> cells;
  std::set<std::tuple<int, int, std::string>> groups;
  std::vector<double> coarse;
};

MeshioView meshio_view(const fs::path& file) {
  std::istringstream in(python("meshio_dump.py", quoted(file)));
  MeshioView v;
  std::string word, line;
  std::size_t n = 0;
  in >> word >> n;
  REQUIRE(word == "points");
  for (std::size_t i = 0; i < n; ++i) {
    std::string x, y, z;
    in >> x >> y >> z;
    v.points.push_back({parse_double(x), parse_double(y), parse_double(z)});
  }
  in >> word >> n;
  REQUIRE(word == "cells");
  std::getline(in, line);
  for (std::size_t i = 0; i < n; ++i) {
    std::getline(in, line);
    std::istringstream ls(line);
    MeshioView::Cell c;
    ls >> c.type >> c.physical >> c.entity;
    i64 k;
    while (ls >> k) c.nodes.push_back(k);
    v.cells.push_back(c);
  }
  in >> word >> n;
  REQUIRE(word == "groups");
  for (std::size_t i = 0; i < n; ++i) {
    int dim, tag;
    in >> dim >> tag;
    std::getline(in, line);
    v.groups.insert({dim, tag, line.substr(1)});
  }
  in >> word >> n;
  REQUIRE(word == "data");
  for (std::size_t i = 0; i < n; ++i) {
    std::string val;
    in >> val;
    v.coarse.push_back(parse_double(val));
  }
  return v;
}

// Our mesh against meshio's reading of the same file: order, coordinates, connectivity,
// tags, names, coarse ids (meshio keeps no node or element tags).
void check_same_as_meshio(const Mesh& m, const MeshioView& v) {
  REQUIRE(v.points.size() == m.node_count());
  for (std::size_t i = 0; i < m.node_count(); ++i) {
    INFO("node index " << i);
    REQUIRE(v.points[i] == m.nodes[i]);
  }
  REQUIRE(v.cells.size() == m.cell_count());
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    INFO("cell index " << c);
    const MeshioView::Cell& k = v.cells[c];
    REQUIRE(k.type == gmsh_type(m.cell_types[c]));
    REQUIRE(k.physical == std::to_string(m.cell_physical[c]));
    REQUIRE(k.entity == std::to_string(m.cell_entity[c]));
    REQUIRE(k.nodes == std::vector<i64>(m.cell(c), m.cell(c) + m.cell_size(c)));
  }
  std::set<std::tuple<int, int, std::string>> ours;
  for (const PhysicalGroup& p : m.physical_groups) ours.insert({p.dim, p.tag, p.name});
  REQUIRE(ours == v.groups);
  REQUIRE(v.coarse.size() == m.cell_coarse_id.size());
  for (std::size_t c = 0; c < v.coarse.size(); ++c) REQUIRE(v.coarse[c] == double(m.cell_coarse_id[c]));
}

// ----------------------------------------------------------------------------------------
// Meshes.

struct Flavour {
  MshVersion version;
  bool binary;
  const char* name;
};
const Flavour kFlavours[4] = {{MshVersion::V22, false, "2.2 ASCII"},
                              {MshVersion::V22, true, "2.2 binary"},
                              {MshVersion::V41, false, "4.1 ASCII"},
                              {MshVersion::V41, true, "4.1 binary"}};

MshWriteOptions options(const Flavour& f) {
  MshWriteOptions o;
  o.version = f.version;
  o.binary = f.binary;
  return o;
}

// Tags 1..N in order are stored as "no tags" (mesh.h); readers return that form.
void canonicalize(Mesh& m) {
  auto identity = [](const std::vector<i64>& t) {
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] != i64(i) + 1) return false;
    return true;
  };
  if (identity(m.node_tags)) m.node_tags.clear();
  if (identity(m.cell_tags)) m.cell_tags.clear();
}

// One cell of every type, non-contiguous node and element tags, entities and physical groups
// in every dimension, coarse ids. Every cell has a physical tag (meshio needs that in 4.1).
Mesh sample_mesh() {
  Mesh m;
  // A 3 x 2 x 2 grid of nodes, plus an apex for the pyramid.
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) m.nodes.push_back({0.1 * i, 1.0 / 3 * j, -2.5e-7 * k + k});
  m.nodes.push_back({0.5, 0.5, 1.75});  // 12
  for (std::size_t i = 0; i < m.nodes.size(); ++i) m.node_tags.push_back(1000 - 7 * i64(i) + (i % 2) * 100000);
  auto id = [](int i, int j, int k) { return i64(i + 3 * (j + 2 * k)); };
  const i64 hex[8] = {id(0, 0, 0), id(1, 0, 0), id(1, 1, 0), id(0, 1, 0), id(0, 0, 1), id(1, 0, 1), id(1, 1, 1), id(0, 1, 1)};
  const i64 prism[6] = {id(1, 0, 0), id(2, 0, 0), id(1, 1, 0), id(1, 0, 1), id(2, 0, 1), id(1, 1, 1)};
  const i64 tet[4] = {id(2, 0, 0), id(2, 1, 0), id(1, 1, 0), id(2, 0, 1)};
  const i64 pyr[5] = {id(0, 0, 1), id(1, 0, 1), id(1, 1, 1), id(0, 1, 1), 12};
  const i64 quad[4] = {id(0, 0, 0), id(1, 0, 0), id(1, 1, 0), id(0, 1, 0)};
  const i64 tri[3] = {id(1, 0, 0), id(2, 0, 0), id(1, 1, 0)};
  const i64 line[2] = {id(0, 0, 0), id(1, 0, 0)};
  const i64 point[1] = {id(0, 0, 0)};
  m.add_cell(CellType::Hexahedron, hex, 1, 1, 50, 0);
  m.add_cell(CellType::Prism, prism, 1, 2, 7, 1);
  m.add_cell(CellType::Tetrahedron, tet, 2, 3, 8, 2);
  m.add_cell(CellType::Pyramid, pyr, 2, 4, 9000, 3);
  m.add_cell(CellType::Quadrangle, quad, 10, 1, 3, -1);
  m.add_cell(CellType::Triangle, tri, 10, 1, 4, -1);
  m.add_cell(CellType::Line, line, 20, 5, 100, -1);
  m.add_cell(CellType::Point, point, 30, 6, 101, -1);
  const i64 tet2[4] = {id(2, 0, 1), id(2, 1, 0), id(1, 1, 1), id(2, 1, 1)};  // every node is used
  m.add_cell(CellType::Tetrahedron, tet2, 2, 3, 12, 2);
  m.physical_groups = {{3, 1, "matrix"}, {3, 2, "rock 2"}, {2, 10, "bottom"}, {1, 20, "edge"}, {0, 30, "corner"}};
  REQUIRE(m.is_valid());
  return m;
}

// A structured hexahedral box of nx*ny*nz cells (node and cell tags implicit).
Mesh hex_box(int nx, int ny, int nz) {
  Mesh m;
  m.nodes.reserve(std::size_t(nx + 1) * (ny + 1) * (nz + 1));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.nodes.push_back({double(i) / nx, double(j) / ny, double(k) / nz * 0.7});
  auto id = [&](int i, int j, int k) { return i64(i + (nx + 1) * (j + i64(ny + 1) * k)); };
  const std::size_t cells = std::size_t(nx) * ny * nz;
  m.cell_types.reserve(cells);
  m.cell_nodes.reserve(cells * 8);
  m.cell_offsets.reserve(cells + 1);
  m.cell_physical.reserve(cells);
  m.cell_entity.reserve(cells);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const i64 h[8] = {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        m.add_cell(CellType::Hexahedron, h, 1, 1);
      }
  m.physical_groups.push_back({3, 1, "matrix"});
  return m;
}

// ----------------------------------------------------------------------------------------
// RapidCheck generators.

// Doubles of every kind that a file must carry exactly: any finite bit pattern
// (subnormals, huge, negative zero), small integers, and short decimals.
rc::Gen<double> any_coordinate() {
  return rc::gen::oneOf(
      rc::gen::suchThat(rc::gen::map(rc::gen::arbitrary<std::uint64_t>(), [](std::uint64_t b) { return std::bit_cast<double>(b); }),
                        [](double v) { return std::isfinite(v); }),
      rc::gen::map(rc::gen::inRange(-20, 21), [](int k) { return double(k); }),
      rc::gen::map(rc::gen::inRange(-100000, 100001), [](int k) { return k / 1000.0; }),
      rc::gen::element(0.0, -0.0, 1e-310, 1.7976931348623157e308, 0.1, 1.0 / 3));
}

// n distinct positive tags (or implicit ones), up to `max_tag`.
std::vector<i64> any_tags(std::size_t n, i64 max_tag) {
  if (n == 0 || *rc::gen::inRange(0, 3) == 0) return {};
  std::set<i64> used;
  std::vector<i64> tags;
  const bool huge = *rc::gen::inRange(0, 4) == 0;
  while (tags.size() < n) {
    i64 t = huge ? *rc::gen::inRange<i64>(1, max_tag) : *rc::gen::inRange<i64>(1, i64(3 * n + 5));
    if (used.insert(t).second) tags.push_back(t);
  }
  return tags;
}

// A random valid mesh in canonical form. consistent: each (dimension, entity) has one
// physical tag, as .msh 4.1 needs; max_tag bounds node and element tags.
Mesh any_mesh(bool consistent, i64 max_tag) {
  Mesh m;
  const std::size_t n = *rc::gen::inRange<std::size_t>(0, 25);
  for (std::size_t i = 0; i < n; ++i) m.nodes.push_back({*any_coordinate(), *any_coordinate(), *any_coordinate()});
  m.node_tags = any_tags(n, max_tag);
  const std::size_t cells = n == 0 ? 0 : *rc::gen::inRange<std::size_t>(0, 25);
  std::map<std::pair<int, int>, int> physical_of;
  for (std::size_t c = 0; c < cells; ++c) {
    const CellType t = CellType(*rc::gen::inRange(0, kCellTypeCount));
    i64 nodes[8];
    for (int v = 0; v < cell_node_count(t); ++v) nodes[v] = *rc::gen::inRange<i64>(0, i64(n));
    const int entity = *rc::gen::element(0, 1, 2, 3, -4, 77, 2147483647);
    int physical = *rc::gen::element(0, 1, 2, -3, 100, -2147483647 - 1);
    if (consistent) physical = physical_of.try_emplace({cell_dimension(t), entity}, physical).first->second;
    m.add_cell(t, nodes, physical, entity);
  }
  m.cell_tags = any_tags(cells, max_tag);
  if (cells > 0 && *rc::gen::arbitrary<bool>())
    for (std::size_t c = 0; c < cells; ++c)
      m.cell_coarse_id.push_back(*rc::gen::oneOf(rc::gen::inRange<i64>(-1, 50), rc::gen::element<i64>(-1, i64(1) << 53)));
  const int ngroups = *rc::gen::inRange(0, 5);
  std::set<std::pair<int, int>> seen;
  for (int g = 0; g < ngroups; ++g) {
    const int dim = *rc::gen::inRange(0, 4), tag = *rc::gen::inRange(-3, 200);
    if (!seen.insert({dim, tag}).second) continue;
    std::string name = *rc::gen::container<std::string>(rc::gen::oneOf(
        rc::gen::inRange<char>(' ', '~' + 1), rc::gen::element<char>('\t', '$', char(0xC3), char(0xA9))));
    std::replace(name.begin(), name.end(), '"', '\'');
    m.physical_groups.push_back({dim, tag, name});
  }
  canonicalize(m);
  RC_ASSERT(m.is_valid());
  return m;
}

// Catches a ParseError from reading `text` and returns it.
ParseError parse_error(const std::string& text, const std::string& name = "bad.msh") {
  try {
    read_msh_buffer(text, name);
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("no ParseError for:\n" << text.substr(0, 400));
  throw;  // unreachable
}

// A small valid 4.1 ASCII file, one section per line group, to break in tests.
const char* const kGood41 =
    "$MeshFormat\n"             // 1
    "4.1 0 8\n"                 // 2
    "$EndMeshFormat\n"          // 3
    "$PhysicalNames\n"          // 4
    "1\n"                       // 5
    "3 5 \"rock\"\n"            // 6
    "$EndPhysicalNames\n"       // 7
    "$Entities\n"               // 8
    "0 0 0 1\n"                 // 9
    "2 0 0 0 1 1 1 1 5 0\n"     // 10
    "$EndEntities\n"            // 11
    "$Nodes\n"                  // 12
    "1 5 10 50\n"               // 13
    "3 2 0 5\n"                 // 14
    "10\n20\n30\n40\n50\n"      // 15-19
    "0 0 0\n"                   // 20
    "1 0 0\n"                   // 21
    "0 1 0\n"                   // 22
    "0 0 1\n"                   // 23
    "1 1 1\n"                   // 24
    "$EndNodes\n"               // 25
    "$Elements\n"               // 26
    "1 2 7 8\n"                 // 27
    "3 2 4 2\n"                 // 28
    "7 10 20 30 40\n"           // 29
    "8 20 30 40 50\n"           // 30
    "$EndElements\n"            // 31
    "$ElementData\n"            // 32
    "1\n\"coarse_id\"\n1\n0.0\n3\n0\n1\n2\n"  // 33-40
    "7 0\n"                     // 41
    "8 3\n"                     // 42
    "$EndElementData\n";        // 43

// The same mesh as .msh 2.2 ASCII.
const char* const kGood22 =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"  // 1-3
    "$Nodes\n"                                // 4
    "3\n"                                     // 5
    "1 0 0 0\n"                               // 6
    "2 1 0 0\n"                               // 7
    "5 0 1 0\n"                               // 8
    "$EndNodes\n"                             // 9
    "$Elements\n"                             // 10
    "2\n"                                     // 11
    "1 2 2 4 1 1 2 5\n"                       // 12
    "2 1 2 0 3 1 5\n"                         // 13
    "$EndElements\n";                         // 14

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const std::size_t k = s.find(from);
  REQUIRE(k != std::string::npos);
  return s.replace(k, from.size(), to);
}

// Writes values big-endian: for hand-made byte-swapped binary files.
struct BigEndian {
  std::string bytes;
  BigEndian& text(const std::string& s) { return bytes += s, *this; }
  template <class T>
  BigEndian& put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    std::reverse(b, b + sizeof v);
    bytes.append(reinterpret_cast<const char*>(b), sizeof v);
    return *this;
  }
};

}  // namespace

// ========================================================================================
// Round trips.

TEST_CASE("the sample mesh round-trips exactly in all four flavours, also through files") {
  const Mesh m = sample_mesh();
  for (const Flavour& f : kFlavours) {
    INFO(f.name);
    const std::string bytes = write_msh_buffer(m, options(f));
    CHECK(read_msh_buffer(bytes, "sample.msh") == m);
    const fs::path p = scratch(std::string("roundtrip_") + (f.version == MshVersion::V22 ? "22" : "41") +
                               (f.binary ? "b" : "a") + ".msh");
    write_msh(m, p.string(), options(f));
    CHECK(slurp(p) == bytes);
    CHECK(read_msh(p.string()) == m);
  }
}

TEST_CASE("random meshes round-trip exactly in all four flavours") {
  rc::prop("write then read gives an equal Mesh", [] {
    const Mesh m = any_mesh(true, 2147483647);
    RC_CLASSIFY(m.cell_count() >= 10, "10+ cells");
    RC_CLASSIFY(!m.node_tags.empty(), "explicit node tags");
    RC_CLASSIFY(!m.cell_coarse_id.empty(), "coarse ids");
    for (const Flavour& f : kFlavours) {
      const Mesh back = read_msh_buffer(write_msh_buffer(m, options(f)), "random.msh");
      RC_ASSERT(back.is_valid());
      if (!(back == m)) RC_FAIL(std::string(f.name) + " differs");
    }
  });
}

TEST_CASE("4.1 keeps 64-bit tags exactly") {
  rc::prop("tags up to 2^62 survive 4.1 ASCII and binary", [] {
    Mesh m = any_mesh(true, i64(1) << 62);
    // Element data tags are ints in .msh: only small element tags may carry coarse ids.
    if (!m.cell_tags.empty() && *std::max_element(m.cell_tags.begin(), m.cell_tags.end()) > 2147483647)
      m.cell_coarse_id.clear();
    for (bool binary : {false, true}) {
      MshWriteOptions o;
      o.binary = binary;
      RC_ASSERT(read_msh_buffer(write_msh_buffer(m, o), "big.msh") == m);
    }
  });
}

TEST_CASE("an entity tag with several physical tags is split in 4.1, physical tags kept") {
  rc::prop("4.1 keeps everything but the entity tags of split cells", [] {
    const Mesh m = any_mesh(false, 2147483647);
    for (bool binary : {false, true}) {
      MshWriteOptions o;
      o.binary = binary;
      Mesh back = read_msh_buffer(write_msh_buffer(m, o), "split.msh");
      // Cells whose (dim, entity) kept its first physical tag keep the entity tag.
      std::map<std::pair<int, int>, int> first;
      for (std::size_t c = 0; c < m.cell_count(); ++c) {
        const auto key = std::make_pair(cell_dimension(m.cell_types[c]), m.cell_entity[c]);
        const int p = first.try_emplace(key, m.cell_physical[c]).first->second;
        if (p == m.cell_physical[c]) RC_ASSERT(back.cell_entity[c] == m.cell_entity[c]);
      }
      // Within a dimension, the written entity tags separate exactly the (entity, physical) pairs.
      std::map<std::tuple<int, int, int>, int> to_new;
      std::map<std::pair<int, int>, std::tuple<int, int, int>> from_new;
      for (std::size_t c = 0; c < m.cell_count(); ++c) {
        const int d = cell_dimension(m.cell_types[c]);
        const auto key = std::make_tuple(d, m.cell_entity[c], m.cell_physical[c]);
        RC_ASSERT(to_new.try_emplace(key, back.cell_entity[c]).first->second == back.cell_entity[c]);
        RC_ASSERT(from_new.try_emplace({d, back.cell_entity[c]}, key).first->second == key);
      }
      back.cell_entity = m.cell_entity;
      RC_ASSERT(back == m);
    }
    // 2.2 stores both tags per element: nothing changes.
    for (bool binary : {false, true}) {
      MshWriteOptions o;
      o.version = MshVersion::V22;
      o.binary = binary;
      RC_ASSERT(read_msh_buffer(write_msh_buffer(m, o), "split22.msh") == m);
    }
  });
}

TEST_CASE("the empty mesh and a mesh without cells round-trip") {
  Mesh empty;
  Mesh cloud;
  cloud.nodes = {{1, 2, 3}, {4, 5, 6}};
  cloud.node_tags = {9, 4};
  for (const Flavour& f : kFlavours) {
    INFO(f.name);
    CHECK(read_msh_buffer(write_msh_buffer(empty, options(f)), "e.msh") == empty);
    CHECK(read_msh_buffer(write_msh_buffer(cloud, options(f)), "c.msh") == cloud);
  }
}

TEST_CASE("ASCII output is shortest round-trip decimal, binary is native doubles") {
  Mesh m;
  m.nodes = {{0.1, -0.0, 1e-310}, {1.0 / 3, 123456789.0, -1.7976931348623157e308}};
  const i64 line[2] = {0, 1};
  m.add_cell(CellType::Line, line, 1, 1);
  MshWriteOptions o;
  const std::string text = write_msh_buffer(m, o);
  CHECK(text.find("\n0.1 -0 1e-310\n") != std::string::npos);
  CHECK(text.find("\n0.3333333333333333 123456789 -1.7976931348623157e+308\n") != std::string::npos);
  const Mesh back = read_msh_buffer(text, "x.msh");
  CHECK(back == m);
  CHECK(std::signbit(back.nodes[0].y));  // -0 survives (== would not see it)
  o.binary = true;
  CHECK(std::signbit(read_msh_buffer(write_msh_buffer(m, o), "x.msh").nodes[0].y));
}

TEST_CASE("writer output has Gmsh's layout") {
  const Mesh m = sample_mesh();
  const std::string v41 = write_msh_buffer(m, {});
  CHECK(v41.rfind("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n5\n3 1 \"matrix\"\n", 0) == 0);
  // entities: 1 point, 1 curve, 1 surface, 4 volumes; the point has its coordinates.
  CHECK(v41.find("$Entities\n1 1 1 4\n6 0 0 0 1 30\n") != std::string::npos);
  // one node block on the first volume entity; element blocks follow cell order.
  CHECK(v41.find("$Nodes\n1 13 ") != std::string::npos);
  CHECK(v41.find("\n3 1 0 13\n") != std::string::npos);
  CHECK(v41.find("$Elements\n9 9 3 9000\n3 1 5 1\n50 ") != std::string::npos);
  CHECK(v41.find("$ElementData\n1\n\"coarse_id\"\n1\n0\n3\n0\n1\n9\n50 0\n7 1\n") != std::string::npos);
  MshWriteOptions o;
  o.version = MshVersion::V22;
  const std::string v22 = write_msh_buffer(m, o);
  CHECK(v22.find("$Elements\n9\n50 5 2 1 1 ") != std::string::npos);
  CHECK(v22.find("\n101 15 2 30 6 1000\n") != std::string::npos);
  o.binary = true;
  const std::string b22 = write_msh_buffer(m, o);
  CHECK(b22.rfind("$MeshFormat\n2.2 1 8\n" + std::string("\x01\0\0\0", 4) + "\n$EndMeshFormat\n", 0) == 0);
}

// ========================================================================================
// Files Gmsh writes, checked against Gmsh's own reader.

TEST_CASE("meshes Gmsh writes (2.2/4.1, ASCII/binary) read as Gmsh's API reads them") {
  for (const char* geo : {"box.geo", "box_physical.geo", "hybrid.geo"})
    for (const char* format : {"msh2", "msh41"})
      for (bool binary : {false, true}) {
        INFO(geo << " " << format << (binary ? " binary" : " ASCII"));
        const fs::path file = gmsh_mesh("read", geo, format, binary);
        const Mesh m = read_msh(file.string());
        CHECK(m.is_valid());
        check_same_as_gmsh(m, gmsh_view(file), std::string(format) == "msh2");
      }
}

TEST_CASE("Gmsh's hybrid mesh has every 3D type, and one physical group wins in 4.1") {
  const Mesh m = read_msh(gmsh_mesh("types", "hybrid.geo", "msh41", true).string());
  std::map<CellType, int> count;
  for (CellType t : m.cell_types) ++count[t];
  for (CellType t : {CellType::Point, CellType::Line, CellType::Triangle, CellType::Quadrangle,
                     CellType::Tetrahedron, CellType::Hexahedron, CellType::Prism, CellType::Pyramid})
    CHECK(count[t] > 0);
  CHECK(count[CellType::Hexahedron] == 8);
  CHECK(count[CellType::Prism] == 12);
  const Mesh b = read_msh(gmsh_mesh("types", "box_physical.geo", "msh41", false).string());
  // Surface 1 is in "sides" (4) and "both" (9): its triangles keep 4, the first listed.
  std::set<int> surface1;
  for (std::size_t c = 0; c < b.cell_count(); ++c)
    if (cell_dimension(b.cell_types[c]) == 2 && b.cell_entity[c] == 1) surface1.insert(b.cell_physical[c]);
  CHECK(surface1 == std::set<int>{4});
  // In 2.2 Gmsh writes those triangles twice, once per group.
  const Mesh b2 = read_msh(gmsh_mesh("types", "box_physical.geo", "msh2", false).string());
  std::map<int, int> per_group;
  for (std::size_t c = 0; c < b2.cell_count(); ++c)
    if (cell_dimension(b2.cell_types[c]) == 2 && b2.cell_entity[c] == 1) ++per_group[b2.cell_physical[c]];
  REQUIRE(per_group.size() == 2);
  CHECK(per_group[4] == per_group[9]);
}

TEST_CASE("the flemisch benchmark's coarse meshes read as Gmsh reads them") {
  const fs::path dir = fs::path(DFNKIT_TEST_DATA) / "dfnmesh" / "examples" / "flemisch_benchmark";
  int files = 0;
  for (const char* name : {"fl_case1.msh", "fl_case2.msh", "fl_case3.msh", "fl_case4_coarse.msh"}) {
    INFO(name);
    const fs::path file = dir / name;
    REQUIRE(fs::exists(file));
    const Mesh m = read_msh(file.string());
    CHECK(m.is_valid());
    CHECK(m.cell_count() > 0);
    check_same_as_gmsh(m, gmsh_view(file), false);
    // and they round-trip through our writer
    for (const Flavour& f : kFlavours) CHECK(read_msh_buffer(write_msh_buffer(m, options(f)), name) == m);
    ++files;
  }
  CHECK(files == 4);
}

TEST_CASE("fl_case4's coarse mesh keeps its negative physical tags and names") {
  const Mesh m = read_msh(std::string(DFNKIT_TEST_DATA) +
                          "/dfnmesh/examples/flemisch_benchmark/fl_case4_coarse.msh");
  CHECK(m.node_count() == 55);
  CHECK(m.cell_count() == 224);
  const std::vector<PhysicalGroup> groups = {{2, -3, "outlet"}, {2, -2, "inlet"}, {2, -1, "NoFlux"}, {3, 4, "rock"}};
  CHECK(m.physical_groups == groups);
  std::set<int> physicals(m.cell_physical.begin(), m.cell_physical.end());
  CHECK(physicals == std::set<int>{-3, -2, -1, 4});
}

// ========================================================================================
// Files we write, checked with Gmsh's reader and meshio's.

TEST_CASE("files we write read the same in Gmsh's API and in meshio") {
  const Mesh m = sample_mesh();
  for (const Flavour& f : kFlavours) {
    INFO(f.name);
    const fs::path file = scratch(std::string("ours_") + (f.version == MshVersion::V22 ? "22" : "41") + (f.binary ? "b" : "a") + ".msh");
    write_msh(m, file.string(), options(f));
    check_same_as_gmsh(m, gmsh_view(file), f.version == MshVersion::V22);
    // meshio insists on element tags 1..N with binary element data, and on node tags 1..N
    // in binary 2.2.
    Mesh contiguous = m;
    contiguous.cell_tags.clear();
    if (f.binary && f.version == MshVersion::V22) contiguous.node_tags.clear();
    write_msh(contiguous, file.string(), options(f));
    check_same_as_meshio(contiguous, meshio_view(file));
    check_same_as_gmsh(contiguous, gmsh_view(file), f.version == MshVersion::V22);
  }
}

TEST_CASE("gmsh -0 converts our files and we read back the same mesh") {
  const Mesh m = sample_mesh();
  for (const Flavour& f : kFlavours) {
    INFO(f.name);
    const fs::path in = scratch(std::string("convert_in_") + (f.version == MshVersion::V22 ? "22" : "41") + (f.binary ? "b" : "a") + ".msh");
    const fs::path out = scratch(std::string("convert_out_") + (f.version == MshVersion::V22 ? "22" : "41") + (f.binary ? "b" : "a") + ".msh");
    write_msh(m, in.string(), options(f));
    run("gmsh -0 -v 1 " + quoted(in) + " -format msh41 -bin -o " + quoted(out));
    Mesh back = read_msh(out.string());
    // Gmsh re-sorts nodes and elements by entity and drops our element data on -0: compare
    // by tag.
    REQUIRE(back.node_count() == m.node_count());
    REQUIRE(back.cell_count() == m.cell_count());
    std::map<i64, Point3> nodes;
    for (std::size_t i = 0; i < back.node_count(); ++i) nodes[back.node_tag(i)] = back.nodes[i];
    for (std::size_t i = 0; i < m.node_count(); ++i) CHECK(nodes.at(m.node_tag(i)) == m.nodes[i]);
    std::map<i64, std::size_t> cells;
    for (std::size_t c = 0; c < back.cell_count(); ++c) cells[back.cell_tag(c)] = c;
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      const std::size_t k = cells.at(m.cell_tag(c));
      CHECK(back.cell_types[k] == m.cell_types[c]);
      CHECK(back.cell_physical[k] == m.cell_physical[c]);
      CHECK(back.cell_entity[k] == m.cell_entity[c]);
      for (int v = 0; v < m.cell_size(c); ++v)
        CHECK(back.node_tag(std::size_t(back.cell(k)[v])) == m.node_tag(std::size_t(m.cell(c)[v])));
    }
  }
}

// ========================================================================================
// Files meshio writes.

TEST_CASE("files meshio writes (2.2/4.1, ASCII/binary) read as meshio reads them") {
  const fs::path source = gmsh_mesh("meshio", "box_physical.geo", "msh41", false);
  for (const char* format : {"gmsh22", "gmsh"})
    for (const char* mode : {"ascii", "binary"}) {
      INFO(format << " " << mode);
      const fs::path file = scratch(std::string("meshio_") + format + "_" + mode + ".msh");
      python("meshio_write.py", quoted(source) + " " + quoted(file) + " " + format + " " + mode);
      const Mesh m = read_msh(file.string());
      CHECK(m.is_valid());
      REQUIRE(m.cell_coarse_id.size() == m.cell_count());
      check_same_as_meshio(m, meshio_view(file));
    }
}

// ========================================================================================
// Byte order and formats.

namespace {
// The same mesh (two nodes, one line element with physical 3 and entity 4) as byte-swapped
// binary .msh 2.2 and 4.1.
std::string big_endian_22() {
  BigEndian b;
  b.text("$MeshFormat\n2.2 1 8\n").put<std::int32_t>(1).text("\n$EndMeshFormat\n$Nodes\n2\n");
  b.put<std::int32_t>(5).put(1.5).put(-2.0).put(0.25);
  b.put<std::int32_t>(9).put(3.0).put(4.0).put(1e-300);
  b.text("\n$EndNodes\n$Elements\n1\n");
  b.put<std::int32_t>(1).put<std::int32_t>(1).put<std::int32_t>(2);
  b.put<std::int32_t>(11).put<std::int32_t>(3).put<std::int32_t>(4).put<std::int32_t>(9).put<std::int32_t>(5);
  b.text("\n$EndElements\n");
  return b.bytes;
}

std::string big_endian_41() {
  BigEndian b;
  b.text("$MeshFormat\n4.1 1 8\n").put<std::int32_t>(1).text("\n$EndMeshFormat\n$Entities\n");
  b.put<std::uint64_t>(0).put<std::uint64_t>(1).put<std::uint64_t>(0).put<std::uint64_t>(0);
  b.put<std::int32_t>(4);
  for (int k = 0; k < 6; ++k) b.put(0.0);
  b.put<std::uint64_t>(1).put<std::int32_t>(3).put<std::uint64_t>(0);
  b.text("\n$EndEntities\n$Nodes\n");
  b.put<std::uint64_t>(1).put<std::uint64_t>(2).put<std::uint64_t>(5).put<std::uint64_t>(9);
  b.put<std::int32_t>(1).put<std::int32_t>(4).put<std::int32_t>(0).put<std::uint64_t>(2);
  b.put<std::uint64_t>(5).put<std::uint64_t>(9);
  b.put(1.5).put(-2.0).put(0.25).put(3.0).put(4.0).put(1e-300);
  b.text("\n$EndNodes\n$Elements\n");
  b.put<std::uint64_t>(1).put<std::uint64_t>(1).put<std::uint64_t>(11).put<std::uint64_t>(11);
  b.put<std::int32_t>(1).put<std::int32_t>(4).put<std::int32_t>(1).put<std::uint64_t>(1);
  b.put<std::uint64_t>(11).put<std::uint64_t>(9).put<std::uint64_t>(5);
  b.text("\n$EndElements\n");
  return b.bytes;
}
}  // namespace

TEST_CASE("byte-swapped (big-endian) binary files are read") {
  Mesh want;
  want.nodes = {{1.5, -2.0, 0.25}, {3.0, 4.0, 1e-300}};
  want.node_tags = {5, 9};
  const i64 line[2] = {1, 0};
  want.add_cell(CellType::Line, line, 3, 4, 11);
  CHECK(read_msh_buffer(big_endian_22(), "be22.msh") == want);
  CHECK(read_msh_buffer(big_endian_41(), "be41.msh") == want);
}

TEST_CASE("CRLF line ends, a byte order mark, comments, unknown sections and blank lines are accepted") {
  std::string text = kGood41;
  text = replace(text, "$Nodes\n", "$Comments\nanything $Nodes 1 2 3\n$EndComments\n\n$NodeData\n1\n\"t\"\n1\n0\n3\n0\n1\n0\n$EndNodeData\n$Nodes\n");
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const Mesh a = read_msh_buffer(kGood41, "a.msh");
  CHECK(read_msh_buffer(text, "b.msh") == a);
  CHECK(read_msh_buffer(crlf, "c.msh") == a);
  CHECK(read_msh_buffer("\xEF\xBB\xBF" + crlf, "bom.msh") == a);
  CHECK(a.node_tags == std::vector<i64>{10, 20, 30, 40, 50});
  CHECK(a.cell_tags == std::vector<i64>{7, 8});
  CHECK(a.cell_physical == std::vector<int>{5, 5});
  CHECK(a.cell_entity == std::vector<int>{2, 2});
  CHECK(a.cell_coarse_id == std::vector<i64>{0, 3});
  CHECK(a.physical_groups == std::vector<PhysicalGroup>{{3, 5, "rock"}});
  const Mesh b = read_msh_buffer(kGood22, "g.msh");
  CHECK(b.node_tags == std::vector<i64>{1, 2, 5});
  CHECK(b.cell_tags.empty());
  CHECK(b.cell_physical == std::vector<int>{4, 0});
  CHECK(b.cell_entity == std::vector<int>{1, 3});
}

TEST_CASE("4.1 element data before $Elements, parametric nodes and entity-less files") {
  // Parametric node block (curve: one extra value per node), no $Entities (meshio writes
  // such files), element data before the elements it refers to.
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Nodes\n1 2 1 2\n1 0 1 2\n1\n2\n0 0 0 0.0\n1 0 0 1.0\n$EndNodes\n"
      "$ElementData\n1\n\"coarse_id\"\n1\n0\n3\n0\n1\n1\n4 6\n$EndElementData\n"
      "$Elements\n1 1 4 4\n1 0 1 1\n4 1 2\n$EndElements\n";
  const Mesh m = read_msh_buffer(text, "p.msh");
  CHECK(m.node_count() == 2);
  CHECK(m.nodes[1] == Point3{1, 0, 0});
  CHECK(m.cell_tags == std::vector<i64>{4});
  CHECK(m.cell_physical == std::vector<int>{0});
  CHECK(m.cell_coarse_id == std::vector<i64>{6});
}

// ========================================================================================
// Bad input: each message names the file, the line (or byte) and the offending value.

TEST_CASE("unsupported versions and non-.msh files are named") {
  auto e = parse_error("$MeshFormat\n4 0 8\n$EndMeshFormat\n");
  CHECK(std::string(e.what()) == "bad.msh:2: MSH version 4 is not supported: dfnkit reads versions 2.2 and 4.1 "
                                 "(convert with: gmsh -0 FILE -format msh41 -o OUT.msh)");
  CHECK(std::string(parse_error("$MeshFormat\n3.0 0 8\n$EndMeshFormat\n").what()).find("MSH version 3.0 is not supported") != std::string::npos);
  CHECK(std::string(parse_error("$MeshFormat\n4.0 0 8\n").what()).find("bad.msh:2: MSH version 4.0") == 0);
  CHECK(std::string(parse_error("$NOD\n1\n1 0 0 0\n$ENDNOD\n").what()).find("bad.msh:1: MSH version 1 ($NOD)") == 0);
  CHECK(std::string(parse_error("solid x\nfacet\n").what()) == "bad.msh:1: not a Gmsh .msh file: expected $MeshFormat, found 'solid'");
  CHECK(std::string(parse_error("").what()) == "bad.msh:1: the file is empty: not a Gmsh .msh file");
  CHECK(std::string(parse_error("$MeshFormat\n4.1 2 8\n$EndMeshFormat\n").what()).find("bad.msh:2: file type 2") == 0);
  CHECK(std::string(parse_error("$MeshFormat\n4.1 1 4\n").what()).find("bad.msh:2: data size 4") == 0);
  const std::string word = std::string("$MeshFormat\n4.1 1 8\n") + std::string("\x07\0\0\0", 4) + "\n$EndMeshFormat\n";
  const ParseError w = parse_error(word);
  CHECK(w.byte_offset() == 20);
  CHECK(std::string(w.what()) == "bad.msh: byte 20: the binary endianness word in $MeshFormat is 7, not 1");
}

TEST_CASE("a file cut anywhere is either a valid prefix or a ParseError with a location") {
  for (const char* good : {kGood41, kGood22}) {
    const std::string text = good;
    for (std::size_t cut = 0; cut < text.size(); ++cut) {
      INFO("cut at " << cut << ": ..." << text.substr(cut > 30 ? cut - 30 : 0, 30));
      try {
        const Mesh m = read_msh_buffer(text.substr(0, cut), "cut.msh");
        // Only cuts after $EndElements can succeed.
        CHECK(m.is_valid());
        CHECK(text.substr(0, cut).find("$EndElements") != std::string::npos);
      } catch (const ParseError& e) {
        CHECK(e.file() == "cut.msh");
        CHECK(e.line() >= 1);
        CHECK(std::string(e.what()).rfind("cut.msh:" + std::to_string(e.line()) + ": ", 0) == 0);
      }
    }
  }
}

TEST_CASE("truncated files name the section that was cut") {
  const std::string t = kGood41;
  auto cut_before = [&](const std::string& marker) { return t.substr(0, t.find(marker)); };
  CHECK(std::string(parse_error(cut_before("$EndMeshFormat")).what()) ==
        "bad.msh:3: the file ends inside $MeshFormat (no $EndMeshFormat): truncated file?");
  CHECK(std::string(parse_error(cut_before("3 5 \"rock\"")).what()) ==
        "bad.msh:6: expected physical group dimension, found the end of the file (truncated file?)");
  CHECK(std::string(parse_error(cut_before("2 0 0 0 1 1")).what()) ==
        "bad.msh:10: expected entity tag, found the end of the file (truncated file?)");
  CHECK(std::string(parse_error(cut_before("1 1 1\n$EndNodes")).what()) ==
        "bad.msh:24: expected node coordinate, found the end of the file (truncated file?)");
  CHECK(std::string(parse_error(cut_before("8 20 30")).what()) ==
        "bad.msh:30: expected element tag, found the end of the file (truncated file?)");
  CHECK(std::string(parse_error(cut_before("8 3\n")).what()) ==
        "bad.msh:42: expected element tag of a \"coarse_id\" entry, found the end of the file (truncated file?)");
  CHECK(std::string(parse_error(cut_before("$Elements")).what()) ==
        "bad.msh:26: no $Elements section: truncated file?");
  CHECK(std::string(parse_error(cut_before("$Nodes")).what()) ==
        "bad.msh:12: no $Nodes section: not a mesh, or a truncated file");
  CHECK(std::string(parse_error(cut_before("$EndElementData")).what()) ==
        "bad.msh:43: the file ends inside $ElementData (no $EndElementData): truncated file?");
  CHECK(std::string(parse_error(replace(t, "$Nodes\n", "$Comments\nno end\n$Nodes\n")).what()) ==
        "bad.msh:12: section $Comments has no $EndComments (truncated file?)");
}

TEST_CASE("wrong counts are reported where the section disagrees") {
  const std::string t = kGood41;
  CHECK(std::string(parse_error(replace(t, "1 5 10 50\n", "1 6 10 50\n")).what()) ==
        "bad.msh:13: the $Nodes header declares 6 nodes but its blocks hold 5");
  CHECK(std::string(parse_error(replace(t, "3 2 0 5\n", "3 2 0 4\n")).what()) ==
        "bad.msh:13: the $Nodes header declares 5 nodes but its blocks hold 4");
  CHECK(std::string(parse_error(replace(t, "3 2 0 5\n", "3 2 0 6\n")).what()) ==
        "bad.msh:14: the node blocks hold more nodes than the 5 the $Nodes header declares");
  CHECK(std::string(parse_error(replace(t, "1 2 7 8\n", "2 2 7 8\n")).what()) ==
        "bad.msh:31: expected element block entity dimension, found '$EndElements' (the section ends "
        "before its declared count: wrong count or truncated file?)");
  CHECK(std::string(parse_error(replace(t, "1\n3 5 \"rock\"", "2\n3 5 \"rock\"")).what()) ==
        "bad.msh:7: expected physical group dimension, found '$EndPhysicalNames' (the section ends "
        "before its declared count: wrong count or truncated file?)");
  CHECK(std::string(parse_error(replace(t, "0 0 0 1\n2 0", "0 0 0 2\n2 0")).what()) ==
        "bad.msh:11: expected entity tag, found '$EndEntities' (the section ends before its declared "
        "count: wrong count or truncated file?)");
  const std::string u = kGood22;
  CHECK(std::string(parse_error(replace(u, "$Nodes\n3\n", "$Nodes\n2\n")).what()) ==
        "bad.msh:8: expected $EndNodes, found '5' (more nodes than the declared count?)");
  CHECK(std::string(parse_error(replace(u, "$Elements\n2\n", "$Elements\n3\n")).what()) ==
        "bad.msh:14: expected element tag, found '$EndElements' (the section ends before its declared "
        "count: wrong count or truncated file?)");
  // Absurd counts are refused before anything is allocated.
  CHECK(std::string(parse_error(replace(u, "$Nodes\n3\n", "$Nodes\n900000000000000000\n")).what()) ==
        "bad.msh:5: number of nodes 900000000000000000 is more than the rest of the file can hold (90 "
        "bytes left): wrong count or truncated file");
}

TEST_CASE("unknown and second-order element types are named with their line") {
  const std::string u = kGood22;
  CHECK(std::string(parse_error(replace(u, "2 1 2 0 3 1 5", "2 200 2 0 3 1 5")).what()) ==
        "bad.msh:13: element 2: unknown element type 200 (dfnkit reads Gmsh types 1-7 and 15: lines, "
        "triangles, quadrangles, tetrahedra, hexahedra, prisms, pyramids, points)");
  CHECK(std::string(parse_error(replace(u, "2 1 2 0 3 1 5", "2 8 2 0 3 1 5 2")).what()) ==
        "bad.msh:13: element 2: element type 8 (3-node second-order line) is not first-order; dfnkit reads "
        "first-order elements only (lower the order with Gmsh, e.g. a .geo file with: Merge \"in.msh\"; "
        "SetOrder 1; Save \"out.msh\";)");
  const std::string t = kGood41;
  CHECK(std::string(parse_error(replace(t, "3 2 4 2\n", "3 2 11 2\n")).what()).rfind(
            "bad.msh:28: element type 11 (10-node second-order tetrahedron) is not first-order", 0) == 0);
}

TEST_CASE("non-finite coordinates are refused with the node and the value") {
  const std::string t = kGood41;
  CHECK(std::string(parse_error(replace(t, "0 1 0\n", "0 nan 0\n")).what()) ==
        "bad.msh:22: node 30 has a non-finite coordinate 'nan'");
  CHECK(std::string(parse_error(replace(t, "0 1 0\n", "0 1 -inf\n")).what()) ==
        "bad.msh:22: node 30 has a non-finite coordinate '-inf'");
  CHECK(std::string(parse_error(replace(t, "0 1 0\n", "0 1e999 0\n")).what()) ==
        "bad.msh:22: node coordinate '1e999' is out of the range of doubles");
  CHECK(std::string(parse_error(replace(t, "0 1 0\n", "0 1,5 0\n")).what()) ==
        "bad.msh:22: expected node coordinate, found '1,5'");
  // Underflow reads as C's strtod reads it.
  CHECK(read_msh_buffer(replace(t, "0 1 0\n", "0 1e-400 0\n"), "ok.msh").nodes[2].y == 0.0);
  // binary: the byte offset of the coordinate
  Mesh m;
  m.nodes = {{0, 0, 0}, {1, 2, 3}};
  std::string bin = write_msh_buffer(m, {MshVersion::V41, true, {}});
  const double nan = std::nan("");
  const std::size_t at = bin.find("$Nodes\n") + 7 + 32 + 20 + 16 + 24 + 8;
  std::memcpy(&bin[at], &nan, 8);
  const ParseError e = parse_error(bin);
  CHECK(e.byte_offset() == i64(at));
  CHECK(std::string(e.what()) == "bad.msh: byte " + std::to_string(at) + ": node 2 has a non-finite coordinate nan");
}

TEST_CASE("undefined and duplicate tags are refused with the tag") {
  const std::string t = kGood41;
  CHECK(std::string(parse_error(replace(t, "8 20 30 40 50", "8 20 30 40 42")).what()) ==
        "bad.msh:30: element 8 refers to node 42, which $Nodes does not define");
  CHECK(std::string(parse_error(replace(t, "10\n20\n30\n", "10\n20\n10\n")).what()) ==
        "bad.msh:17: duplicate node tag 10");
  CHECK(std::string(parse_error(replace(t, "8 20 30 40 50", "7 20 30 40 50")).what()) ==
        "bad.msh:30: duplicate element tag 7");
  CHECK(std::string(parse_error(replace(t, "10\n20\n", "10\n0\n")).what()) == "bad.msh:16: node tag 0 is not positive");
  CHECK(std::string(parse_error(replace(t, "7 0\n", "9 0\n")).what()) ==
        "bad.msh:41: \"coarse_id\" is given for element 9, which $Elements does not define");
  CHECK(std::string(parse_error(replace(t, "8 3\n", "7 3\n")).what()) ==
        "bad.msh:42: \"coarse_id\" is given twice for element 7");
  CHECK(std::string(parse_error(replace(t, "8 3\n", "8 2.5\n")).what()) ==
        "bad.msh:42: \"coarse_id\" of element 8 is 2.5, not a whole number >= 0 (or -1 for none)");
  CHECK(std::string(parse_error(replace(t, "3\n0\n1\n2\n7 0", "3\n0\n3\n2\n7 0")).what()) ==
        "bad.msh:39: \"coarse_id\" element data must have 1 component, not 3");
  CHECK(std::string(parse_error(replace(t, "1\n3 5 \"rock\"", "2\n3 5 \"rock\"\n3 5 \"again\"")).what()) ==
        "bad.msh:7: physical group (3, 5) is named twice");
  CHECK(std::string(parse_error(replace(t, "3 5 \"rock\"", "3 5 rock")).what()) ==
        "bad.msh:6: the name of physical group (3, 5) must be in double quotes, found 'rock'");
  CHECK(std::string(parse_error(replace(t, "0 0 0 1\n2 0 0 0 1 1 1 1 5 0\n", "0 0 0 2\n2 0 0 0 1 1 1 1 5 0\n2 0 0 0 1 1 1 0 0\n")).what()) ==
        "bad.msh:11: entity (3, 2) is listed twice in $Entities");
}

TEST_CASE("structural errors: missing $End lines, stray text, misplaced sections") {
  const std::string t = kGood41;
  CHECK(std::string(parse_error(replace(t, "$EndNodes\n", "")).what()) ==
        "bad.msh:25: expected $EndNodes, found '$Elements' (more nodes or blocks than the $Nodes header declares?)");
  CHECK(std::string(parse_error(replace(t, "$EndNodes\n", "$EndNodes\nstray\n")).what()) ==
        "bad.msh:26: expected a section header such as $Nodes, found 'stray'");
  CHECK(std::string(parse_error(replace(t, "$EndEntities\n", "$EndEntities\n$EndNodes\n")).what()) ==
        "bad.msh:12: $EndNodes without a matching $Nodes");
  std::string swapped = kGood22;
  const std::string nodes = swapped.substr(swapped.find("$Nodes"), swapped.find("$Elements") - swapped.find("$Nodes"));
  swapped = replace(swapped, nodes, "");
  swapped += nodes;
  CHECK(std::string(parse_error(swapped).what()) == "bad.msh:4: $Elements comes before $Nodes");
  CHECK(std::string(parse_error(t + "$Nodes\n1 0 1 1\n$EndNodes\n").what()) == "bad.msh:44: second $Nodes section");
  CHECK(std::string(parse_error(replace(t, "$Entities\n", "$PartitionedEntities\n")).what()).rfind(
            "bad.msh:8: partitioned meshes ($PartitionedEntities) are not supported", 0) == 0);
}

TEST_CASE("binary files cut mid-block give the byte offset") {
  const Mesh m = sample_mesh();
  for (const Flavour& f : kFlavours) {
    if (!f.binary) continue;
    INFO(f.name);
    const std::string bin = write_msh_buffer(m, options(f));
    // Inside the node coordinates and inside the element records.
    for (const char* marker : {"$EndNodes", "$EndElements", "$EndElementData"}) {
      const std::size_t cut = bin.find(marker) - 9;
      const ParseError e = parse_error(bin.substr(0, cut), "cut.bin.msh");
      CHECK(e.line() == 0);
      CHECK(e.byte_offset() >= 0);
      CHECK(e.byte_offset() <= i64(cut));
      CHECK(std::string(e.what()).rfind("cut.bin.msh: byte " + std::to_string(e.byte_offset()) + ": the file ends inside ", 0) == 0);
    }
    // Every cut point: a ParseError with a byte offset, or a valid mesh.
    for (std::size_t cut = 0; cut < bin.size(); ++cut) {
      try {
        const Mesh back = read_msh_buffer(bin.substr(0, cut), "c.msh");
        CHECK(back.is_valid());
      } catch (const ParseError& e) {
        CHECK(e.file() == "c.msh");
        CHECK((e.line() > 0 || e.byte_offset() >= 0));
      }
    }
  }
  // The exact message for one 4.1 cut inside the node tags.
  const std::string bin = write_msh_buffer(m, {MshVersion::V41, true, {}});
  const std::size_t tags = bin.find("$Nodes\n") + 7 + 32 + 20;
  const ParseError e = parse_error(bin.substr(0, tags + 12));
  CHECK(std::string(e.what()) == "bad.msh: byte " + std::to_string(tags) + ": the file ends inside $Nodes (104 bytes "
                                 "needed, 12 left): truncated file?");
}

TEST_CASE("read_msh names the file, and a missing file is a FileError") {
  const fs::path p = scratch("bad_on_disk.msh");
  spit(p, replace(kGood41, "0 1 0\n", "0 nan 0\n"));
  try {
    read_msh(p.string());
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(e.file() == p.string());
    CHECK(e.line() == 22);
    CHECK(std::string(e.what()) == p.string() + ":22: node 30 has a non-finite coordinate 'nan'");
  }
  CHECK_THROWS_AS(read_msh(scratch("does_not_exist.msh").string()), FileError);
  CHECK_THROWS_WITH(read_msh(scratch("does_not_exist.msh").string()), Catch::Contains("cannot open for reading"));
}

// ========================================================================================
// Writing: refusals leave no file; progress.

TEST_CASE("meshes the format cannot hold are refused before anything is written") {
  const fs::path p = scratch("refused.msh");
  spit(p, "previous content");
  auto refused = [&](const Mesh& m, MshWriteOptions o, const std::string& why) {
    INFO(why);
    CHECK_THROWS_WITH(write_msh(m, p.string(), o), Catch::Contains(why));
    CHECK_THROWS_AS(write_msh(m, p.string(), o), dfn::kernel::InputError);
    CHECK(slurp(p) == "previous content");
    for (const auto& entry : fs::directory_iterator(p.parent_path()))
      CHECK(entry.path().filename().string().find("refused.msh.tmp") == std::string::npos);
  };
  Mesh bad = sample_mesh();
  bad.cell_nodes[3] = 99;
  refused(bad, {}, "cannot write .msh: the mesh is not valid: cell 50 refers to a node index out of range");
  Mesh quote = sample_mesh();
  quote.physical_groups[0].name = "a\"b";
  refused(quote, {}, "physical group (3, 1) has a name with a double quote");
  Mesh big = sample_mesh();
  big.node_tags[0] = i64(1) << 40;
  refused(big, {MshVersion::V22, false, {}}, "node tag 1099511627776 does not fit the int of .msh 2.2");
  big = sample_mesh();
  big.cell_tags[0] = i64(1) << 40;
  refused(big, {}, "element tag 1099511627776 does not fit the int that $ElementData (coarse_id) uses");
  Mesh coarse = sample_mesh();
  coarse.cell_coarse_id[0] = -2;
  refused(coarse, {}, "coarse id -2 of element 50 is not -1 or a whole number up to 2^53");
  // A progress callback that throws aborts the write and leaves the old file.
  MshWriteOptions o;
  o.progress = [](double f) {
    if (f > 0.5) throw std::runtime_error("cancelled");
  };
  CHECK_THROWS_WITH(write_msh(hex_box(10, 10, 10), p.string(), o), "cancelled");
  CHECK(slurp(p) == "previous content");
}

TEST_CASE("progress is reported in increasing fractions ending at 1") {
  const Mesh m = hex_box(20, 20, 20);
  for (const Flavour& f : kFlavours) {
    INFO(f.name);
    std::vector<double> seen;
    MshWriteOptions o = options(f);
    o.progress = [&](double x) { seen.push_back(x); };
    const std::string bytes = write_msh_buffer(m, o);
    REQUIRE(seen.size() >= 10);
    CHECK(seen.size() <= 250);
    CHECK(std::is_sorted(seen.begin(), seen.end()));
    CHECK(seen.back() == 1.0);
    CHECK(seen.front() < 0.2);
    seen.clear();
    MshReadOptions r;
    r.progress = [&](double x) { seen.push_back(x); };
    CHECK(read_msh_buffer(bytes, "p.msh", r) == m);
    REQUIRE(seen.size() >= 10);
    CHECK(seen.size() <= 250);
    CHECK(std::is_sorted(seen.begin(), seen.end()));
    CHECK(seen.back() == 1.0);
  }
}

// ========================================================================================
// The dfnkit-made seeds of fuzz/corpus/msh (not a test: run with `test_msh "[.corpus]"`;
// tests/data/msh/make_fuzz_corpus.sh writes the Gmsh- and meshio-made ones).

TEST_CASE("write the dfnkit-made seeds of the msh fuzz corpus", "[.corpus]") {
  const fs::path dir = fs::path(DFNKIT_SOURCE_DIR) / "fuzz" / "corpus" / "msh";
  fs::create_directories(dir);
  const Mesh m = sample_mesh();
  for (const Flavour& f : kFlavours) {
    const std::string name = std::string("dfnkit_sample_") + (f.version == MshVersion::V22 ? "22" : "41") +
                             (f.binary ? "_bin" : "_ascii") + ".msh";
    spit(dir / name, write_msh_buffer(m, options(f)));
  }
  spit(dir / "hand_41.msh", kGood41);
  spit(dir / "hand_22.msh", kGood22);
  spit(dir / "big_endian_22.msh", big_endian_22());
  spit(dir / "big_endian_41.msh", big_endian_41());
  spit(dir / "bad_nan.msh", replace(kGood41, "0 1 0\n", "0 nan 0\n"));
  spit(dir / "bad_second_order.msh", replace(kGood22, "2 1 2 0 3 1 5", "2 8 2 0 3 1 5 2"));
  spit(dir / "bad_count.msh", replace(kGood41, "1 5 10 50\n", "1 6 10 50\n"));
  spit(dir / "bad_undefined_node.msh", replace(kGood41, "8 20 30 40 50", "8 20 30 40 42"));
  spit(dir / "bad_duplicate_node.msh", replace(kGood41, "10\n20\n30\n", "10\n20\n10\n"));
  const std::string bin = write_msh_buffer(m, {MshVersion::V41, true, {}});
  spit(dir / "bad_cut_binary.msh", bin.substr(0, bin.find("$EndNodes") - 9));
  CHECK(fs::exists(dir / "bad_cut_binary.msh"));
}

// ========================================================================================
// Timing (not a test: run with `test_msh "[.timing]"`). Writes a 100^3 hexahedral box as
// 4.1 ASCII and binary into the scratch directory and prints read and write times.

TEST_CASE("timing of a 1,000,000-hexahedron mesh", "[.timing]") {
  using clock = std::chrono::steady_clock;
  auto seconds = [](clock::time_point a) { return std::chrono::duration<double>(clock::now() - a).count(); };
  const Mesh m = hex_box(100, 100, 100);
  for (bool binary : {false, true}) {
    const fs::path p = scratch(binary ? "timing_41_bin.msh" : "timing_41_ascii.msh");
    MshWriteOptions o;
    o.binary = binary;
    std::vector<double> w, r, wb;
    Mesh back;
    for (int i = 0; i < 3; ++i) {
      auto t = clock::now();
      write_msh(m, p.string(), o);
      w.push_back(seconds(t));
      t = clock::now();
      back = read_msh(p.string());
      r.push_back(seconds(t));
      t = clock::now();
      write_msh(back, scratch("timing_out.msh").string(), {MshVersion::V41, true, {}});
      wb.push_back(seconds(t));
    }
    std::sort(w.begin(), w.end());
    std::sort(r.begin(), r.end());
    std::sort(wb.begin(), wb.end());
    CHECK(back == m);
    WARN((binary ? "4.1 binary" : "4.1 ASCII") << " (" << fs::file_size(p) / 1e6 << " MB): write " << w[1]
                                               << " s, read " << r[1] << " s, then write 4.1 binary " << wb[1]
                                               << " s (medians of 3)");
  }
}

TEST_CASE("read_mesh detects a .msh that starts with a UTF-8 byte order mark") {
  const fs::path p = scratch("bom.msh");
  const std::string text = write_msh_buffer(dfn::io::generate_box([] {
    dfn::io::BoxSpec s;
    s.min = {0, 0, 0};
    s.max = {1, 1, 1};
    return s;
  }()), {});
  {
    std::ofstream out(p, std::ios::binary);
    out << "\xEF\xBB\xBF" << text;
  }
  CHECK(dfn::io::detect_format(p.string()) == dfn::io::MeshFormat::Msh41);
  const dfn::io::Mesh m = dfn::io::read_mesh(p.string());
  CHECK(m.cell_count() == 7);
}
