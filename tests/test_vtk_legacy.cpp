// Tests of the legacy .vtk writer (converters/src/vtk_legacy_write.cpp), and of what VTK's
// own readers, the ones ParaView uses (vtkXMLUnstructuredGridReader for .vtu,
// vtkUnstructuredGridReader for .vtk; Debian python3-vtk9, run live), make of every file
// dfnkit writes: points, cell types and nodes, cell and point data, group names.

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dfnkit/io/mesh.h"
#include "dfnkit/io/mesh_io.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/io/vtk_legacy.h"
#include "dfnkit/io/vtu.h"
#include "dfnkit/kernel/error.h"
#include "support/test_io.h"
#include "support/vtu_meshes.h"

namespace {

using namespace dfn::io;
using namespace dfn::test_vtu;
namespace fs = std::filesystem;
using dfn::test_io::slurp;

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(DFNKIT_TEST_SCRATCH) / "vtk_legacy";
  fs::create_directories(dir);
  return (dir / name).string();
}

int run_python(const std::string& script, const std::vector<std::string>& args, std::string* output = nullptr) {
  return dfn::test_io::run_python(fs::path(scratch("script")).parent_path().string(), script, args, output);
}

std::string legacy_string(const Mesh& m, bool binary) {
  std::ostringstream out;
  VtkLegacyWriteOptions o;
  o.binary = binary;
  write_vtk_legacy(m, out, o);
  return out.str();
}

// VTK node order of cell c (prisms permuted, as vtu.h says).
std::vector<std::int64_t> vtk_nodes(const Mesh& m, std::size_t c) {
  static constexpr int kPrism[] = {0, 2, 1, 3, 5, 4};
  std::vector<std::int64_t> v;
  for (int k = 0; k < m.cell_size(c); ++k) v.push_back(m.cell(c)[m.cell_types[c] == CellType::Prism ? kPrism[k] : k]);
  return v;
}

// ------------------------------------------------------------------------------------------
// The file itself.

TEST_CASE("legacy: ASCII header, sections and counts") {
  const Mesh m = reference_mesh();
  const std::string t = legacy_string(m, false);
  CHECK(t.rfind("# vtk DataFile Version 4.2\ndfnkit mesh\nASCII\nDATASET UNSTRUCTURED_GRID\n", 0) == 0);
  CHECK(t.find("FIELD FieldData " + std::to_string(m.physical_groups.size()) + "\n") != std::string::npos);
  CHECK(t.find("POINTS " + std::to_string(m.node_count()) + " double\n") != std::string::npos);
  CHECK(t.find("CELLS " + std::to_string(m.cell_count()) + " " + std::to_string(m.cell_count() + m.cell_nodes.size()) + "\n") !=
        std::string::npos);
  CHECK(t.find("CELL_TYPES " + std::to_string(m.cell_count()) + "\n") != std::string::npos);
  CHECK(t.find("CELL_DATA " + std::to_string(m.cell_count()) + "\nFIELD FieldData 5\ncoarse_id 1 8 int\n") !=
        std::string::npos);
  CHECK(t.find("POINT_DATA 12\nFIELD FieldData 1\nnode_tag 1 12 int\n") != std::string::npos);
  // Names are one token each: blanks, '%' and non-ASCII bytes as %XX.
  CHECK(t.find("\ndomain%20boundary%09with%09tabs%0Aand%20a%20newline 2 1 int\n11 2\n") != std::string::npos);
  CHECK(t.find("\nan%20empty%20group,%20%C3%A9t%C3%A9 2 1 int\n99 0\n") != std::string::npos);
  // No element_tag or node_tag when the mesh has none; coarse ids -1 when it has none.
  const Mesh bare = reference_mesh(false, false);
  const std::string b = legacy_string(bare, false);
  CHECK(b.find("FIELD FieldData 4\n") != std::string::npos);
  CHECK(b.find("element_tag") == std::string::npos);
  CHECK(b.find("POINT_DATA") == std::string::npos);
}

