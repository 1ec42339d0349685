// The reference tables of the mesh model's cell types (cell_type.h), checked on the reference
// cells of sides.h with exact orientation: outward faces, corner tetrahedra, volume split.
#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/mesh/cell_type.h"
#include "dfnkit/mesh/sides.h"

using namespace dfn;
using dfn::kernel::Point3;
using dfn::kernel::Sign;

namespace {
const CellType k3D[] = {CellType::Tetrahedron, CellType::Hexahedron, CellType::Prism, CellType::Pyramid};

Point3 ref(CellType t, int k) {
  const auto r = reference_corner(t, k);
  return {r[0], r[1], r[2]};
}
Point3 centroid(CellType t) {
  Point3 c{0, 0, 0};
  const int n = cell_node_count(t);
  for (int k = 0; k < n; ++k) c = {c.x + ref(t, k).x / n, c.y + ref(t, k).y / n, c.z + ref(t, k).z / n};
  return c;
}
}  // namespace

TEST_CASE("outward faces point out of the reference cell and cover each edge twice, once each way") {
  for (CellType t : k3D) {
    INFO(to_string(t));
    const FaceTable& ft = outward_faces(t);
    CHECK(ft.count == side_count(t, 2));
    const Point3 c = centroid(t);
    std::map<std::pair<int, int>, int> directed;
    std::set<int> used;
    for (int f = 0; f < ft.count; ++f) {
      const int n = ft.size(f);
      // Every corner triple of the loop sees the centroid below it (the faces are planar).
      for (int k = 0; k < n; ++k)
        CHECK(kernel::orient3d(ref(t, ft.nodes[f][k]), ref(t, ft.nodes[f][(k + 1) % n]),
                               ref(t, ft.nodes[f][(k + 2) % n]), c) == Sign::Negative);
      for (int k = 0; k < n; ++k) {
        ++directed[{ft.nodes[f][k], ft.nodes[f][(k + 1) % n]}];
        used.insert(ft.nodes[f][k]);
      }
      if (n == 3) CHECK(ft.nodes[f][3] == -1);
    }
    CHECK(int(used.size()) == cell_node_count(t));
    CHECK(int(directed.size()) == 2 * side_count(t, 1));
    for (const auto& [e, n] : directed) {
      CHECK(n == 1);
      CHECK(directed.count({e.second, e.first}) == 1);
    }
  }
}

TEST_CASE("corner tetrahedra are positive on the reference cell, one per corner") {
  for (CellType t : k3D) {
    INFO(to_string(t));
    const CornerTetrahedra& ct = corner_tetrahedra(t);
    std::set<int> apex;
    for (int k = 0; k < ct.count; ++k) {
      const int* q = ct.tets[k];
      CHECK(kernel::orient3d(ref(t, q[0]), ref(t, q[1]), ref(t, q[2]), ref(t, q[3])) == Sign::Positive);
      // The other three are edge neighbours of the first.
      for (int j = 1; j < 4; ++j) CHECK(edge_between(t, q[0], q[j]) >= 0);
      apex.insert(q[0]);
    }
    // One per corner, except the tetrahedron (itself) and the pyramid (its apex has four
    // neighbours: the base corners' tetrahedra cover it).
    const int expected = t == CellType::Tetrahedron ? 1 : t == CellType::Pyramid ? 4 : cell_node_count(t);
    CHECK(int(apex.size()) == expected);
    CHECK(ct.count == expected);
  }
}

TEST_CASE("the volume split of each type adds up to the reference cell's volume") {
  const std::map<CellType, double> volume = {
      {CellType::Tetrahedron, 1.0 / 6}, {CellType::Hexahedron, 1.0}, {CellType::Prism, 0.5}, {CellType::Pyramid, 4.0 / 3}};
  for (CellType t : k3D) {
    INFO(to_string(t));
    const VolumeTetrahedra& vt = volume_tetrahedra(t);
    double sum = 0;
    for (int k = 0; k < vt.count; ++k) {
      const int* q = vt.tets[k];
      CHECK(kernel::orient3d(ref(t, q[0]), ref(t, q[1]), ref(t, q[2]), ref(t, q[3])) == Sign::Positive);
      sum += kernel::tetrahedron_volume_inexact(ref(t, q[0]), ref(t, q[1]), ref(t, q[2]), ref(t, q[3]));
    }
    CHECK(sum == Approx(volume.at(t)).epsilon(1e-14));
  }
}

TEST_CASE("the hexahedron and quadrangle bit orders are Gmsh's corners at x + 2y + 4z") {
  for (int b = 0; b < 8; ++b) {
    const Point3 p = ref(CellType::Hexahedron, kHexCornerOfBits[std::size_t(b)]);
    CHECK(p.x == double(b & 1));
    CHECK(p.y == double((b >> 1) & 1));
    CHECK(p.z == double((b >> 2) & 1));
    CHECK(kHexCornerOfBits[std::size_t(kHexCornerOfBits[std::size_t(b)])] == b);
  }
  for (int b = 0; b < 4; ++b) {
    const Point3 p = ref(CellType::Quadrangle, kQuadCornerOfBits[std::size_t(b)]);
    CHECK(p.x == double(b & 1));
    CHECK(p.y == double((b >> 1) & 1));
  }
}

TEST_CASE("cell type numbers of Gmsh and VTK go both ways") {
  for (int i = 0; i < kCellTypeCount; ++i) {
    const CellType t = CellType(i);
    CellType back{};
    REQUIRE(from_gmsh_type(gmsh_type(t), back));
    CHECK(back == t);
    REQUIRE(from_vtk_type(vtk_type(t), back));
    CHECK(back == t);
  }
  CellType none{};
  CHECK_FALSE(from_gmsh_type(11, none));  // second-order tetrahedron
  CHECK_FALSE(from_vtk_type(42, none));
}
