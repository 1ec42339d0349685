// The Mesh container: cell type tables and is_valid.
#include <catch2/catch.hpp>

#include "dfnkit/io/mesh.h"

using namespace dfn::io;

namespace {
Mesh two_tets() {
  Mesh m;
  m.nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  const std::int64_t a[4] = {0, 1, 2, 3}, b[4] = {1, 2, 3, 4};
  m.add_cell(CellType::Tetrahedron, a, 1, 1);
  m.add_cell(CellType::Tetrahedron, b, 1, 2);
  m.physical_groups.push_back({3, 1, "matrix"});
  return m;
}
}  // namespace

TEST_CASE("cell type tables agree with Gmsh and VTK numbers") {
  // Gmsh: MSH element types 15, 1, 2, 3, 4, 5, 6, 7; VTK: 1, 3, 5, 9, 10, 12, 13, 14.
  const int gmsh[kCellTypeCount] = {15, 1, 2, 3, 4, 5, 6, 7};
  const int vtk[kCellTypeCount] = {1, 3, 5, 9, 10, 12, 13, 14};
  const int nodes[kCellTypeCount] = {1, 2, 3, 4, 4, 8, 6, 5};
  const int dims[kCellTypeCount] = {0, 1, 2, 2, 3, 3, 3, 3};
  for (int i = 0; i < kCellTypeCount; ++i) {
    const CellType t = CellType(i);
    CHECK(gmsh_type(t) == gmsh[i]);
    CHECK(vtk_type(t) == vtk[i]);
    CHECK(cell_node_count(t) == nodes[i]);
    CHECK(cell_dimension(t) == dims[i]);
    CellType back{};
    REQUIRE(from_gmsh_type(gmsh[i], back));
    CHECK(back == t);
    REQUIRE(from_vtk_type(vtk[i], back));
    CHECK(back == t);
  }
  CellType dummy{};
  CHECK_FALSE(from_gmsh_type(11, dummy));  // second-order tetrahedron: not taken
  CHECK_FALSE(from_vtk_type(42, dummy));
}

TEST_CASE("a well-formed mesh is valid and add_cell keeps arrays aligned") {
  Mesh m = two_tets();
  std::string why;
  CHECK(m.is_valid(&why));
  CHECK(m.cell_count() == 2);
  CHECK(m.cell_size(1) == 4);
  CHECK(m.cell(1)[3] == 4);
  CHECK(m.cell_tags.empty());
  CHECK(m.cell_tag(1) == 2);
  // A tag given later backfills 1-based tags for the earlier cells.
  const std::int64_t c[4] = {0, 2, 3, 4};
  m.add_cell(CellType::Tetrahedron, c, 1, 3, 17, 5);
  REQUIRE(m.cell_tags.size() == 3);
  CHECK(m.cell_tags == std::vector<std::int64_t>{1, 2, 17});
  CHECK(m.cell_coarse_id == std::vector<std::int64_t>{-1, -1, 5});
  CHECK(m.is_valid());
}

TEST_CASE("is_valid names what is wrong") {
  std::string why;
  SECTION("node index out of range") {
    Mesh m = two_tets();
    m.cell_nodes[7] = 9;
    CHECK_FALSE(m.is_valid(&why));
    CHECK_THAT(why, Catch::Contains("cell 2") && Catch::Contains("out of range"));
  }
  SECTION("non-finite coordinate") {
    Mesh m = two_tets();
    m.nodes[2].y = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(m.is_valid(&why));
    CHECK_THAT(why, Catch::Contains("node 3") && Catch::Contains("non-finite"));
  }
  SECTION("duplicate node tags") {
    Mesh m = two_tets();
    m.node_tags = {1, 2, 3, 3, 5};
    CHECK_FALSE(m.is_valid(&why));
    CHECK_THAT(why, Catch::Contains("node tag 3"));
  }
  SECTION("duplicate physical group") {
    Mesh m = two_tets();
    m.physical_groups.push_back({3, 1, "again"});
    CHECK_FALSE(m.is_valid(&why));
    CHECK_THAT(why, Catch::Contains("(3, 1)"));
  }
  SECTION("wrong node count for the type") {
    Mesh m = two_tets();
    m.cell_types[0] = CellType::Triangle;
    CHECK_FALSE(m.is_valid(&why));
    CHECK_THAT(why, Catch::Contains("wrong number of nodes"));
  }
  SECTION("misaligned per-cell arrays") {
    Mesh m = two_tets();
    m.cell_physical.pop_back();
    CHECK_FALSE(m.is_valid(&why));
    CHECK_THAT(why, Catch::Contains("cell_physical"));
  }
}

