// The side tables of the eight topologies (thesis 2.4.1, NeoPZ numbering).
#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "dfnkit/mesh/sides.h"

using namespace dfn;

namespace {
const CellType kAll[] = {CellType::Point,       CellType::Line,    CellType::Triangle,
                         CellType::Quadrangle, CellType::Tetrahedron, CellType::Pyramid,
                         CellType::Prism,       CellType::Hexahedron};
}

TEST_CASE("side counts are those of the thesis' Table 2.1") {
  // N(0) N(1) N(2) N(3) N
  const int expected[8][5] = {{1, 0, 0, 0, 1},  {2, 1, 0, 0, 3},  {3, 3, 1, 0, 7},
                              {4, 4, 1, 0, 9},  {4, 6, 4, 1, 15}, {5, 8, 5, 1, 19},
                              {6, 9, 5, 1, 21}, {8, 12, 6, 1, 27}};
  for (int i = 0; i < 8; ++i) {
    const CellType t = kAll[i];
    INFO(to_string(t));
    for (int d = 0; d < 4; ++d) CHECK(side_count(t, d) == expected[i][d]);
    CHECK(side_count(t) == expected[i][4]);
    CHECK(cell_node_count(t) == expected[i][0]);
    CHECK(side_dimension(t, side_count(t) - 1) == cell_dimension(t));
    CHECK(side_topology(t, side_count(t) - 1) == t);
  }
}

TEST_CASE("sides go from corners to edges to faces to the interior") {
  for (CellType t : kAll) {
    INFO(to_string(t));
    int previous = 0;
    for (int s = 0; s < side_count(t); ++s) {
      CHECK(side_dimension(t, s) >= previous);
      previous = side_dimension(t, s);
      const auto cs = side_corners(t, s);
      // A side's corner count follows from its topology.
      CHECK(int(cs.size()) == cell_node_count(side_topology(t, s)));
      std::set<int> distinct(cs.begin(), cs.end());
      CHECK(distinct.size() == cs.size());
      for (auto c : cs) CHECK(int(c) < cell_node_count(t));
    }
    for (int d = 0; d <= cell_dimension(t); ++d)
      for (int s = first_side(t, d); s < first_side(t, d) + side_count(t, d); ++s) CHECK(side_dimension(t, s) == d);
  }
}

TEST_CASE("NeoPZ numbering of a few sides, checked by hand") {
  auto corners = [](CellType t, int s) {
    auto cs = side_corners(t, s);
    return std::vector<int>(cs.begin(), cs.end());
  };
  CHECK(corners(CellType::Tetrahedron, 6) == std::vector<int>{2, 0});
  CHECK(corners(CellType::Tetrahedron, 12) == std::vector<int>{1, 2, 3});
  CHECK(corners(CellType::Pyramid, 16) == std::vector<int>{3, 2, 4});
  CHECK(corners(CellType::Prism, 18) == std::vector<int>{0, 2, 5, 3});
  CHECK(corners(CellType::Prism, 14) == std::vector<int>{5, 3});
  CHECK(corners(CellType::Hexahedron, 19) == std::vector<int>{7, 4});
  CHECK(corners(CellType::Hexahedron, 23) == std::vector<int>{3, 2, 6, 7});
  CHECK(corners(CellType::Quadrangle, 7) == std::vector<int>{3, 0});
  CHECK(edge_between(CellType::Hexahedron, 6, 2) == 14);
  CHECK(edge_between(CellType::Hexahedron, 0, 6) == -1);
}

TEST_CASE("faces of every volume are closed: Euler's formula and each edge in two faces") {
  for (CellType t : {CellType::Tetrahedron, CellType::Pyramid, CellType::Prism, CellType::Hexahedron}) {
    INFO(to_string(t));
    CHECK(side_count(t, 0) - side_count(t, 1) + side_count(t, 2) == 2);
    std::map<int, int> uses;
    for (int f = first_side(t, 2); f < first_side(t, 3); ++f) {
      auto cs = side_corners(t, f);
      for (std::size_t k = 0; k < cs.size(); ++k) {
        const int e = edge_between(t, cs[k], cs[(k + 1) % cs.size()]);
        REQUIRE(e >= 0);
        ++uses[e];
      }
    }
    CHECK(int(uses.size()) == side_count(t, 1));
    for (auto [e, n] : uses) CHECK(n == 2);
  }
}

TEST_CASE("outward flags make every face loop outward-consistent") {
  // Hand-computed for the hexahedron and the tetrahedron from the reference coordinates.
  const bool hex[6] = {false, true, true, false, false, true};
  for (int j = 0; j < 6; ++j) CHECK(face_points_outward(CellType::Hexahedron, 20 + j) == hex[j]);
  const bool tet[4] = {false, true, true, false};
  for (int j = 0; j < 4; ++j) CHECK(face_points_outward(CellType::Tetrahedron, 10 + j) == tet[j]);
  // Independent of the flags' derivation: outward loops of a closed surface run along each
  // edge once in each direction.
  for (CellType t : {CellType::Tetrahedron, CellType::Pyramid, CellType::Prism, CellType::Hexahedron}) {
    INFO(to_string(t));
    std::map<std::pair<int, int>, int> directed;
    for (int f = first_side(t, 2); f < first_side(t, 3); ++f) {
      auto cs = side_corners(t, f);
      std::vector<int> loop(cs.begin(), cs.end());
      if (!face_points_outward(t, f)) std::reverse(loop.begin(), loop.end());
      for (std::size_t k = 0; k < loop.size(); ++k) ++directed[{loop[k], loop[(k + 1) % loop.size()]}];
    }
    for (auto [e, n] : directed) {
      CHECK(n == 1);
      CHECK(directed.count({e.second, e.first}) == 1);
    }
  }
  CHECK_THROWS(face_points_outward(CellType::Hexahedron, 8));
  CHECK_THROWS(side_corners(CellType::Triangle, 7));
}
