#pragma once
// Meshes the VTU and VTK tests share: the reference mesh of tests/data/vtu/make_data.py (one
// cell of every type, groups with names that need escaping), a small hexahedral box, and a
// RapidCheck generator of any valid mesh.
#include <rapidcheck.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dfnkit/io/mesh.h"

namespace dfn::test_vtu {

using namespace dfn::io;

inline Mesh canonical(Mesh m) {
  if (std::all_of(m.cell_coarse_id.begin(), m.cell_coarse_id.end(), [](std::int64_t v) { return v == -1; }))
    m.cell_coarse_id.clear();
  return m;
}

// The mesh of make_data.py: one cell of every type, Gmsh node order.
inline Mesh reference_mesh(bool with_tags = true, bool with_groups = true) {
  Mesh m;
  m.nodes = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1},
             {1, 1, 1}, {0, 1, 1}, {2, 0, 0}, {2, 0, 1}, {0.5, 0.5, -1}, {0.1, 1.0 / 3.0, 2.5}};
  struct C {
    CellType t;
    std::vector<std::int64_t> n;
  };
  const std::vector<C> cells = {
      {CellType::Hexahedron, {0, 1, 2, 3, 4, 5, 6, 7}}, {CellType::Prism, {1, 8, 2, 5, 9, 6}},
      {CellType::Pyramid, {0, 3, 2, 1, 10}},           {CellType::Tetrahedron, {4, 5, 7, 11}},
      {CellType::Triangle, {4, 5, 6}},                 {CellType::Quadrangle, {0, 1, 5, 4}},
      {CellType::Line, {0, 8}},                        {CellType::Point, {11}},
  };
  const int physical[] = {1, 1, 2, 2, 10, 11, 20, 0};
  const int entity[] = {5, 6, 7, 8, 9, 10, 11, 12};
  const std::int64_t coarse[] = {0, 0, 1, 2, -1, -1, -1, -1};
  for (std::size_t c = 0; c < cells.size(); ++c)
    m.add_cell(cells[c].t, cells[c].n.data(), physical[c], entity[c], with_tags ? std::int64_t(10 + c) : -1, coarse[c]);
  if (with_tags)
    for (std::size_t i = 0; i < m.nodes.size(); ++i) m.node_tags.push_back(std::int64_t(101 + i));
  if (with_groups)
    m.physical_groups = {{3, 1, "matrix"},
                         {3, 2, "inclusion & <core> \"q\" 'a'"},
                         {2, 10, "fracture_1"},
                         {2, 11, "domain boundary\twith\ttabs\nand a newline"},
                         {1, 20, "fracture_1_boundary"},
                         {0, 99, "an empty group, \xC3\xA9t\xC3\xA9"}};
  return m;
}

// A box of nx*ny*nz hexahedra (the benchmark's shape, small).
inline Mesh box_mesh(int nx, int ny, int nz) {
  Mesh m;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.nodes.push_back({i * 0.1, j / 3.0, k * 1e-3});
  auto id = [&](int i, int j, int k) { return std::int64_t(i + (nx + 1) * (j + (ny + 1) * k)); };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::int64_t n[8] = {id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                                   id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        m.add_cell(CellType::Hexahedron, n, 1, 1, -1, i + nx * (j + ny * k));
      }
  m.physical_groups = {{3, 1, "matrix"}};
  return m;
}

// RapidCheck generators.

inline rc::Gen<double> any_coordinate() {
  return rc::gen::oneOf(
      rc::gen::map(rc::gen::inRange(-8, 9), [](int k) { return double(k); }),
      rc::gen::map(rc::gen::arbitrary<std::uint64_t>(),
                   [](std::uint64_t bits) {
                     const double d = std::bit_cast<double>(bits);
                     return std::isfinite(d) ? d : 0.5;
                   }),
      rc::gen::element(-0.0, 0.1, 1.0 / 3.0, std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min(),
                       -std::numeric_limits<double>::min(), 1e300, -1e-300));
}

// Distinct positive tags, in random order.
inline std::vector<std::int64_t> distinct_tags(std::size_t n) {
  std::vector<std::int64_t> t;
  std::int64_t v = *rc::gen::element<std::int64_t>(1, 1000, std::int64_t(1) << 40);
  for (std::size_t i = 0; i < n; ++i) {
    t.push_back(v);
    v += *rc::gen::inRange<std::int64_t>(1, 5);
  }
  return t;
}

inline std::string group_name() {
  const std::string chars = "abcXYZ019 _-.&<>\"'\t\n/\xC3\xA9";
  const int len = *rc::gen::inRange(0, 12);
  std::string s;
  for (int i = 0; i < len; ++i) s += chars[std::size_t(*rc::gen::inRange<int>(0, int(chars.size())))];
  return s;
}

inline rc::Gen<Mesh> any_mesh() {
  return rc::gen::exec([] {
    Mesh m;
    const int n = *rc::gen::inRange(0, 25);
    for (int i = 0; i < n; ++i) m.nodes.push_back({*any_coordinate(), *any_coordinate(), *any_coordinate()});
    const int cells = n == 0 ? 0 : *rc::gen::inRange(0, 30);
    const bool coarse = *rc::gen::arbitrary<bool>();
    for (int c = 0; c < cells; ++c) {
      const CellType t = CellType(*rc::gen::inRange(0, kCellTypeCount));
      std::vector<std::int64_t> nodes;
      for (int k = 0; k < cell_node_count(t); ++k) nodes.push_back(*rc::gen::inRange<std::int64_t>(0, n));
      const int physical = *rc::gen::element(0, 1, 2, 7, 100, -3, std::numeric_limits<int>::max(), std::numeric_limits<int>::min());
      const int entity = *rc::gen::inRange(-5, 50);
      const std::int64_t cid = coarse ? *rc::gen::element<std::int64_t>(-1, 0, 1, 17, std::int64_t(1) << 50) : -1;
      m.add_cell(t, nodes.data(), physical, entity, -1, cid);
    }
    if (*rc::gen::arbitrary<bool>()) {
      m.cell_tags = distinct_tags(m.cell_count());
      std::vector<std::size_t> perm(m.cell_tags.size());
      for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
      // A shuffled order, so that tags are not monotone.
      for (std::size_t i = perm.size(); i > 1; --i) std::swap(m.cell_tags[i - 1], m.cell_tags[std::size_t(*rc::gen::inRange<std::size_t>(0, i))]);
    }
    if (*rc::gen::arbitrary<bool>()) m.node_tags = distinct_tags(m.node_count());
    std::set<std::pair<int, int>> used;
    const int groups = *rc::gen::inRange(0, 5);
    for (int g = 0; g < groups; ++g) {
      const int dim = *rc::gen::inRange(0, 4);
      const int tag = *rc::gen::element(1, 2, 7, 100, -3);
      if (used.insert({dim, tag}).second) m.physical_groups.push_back({dim, tag, group_name()});
    }
    return m;
  });
}

}  // namespace dfn::test_vtu