// --- check_mesh -------------------------------------------------------------------------
#include "dfnkit/io/mesh_check.h"
#include "dfnkit/kernel/orient.h"

namespace {
// Node index of grid point (i, j, k) in a grid with nx+1 by ny+1 points per layer.
std::int64_t g(int i, int j, int k, int nx = 2, int ny = 1) { return i + (nx + 1) * (j + (ny + 1) * k); }

Mesh grid_nodes(int nx = 2, int ny = 1, int nz = 1) {
  Mesh m;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.nodes.push_back({double(i), double(j), double(k)});
  return m;
}

void add_hex(Mesh& m, int i) {
  const std::int64_t h[8] = {g(i, 0, 0), g(i + 1, 0, 0), g(i + 1, 1, 0), g(i, 1, 0),
                             g(i, 0, 1), g(i + 1, 0, 1), g(i + 1, 1, 1), g(i, 1, 1)};
  m.add_cell(CellType::Hexahedron, h, 1, 1);
}

// The 6 tetrahedra around the main diagonal 0-6 of the unit cell at x offset i.
void add_kuhn_tets(Mesh& m, int i) {
  const std::int64_t v[8] = {g(i, 0, 0), g(i + 1, 0, 0), g(i + 1, 1, 0), g(i, 1, 0),
                             g(i, 0, 1), g(i + 1, 0, 1), g(i + 1, 1, 1), g(i, 1, 1)};
  const int t[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
  for (const auto& q : t) {
    const std::int64_t c[4] = {v[q[0]], v[q[1]], v[q[2]], v[q[3]]};
    m.add_cell(CellType::Tetrahedron, c, 1, 1);
  }
}
}  // namespace

TEST_CASE("check_mesh accepts two conforming hexahedra") {
  Mesh m = grid_nodes();
  add_hex(m, 0);
  add_hex(m, 1);
  const MeshCheckReport r = check_mesh(m);
  CHECK(r.ok());
  CHECK(r.interior_faces == 1);
  CHECK(r.boundary_faces == 10);
  CHECK(r.volume_inexact == Approx(2.0));
  CHECK(r.cells_by_type[std::size_t(CellType::Hexahedron)] == 2);
  CHECK_THAT(format_report(r), Catch::Contains("check: ok"));
}

TEST_CASE("check_mesh accepts a hexahedron next to Kuhn tetrahedra only if faces match") {
  // Two cubes of tetrahedra share a face split the same way: conforming.
  Mesh ok = grid_nodes();
  add_kuhn_tets(ok, 0);
  add_kuhn_tets(ok, 1);
  CHECK(check_mesh(ok).ok());
  CHECK(check_mesh(ok).volume_inexact == Approx(2.0));
  // A hexahedron's quadrilateral face met by two triangles: not conforming.
  Mesh bad = grid_nodes();
  add_hex(bad, 0);
  add_kuhn_tets(bad, 1);
  const MeshCheckReport r = check_mesh(bad);
  CHECK_FALSE(r.ok());
  // The interface's outer edges are used by four boundary faces (two on the interface, two
  // outside): an open, non-manifold boundary.
  CHECK(r.open_boundary_edges == 4);
  CHECK_THAT(format_report(r), Catch::Contains("not conforming") && Catch::Contains("check: FAILED"));
}

TEST_CASE("check_mesh finds a hanging node") {
  // A unit hexahedron beside two half-height hexahedra: the big face meets two small ones.
  Mesh m;
  for (int k = 0; k <= 2; ++k)
    for (int j = 0; j <= 1; ++j)
      for (int i = 0; i <= 2; ++i) m.nodes.push_back({double(i), double(j), k * 0.5});
  auto n = [](int i, int j, int k) { return std::int64_t(i + 3 * (j + 2 * k)); };
  const std::int64_t big[8] = {n(0, 0, 0), n(1, 0, 0), n(1, 1, 0), n(0, 1, 0),
                               n(0, 0, 2), n(1, 0, 2), n(1, 1, 2), n(0, 1, 2)};
  m.add_cell(CellType::Hexahedron, big);
  for (int k = 0; k < 2; ++k) {
    const std::int64_t s[8] = {n(1, 0, k), n(2, 0, k), n(2, 1, k), n(1, 1, k),
                               n(1, 0, k + 1), n(2, 0, k + 1), n(2, 1, k + 1), n(1, 1, k + 1)};
    m.add_cell(CellType::Hexahedron, s);
  }
  const MeshCheckReport r = check_mesh(m);
  CHECK_FALSE(r.ok());
  CHECK(r.open_boundary_edges + r.folded_boundary_edges > 0);
  CHECK(r.unused_nodes == 2);  // the middle nodes at x = 0 are used by nobody
}

TEST_CASE("check_mesh finds two boundary faces folded onto each other") {
  // Two positive tetrahedra sharing the face (0, 1, 4) but lying on the same side of it, so
  // one overlaps the other: at edge 0-1 the only boundary faces are (0, 1, 2) and (0, 1, 3),
  // in the same half-plane (angle zero), and likewise (0, 4, 2) and (0, 4, 3) at edge 0-4.
  Mesh m;
  m.nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 2, 0}, {0, 0, 1}};
  const std::int64_t a[4] = {0, 1, 2, 4};
  const std::int64_t b[4] = {0, 1, 3, 4};
  m.add_cell(CellType::Tetrahedron, a);
  m.add_cell(CellType::Tetrahedron, b);
  const MeshCheckReport r = check_mesh(m);
  CHECK(r.inverted_cells == 0);
  CHECK(r.interior_faces == 1);
  CHECK(r.folded_boundary_edges == 2);
  CHECK_FALSE(r.ok());
  CHECK_THAT(format_report(r), Catch::Contains("overlap"));
}