TEST_CASE("legacy: BINARY values are big-endian, each section ends with a newline") {
  const Mesh m = reference_mesh();
  const std::string t = legacy_string(m, true);
  CHECK(t.find("\nBINARY\n") != std::string::npos);
  const std::string key = "POINTS " + std::to_string(m.node_count()) + " double\n";
  const std::size_t at = t.find(key) + key.size();
  for (std::size_t i = 0; i < 3 * m.node_count(); ++i) {
    unsigned char b[8];
    std::memcpy(b, t.data() + at + 8 * i, 8);
    std::uint64_t bits = 0;
    for (unsigned char c : b) bits = (bits << 8) | c;
    CHECK(std::bit_cast<double>(bits) == m.nodes[i / 3][int(i % 3)]);
  }
  CHECK(t.substr(at + 24 * m.node_count(), 7) == "\nCELLS ");
  // The first cell (a hexahedron): 8, then its nodes, as big-endian int32.
  const std::size_t cells = t.find('\n', at + 24 * m.node_count() + 1) + 1;
  auto int32_at = [&](std::size_t k) {
    std::uint32_t v = 0;
    for (int j = 0; j < 4; ++j) v = (v << 8) | static_cast<unsigned char>(t[cells + 4 * k + std::size_t(j)]);
    return std::int32_t(v);
  };
  CHECK(int32_at(0) == m.cell_size(0));
  for (int k = 0; k < m.cell_size(0); ++k) CHECK(int32_at(std::size_t(k) + 1) == m.cell(0)[k]);
}

TEST_CASE("legacy: what a legacy file cannot hold is refused before any file is created") {
  const std::string path = scratch("refused.vtk");
  fs::remove(path);
  Mesh m = reference_mesh();
  m.physical_groups.push_back({2, 77, ""});
  CHECK_THROWS_AS(write_vtk_legacy(m, path), dfn::kernel::InputError);
  CHECK_THROWS_WITH(write_vtk_legacy(m, path), Catch::Contains("empty name"));
  Mesh bad = reference_mesh();
  bad.nodes[3].y = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(write_vtk_legacy(bad, path), Catch::Contains("node 3 has a non-finite coordinate"));
  CHECK_FALSE(fs::exists(path));
}

TEST_CASE("legacy: chosen by the .vtk extension and --format vtk, detected as legacy and refused as input") {
  CHECK(format_from_extension("a/b.VTK") == MeshFormat::VtkLegacy);
  CHECK(parse_mesh_format("vtk") == MeshFormat::VtkLegacy);
  const Mesh m = reference_mesh();
  const std::string path = scratch("by_extension.vtk");
  MeshWriteOptions o;
  o.format = format_from_extension(path);
  o.ascii = true;
  write_mesh(m, path, o);
  CHECK(slurp(path) == legacy_string(m, false));
  o.ascii = false;
  write_mesh(m, path, o);
  CHECK(slurp(path) == legacy_string(m, true));
  CHECK_THROWS_WITH(read_mesh(path), Catch::Contains("legacy VTK (.vtk) file") && Catch::Contains("reads .vtu"));
}

// ------------------------------------------------------------------------------------------
// VTK's readers.

// Dumps what VTK's reader for the file's extension reads; any VTK error or warning fails.
const char* kVtkDump = R"PY(
import sys
import vtk
path, out = sys.argv[1:3]
r = vtk.vtkUnstructuredGridReader() if path.endswith(".vtk") else vtk.vtkXMLUnstructuredGridReader()
events = []
for ev in ("ErrorEvent", "WarningEvent"):
    r.AddObserver(ev, lambda obj, e: events.append(e))
r.SetFileName(path)
if path.endswith(".vtk"):
    r.ReadAllFieldsOn()
r.Update()
if events:
    sys.exit("VTK reported: %s" % events)
g = r.GetOutput()
with open(out, "w") as f:
    pts = g.GetPoints()
    n = g.GetNumberOfPoints()
    f.write("points %d\n" % n)
    for i in range(n):
        f.write(" ".join(repr(v) for v in pts.GetPoint(i)) + "\n")
    f.write("cells %d\n" % g.GetNumberOfCells())
    ids = vtk.vtkIdList()
    for c in range(g.GetNumberOfCells()):
        g.GetCellPoints(c, ids)
        f.write(" ".join(str(v) for v in [g.GetCellType(c)] + [ids.GetId(k) for k in range(ids.GetNumberOfIds())]) + "\n")
    def arrays(kind, data):
        for i in range(data.GetNumberOfArrays()):
            a = data.GetAbstractArray(i)
            vals = [int(a.GetTuple(t)[k]) for t in range(a.GetNumberOfTuples()) for k in range(a.GetNumberOfComponents())]
            f.write("%s %s %d\n" % (kind, a.GetName().encode("utf-8").hex(), len(vals)))
            f.write(" ".join(str(v) for v in vals) + "\n")
    arrays("cell_data", g.GetCellData())
    arrays("point_data", g.GetPointData())
    arrays("field", g.GetFieldData())
)PY";

