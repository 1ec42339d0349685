// Tests of box.h: the box generator (numbering, exact tiling, conformity, orientation,
// boundary groups) and the PZGenGrid mapping. Volumes and areas are summed in exact rationals
// (GMP, support/exact_reference.h); orientation uses the kernel's exact orient3d. The checks
// are written from box.h's documented contract, not from the generator's tables.

#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "dfnkit/io/box.h"
#include "dfnkit/io/mesh.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::io;
using dfn::kernel::InputError;
using dfn::kernel::Sign;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;
using Q = ref::Q;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

constexpr CellType kBoxTypes[4] = {CellType::Hexahedron, CellType::Tetrahedron, CellType::Prism,
                                   CellType::Pyramid};

std::string describe(const BoxSpec& s) {
  std::ostringstream os;
  os.precision(17);
  os << to_string(s.type) << " box [" << s.min.x << ", " << s.max.x << "] x [" << s.min.y << ", "
     << s.max.y << "] x [" << s.min.z << ", " << s.max.z << "], cells " << s.cells[0] << 'x'
     << s.cells[1] << 'x' << s.cells[2] << (s.boundary_faces ? ", with" : ", without")
     << " boundary faces";
  return os.str();
}

// Faces of each 3D type in Gmsh's local numbering (node sets only matter here).
const std::vector<std::vector<int>>& faces_of(CellType t) {
  static const std::vector<std::vector<int>> tet{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  static const std::vector<std::vector<int>> hex{{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                 {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  static const std::vector<std::vector<int>> prism{
      {0, 1, 2}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
  static const std::vector<std::vector<int>> pyramid{
      {0, 1, 2, 3}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  switch (t) {
    case CellType::Tetrahedron: return tet;
    case CellType::Hexahedron: return hex;
    case CellType::Prism: return prism;
    default: return pyramid;
  }
}

// A fixed decomposition into tetrahedra that are all positive when the cell is (for hexahedra
// along Gmsh nodes 0 -> 6, whose ring is 1, 2, 3, 7, 4, 5). Exact volume for planar faces.
const std::vector<std::array<int, 4>>& tets_of(CellType t) {
  static const std::vector<std::array<int, 4>> tet{{0, 1, 2, 3}};
  static const std::vector<std::array<int, 4>> hex{{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6},
                                                   {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
  static const std::vector<std::array<int, 4>> prism{{0, 1, 2, 5}, {0, 1, 5, 4}, {0, 4, 5, 3}};
  static const std::vector<std::array<int, 4>> pyramid{{0, 1, 2, 4}, {0, 2, 3, 4}};
  switch (t) {
    case CellType::Tetrahedron: return tet;
    case CellType::Hexahedron: return hex;
    case CellType::Prism: return prism;
    default: return pyramid;
  }
}

// The corner tetrahedra (a node and its three neighbours, right-handed) of Gmsh's positive
// hexahedron, prism and pyramid (the pyramid's base corners; its apex is covered by tets_of).
const std::vector<std::array<int, 4>>& corners_of(CellType t) {
  static const std::vector<std::array<int, 4>> tet{{0, 1, 2, 3}};
  static const std::vector<std::array<int, 4>> hex{{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6},
                                                   {3, 0, 2, 7}, {4, 7, 5, 0}, {5, 4, 6, 1},
                                                   {6, 5, 7, 2}, {7, 6, 4, 3}};
  static const std::vector<std::array<int, 4>> prism{{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5},
                                                     {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}};
  static const std::vector<std::array<int, 4>> pyramid{
      {0, 1, 3, 4}, {1, 2, 0, 4}, {2, 3, 1, 4}, {3, 0, 2, 4}};
  switch (t) {
    case CellType::Tetrahedron: return tet;
    case CellType::Hexahedron: return hex;
    case CellType::Prism: return prism;
    default: return pyramid;
  }
}

using FaceKey = std::array<std::int64_t, 4>;

FaceKey face_key(const std::int64_t* n, int count) {
  FaceKey k{-1, -1, -1, -1};
  std::copy(n, n + count, k.begin());
  std::sort(k.begin(), k.end());
  return k;
}

ref::QPoint qnode(const Mesh& m, std::int64_t i) { return ref::to_q(m.nodes[std::size_t(i)]); }

// 6 x the signed volume of tetrahedron (a, b, c, d), exactly.
Q six_volume(const Mesh& m, std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
  const ref::QPoint pa = qnode(m, a);
  return ref::dot(ref::cross(ref::sub(qnode(m, b), pa), ref::sub(qnode(m, c), pa)),
                  ref::sub(qnode(m, d), pa));
}

Q six_volume(const Mesh& m, std::size_t c) {
  const std::int64_t* n = m.cell(c);
  Q v = 0;
  for (const auto& t : tets_of(m.cell_types[c]))
    v += six_volume(m, n[t[0]], n[t[1]], n[t[2]], n[t[3]]);
  return v;
}

// The documented grid coordinate i of n along [lo, hi].
double grid_coordinate(double lo, double hi, int i, int n) {
  return i == n ? hi : lo + ((hi - lo) * i) / n;
}

// Side (0..5, BoxSide order) on which all the points lie, exactly; -1 if none.
int side_of(const Mesh& m, const std::int64_t* n, int count, const BoxSpec& s) {
  for (int a = 0; a < 3; ++a)
    for (int hi = 0; hi < 2; ++hi) {
      const double bound = hi ? s.max[a] : s.min[a];
      bool all = true;
      for (int t = 0; t < count; ++t) all = all && m.nodes[std::size_t(n[t])][a] == bound;
      if (all) return 2 * a + hi;
    }
  return -1;
}

// Checks everything box.h documents about generate_box(spec); returns "" or what is wrong.
std::string verify_box(const BoxSpec& s, const Mesh& m) {
  std::string why;
  if (!m.is_valid(&why)) return "Mesh::is_valid: " + why;
  const std::int64_t N[3] = {s.cells[0], s.cells[1], s.cells[2]};
  const std::int64_t sx = N[0] + 1, sy = N[1] + 1, sxy = sx * sy;
  const std::int64_t n_grid = sxy * (N[2] + 1), n_hex = N[0] * N[1] * N[2];
  const bool pyr = s.type == CellType::Pyramid;
  const int per = box_cells_per_hexahedron(s.type);
  const std::int64_t n3 = n_hex * per;
  auto fail = [&](const std::string& w) { return describe(s) + ": " + w; };

  // Counts.
  if (per != (s.type == CellType::Hexahedron ? 1 : s.type == CellType::Prism ? 2 : 6))
    return fail("box_cells_per_hexahedron");
  if (std::int64_t(m.node_count()) != n_grid + (pyr ? n_hex : 0)) return fail("node count");
  std::int64_t n2 = 0;
  auto split_side = [&](int side) {
    return s.type == CellType::Tetrahedron || (s.type == CellType::Prism && side / 2 == 2);
  };
  if (s.boundary_faces)
    for (int side = 0; side < 6; ++side) {
      const int a = side / 2;
      n2 += N[(a + 1) % 3] * N[(a + 2) % 3] * (split_side(side) ? 2 : 1);
    }
  if (std::int64_t(m.cell_count()) != n3 + n2) return fail("cell count");
  if (!m.node_tags.empty() || !m.cell_tags.empty()) return fail("tags are not implicit");
  if (m.cell_coarse_id.size() != m.cell_count()) return fail("cell_coarse_id not sized");

  // Groups.
  std::vector<PhysicalGroup> groups{{3, 1, "matrix"}};
  if (s.boundary_faces)
    for (int side = 0; side < 6; ++side) groups.push_back({2, 2 + side, to_string(BoxSide(side))});
  if (m.physical_groups != groups) return fail("physical groups");

  // Grid nodes: the numbering formula and the documented coordinates.
  std::vector<double> xs[3];
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i <= N[a]; ++i)
      xs[a].push_back(grid_coordinate(s.min[a], s.max[a], i, int(N[a])));
  for (std::int64_t k = 0; k <= N[2]; ++k)
    for (std::int64_t j = 0; j <= N[1]; ++j)
      for (std::int64_t i = 0; i <= N[0]; ++i) {
        const Point3& p = m.nodes[std::size_t(i + sx * (j + sy * k))];
        if (!(p == Point3{xs[0][i], xs[1][j], xs[2][k]}))
          return fail("grid node (" + std::to_string(i) + "," + std::to_string(j) + "," +
                      std::to_string(k) + ") misplaced");
      }
  for (int a = 0; a < 3; ++a)
    if (xs[a].front() != s.min[a] || xs[a].back() != s.max[a]) return fail("grid ends");
  // Pyramid centres strictly inside their cells.
  if (pyr)
    for (std::int64_t h = 0; h < n_hex; ++h) {
      const std::int64_t idx[3] = {h % N[0], (h / N[0]) % N[1], h / (N[0] * N[1])};
      const Point3& c = m.nodes[std::size_t(n_grid + h)];
      for (int a = 0; a < 3; ++a)
        if (!(xs[a][idx[a]] < c[a] && c[a] < xs[a][idx[a] + 1]))
          return fail("centre node of cell " + std::to_string(h) + " not inside");
    }
  // No two nodes equal.
  {
    std::vector<Point3> sorted = m.nodes;
    std::sort(sorted.begin(), sorted.end(), [](const Point3& p, const Point3& q) {
      return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
    });
    for (std::size_t i = 1; i < sorted.size(); ++i)
      if (sorted[i] == sorted[i - 1]) return fail("two nodes are equal");
  }

  // 3D cells: data, numbering, orientation, volumes.
  Q total = 0;
  for (std::int64_t h = 0; h < n_hex; ++h) {
    const std::int64_t idx[3] = {h % N[0], (h / N[0]) % N[1], h / (N[0] * N[1])};
    auto corner = [&](int dx, int dy, int dz) {
      return (idx[0] + dx) + sx * ((idx[1] + dy) + sy * (idx[2] + dz));
    };
    Q hex_volume = 0;
    for (int l = 0; l < per; ++l) {
      const std::size_t c = std::size_t(h * per + l);
      const std::string cs = "cell " + std::to_string(c);
      if (m.cell_types[c] != s.type) return fail(cs + " has the wrong type");
      if (m.cell_physical[c] != 1 || m.cell_entity[c] != int(c) + 1 ||
          m.cell_coarse_id[c] != std::int64_t(c))
        return fail(cs + ": physical, entity or coarse id");
      const std::int64_t* n = m.cell(c);
      // Every node is a corner of hexahedral cell h, or its centre node.
      for (int t = 0; t < m.cell_size(c); ++t) {
        if (pyr && n[t] == n_grid + h) continue;
        if (n[t] >= n_grid) return fail(cs + " uses a foreign centre node");
        const std::int64_t g[3] = {n[t] % sx, (n[t] / sx) % sy, n[t] / sxy};
        for (int a = 0; a < 3; ++a)
          if (g[a] != idx[a] && g[a] != idx[a] + 1)
            return fail(cs + " uses a node outside hexahedral cell " + std::to_string(h));
      }
      if (pyr && n[4] != n_grid + h) return fail(cs + ": the apex is not the centre node");
      if (s.type == CellType::Hexahedron) {
        const std::int64_t want[8] = {corner(0, 0, 0), corner(1, 0, 0), corner(1, 1, 0),
                                      corner(0, 1, 0), corner(0, 0, 1), corner(1, 0, 1),
                                      corner(1, 1, 1), corner(0, 1, 1)};
        if (!std::equal(want, want + 8, n)) return fail(cs + ": not the Gmsh corner order");
      }
      for (const auto& t : tets_of(s.type))
        if (dfn::kernel::orient3d(m.nodes[n[t[0]]], m.nodes[n[t[1]]], m.nodes[n[t[2]]],
                                  m.nodes[n[t[3]]]) != Sign::Positive)
          return fail(cs + " has a non-positive tetrahedron in its decomposition");
      for (const auto& t : corners_of(s.type))
        if (dfn::kernel::orient3d(m.nodes[n[t[0]]], m.nodes[n[t[1]]], m.nodes[n[t[2]]],
                                  m.nodes[n[t[3]]]) != Sign::Positive)
          return fail(cs + " has a non-positive corner");
      hex_volume += six_volume(m, c);
    }
    const Q want = Q(ref::to_q(xs[0][idx[0] + 1]) - ref::to_q(xs[0][idx[0]])) *
                   Q(ref::to_q(xs[1][idx[1] + 1]) - ref::to_q(xs[1][idx[1]])) *
                   Q(ref::to_q(xs[2][idx[2] + 1]) - ref::to_q(xs[2][idx[2]])) * 6;
    if (hex_volume != want)
      return fail("the sub-cells of hexahedral cell " + std::to_string(h) + " do not tile it");
    total += hex_volume;
  }
  {
    const Q box = Q(ref::to_q(s.max.x) - ref::to_q(s.min.x)) *
                  Q(ref::to_q(s.max.y) - ref::to_q(s.min.y)) *
                  Q(ref::to_q(s.max.z) - ref::to_q(s.min.z)) * 6;
    if (total != box) return fail("total volume " + total.get_str() + "/6 differs from the box's");
  }

  // Faces of the 3D cells: each shared by two cells or lying on the box boundary.
  struct Use {
    int count = 0;
    std::size_t cell = 0;
  };
  std::map<FaceKey, Use> faces;
  for (std::size_t c = 0; c < std::size_t(n3); ++c) {
    const std::int64_t* n = m.cell(c);
    for (const auto& f : faces_of(s.type)) {
      std::int64_t fn[4];
      for (std::size_t t = 0; t < f.size(); ++t) fn[t] = n[f[t]];
      Use& u = faces[face_key(fn, int(f.size()))];
      ++u.count;
      u.cell = c;
    }
  }
  std::size_t n_outer = 0;
  for (const auto& [k, u] : faces) {
    const int count = k[0] < 0 ? 3 : 4;
    const int side = side_of(m, k.data() + (4 - count), count, s);
    if (u.count > 2) return fail("a face is shared by more than two cells");
    if (u.count == 1 && side < 0)
      return fail("a face of one cell is not on the box boundary (non-conforming)");
    if (u.count == 2 && side >= 0)
      return fail("a face shared by two cells lies on the box boundary");
    if (u.count == 1) ++n_outer;
  }

  // Boundary faces: each outer face once, in its side's group, outward, covering the side.
  if (s.boundary_faces) {
    std::set<FaceKey> seen;
    Q area[6];
    int last_side = 0;
    std::int64_t rank_in_side = 0;
    for (std::size_t c = std::size_t(n3); c < m.cell_count(); ++c) {
      const std::string cs = "boundary cell " + std::to_string(c);
      const std::int64_t* n = m.cell(c);
      const int count = m.cell_size(c);
      const int side = side_of(m, n, count, s);
      if (side < 0) return fail(cs + " is not on one box side");
      const CellType want = split_side(side) ? CellType::Triangle : CellType::Quadrangle;
      if (m.cell_types[c] != want) return fail(cs + " has the wrong type");
      if (m.cell_physical[c] != box_side_physical_tag(BoxSide(side)) ||
          m.cell_entity[c] != int(n3) + 1 + side || m.cell_coarse_id[c] != -1)
        return fail(cs + ": physical, entity or coarse id");
      // Order: sides in BoxSide order; within one, by the bounded cell, row-major in (u, v).
      if (side < last_side) return fail(cs + " is out of side order");
      if (side != last_side) last_side = side, rank_in_side = 0;
      const int a = side / 2, u = a == 0 ? 1 : 0, v = a == 2 ? 1 : 2;
      std::int64_t lo[3] = {sx, sy, N[2] + 1};
      for (int t = 0; t < count; ++t) {
        const std::int64_t g[3] = {n[t] % sx, (n[t] / sx) % sy, n[t] / sxy};
        for (int b = 0; b < 3; ++b) lo[b] = std::min(lo[b], g[b]);
      }
      if (lo[u] + N[u] * lo[v] != rank_in_side / (split_side(side) ? 2 : 1))
        return fail(cs + " is out of order within its side");
      ++rank_in_side;
      // Matches exactly one outer face of the 3D cells, once.
      const FaceKey k = face_key(n, count);
      const auto it = faces.find(k);
      if (it == faces.end() || it->second.count != 1)
        return fail(cs + " is not a face of one 3D cell");
      if (!seen.insert(k).second) return fail(cs + " appears twice");
      // Outward: a node of the adjacent cell off the face is below each of its triangles.
      const std::size_t cell = it->second.cell;
      std::int64_t inner = -1;
      for (int t = 0; t < m.cell_size(cell); ++t)
        if (std::find(n, n + count, m.cell(cell)[t]) == n + count) inner = m.cell(cell)[t];
      for (int t = 1; t + 1 < count; ++t)
        if (dfn::kernel::orient3d(m.nodes[n[0]], m.nodes[n[t]], m.nodes[n[t + 1]],
                                  m.nodes[std::size_t(inner)]) != Sign::Negative)
          return fail(cs + " is not oriented outwards");
      // Twice its area in the side's plane, exactly.
      Q twice = 0;
      for (int t = 0; t < count; ++t) {
        const ref::QPoint p = qnode(m, n[t]), q = qnode(m, n[(t + 1) % count]);
        twice += p[u] * q[v] - q[u] * p[v];
      }
      area[side] += abs(twice);
    }
    if (seen.size() != n_outer) return fail("some outer faces have no boundary cell");
    for (int side = 0; side < 6; ++side) {
      const int a = side / 2, u = (a + 1) % 3, v = (a + 2) % 3;
      const Q want = Q(ref::to_q(s.max[u]) - ref::to_q(s.min[u])) *
                     Q(ref::to_q(s.max[v]) - ref::to_q(s.min[v])) * 2;
      if (area[side] != want)
        return fail(std::string("side ") + to_string(BoxSide(side)) + " is not covered exactly");
    }
  }
  return "";
}

// A box of 1..6 cells per axis at one of several scales, with random corners.
rc::Gen<BoxSpec> random_box() {
  return rc::gen::exec([] {
    BoxSpec s;
    s.type = *rc::gen::elementOf(std::vector<CellType>(std::begin(kBoxTypes), std::end(kBoxTypes)));
    s.boundary_faces = *rc::gen::weightedElement<bool>({{4, true}, {1, false}});
    const int e = *rc::gen::element(0, 0, 0, -900, 900);
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      s.cells[a] = *tg::uniform<int>(1, 6);
      const double mn =
          *rc::gen::oneOf(tg::small_int_coord(), tg::dyadic_coord(), tg::random_coord());
      const double ext = *rc::gen::oneOf(
          rc::gen::map(tg::uniform<int>(1, 8), [](int k) { return double(k); }),
          rc::gen::map(tg::dyadic_coord(), [](double d) { return std::abs(d) + 0.5; }),
          tg::full_mantissa_coord(-8, 8));
      lo[a] = std::ldexp(mn, e);
      hi[a] = std::ldexp(mn + std::abs(ext), e);  // rounded; still > lo at these scales
    }
    s.min = {lo[0], lo[1], lo[2]};
    s.max = {hi[0], hi[1], hi[2]};
    RC_PRE(s.min.x < s.max.x && s.min.y < s.max.y && s.min.z < s.max.z);
    return s;
  });
}

BoxSpec unit_box(CellType t, int nx = 1, int ny = 1, int nz = 1) {
  BoxSpec s;
  s.min = {0, 0, 0};
  s.max = {1, 1, 1};
  s.cells = {nx, ny, nz};
  s.type = t;
  return s;
}

std::int64_t count_type(const Mesh& m, CellType t) {
  return std::count(m.cell_types.begin(), m.cell_types.end(), t);
}

// Faces (as node keys) of cells [first, last) whose nodes all lie on the plane x = v.
std::set<FaceKey> faces_on_plane(const Mesh& m, std::size_t first, std::size_t last, int axis,
                                 double v) {
  std::set<FaceKey> out;
  for (std::size_t c = first; c < last; ++c)
    for (const auto& f : faces_of(m.cell_types[c])) {
      std::int64_t fn[4];
      bool on = true;
      for (std::size_t t = 0; t < f.size(); ++t) {
        fn[t] = m.cell(c)[f[t]];
        on = on && m.nodes[std::size_t(fn[t])][axis] == v;
      }
      if (on) out.insert(face_key(fn, int(f.size())));
    }
  return out;
}

bool has_edge(const FaceKey& k, std::int64_t a, std::int64_t b) {
  return std::count(k.begin(), k.end(), a) && std::count(k.begin(), k.end(), b);
}

}  // namespace

namespace dfn::io {
// RapidCheck prints counterexamples with this.
std::ostream& operator<<(std::ostream& os, const BoxSpec& s) { return os << describe(s); }
}  // namespace dfn::io

// ---------------------------------------------------------------------------------------
// Properties.

TEST_CASE("random boxes of every type satisfy the whole documented contract", "[box][property]") {
  rc::prop("exact tiling, conformity, orientation, numbering, boundary groups", [] {
    const BoxSpec s = *random_box();
    RC_TAG(to_string(s.type));
    const Mesh m = generate_box(s);
    const std::string err = verify_box(s, m);
    if (!err.empty()) RC_FAIL(err);
  });
}

TEST_CASE("the checker rejects a non-conforming or mis-numbered box", "[box]") {
  // The checks above can fail: break a generated mesh in ways the contract forbids.
  SECTION("one tetrahedron's shared face split along the other diagonal") {
    const BoxSpec s = unit_box(CellType::Tetrahedron, 2, 1, 1);
    Mesh m = generate_box(s);
    REQUIRE(verify_box(s, m).empty());
    // Mirror hexahedral cell 1's split in y (swap its j = 0 and j = 1 nodes; grid 3 x 2 x 2),
    // then swap two nodes of each tetrahedron to keep it positive: every check but
    // conformity still passes, since its split now uses the other diagonal of x = 0.5.
    for (std::size_t c = 6; c < 12; ++c) {
      std::int64_t* n = m.cell_nodes.data() + m.cell_offsets[c];
      for (int t = 0; t < 4; ++t) n[t] = (n[t] % 3) + 3 * (1 - (n[t] / 3) % 2) + 6 * (n[t] / 6);
      std::swap(n[1], n[2]);
    }
    CHECK_THAT(verify_box(s, m), Contains("non-conforming"));
  }
  SECTION("a wrong entity tag") {
    const BoxSpec s = unit_box(CellType::Prism, 1, 2, 1);
    Mesh m = generate_box(s);
    m.cell_entity[1] = 1;
    CHECK_THAT(verify_box(s, m), Contains("entity"));
  }
  SECTION("a missing boundary face") {
    const BoxSpec s = unit_box(CellType::Hexahedron, 1, 1, 1);
    Mesh m = generate_box(s);
    m.cell_types.pop_back();
    m.cell_offsets.pop_back();
    m.cell_nodes.resize(std::size_t(m.cell_offsets.back()));
    m.cell_physical.pop_back();
    m.cell_entity.pop_back();
    m.cell_coarse_id.pop_back();
    CHECK_FALSE(verify_box(s, m).empty());
  }
}

// ---------------------------------------------------------------------------------------
// Hand-made cases.

TEST_CASE("1x1x1 boxes: counts of nodes, cells and boundary faces per type", "[box]") {
  struct Want {
    CellType type;
    std::int64_t nodes, cells3, tris, quads;
  };
  const Want wants[] = {{CellType::Hexahedron, 8, 1, 0, 6},
                        {CellType::Tetrahedron, 8, 6, 12, 0},
                        {CellType::Prism, 8, 2, 4, 4},
                        {CellType::Pyramid, 9, 6, 0, 6}};
  for (const Want& w : wants) {
    const BoxSpec s = unit_box(w.type);
    const Mesh m = generate_box(s);
    INFO(to_string(w.type));
    CHECK(std::int64_t(m.node_count()) == w.nodes);
    CHECK(count_type(m, w.type) == w.cells3);
    CHECK(count_type(m, CellType::Triangle) == w.tris);
    CHECK(count_type(m, CellType::Quadrangle) == w.quads);
    CHECK(std::int64_t(m.cell_count()) == w.cells3 + w.tris + w.quads);
    CHECK(m.physical_groups.size() == 7);
    CHECK(verify_box(s, m) == "");
    if (w.type == CellType::Pyramid) CHECK(m.nodes[8] == Point3{0.5, 0.5, 0.5});

    BoxSpec bare = s;
    bare.boundary_faces = false;
    const Mesh mb = generate_box(bare);
    CHECK(std::int64_t(mb.cell_count()) == w.cells3);
    CHECK(mb.physical_groups == std::vector<PhysicalGroup>{{3, 1, "matrix"}});
    CHECK(verify_box(bare, mb) == "");
  }
}

TEST_CASE("2x1x1 tetrahedral box: both cells split the shared face along one diagonal", "[box]") {
  const BoxSpec s = unit_box(CellType::Tetrahedron, 2, 1, 1);
  const Mesh m = generate_box(s);
  REQUIRE(verify_box(s, m) == "");
  // Grid 3 x 2 x 2: the face x = 0.5 has nodes 1 (lowest), 4, 7 and 10 (highest).
  REQUIRE(m.nodes[1] == Point3{0.5, 0, 0});
  REQUIRE(m.nodes[10] == Point3{0.5, 1, 1});
  const auto left = faces_on_plane(m, 0, 6, 0, 0.5);
  const auto right = faces_on_plane(m, 6, 12, 0, 0.5);
  REQUIRE(left.size() == 2);
  CHECK(left == right);
  for (const FaceKey& k : left) {
    CHECK(k[0] == -1);  // triangles
    CHECK(has_edge(k, 1, 10));
  }
}

TEST_CASE("1x1x2 prism box: both layers split the shared face along one diagonal", "[box]") {
  const BoxSpec s = unit_box(CellType::Prism, 1, 1, 2);
  const Mesh m = generate_box(s);
  REQUIRE(verify_box(s, m) == "");
  // Grid 2 x 2 x 3: the face z = 0.5 has nodes 4 (lowest) .. 7 (highest).
  const auto below = faces_on_plane(m, 0, 2, 2, 0.5);
  const auto above = faces_on_plane(m, 2, 4, 2, 0.5);
  REQUIRE(below.size() == 2);
  CHECK(below == above);
  for (const FaceKey& k : below) CHECK(has_edge(k, 4, 7));
}

TEST_CASE("hexahedral numbering: cell i + NX*(j + NY*k), nodes in Gmsh order", "[box]") {
  BoxSpec s = unit_box(CellType::Hexahedron, 2, 2, 2);
  s.max = {2, 2, 2};
  const Mesh m = generate_box(s);
  // Cell 5 = (1, 0, 1); node (i, j, k) = i + 3 (j + 3 k).
  const std::vector<std::int64_t> want{10, 11, 14, 13, 19, 20, 23, 22};
  CHECK(std::vector<std::int64_t>(m.cell(5), m.cell(5) + 8) == want);
  CHECK(m.nodes[10] == Point3{1, 0, 1});
  CHECK(m.cell_coarse_id[5] == 5);
  CHECK(m.cell_entity[5] == 6);
  // Boundary cells start after the 8 hexahedra: xmin first, entity 8 + 1 + 0.
  CHECK(m.cell_types[8] == CellType::Quadrangle);
  CHECK(m.cell_physical[8] == box_side_physical_tag(BoxSide::XMin));
  CHECK(m.cell_entity[8] == 9);
  CHECK(m.cell_entity.back() == 8 + 1 + 5);
}

TEST_CASE("sub-cells of hexahedral cell c are c*m + local", "[box]") {
  for (CellType t : {CellType::Tetrahedron, CellType::Prism, CellType::Pyramid}) {
    INFO(to_string(t));
    const BoxSpec s = unit_box(t, 3, 2, 2);
    const Mesh m = generate_box(s);
    const int per = box_cells_per_hexahedron(t);
    // Hexahedral cell 7 = (1, 0, 1) spans x in [1/3, 2/3], y in [0, 1/2], z in [1/2, 1].
    for (int l = 0; l < per; ++l)
      for (int q = 0; q < m.cell_size(std::size_t(7 * per + l)); ++q) {
        const Point3& p = m.nodes[std::size_t(m.cell(std::size_t(7 * per + l))[q])];
        CHECK(p.x >= 1.0 / 3);
        CHECK(p.x <= 2.0 / 3);
        CHECK(p.y <= 0.5);
        CHECK(p.z >= 0.5);
      }
    if (t == CellType::Pyramid) {
      // Its centre node is grid count + 7.
      CHECK(m.cell(std::size_t(7 * per))[4] == 4 * 3 * 3 + 7);
    }
  }
}

TEST_CASE("the last grid node is max exactly, even where the formula misses it", "[box]") {
  const double lo = -3.0, hi = -0.9;
  REQUIRE(lo + ((hi - lo) * 1) / 1 != hi);  // the premise: the plain formula is an ulp off
  BoxSpec s = unit_box(CellType::Tetrahedron);
  s.min.x = lo;
  s.max.x = hi;
  const Mesh m = generate_box(s);
  CHECK(m.nodes[1].x == hi);
  CHECK(verify_box(s, m) == "");
}

TEST_CASE("grid coordinates of decimal boxes are the documented doubles", "[box]") {
  BoxSpec s;
  s.min = {0, 0, 0};
  s.max = {1, 1, 1};
  s.cells = {10, 1, 1};
  const Mesh m = generate_box(s);
  for (int i = 0; i <= 10; ++i)
    CHECK(m.nodes[std::size_t(i)].x == (i == 10 ? 1.0 : double(i) / 10));
  CHECK(verify_box(s, m) == "");
}

TEST_CASE("a 12x10x8 box of each type, checked in full", "[box]") {
  for (CellType t : kBoxTypes) {
    BoxSpec s;
    s.min = {-1.5, 0.25, 100};
    s.max = {2.75, 1, 100.125};
    s.cells = {12, 10, 8};
    s.type = t;
    const Mesh m = generate_box(s);
    INFO(to_string(t));
    CHECK(verify_box(s, m) == "");
  }
}

TEST_CASE("a 100x100x100 hexahedral box has the expected sizes", "[box]") {
  BoxSpec s;
  s.min = {0, 0, 0};
  s.max = {1, 1, 1};
  s.cells = {100, 100, 100};
  const Mesh m = generate_box(s);
  CHECK(m.node_count() == 101u * 101u * 101u);
  CHECK(m.cell_count() == 1'000'000u + 6u * 100u * 100u);
  CHECK(m.nodes.back() == Point3{1, 1, 1});
  CHECK(m.cell(999'999)[6] == std::int64_t(m.node_count()) - 1);
  CHECK(m.is_valid());
}

TEST_CASE("bad box specifications are input errors naming the value", "[box]") {
  const BoxSpec ok = unit_box(CellType::Hexahedron, 2, 2, 2);
  REQUIRE_NOTHROW(check_box_spec(ok));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Bad {
    const char* what;
    BoxSpec spec;
    const char* message;
  };
  std::vector<Bad> bad;
  auto with = [&](auto f) {
    BoxSpec s = ok;
    f(s);
    return s;
  };
  bad.push_back({"zero cells", with([](BoxSpec& s) { s.cells[1] = 0; }),
                 "along y must be at least 1, got 0"});
  bad.push_back({"negative cells", with([](BoxSpec& s) { s.cells[0] = -3; }), "got -3"});
  bad.push_back(
      {"absurd cells on one axis", with([](BoxSpec& s) { s.cells[2] = 2'000'000'000; }), "limit"});
  bad.push_back({"absurd cells in all", with([](BoxSpec& s) {
                   s.cells = {1000, 1000, 1000};
                 }),
                 "1000 x 1000 x 1000 hexahedral cells make 1000000000 hexahedron cells"});
  bad.push_back({"absurd tetrahedra", with([](BoxSpec& s) {
                   s.cells = {300, 300, 300}, s.type = CellType::Tetrahedron;
                 }),
                 "162000000 tetrahedron cells"});
  bad.push_back({"not a box type", with([](BoxSpec& s) { s.type = CellType::Triangle; }),
                 "cell type triangle"});
  bad.push_back({"empty", with([](BoxSpec& s) { s.max.y = s.min.y; }),
                 "empty or inverted along y: min 0 must be less than max 0"});
  bad.push_back({"inverted", with([](BoxSpec& s) { s.max.z = -1; }), "inverted along z"});
  bad.push_back({"NaN corner", with([&](BoxSpec& s) { s.min.x = nan; }),
                 "lowest corner has a non-finite x coordinate: nan"});
  bad.push_back({"infinite corner", with([&](BoxSpec& s) { s.max.z = inf; }),
                 "highest corner has a non-finite z coordinate: inf"});
  bad.push_back({"overflowing extent", with([](BoxSpec& s) { s.min.x = -1e308, s.max.x = 1e308; }),
                 "overflows"});
  bad.push_back({"too thin for its cells",
                 with([](BoxSpec& s) { s.min.y = 1, s.max.y = std::nextafter(1.0, 2.0); }),
                 "2 cells along y are too many"});
  bad.push_back({"too thin for pyramids", with([](BoxSpec& s) {
                   s.min.x = 1, s.max.x = std::nextafter(std::nextafter(1.0, 2.0), 2.0);
                   s.type = CellType::Pyramid;
                 }),
                 "too thin for pyramids"});
  for (const Bad& b : bad) {
    INFO(b.what);
    CHECK_THROWS_AS(check_box_spec(b.spec), InputError);
    CHECK_THROWS_WITH(generate_box(b.spec), StartsWith("box: ") && Contains(b.message));
  }
  // The same two-ulp box is fine for hexahedra.
  BoxSpec thin = ok;
  thin.min.x = 1;
  thin.max.x = std::nextafter(std::nextafter(1.0, 2.0), 2.0);
  const Mesh m = generate_box(thin);
  CHECK(verify_box(thin, m) == "");
}

// ---------------------------------------------------------------------------------------
// PZGenGrid mapping and type names.

TEST_CASE("MMeshType spellings of the thesis' schema", "[box][pzgengrid]") {
  CHECK(cell_type_from_mmesh_type("EHexahedral") == CellType::Hexahedron);
  CHECK(cell_type_from_mmesh_type("ETetrahedral") == CellType::Tetrahedron);
  CHECK(cell_type_from_mmesh_type("EPrismatic") == CellType::Prism);
  CHECK(cell_type_from_mmesh_type("EPyramidal") == CellType::Pyramid);
  CHECK_THROWS_WITH(cell_type_from_mmesh_type("EQuadrilateral"), Contains("2D grid"));
  CHECK_THROWS_WITH(cell_type_from_mmesh_type("ETriangular"), Contains("2D grid"));
  CHECK_THROWS_WITH(cell_type_from_mmesh_type("EHexaPyrMixed"), Contains("not supported"));
  CHECK_THROWS_AS(cell_type_from_mmesh_type("ehexahedral"), InputError);
  CHECK_THROWS_WITH(cell_type_from_mmesh_type("Hexahedral"),
                    Contains("unknown MMeshType \"Hexahedral\"") && Contains("EPyramidal"));
}

TEST_CASE("command-line cell type names", "[box]") {
  CHECK(cell_type_from_box_name("hex") == CellType::Hexahedron);
  CHECK(cell_type_from_box_name("tet") == CellType::Tetrahedron);
  CHECK(cell_type_from_box_name("tetrahedron") == CellType::Tetrahedron);
  CHECK(cell_type_from_box_name("prism") == CellType::Prism);
  CHECK(cell_type_from_box_name("pyramid") == CellType::Pyramid);
  CHECK_THROWS_WITH(cell_type_from_box_name("wedge"),
                    Contains("\"wedge\"") && Contains("hex, tet"));
}

TEST_CASE("PZGenGrid blocks of the thesis and its examples map onto BoxSpec", "[box][pzgengrid]") {
  SECTION("Appendix A: minX + Dimensions") {
    const BoxSpec s = box_from_pzgengrid({0, 0, 0}, {4, 4, 2}, PzGenGridExtent::Dimensions,
                                         "EHexahedral", {4, 4, 2});
    CHECK(s.min == Point3{0, 0, 0});
    CHECK(s.max == Point3{4, 4, 2});
    CHECK(s.cells == std::array<int, 3>{4, 4, 2});
    CHECK(s.type == CellType::Hexahedron);
    CHECK(s.boundary_faces);
    const Mesh m = generate_box(s);
    CHECK(m.cell_count() == 32u + 2 * 16u + 2 * 8u + 2 * 8u);
    CHECK(verify_box(s, m) == "");
  }
  SECTION("x0 / xf") {
    const BoxSpec s = box_from_pzgengrid({-1, -1, -1}, {1, 1, 1}, PzGenGridExtent::Endpoint,
                                         "ETetrahedral", {1, 1, 2});
    CHECK(s.min == Point3{-1, -1, -1});
    CHECK(s.max == Point3{1, 1, 1});
    CHECK(s.cells == std::array<int, 3>{1, 1, 2});
    CHECK(s.type == CellType::Tetrahedron);
  }
  SECTION("minX / maxX (Flemisch case 4)") {
    const BoxSpec s = box_from_pzgengrid({-500, 100, -100}, {350, 1500, 500},
                                         PzGenGridExtent::Endpoint, "EPyramidal", {5, 5, 5});
    CHECK(s.max == Point3{350, 1500, 500});
    CHECK(verify_box(s, generate_box(s)) == "");
  }
  SECTION("Dimensions are added to the origin and rounded once") {
    const BoxSpec s = box_from_pzgengrid({0.1, 0, 0}, {0.2, 1, 1}, PzGenGridExtent::Dimensions,
                                         "EPrismatic", {1, 1, 1});
    CHECK(s.max.x == 0.1 + 0.2);
    CHECK(s.type == CellType::Prism);
  }
}

TEST_CASE("bad PZGenGrid values are input errors starting with PZGenGrid:", "[box][pzgengrid]") {
  using E = PzGenGridExtent;
  const std::array<double, 3> o{0, 0, 0}, d{1, 1, 1};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(box_from_pzgengrid(o, d, E::Dimensions, "EHexahedral", {1, 1, 0}),
                    StartsWith("PZGenGrid: Nels[2] must be at least 1, got 0"));
  CHECK_THROWS_WITH(box_from_pzgengrid(o, d, E::Dimensions, "EHexahedral", {10'000'000'000, 1, 1}),
                    StartsWith("PZGenGrid: Nels[0] is 10000000000"));
  CHECK_THROWS_WITH(box_from_pzgengrid(o, d, E::Dimensions, "EHexahedral", {1000, 1000, 1000}),
                    StartsWith("PZGenGrid: ") && Contains("limit"));
  CHECK_THROWS_WITH(box_from_pzgengrid(o, {1, -2, 1}, E::Dimensions, "EHexahedral", {1, 1, 1}),
                    StartsWith("PZGenGrid: Dimensions[1] must be positive, got -2"));
  CHECK_THROWS_WITH(box_from_pzgengrid({1e20, 0, 0}, d, E::Dimensions, "EHexahedral", {1, 1, 1}),
                    StartsWith("PZGenGrid: Dimensions[0] = 1 vanishes"));
  CHECK_THROWS_WITH(
      box_from_pzgengrid({1e308, 0, 0}, {1e308, 1, 1}, E::Dimensions, "EHexahedral", {1, 1, 1}),
      StartsWith("PZGenGrid: origin + Dimensions overflows along x"));
  CHECK_THROWS_WITH(box_from_pzgengrid(o, {1, 1, 0}, E::Endpoint, "EHexahedral", {1, 1, 1}),
                    StartsWith("PZGenGrid: the box is empty or inverted along z"));
  CHECK_THROWS_WITH(box_from_pzgengrid({0, nan, 0}, d, E::Endpoint, "EHexahedral", {1, 1, 1}),
                    StartsWith("PZGenGrid: the origin has a non-finite y coordinate"));
  CHECK_THROWS_WITH(box_from_pzgengrid(o, {1, 1, nan}, E::Dimensions, "EHexahedral", {1, 1, 1}),
                    StartsWith("PZGenGrid: Dimensions has a non-finite z value"));
  CHECK_THROWS_WITH(box_from_pzgengrid(o, d, E::Endpoint, "EHexaPyrMixed", {1, 1, 1}),
                    StartsWith("PZGenGrid: MMeshType"));
  CHECK_THROWS_WITH(box_from_pzgengrid({1, 0, 0}, {std::nextafter(1.0, 2.0), 1, 1}, E::Endpoint,
                                       "EHexahedral", {3, 1, 1}),
                    StartsWith("PZGenGrid: 3 cells along x are too many"));
}