TEST_CASE("check_mesh finds inverted cells, duplicate nodes and overshared faces") {
  SECTION("inverted") {
    Mesh m = grid_nodes();
    const std::int64_t t[4] = {g(0, 0, 0), g(0, 1, 0), g(1, 0, 0), g(0, 0, 1)};  // negative
    m.add_cell(CellType::Tetrahedron, t);
    const MeshCheckReport r = check_mesh(m);
    CHECK(r.inverted_cells == 1);
    CHECK_THAT(r.problems.at(0), Catch::Contains("tetrahedron 1") && Catch::Contains("inverted"));
  }
  SECTION("flat") {
    Mesh m = grid_nodes();
    const std::int64_t t[4] = {g(0, 0, 0), g(1, 0, 0), g(2, 0, 0), g(0, 0, 1)};  // collinear base
    m.add_cell(CellType::Tetrahedron, t);
    CHECK(check_mesh(m).inverted_cells == 1);
  }
  SECTION("duplicate nodes") {
    Mesh m = grid_nodes();
    m.nodes.push_back(m.nodes[3]);
    add_hex(m, 0);
    const MeshCheckReport r = check_mesh(m);
    CHECK(r.duplicate_nodes == 1);
    CHECK_FALSE(r.ok());
    CHECK_THAT(r.problems.at(0), Catch::Contains("node 13") && Catch::Contains("node 4"));
  }
  SECTION("a face of three cells") {
    Mesh m = grid_nodes();
    add_hex(m, 0);
    add_hex(m, 1);
    add_hex(m, 1);
    CHECK(check_mesh(m).overshared_faces > 0);
  }
}