struct Dump {
  std::vector<Point3> points;
  std::vector<std::vector<std::int64_t>> cells;  // VTK type, then nodes
  std::map<std::string, std::vector<std::int64_t>> cell_data, point_data, field;
};

std::string unhex(const std::string& h) {
  std::string s;
  for (std::size_t i = 0; i + 1 < h.size(); i += 2) s += char(std::stoi(h.substr(i, 2), nullptr, 16));
  return s;
}

Dump parse_dump(const std::string& text) {
  std::istringstream in(text);
  Dump d;
  std::string word;
  std::size_t n = 0;
  in >> word >> n;
  for (std::size_t i = 0; i < n; ++i) {
    std::string x, y, z;
    in >> x >> y >> z;
    d.points.push_back({std::stod(x), std::stod(y), std::stod(z)});
  }
  in >> word >> n;
  std::string line;
  std::getline(in, line);
  for (std::size_t c = 0; c < n && std::getline(in, line); ++c) {
    std::istringstream row(line);
    std::vector<std::int64_t> v;
    for (std::int64_t x; row >> x;) v.push_back(x);
    d.cells.push_back(v);
  }
  std::string kind, name;
  while (in >> kind >> name >> n) {
    std::vector<std::int64_t> v(n);
    for (auto& x : v) in >> x;
    auto& target = kind == "cell_data" ? d.cell_data : (kind == "point_data" ? d.point_data : d.field);
    target[unhex(name)] = v;
  }
  return d;
}

// What VTK must read from any file dfnkit writes of m.
void check_dump(const Dump& d, const Mesh& m) {
  CHECK(d.points == m.nodes);
  REQUIRE(d.cells.size() == m.cell_count());
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    std::vector<std::int64_t> want = {vtk_type(m.cell_types[c])};
    for (std::int64_t v : vtk_nodes(m, c)) want.push_back(v);
    CHECK(d.cells[c] == want);
  }
  std::map<std::string, std::vector<std::int64_t>> cd;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    cd["coarse_id"].push_back(m.cell_coarse_id.empty() ? -1 : m.cell_coarse_id[c]);
    cd["physical"].push_back(m.cell_physical[c]);
    cd["dim"].push_back(cell_dimension(m.cell_types[c]));
    cd["entity"].push_back(m.cell_entity[c]);
    if (!m.cell_tags.empty()) cd["element_tag"].push_back(m.cell_tags[c]);
  }
  CHECK(d.cell_data == cd);
  std::map<std::string, std::vector<std::int64_t>> pd;
  if (!m.node_tags.empty()) pd["node_tag"] = m.node_tags;
  CHECK(d.point_data == pd);
  std::map<std::string, std::vector<std::int64_t>> groups;
  for (const PhysicalGroup& g : m.physical_groups) groups[g.name] = {g.tag, g.dim};
  CHECK(d.field == groups);
}

