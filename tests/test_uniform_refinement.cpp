// Tests of uniform_refinement.h (refine_uniformly) and coarse_mesh.h (prepare_coarse_mesh).
// Expected values are computed independently of the refinement code: closed-form counts,
// node counts from the parent mesh's own edges/faces (tables written here from Gmsh's
// numbering), volumes summed in exact rationals (support/exact_reference.h, GMP), and
// orientation with the reference orient3d (GMP, not the kernel).

#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "dfnkit/io/box.h"
#include "dfnkit/io/mesh.h"
#include "dfnkit/io/mesh_check.h"
#include "dfnkit/io/msh.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/mesher/coarse_mesh.h"
#include "dfnkit/mesher/uniform_refinement.h"
#include "support/exact_reference.h"

using namespace dfn::io;
using dfn::kernel::InputError;
using dfn::mesher::CoarseMesh;
using dfn::mesher::prepare_coarse_mesh;
using dfn::mesher::refine_uniformly;
namespace ref = dfn::reference;
using Q = ref::Q;
using Catch::Matchers::Contains;

namespace {

constexpr CellType kBoxTypes[4] = {CellType::Hexahedron, CellType::Tetrahedron, CellType::Prism,
                                   CellType::Pyramid};

// ---- Independent topology tables (Gmsh numbering) ------------------------------------

const std::vector<std::array<int, 2>>& edges_of(CellType t) {
  static const std::vector<std::array<int, 2>> line{{0, 1}};
  static const std::vector<std::array<int, 2>> tri{{0, 1}, {1, 2}, {2, 0}};
  static const std::vector<std::array<int, 2>> quad{{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  static const std::vector<std::array<int, 2>> tet{{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
  static const std::vector<std::array<int, 2>> hex{{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                                   {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  static const std::vector<std::array<int, 2>> prism{{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5},
                                                     {5, 3}, {0, 3}, {1, 4}, {2, 5}};
  static const std::vector<std::array<int, 2>> pyr{{0, 1}, {1, 2}, {2, 3}, {3, 0},
                                                   {0, 4}, {1, 4}, {2, 4}, {3, 4}};
  static const std::vector<std::array<int, 2>> none;
  switch (t) {
    case CellType::Line: return line;
    case CellType::Triangle: return tri;
    case CellType::Quadrangle: return quad;
    case CellType::Tetrahedron: return tet;
    case CellType::Hexahedron: return hex;
    case CellType::Prism: return prism;
    case CellType::Pyramid: return pyr;
    default: return none;
  }
}

const std::vector<std::vector<int>>& faces_of(CellType t) {
  static const std::vector<std::vector<int>> tet{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  static const std::vector<std::vector<int>> hex{{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                 {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  static const std::vector<std::vector<int>> prism{
      {0, 1, 2}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
  static const std::vector<std::vector<int>> pyramid{
      {0, 1, 2, 3}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  static const std::vector<std::vector<int>> none;
  switch (t) {
    case CellType::Tetrahedron: return tet;
    case CellType::Hexahedron: return hex;
    case CellType::Prism: return prism;
    case CellType::Pyramid: return pyramid;
    default: return none;
  }
}

// Corner tetrahedra (corner, then its edge neighbours in positive order).
const std::vector<std::array<int, 4>>& corner_tets_of(CellType t) {
  static const std::vector<std::array<int, 4>> tet{{0, 1, 2, 3}};
  static const std::vector<std::array<int, 4>> hex{{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                                   {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
  static const std::vector<std::array<int, 4>> prism{{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5},
                                                     {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}};
  static const std::vector<std::array<int, 4>> pyr{{0, 1, 3, 4}, {1, 2, 0, 4}, {2, 3, 1, 4}, {3, 0, 2, 4}};
  static const std::vector<std::array<int, 4>> none;
  switch (t) {
    case CellType::Tetrahedron: return tet;
    case CellType::Hexahedron: return hex;
    case CellType::Prism: return prism;
    case CellType::Pyramid: return pyr;
    default: return none;
  }
}

// Tetrahedra covering a cell with planar quadrilateral faces (signed: positive for a
// positively oriented cell).
const std::vector<std::array<int, 4>>& tet_split_of(CellType t) {
  static const std::vector<std::array<int, 4>> tet{{0, 1, 2, 3}};
  static const std::vector<std::array<int, 4>> hex{{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6},
                                                   {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
  static const std::vector<std::array<int, 4>> prism{{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}};
  static const std::vector<std::array<int, 4>> pyr{{0, 1, 2, 4}, {0, 2, 3, 4}};
  static const std::vector<std::array<int, 4>> none;
  switch (t) {
    case CellType::Tetrahedron: return tet;
    case CellType::Hexahedron: return hex;
    case CellType::Prism: return prism;
    case CellType::Pyramid: return pyr;
    default: return none;
  }
}

// Six times the signed volume of the 3D cells, exactly.
Q exact_total_volume6(const Mesh& m) {
  Q total = 0;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const std::int64_t* n = m.cell(c);
    auto P = [&](int k) { return ref::to_q(m.nodes[std::size_t(n[k])]); };
    for (const auto& q : tet_split_of(m.cell_types[c])) {
      const ref::QPoint a = P(q[0]);
      total += ref::dot(ref::cross(ref::sub(P(q[1]), a), ref::sub(P(q[2]), a)), ref::sub(P(q[3]), a));
    }
  }
  return total;
}
Q exact_total_volume(const Mesh& m) { return exact_total_volume6(m) / 6; }

bool positively_oriented(const Mesh& m, std::size_t c) {
  const std::int64_t* n = m.cell(c);
  for (const auto& q : corner_tets_of(m.cell_types[c]))
    if (ref::orient3d(m.nodes[std::size_t(n[q[0]])], m.nodes[std::size_t(n[q[1]])], m.nodes[std::size_t(n[q[2]])],
                      m.nodes[std::size_t(n[q[3]])]) <= 0)
      return false;
  return true;
}

using Key = std::vector<std::int64_t>;
Key sorted_key(const std::int64_t* n, const std::vector<int>& local) {
  Key k;
  for (int l : local) k.push_back(n[l]);
  std::sort(k.begin(), k.end());
  return k;
}
Key sorted_cell(const Mesh& m, std::size_t c) {
  Key k(m.cell(c), m.cell(c) + m.cell_size(c));
  std::sort(k.begin(), k.end());
  return k;
}

// Faces of 3D cells used exactly once (the domain boundary), as sorted node sets.
std::set<Key> boundary_faces(const Mesh& m) {
  std::map<Key, int> uses;
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    for (const auto& f : faces_of(m.cell_types[c])) ++uses[sorted_key(m.cell(c), f)];
  std::set<Key> out;
  for (const auto& [k, u] : uses)
    if (u == 1) out.insert(k);
  return out;
}

// Nodes one uniform step must add: one per distinct edge, per distinct quadrilateral (2D
// cell or face of a 3D cell) and per hexahedron.
std::size_t expected_new_nodes(const Mesh& m) {
  std::set<Key> edges, quads;
  std::size_t hexes = 0;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const CellType t = m.cell_types[c];
    for (const auto& e : edges_of(t)) edges.insert(sorted_key(m.cell(c), {e[0], e[1]}));
    if (t == CellType::Quadrangle) quads.insert(sorted_cell(m, c));
    for (const auto& f : faces_of(t))
      if (f.size() == 4) quads.insert(sorted_key(m.cell(c), f));
    hexes += t == CellType::Hexahedron;
  }
  return edges.size() + quads.size() + hexes;
}

std::map<CellType, std::size_t> count_types(const Mesh& m, int dim) {
  std::map<CellType, std::size_t> out;
  for (CellType t : m.cell_types)
    if (cell_dimension(t) == dim) ++out[t];
  return out;
}

// Children per type after one step, written from the patterns' definition.
std::map<CellType, std::size_t> expected_types_after(const std::map<CellType, std::size_t>& before) {
  std::map<CellType, std::size_t> out;
  for (const auto& [t, n] : before) {
    switch (t) {
      case CellType::Pyramid:
        out[CellType::Pyramid] += 6 * n;
        out[CellType::Tetrahedron] += 4 * n;
        break;
      case CellType::Line: out[t] += 2 * n; break;
      case CellType::Triangle:
      case CellType::Quadrangle: out[t] += 4 * n; break;
      case CellType::Point: out[t] += n; break;
      default: out[t] += 8 * n;
    }
  }
  return out;
}

// Everything a refined mesh must satisfy, compared with the mesh it came from.
void check_refinement(const Mesh& before, const Mesh& after, const std::vector<std::int64_t>& parent, int levels) {
  REQUIRE(after.is_valid());
  // Counts, level by level from the type counts alone.
  for (int dim = 0; dim <= 3; ++dim) {
    auto expect = count_types(before, dim);
    for (int l = 0; l < levels; ++l) expect = expected_types_after(expect);
    CHECK(count_types(after, dim) == expect);
  }
  // Volume: exact rationals for both.
  const Q v0 = exact_total_volume(before), v1 = exact_total_volume(after);
  CHECK(std::abs(v1.get_d() - v0.get_d()) <= 1e-12 * v0.get_d());
  // Orientation and conformity.
  std::size_t inverted = 0;
  for (std::size_t c = 0; c < after.cell_count(); ++c)
    if (cell_dimension(after.cell_types[c]) == 3 && !positively_oriented(after, c)) ++inverted;
  CHECK(inverted == 0);
  const MeshCheckReport r = check_mesh(after);
  INFO(format_report(r));
  CHECK(r.ok());
  CHECK(r.duplicate_nodes == 0);
  CHECK(r.overshared_faces == 0);
  CHECK(r.open_boundary_edges == 0);
  CHECK(r.unused_nodes == 0);
  // The first nodes are the input's.
  REQUIRE(after.node_count() >= before.node_count());
  CHECK(std::equal(before.nodes.begin(), before.nodes.end(), after.nodes.begin()));
  // Every 2D cell is a face of a 3D cell iff it was before; boundary 2D cells still tile
  // the boundary when they did.
  const std::set<Key> bf_before = boundary_faces(before), bf_after = boundary_faces(after);
  std::set<Key> faces2_before, faces2_after;
  for (std::size_t c = 0; c < before.cell_count(); ++c)
    if (cell_dimension(before.cell_types[c]) == 2) faces2_before.insert(sorted_cell(before, c));
  for (std::size_t c = 0; c < after.cell_count(); ++c)
    if (cell_dimension(after.cell_types[c]) == 2) faces2_after.insert(sorted_cell(after, c));
  if (faces2_before == bf_before) CHECK(faces2_after == bf_after);
  // Physical tags by group: 4^levels faces per face, 8^levels (or the pyramid recurrence)
  // volumes, same groups.
  CHECK(after.physical_groups == before.physical_groups);
  REQUIRE(parent.size() == after.cell_count());
  for (std::size_t c = 0; c < after.cell_count(); ++c) {
    REQUIRE(parent[c] >= 0);
    REQUIRE(std::size_t(parent[c]) < before.cell_count());
    CHECK(after.cell_physical[c] == before.cell_physical[std::size_t(parent[c])]);
    CHECK(cell_dimension(after.cell_types[c]) == cell_dimension(before.cell_types[std::size_t(parent[c])]));
  }
  // 2D children face the way their parent faces (outward normals stay outward).
  auto normal = [](const Mesh& m, std::size_t c) {
    const std::int64_t* n = m.cell(c);
    auto P = [&](int k) { return ref::to_q(m.nodes[std::size_t(n[k])]); };
    return m.cell_size(c) == 3 ? ref::cross(ref::sub(P(1), P(0)), ref::sub(P(2), P(0)))
                               : ref::cross(ref::sub(P(2), P(0)), ref::sub(P(3), P(1)));
  };
  std::size_t flipped = 0;
  for (std::size_t c = 0; c < after.cell_count(); ++c)
    if (cell_dimension(after.cell_types[c]) == 2 &&
        ref::sign(ref::dot(normal(after, c), normal(before, std::size_t(parent[c])))) <= 0)
      ++flipped;
  CHECK(flipped == 0);
  // Coarse ids: the refined 3D cells, numbered first to last; entity = coarse id + 1.
  REQUIRE(after.cell_coarse_id.size() == after.cell_count());
  std::int64_t next = 0;
  for (std::size_t c = 0; c < after.cell_count(); ++c) {
    if (cell_dimension(after.cell_types[c]) == 3) {
      CHECK(after.cell_coarse_id[c] == next);
      CHECK(after.cell_entity[c] == next + 1);
      ++next;
    } else {
      CHECK(after.cell_coarse_id[c] == -1);
    }
  }
}

Mesh make_box(CellType type, std::array<int, 3> cells, Point3 min = {0, 0, 0}, Point3 max = {2, 3, 1}) {
  BoxSpec s;
  s.min = min;
  s.max = max;
  s.cells = cells;
  s.type = type;
  return generate_box(s);
}

// Axis-aligned bounding box of a cell contains every node of another cell (a child must
// lie in its parent; box cells are convex and axis-aligned hexahedra tile them).
bool inside_bbox(const Mesh& outer, std::size_t oc, const Mesh& inner, std::size_t ic) {
  for (int a = 0; a < 3; ++a) {
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < outer.cell_size(oc); ++k) {
      lo = std::min(lo, outer.nodes[std::size_t(outer.cell(oc)[k])][a]);
      hi = std::max(hi, outer.nodes[std::size_t(outer.cell(oc)[k])][a]);
    }
    for (int k = 0; k < inner.cell_size(ic); ++k) {
      const double v = inner.nodes[std::size_t(inner.cell(ic)[k])][a];
      if (v < lo || v > hi) return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("children counts per type", "[uniform_refinement]") {
  CHECK(dfn::mesher::uniform_children_count(CellType::Point) == 1);
  CHECK(dfn::mesher::uniform_children_count(CellType::Line) == 2);
  CHECK(dfn::mesher::uniform_children_count(CellType::Triangle) == 4);
  CHECK(dfn::mesher::uniform_children_count(CellType::Quadrangle) == 4);
  CHECK(dfn::mesher::uniform_children_count(CellType::Tetrahedron) == 8);
  CHECK(dfn::mesher::uniform_children_count(CellType::Hexahedron) == 8);
  CHECK(dfn::mesher::uniform_children_count(CellType::Prism) == 8);
  CHECK(dfn::mesher::uniform_children_count(CellType::Pyramid) == 10);
}

TEST_CASE("boxes of each cell type refined 1 and 2 levels", "[uniform_refinement]") {
  const std::array<int, 3> n{2, 3, 1};
  for (CellType type : kBoxTypes) {
    const Mesh box = make_box(type, n);
    Mesh prev = box;
    for (int levels = 1; levels <= 2; ++levels) {
      INFO(to_string(type) << " box, " << levels << " level(s)");
      std::vector<std::int64_t> parent;
      const Mesh r = refine_uniformly(box, levels, &parent);
      check_refinement(box, r, parent, levels);
      // Nodes: the previous level's plus one per edge, quadrilateral and hexahedron of it.
      CHECK(r.node_count() == prev.node_count() + expected_new_nodes(prev));
      // Closed forms: level 1 is the doubled lattice for every box type (plus the pyramids'
      // lateral edge midpoints, 8 per hexahedral cell); hexahedra stay a lattice.
      const std::size_t cells = std::size_t(n[0] * n[1] * n[2]);
      if (levels == 1) {
        const std::size_t lattice = std::size_t((2 * n[0] + 1) * (2 * n[1] + 1) * (2 * n[2] + 1));
        CHECK(r.node_count() == lattice + (type == CellType::Pyramid ? 8 * cells : 0));
      } else if (type == CellType::Hexahedron) {
        CHECK(r.node_count() == std::size_t((4 * n[0] + 1) * (4 * n[1] + 1) * (4 * n[2] + 1)));
      }
      const std::size_t m = std::size_t(box_cells_per_hexahedron(type)) * cells;
      std::size_t n3 = 0;
      for (CellType t : r.cell_types) n3 += cell_dimension(t) == 3;
      if (type == CellType::Pyramid)  // P' = 6P, T' = 4P + 8T
        CHECK(n3 == (levels == 1 ? 10 * m : 36 * m + 56 * m));
      else
        CHECK(n3 == m * (levels == 1 ? 8 : 64));
      // Exact volume (integer box: every midpoint is dyadic).
      CHECK(exact_total_volume(r) == Q(6));
      // Boundary groups: 4^levels faces each, every node exactly on its side's plane.
      for (int s = 0; s < 6; ++s) {
        const int tag = box_side_physical_tag(BoxSide(s));
        const int axis = s / 2;
        const double plane = s % 2 ? (axis == 0 ? 2.0 : axis == 1 ? 3.0 : 1.0) : 0.0;
        std::size_t before = 0, after = 0;
        for (std::size_t c = 0; c < box.cell_count(); ++c) before += box.cell_physical[c] == tag;
        bool on_plane = true;
        for (std::size_t c = 0; c < r.cell_count(); ++c) {
          if (r.cell_physical[c] != tag) continue;
          ++after;
          CHECK(cell_dimension(r.cell_types[c]) == 2);
          for (int k = 0; k < r.cell_size(c); ++k) on_plane &= r.nodes[std::size_t(r.cell(c)[k])][axis] == plane;
        }
        CHECK(before > 0);
        CHECK(after == before * (levels == 1 ? 4 : 16));
        CHECK(on_plane);
      }
      // Each child lies in its parent.
      bool inside = true;
      for (std::size_t c = 0; c < r.cell_count(); ++c) inside &= inside_bbox(box, std::size_t(parent[c]), r, c);
      CHECK(inside);
      // The refined mesh is acceptable mesher input.
      const CoarseMesh cm = prepare_coarse_mesh(r);
      CHECK(cm.volume_cells.size() == n3);
      CHECK(cm.non_planar_faces == 0);
      prev = r;
    }
  }
}

TEST_CASE("refinement of a non-dyadic, sheared box keeps volume and orientation", "[uniform_refinement]") {
  // Shear with dyadic entries, det = 1.0625, applied to a box whose grid is not dyadic.
  for (CellType type : kBoxTypes) {
    INFO(to_string(type));
    Mesh box = make_box(type, {3, 2, 2}, {0.1, -0.3, 0.7}, {0.8, 0.4, 1.9});
    for (Point3& p : box.nodes) p = {p.x + 0.5 * p.y, p.y + 0.25 * p.z, 0.5 * p.x + p.z};
    std::vector<std::int64_t> parent;
    const Mesh r = refine_uniformly(box, 1, &parent);
    check_refinement(box, r, parent, 1);
  }
}

TEST_CASE("levels 0 is a copy, bad arguments are input errors", "[uniform_refinement]") {
  const Mesh box = make_box(CellType::Prism, {1, 1, 1});
  std::vector<std::int64_t> parent;
  CHECK(refine_uniformly(box, 0, &parent) == box);
  CHECK(parent.size() == box.cell_count());
  CHECK_THROWS_AS(refine_uniformly(box, -1), InputError);
  CHECK_THROWS_WITH(refine_uniformly(box, 12), Contains("more than"));
  Mesh bad = box;
  bad.cell_nodes[0] = 999;
  CHECK_THROWS_WITH(refine_uniformly(bad, 1), Contains("not valid"));
}

TEST_CASE("tetrahedron: the inner octahedron is split along its shortest diagonal", "[uniform_refinement]") {
  auto single = [](std::array<Point3, 4> p) {
    Mesh m;
    m.nodes.assign(p.begin(), p.end());
    const std::int64_t n[4] = {0, 1, 2, 3};
    m.add_cell(CellType::Tetrahedron, n, 1, 1);
    return m;
  };
  auto mid = [](Point3 a, Point3 b) { return Point3{(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2}; };
  // |m03 - m12|^2 = 4 < 5 = the other two.
  const std::array<Point3, 4> p{Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{1, 1, 4}};
  // |m02 - m13|^2 = |m03 - m12|^2 = 8 < 24: the tie goes to m02-m13.
  const std::array<Point3, 4> k{Point3{0, 0, 0}, Point3{4, 0, 0}, Point3{4, 4, 0}, Point3{4, 4, 4}};
  // |m03 - m12|^2 is shorter than |m02 - m13|^2 by e^2 = 2^-60 (invisible in doubles at
  // lengths near 1), and both are shorter than |m01 - m23|^2: only an exact decision sees it.
  const double e = std::ldexp(1.0, -30);
  const std::array<Point3, 4> thin{Point3{0, 0, 0}, Point3{e, 0, 0}, Point3{e, 1, 0}, Point3{2 * e, 1, 1}};
  // Here |m02 - m13|^2 - |m03 - m12|^2 = 4 (1 - 1 + e^2): the terms cancel in doubles.
  const std::array<Point3, 4> cancel{Point3{0, 0, 0}, Point3{-1, 1 - e, 0}, Point3{1, 1 + e, -1},
                                     Point3{0, 0, -1}};
  for (const auto& [corners, d0, d1] :
       {std::tuple{p, std::array{0, 3}, std::array{1, 2}}, std::tuple{k, std::array{0, 2}, std::array{1, 3}},
        std::tuple{thin, std::array{0, 3}, std::array{1, 2}},
        std::tuple{cancel, std::array{0, 3}, std::array{1, 2}}}) {
    const Mesh m = single(corners);
    const Mesh r = refine_uniformly(m, 1);
    REQUIRE(r.cell_count() == 8);
    const Point3 a = mid(corners[std::size_t(d0[0])], corners[std::size_t(d0[1])]);
    const Point3 b = mid(corners[std::size_t(d1[0])], corners[std::size_t(d1[1])]);
    int inner = 0;
    for (std::size_t c = 0; c < 8; ++c) {
      bool has_corner = false, has_a = false, has_b = false;
      for (int q = 0; q < 4; ++q) {
        const std::int64_t v = r.cell(c)[q];
        has_corner |= v < 4;
        has_a |= r.nodes[std::size_t(v)] == a;
        has_b |= r.nodes[std::size_t(v)] == b;
      }
      if (!has_corner) {
        ++inner;
        CHECK(has_a);
        CHECK(has_b);
      }
      CHECK(positively_oriented(r, c));
    }
    CHECK(inner == 4);
    CHECK(exact_total_volume(r) == exact_total_volume(m));
  }
}

TEST_CASE("node tags are extended above the largest input tag", "[uniform_refinement]") {
  Mesh box = make_box(CellType::Hexahedron, {1, 1, 1});
  box.node_tags.clear();
  for (std::size_t i = 0; i < box.node_count(); ++i) box.node_tags.push_back(std::int64_t(100 - i));
  const Mesh r = refine_uniformly(box, 1);
  REQUIRE(r.node_tags.size() == 27);
  for (std::size_t i = 0; i < 8; ++i) CHECK(r.node_tags[i] == std::int64_t(100 - i));
  for (std::size_t i = 8; i < 27; ++i) CHECK(r.node_tags[i] == std::int64_t(101 + i - 8));
}

TEST_CASE("benchmark coarse meshes refined once", "[uniform_refinement]") {
  const std::string dir = std::string(DFNKIT_TEST_DATA) + "/dfnmesh/examples/flemisch_benchmark/";
  for (const char* name : {"fl_case1.msh", "fl_case2.msh", "fl_case3.msh", "fl_case4_coarse.msh"}) {
    INFO(name);
    const Mesh coarse = read_msh(dir + name);
    const CoarseMesh cm = prepare_coarse_mesh(coarse);
    CHECK(!cm.volume_cells.empty());
    std::vector<std::int64_t> parent;
    const Mesh r = refine_uniformly(coarse, 1, &parent);
    check_refinement(coarse, r, parent, 1);
    CHECK(r.node_count() == coarse.node_count() + expected_new_nodes(coarse));
    // Every refined 2D cell is a face of a refined 3D cell iff its parent was.
    std::set<Key> faces3;
    for (std::size_t c = 0; c < r.cell_count(); ++c)
      for (const auto& f : faces_of(r.cell_types[c])) faces3.insert(sorted_key(r.cell(c), f));
    const CoarseMesh rm = prepare_coarse_mesh(r);
    CHECK(rm.boundary_cells.size() == 4 * cm.boundary_cells.size());
    CHECK(rm.volume_groups == cm.volume_groups);
    CHECK(rm.boundary_groups == cm.boundary_groups);
    for (std::int64_t c : rm.boundary_cells) CHECK(faces3.count(sorted_cell(r, std::size_t(c))) == 1);
  }
}

TEST_CASE("fl_case1: volume and boundary groups are named", "[coarse_mesh]") {
  const Mesh coarse =
      read_msh(std::string(DFNKIT_TEST_DATA) + "/dfnmesh/examples/flemisch_benchmark/fl_case1.msh");
  const CoarseMesh cm = prepare_coarse_mesh(coarse);
  CHECK(cm.volume_cells.size() == count_types(coarse, 3)[CellType::Hexahedron]);
  std::set<std::string> vnames, bnames;
  for (const auto& g : cm.volume_groups) vnames.insert(g.name);
  for (const auto& g : cm.boundary_groups) bnames.insert(g.name);
  CHECK(vnames == std::set<std::string>{"k33", "k31"});
  CHECK(bnames == std::set<std::string>{"inlet", "outlet", "noflux"});
  CHECK(exact_total_volume(coarse).get_d() == Approx(1e6).epsilon(1e-12));
}

TEST_CASE("prepare_coarse_mesh accepts boxes and reports their parts", "[coarse_mesh]") {
  for (CellType type : kBoxTypes) {
    INFO(to_string(type));
    const Mesh box = make_box(type, {2, 1, 1});
    const CoarseMesh cm = prepare_coarse_mesh(box);
    const std::size_t m = std::size_t(2 * box_cells_per_hexahedron(type));
    REQUIRE(cm.volume_cells.size() == m);
    for (std::size_t e = 0; e < m; ++e) CHECK(cm.volume_cells[e] == std::int64_t(e));
    // Boundary faces: 2 x-sides of 1 quad, y and z sides of 2 quads each: 10 quads, each
    // split in two for tetrahedra (and for prisms on the z sides).
    const std::size_t expect = type == CellType::Tetrahedron ? 20 : type == CellType::Prism ? 14 : 10;
    CHECK(cm.boundary_cells.size() == expect);
    REQUIRE(cm.volume_groups.size() == 1);
    CHECK(cm.volume_groups[0] == PhysicalGroup{3, kBoxMatrixTag, "matrix"});
    REQUIRE(cm.boundary_groups.size() == 6);
    CHECK(cm.boundary_groups[0].name == "xmin");
    CHECK(cm.boundary_groups[5].name == "zmax");
    CHECK(cm.non_planar_faces == 0);
    CHECK(cm.mesh == box);
  }
}

TEST_CASE("prepare_coarse_mesh rejects bad coarse meshes, naming the cell", "[coarse_mesh]") {
  SECTION("inverted hexahedron (two nodes swapped)") {
    Mesh box = make_box(CellType::Hexahedron, {2, 1, 1}, {0, 0, 0}, {2, 1, 1});
    std::swap(box.cell_nodes[std::size_t(box.cell_offsets[1]) + 1], box.cell_nodes[std::size_t(box.cell_offsets[1]) + 3]);
    CHECK_THROWS_AS(prepare_coarse_mesh(box), InputError);
    CHECK_THROWS_WITH(prepare_coarse_mesh(box), Contains("hexahedron 2 (cell index 1)") && Contains("inverted"));
  }
  SECTION("only 2D cells") {
    Mesh m;
    m.nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    const std::int64_t a[3] = {0, 1, 2}, b[3] = {1, 3, 2};
    m.add_cell(CellType::Triangle, a, 2);
    m.add_cell(CellType::Triangle, b, 2);
    CHECK_THROWS_WITH(prepare_coarse_mesh(m), Contains("no 3D cell"));
  }
  SECTION("two hexahedra overlapping through an overshared face") {
    // Two stacked cubes, and a third hexahedron on the upper one's bottom face, half as
    // tall: that face belongs to three cells.
    Mesh m = make_box(CellType::Hexahedron, {1, 1, 2}, {0, 0, 0}, {1, 1, 2});
    const std::int64_t* upper = m.cell(1);
    std::int64_t third[8];
    for (int k = 0; k < 4; ++k) third[k] = upper[k];
    for (int k = 4; k < 8; ++k) {
      const Point3 p = m.nodes[std::size_t(upper[k])];
      m.nodes.push_back({p.x, p.y, 1.5});
      third[k] = std::int64_t(m.nodes.size()) - 1;
    }
    m.add_cell(CellType::Hexahedron, third, 1, 99);
    CHECK_THROWS_WITH(prepare_coarse_mesh(m), Contains("shared by 3 cells") && Contains("(cell index 0)") &&
                                                   Contains("(cell index 1)") &&
                                                   Contains("(cell index " + std::to_string(m.cell_count() - 1) + ")"));
  }
  SECTION("a 2D cell that is not a face") {
    Mesh m = make_box(CellType::Tetrahedron, {1, 1, 1});
    const std::int64_t t[3] = {0, 3, 5};  // across the cube, not a face of the Kuhn split
    m.add_cell(CellType::Triangle, t, 42);
    CHECK_THROWS_WITH(prepare_coarse_mesh(m), Contains("triangle " + std::to_string(m.cell_count())) &&
                                                  Contains("not a face"));
  }
  SECTION("duplicate nodes: two cubes that touch without sharing nodes") {
    Mesh a = make_box(CellType::Hexahedron, {1, 1, 1}, {0, 0, 0}, {1, 1, 1});
    a.cell_types.resize(1);  // keep the cube only (its boundary faces go)
    a.cell_offsets.resize(2);
    a.cell_nodes.resize(8);
    a.cell_physical.resize(1);
    a.cell_entity.resize(1);
    a.cell_coarse_id.resize(1);
    const std::size_t base = a.node_count();
    std::int64_t second[8];
    for (int k = 0; k < 8; ++k) {
      const Point3 p = a.nodes[std::size_t(a.cell(0)[k])];
      a.nodes.push_back({p.x + 1, p.y, p.z});
      second[k] = std::int64_t(base) + k;
    }
    a.add_cell(CellType::Hexahedron, second, 1, 2, -1, 1);
    CHECK_THROWS_WITH(prepare_coarse_mesh(a), Contains("duplicate node"));
  }
}

TEST_CASE("prepare_coarse_mesh counts non-planar faces as warnings", "[coarse_mesh]") {
  Mesh m = make_box(CellType::Hexahedron, {1, 1, 1}, {0, 0, 0}, {1, 1, 1});
  // Move the top corner (1, 1, 1) outwards along the diagonal: its three faces bend.
  for (Point3& p : m.nodes)
    if (p == Point3{1, 1, 1}) p = {1.25, 1.25, 1.25};
  const CoarseMesh cm = prepare_coarse_mesh(m);
  CHECK(cm.non_planar_faces == 3);
  CHECK(cm.warnings.size() == 3);
  CHECK_THAT(cm.warnings[0], Contains("hexahedron 1") && Contains("not planar"));
}

TEST_CASE("property: sheared integer boxes refine with exact volume", "[uniform_refinement][property]") {
  rc::prop("refined once, every child positive and the volume exact", [] {
    const CellType type = *rc::gen::elementOf(std::vector<CellType>(std::begin(kBoxTypes), std::end(kBoxTypes)));
    const int nx = *rc::gen::inRange(1, 3), ny = *rc::gen::inRange(1, 3), nz = *rc::gen::inRange(1, 3);
    // A unimodular-ish integer shear (upper triangular, det 1) keeps everything dyadic.
    const int s01 = *rc::gen::inRange(-2, 3), s02 = *rc::gen::inRange(-2, 3), s12 = *rc::gen::inRange(-2, 3);
    Mesh box = make_box(type, {nx, ny, nz}, {0, 0, 0}, {double(nx), double(ny), double(nz)});
    for (Point3& p : box.nodes) p = {p.x + s01 * p.y + s02 * p.z, p.y + s12 * p.z, p.z};
    const Mesh r = refine_uniformly(box, 1);
    for (std::size_t c = 0; c < r.cell_count(); ++c)
      if (cell_dimension(r.cell_types[c]) == 3) RC_ASSERT(positively_oriented(r, c));
    RC_ASSERT(exact_total_volume(r) == Q(nx * ny * nz));
    RC_ASSERT(check_mesh(r).ok());
  });
}

TEST_CASE("fl_case4.json's PZGenGrid box with its PreRefine 1", "[uniform_refinement]") {
  // The values of fl_case4.json's PZGenGrid block (minX, maxX, MMeshType, Nels).
  const BoxSpec s = box_from_pzgengrid({-500, 100, -100}, {350, 1500, 500}, PzGenGridExtent::Endpoint,
                                       "EHexahedral", {5, 5, 5});
  const Mesh box = generate_box(s);
  std::vector<std::int64_t> parent;
  const Mesh r = refine_uniformly(box, 1, &parent);
  check_refinement(box, r, parent, 1);
  CHECK(count_types(r, 3)[CellType::Hexahedron] == 1000);
  CHECK(r.node_count() == 11 * 11 * 11);
  CHECK(exact_total_volume(r) == Q(850) * 1400 * 600);
}