TEST_CASE("VTK's readers: our .vtu (uncompressed and zlib, raw and base64) and .vtk (ASCII and BINARY)") {
  Mesh box = box_mesh(6, 5, 4);
  for (std::size_t i = 0; i < box.node_count(); ++i) box.node_tags.push_back(std::int64_t(5 * i + 2));
  // Tags and coarse ids beyond 32 bits: vtktypeint64 in the legacy files.
  Mesh wide = reference_mesh();
  for (auto& t : wide.cell_tags) t += std::int64_t(1) << 40;
  for (auto& t : wide.node_tags) t += std::int64_t(1) << 33;
  wide.cell_coarse_id[1] = std::int64_t(1) << 50;
  const std::string wide_text = legacy_string(wide, false);
  CHECK(wide_text.find("coarse_id 1 8 vtktypeint64\n") != std::string::npos);
  CHECK(wide_text.find("element_tag 1 8 vtktypeint64\n") != std::string::npos);
  CHECK(wide_text.find("node_tag 1 12 vtktypeint64\n") != std::string::npos);
  CHECK(wide_text.find("physical 1 8 int\n") != std::string::npos);
  const std::vector<std::pair<std::string, Mesh>> meshes = {
      {"reference", reference_mesh()}, {"untagged", reference_mesh(false, false)}, {"box", box}, {"wide", wide}};
  struct File {
    const char* label;
    std::function<void(const Mesh&, const std::string&)> write;
  };
  auto vtu = [](VtuEncoding e, VtuCompression c) {
    return [e, c](const Mesh& m, const std::string& p) {
      VtuWriteOptions o;
      o.encoding = e;
      o.compression = c;
      write_vtu(m, p, o);
    };
  };
  auto legacy = [](bool binary) {
    return [binary](const Mesh& m, const std::string& p) {
      VtkLegacyWriteOptions o;
      o.binary = binary;
      write_vtk_legacy(m, p, o);
    };
  };
  const File files[] = {
      {"raw.vtu", vtu(VtuEncoding::AppendedRaw, VtuCompression::None)},
      {"base64.vtu", vtu(VtuEncoding::Base64, VtuCompression::None)},
      {"ascii.vtu", vtu(VtuEncoding::Ascii, VtuCompression::None)},
      {"zlib_raw.vtu", vtu(VtuEncoding::AppendedRaw, VtuCompression::Zlib)},
      {"zlib_base64.vtu", vtu(VtuEncoding::Base64, VtuCompression::Zlib)},
      {"ascii.vtk", legacy(false)},
      {"binary.vtk", legacy(true)},
  };
  for (const auto& [label, m] : meshes)
    for (const File& f : files) {
      INFO(label << " " << f.label);
      const std::string path = scratch(label + "_" + f.label), dump = path + ".dump";
      f.write(m, path);
      std::string out;
      REQUIRE(run_python(kVtkDump, {path, dump}, &out) == 0);
      INFO(out);
      check_dump(parse_dump(slurp(dump)), m);
    }
}

// meshio (another independent reader) on our legacy files: points, cells and cell data.
const char* kMeshioLegacy = R"PY(
import sys
import numpy as np
import meshio
m = meshio.read(sys.argv[1])
with open(sys.argv[2], "w") as f:
    f.write("%d %d\n" % (len(m.points), sum(len(b.data) for b in m.cells)))
    f.write(" ".join(repr(float(v)) for v in np.ravel(m.points)) + "\n")
    for name in sorted(m.cell_data):
        f.write(name + " " + " ".join(str(int(x)) for x in np.concatenate(m.cell_data[name])) + "\n")
)PY";

TEST_CASE("meshio: reads our .vtk (ASCII and BINARY) with the same points, cells and cell data") {
  const Mesh m = box_mesh(4, 3, 2);
  for (bool binary : {false, true}) {
    INFO(binary);
    const std::string path = scratch(std::string("meshio_") + (binary ? "binary" : "ascii") + ".vtk");
    VtkLegacyWriteOptions o;
    o.binary = binary;
    write_vtk_legacy(m, path, o);
    std::string out;
    REQUIRE(run_python(kMeshioLegacy, {path, path + ".dump"}, &out) == 0);
    INFO(out);
    std::istringstream d(slurp(path + ".dump"));
    std::size_t n = 0, c = 0;
    d >> n >> c;
    CHECK(n == m.node_count());
    CHECK(c == m.cell_count());
    for (std::size_t i = 0; i < 3 * n; ++i) {
      std::string v;
      d >> v;
      CHECK(std::stod(v) == m.nodes[i / 3][int(i % 3)]);
    }
    std::map<std::string, std::vector<std::int64_t>> cd;
    std::string line;
    std::getline(d, line);
    while (std::getline(d, line)) {
      std::istringstream row(line);
      std::string name;
      row >> name;
      for (std::int64_t x; row >> x;) cd[name].push_back(x);
    }
    CHECK(cd["coarse_id"] == m.cell_coarse_id);
    CHECK(cd["physical"] == std::vector<std::int64_t>(m.cell_physical.begin(), m.cell_physical.end()));
    CHECK(cd["entity"] == std::vector<std::int64_t>(m.cell_entity.begin(), m.cell_entity.end()));
    CHECK(cd["dim"] == std::vector<std::int64_t>(m.cell_count(), 3));
  }
}

}  // namespace
