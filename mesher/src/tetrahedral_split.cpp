#include "dfnkit/mesher/tetrahedral_split.h"

#include <algorithm>
#include <string>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"

namespace dfn::mesher {

using kernel::InputError;
using kernel::Point3;
using kernel::Sign;

namespace {

// The split tables. GENERATED — do not edit by hand: the test "tables: an exhaustive search
// re-derives every split table" in tests/test_tetrahedral_split.cpp prints them on mismatch.
// How: the reference cell has integer corners (cube [0,2]^3; prism (0,0,0) (3,0,0) (0,3,0)
// and the same at z=2; pyramid base [0,4]^2 at z=0, apex (2,2,5)). For each configuration the boundary
// triangles (faces above, quadrilaterals cut by the configuration's diagonals) form a chain;
// a depth-first search repeatedly takes the smallest remaining boundary triangle, tries
// every corner strictly inside it as the apex of a positive tetrahedron (exact integer
// determinants) within the remaining volume, and subtracts the tetrahedron's boundary. An
// empty chain is a tiling (positive tetrahedra whose boundary is the cell's surface cover it
// exactly once), and each tiling is found once: 74 for the cube, 6 for the prism, 2 for the
// pyramid, the known counts. Per configuration the entry is the tiling with the fewest
// tetrahedra, then the smallest sum of squared edge lengths, then the lexicographically
// smallest sorted list; {0, {}} when there is none (18 of the 64 hexahedron configurations,
// the 2 cyclic prism configurations; the smallest-id rule produces none of them, see the
// header). Comments: configuration, number of tilings found.
constexpr SplitPattern kHexPatterns[64] = {
  {6, {{{0, 1, 2, 6}, {0, 2, 3, 7}, {0, 4, 5, 6}, {0, 4, 6, 7}, {0, 5, 1, 6}, {0, 6, 2, 7}}}},  // 0: 1 tiling(s)
  {0, {}},  // 1: none
  {6, {{{0, 1, 2, 4}, {0, 2, 3, 7}, {0, 4, 2, 7}, {1, 2, 4, 6}, {1, 4, 5, 6}, {2, 4, 6, 7}}}},  // 2: 3 tiling(s)
  {6, {{{0, 1, 3, 7}, {0, 4, 1, 7}, {1, 2, 3, 7}, {1, 4, 5, 6}, {1, 4, 6, 7}, {1, 6, 2, 7}}}},  // 3: 1 tiling(s)
  {0, {}},  // 4: none
  {0, {}},  // 5: none
  {6, {{{0, 1, 2, 4}, {0, 2, 3, 4}, {1, 2, 4, 6}, {1, 4, 5, 6}, {2, 3, 4, 7}, {2, 4, 6, 7}}}},  // 6: 1 tiling(s)
  {6, {{{0, 1, 3, 4}, {1, 2, 3, 4}, {1, 2, 4, 6}, {1, 4, 5, 6}, {2, 3, 4, 7}, {2, 4, 6, 7}}}},  // 7: 2 tiling(s)
  {6, {{{0, 1, 2, 5}, {0, 2, 3, 7}, {0, 4, 2, 7}, {0, 5, 2, 4}, {2, 4, 5, 6}, {2, 4, 6, 7}}}},  // 8: 2 tiling(s)
  {0, {}},  // 9: none
  {6, {{{0, 1, 2, 4}, {0, 2, 3, 7}, {0, 4, 2, 7}, {1, 2, 4, 5}, {2, 4, 5, 6}, {2, 4, 6, 7}}}},  // 10: 1 tiling(s)
  {0, {}},  // 11: none
  {6, {{{0, 1, 2, 5}, {0, 2, 3, 4}, {0, 2, 4, 5}, {2, 3, 4, 7}, {2, 4, 5, 6}, {2, 4, 6, 7}}}},  // 12: 1 tiling(s)
  {0, {}},  // 13: none
  {6, {{{0, 1, 2, 4}, {0, 2, 3, 4}, {1, 2, 4, 5}, {2, 3, 4, 7}, {2, 4, 5, 6}, {2, 4, 6, 7}}}},  // 14: 1 tiling(s)
  {6, {{{0, 1, 3, 4}, {1, 2, 3, 4}, {1, 2, 4, 5}, {2, 3, 4, 7}, {2, 4, 5, 6}, {2, 4, 6, 7}}}},  // 15: 1 tiling(s)
  {6, {{{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 4, 5, 6}, {0, 4, 6, 7}, {0, 5, 1, 6}, {0, 6, 3, 7}}}},  // 16: 1 tiling(s)
  {6, {{{0, 1, 3, 6}, {0, 4, 5, 6}, {0, 4, 6, 7}, {0, 5, 1, 6}, {0, 6, 3, 7}, {1, 2, 3, 6}}}},  // 17: 1 tiling(s)
  {6, {{{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 4, 1, 6}, {0, 4, 6, 7}, {0, 6, 3, 7}, {1, 4, 5, 6}}}},  // 18: 1 tiling(s)
  {6, {{{0, 1, 3, 6}, {0, 4, 1, 6}, {0, 4, 6, 7}, {0, 6, 3, 7}, {1, 2, 3, 6}, {1, 4, 5, 6}}}},  // 19: 2 tiling(s)
  {6, {{{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}, {3, 4, 6, 7}}}},  // 20: 1 tiling(s)
  {6, {{{0, 1, 3, 5}, {0, 3, 4, 5}, {1, 2, 3, 6}, {1, 3, 5, 6}, {3, 4, 5, 6}, {3, 4, 6, 7}}}},  // 21: 2 tiling(s)
  {6, {{{0, 1, 2, 4}, {0, 2, 3, 4}, {1, 2, 4, 6}, {1, 4, 5, 6}, {2, 3, 4, 6}, {3, 4, 6, 7}}}},  // 22: 2 tiling(s)
  {5, {{{0, 1, 3, 4}, {1, 2, 3, 6}, {1, 3, 4, 6}, {1, 4, 5, 6}, {3, 4, 6, 7}}}},  // 23: 5 tiling(s)
  {6, {{{0, 1, 2, 5}, {0, 2, 3, 6}, {0, 4, 5, 6}, {0, 4, 6, 7}, {0, 5, 2, 6}, {0, 6, 3, 7}}}},  // 24: 1 tiling(s)
  {0, {}},  // 25: none
  {0, {}},  // 26: none
  {0, {}},  // 27: none
  {6, {{{0, 1, 2, 5}, {0, 2, 3, 4}, {0, 2, 4, 5}, {2, 3, 4, 6}, {2, 4, 5, 6}, {3, 4, 6, 7}}}},  // 28: 3 tiling(s)
  {6, {{{0, 1, 3, 5}, {0, 3, 4, 5}, {1, 2, 3, 5}, {2, 3, 5, 6}, {3, 4, 5, 6}, {3, 4, 6, 7}}}},  // 29: 1 tiling(s)
  {6, {{{0, 1, 2, 4}, {0, 2, 3, 4}, {1, 2, 4, 5}, {2, 3, 4, 6}, {2, 4, 5, 6}, {3, 4, 6, 7}}}},  // 30: 1 tiling(s)
  {6, {{{0, 1, 3, 4}, {1, 2, 3, 4}, {1, 2, 4, 5}, {2, 3, 4, 6}, {2, 4, 5, 6}, {3, 4, 6, 7}}}},  // 31: 2 tiling(s)
  {6, {{{0, 1, 2, 6}, {0, 2, 3, 7}, {0, 4, 5, 7}, {0, 5, 1, 6}, {0, 5, 6, 7}, {0, 6, 2, 7}}}},  // 32: 2 tiling(s)
  {6, {{{0, 1, 3, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}, {1, 2, 3, 7}, {1, 5, 6, 7}, {1, 6, 2, 7}}}},  // 33: 1 tiling(s)
  {6, {{{0, 1, 2, 7}, {0, 2, 3, 7}, {0, 4, 1, 7}, {1, 4, 5, 7}, {1, 5, 6, 7}, {1, 6, 2, 7}}}},  // 34: 1 tiling(s)
  {6, {{{0, 1, 3, 7}, {0, 4, 1, 7}, {1, 2, 3, 7}, {1, 4, 5, 7}, {1, 5, 6, 7}, {1, 6, 2, 7}}}},  // 35: 1 tiling(s)
  {0, {}},  // 36: none
  {0, {}},  // 37: none
  {0, {}},  // 38: none
  {6, {{{0, 1, 3, 4}, {1, 2, 3, 7}, {1, 3, 4, 7}, {1, 4, 5, 7}, {1, 5, 6, 7}, {1, 6, 2, 7}}}},  // 39: 1 tiling(s)
  {5, {{{0, 1, 2, 5}, {0, 2, 3, 7}, {0, 4, 5, 7}, {0, 5, 2, 7}, {2, 5, 6, 7}}}},  // 40: 5 tiling(s)
  {6, {{{0, 1, 3, 5}, {0, 4, 5, 7}, {0, 5, 3, 7}, {1, 2, 3, 5}, {2, 3, 5, 7}, {2, 5, 6, 7}}}},  // 41: 2 tiling(s)
  {6, {{{0, 1, 2, 4}, {0, 2, 3, 7}, {0, 4, 2, 7}, {1, 2, 4, 5}, {2, 4, 5, 7}, {2, 5, 6, 7}}}},  // 42: 2 tiling(s)
  {6, {{{0, 1, 3, 7}, {0, 4, 1, 7}, {1, 2, 3, 7}, {1, 4, 5, 7}, {1, 5, 2, 7}, {2, 5, 6, 7}}}},  // 43: 1 tiling(s)
  {6, {{{0, 1, 2, 5}, {0, 2, 3, 4}, {0, 2, 4, 5}, {2, 3, 4, 7}, {2, 4, 5, 7}, {2, 5, 6, 7}}}},  // 44: 2 tiling(s)
  {6, {{{0, 1, 3, 5}, {0, 3, 4, 5}, {1, 2, 3, 5}, {2, 3, 5, 7}, {2, 5, 6, 7}, {3, 4, 5, 7}}}},  // 45: 1 tiling(s)
  {6, {{{0, 1, 2, 4}, {0, 2, 3, 4}, {1, 2, 4, 5}, {2, 3, 4, 7}, {2, 4, 5, 7}, {2, 5, 6, 7}}}},  // 46: 1 tiling(s)
  {6, {{{0, 1, 3, 4}, {1, 2, 3, 4}, {1, 2, 4, 5}, {2, 3, 4, 7}, {2, 4, 5, 7}, {2, 5, 6, 7}}}},  // 47: 3 tiling(s)
  {6, {{{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 4, 5, 7}, {0, 5, 1, 6}, {0, 5, 6, 7}, {0, 6, 3, 7}}}},  // 48: 1 tiling(s)
  {6, {{{0, 1, 3, 5}, {0, 4, 5, 7}, {0, 5, 3, 7}, {1, 2, 3, 6}, {1, 3, 5, 6}, {3, 5, 6, 7}}}},  // 49: 3 tiling(s)
  {0, {}},  // 50: none
  {6, {{{0, 1, 3, 7}, {0, 4, 1, 7}, {1, 2, 3, 6}, {1, 4, 5, 7}, {1, 5, 6, 7}, {1, 6, 3, 7}}}},  // 51: 1 tiling(s)
  {0, {}},  // 52: none
  {6, {{{0, 1, 3, 5}, {0, 3, 4, 5}, {1, 2, 3, 6}, {1, 3, 5, 6}, {3, 4, 5, 7}, {3, 5, 6, 7}}}},  // 53: 1 tiling(s)
  {0, {}},  // 54: none
  {6, {{{0, 1, 3, 4}, {1, 2, 3, 6}, {1, 3, 4, 5}, {1, 3, 5, 6}, {3, 4, 5, 7}, {3, 5, 6, 7}}}},  // 55: 2 tiling(s)
  {6, {{{0, 1, 2, 5}, {0, 2, 3, 5}, {0, 4, 5, 7}, {0, 5, 3, 7}, {2, 3, 5, 6}, {3, 5, 6, 7}}}},  // 56: 2 tiling(s)
  {6, {{{0, 1, 3, 5}, {0, 4, 5, 7}, {0, 5, 3, 7}, {1, 2, 3, 5}, {2, 3, 5, 6}, {3, 5, 6, 7}}}},  // 57: 1 tiling(s)
  {0, {}},  // 58: none
  {0, {}},  // 59: none
  {6, {{{0, 1, 2, 5}, {0, 2, 3, 5}, {0, 3, 4, 5}, {2, 3, 5, 6}, {3, 4, 5, 7}, {3, 5, 6, 7}}}},  // 60: 1 tiling(s)
  {6, {{{0, 1, 3, 5}, {0, 3, 4, 5}, {1, 2, 3, 5}, {2, 3, 5, 6}, {3, 4, 5, 7}, {3, 5, 6, 7}}}},  // 61: 1 tiling(s)
  {0, {}},  // 62: none
  {6, {{{0, 1, 3, 4}, {1, 2, 3, 5}, {1, 3, 4, 5}, {2, 3, 5, 6}, {3, 4, 5, 7}, {3, 5, 6, 7}}}},  // 63: 1 tiling(s)
};
constexpr SplitPattern kPrismPatterns[8] = {
  {3, {{{0, 1, 2, 5}, {0, 3, 4, 5}, {0, 4, 1, 5}}}},  // 0: 1 tiling(s)
  {3, {{{0, 1, 2, 5}, {0, 3, 1, 5}, {1, 3, 4, 5}}}},  // 1: 1 tiling(s)
  {0, {}},  // 2: none
  {3, {{{0, 1, 2, 3}, {1, 2, 3, 5}, {1, 3, 4, 5}}}},  // 3: 1 tiling(s)
  {3, {{{0, 1, 2, 4}, {0, 3, 4, 5}, {0, 4, 2, 5}}}},  // 4: 1 tiling(s)
  {0, {}},  // 5: none
  {3, {{{0, 1, 2, 4}, {0, 2, 3, 4}, {2, 3, 4, 5}}}},  // 6: 1 tiling(s)
  {3, {{{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}}}},  // 7: 1 tiling(s)
};
constexpr SplitPattern kPyramidPatterns[2] = {
  {2, {{{0, 1, 2, 4}, {0, 2, 3, 4}}}},  // 0: 1 tiling(s)
  {2, {{{0, 1, 3, 4}, {1, 2, 3, 4}}}},  // 1: 1 tiling(s)
};
constexpr SplitPattern kTetPatterns[1] = {{1, {{{0, 1, 2, 3}}}}};

bool is_split_type(CellType t) {
  return t == CellType::Tetrahedron || t == CellType::Hexahedron || t == CellType::Prism ||
         t == CellType::Pyramid;
}

// "hexahedron with nodes 4 8 ..." for messages.
std::string describe_cell(CellType type, std::span<const std::int64_t> ids) {
  std::string s = std::string(to_string(type)) + " with nodes";
  for (std::int64_t id : ids) s += ' ' + std::to_string(id);
  return s;
}

// Exact orientation of tetrahedron t over pts; Zero for a flat one.
Sign orientation(const Point3* pts, const std::array<std::uint8_t, 4>& t) {
  return kernel::orient3d(pts[t[0]], pts[t[1]], pts[t[2]], pts[t[3]]);
}

// Keeps `out`'s tetrahedra when all share one non-zero orientation, turning them positive.
bool orient_all(const Point3* pts, TetSplitOutput& out) {
  const Sign s0 = orientation(pts, out.tets[0]);
  if (s0 == Sign::Zero) return false;
  for (int i = 1; i < out.tet_count; ++i)
    if (orientation(pts, out.tets[std::size_t(i)]) != s0) return false;
  out.mirrored = s0 == Sign::Negative;
  if (out.mirrored)
    for (int i = 0; i < out.tet_count; ++i) std::swap(out.tets[std::size_t(i)][2], out.tets[std::size_t(i)][3]);
  return true;
}

}  // namespace

QuadDiagonal quad_diagonal(const std::array<std::int64_t, 4>& g) {
  // Equal ids would let two neighbours pick different diagonals.
  if (g[0] == g[1] || g[0] == g[2] || g[0] == g[3] || g[1] == g[2] || g[1] == g[3] || g[2] == g[3])
    throw InputError("quadrilateral with nodes " + std::to_string(g[0]) + ' ' + std::to_string(g[1]) +
                     ' ' + std::to_string(g[2]) + ' ' + std::to_string(g[3]) +
                     ": repeated node id, no diagonal can be chosen");
  int m = 0;
  for (int i = 1; i < 4; ++i)
    if (g[std::size_t(i)] < g[std::size_t(m)]) m = i;
  return (m & 1) ? QuadDiagonal::D13 : QuadDiagonal::D02;
}

std::span<const CellFace> cell_faces(CellType type) {
  // The model's outward faces (cell_type.h), in this header's compact form, made once.
  struct Faces {
    std::array<std::array<CellFace, 6>, kCellTypeCount> face{};
    std::array<std::size_t, kCellTypeCount> count{};
  };
  static const Faces all = [] {
    Faces f;
    for (CellType t : {CellType::Tetrahedron, CellType::Hexahedron, CellType::Prism, CellType::Pyramid}) {
      const FaceTable& ft = outward_faces(t);
      const std::size_t i = std::size_t(t);
      f.count[i] = std::size_t(ft.count);
      for (int k = 0; k < ft.count; ++k) {
        CellFace& cf = f.face[i][std::size_t(k)];
        cf.size = std::uint8_t(ft.size(k));
        for (int j = 0; j < cf.size; ++j) cf.corners[std::size_t(j)] = std::uint8_t(ft.nodes[k][j]);
      }
    }
    return f;
  }();
  const std::size_t i = std::size_t(type);
  return {all.face[i].data(), all.count[i]};
}

std::span<const SplitPattern> split_patterns(CellType type) {
  switch (type) {
    case CellType::Tetrahedron: return kTetPatterns;
    case CellType::Hexahedron: return kHexPatterns;
    case CellType::Prism: return kPrismPatterns;
    case CellType::Pyramid: return kPyramidPatterns;
    default: return {};
  }
}

int split_configuration(CellType type, std::span<const std::int64_t> ids) {
  if (is_split_type(type) && int(ids.size()) != cell_node_count(type))
    throw InputError(std::string("split configuration: a ") + to_string(type) + " has " +
                     std::to_string(cell_node_count(type)) + " nodes, got " +
                     std::to_string(ids.size()) + " ids");
  int config = 0, q = 0;
  for (const CellFace& f : cell_faces(type)) {
    if (f.size != 4) continue;
    const std::array<std::int64_t, 4> g{ids[f.corners[0]], ids[f.corners[1]], ids[f.corners[2]],
                                        ids[f.corners[3]]};
    if (quad_diagonal(g) == QuadDiagonal::D13) config |= 1 << q;
    ++q;
  }
  return config;
}

void split_cell_into_tetrahedra(CellType type, std::span<const std::int64_t> global_ids,
                                std::span<const Point3> corners, TetSplitOutput& out) {
  if (!is_split_type(type))
    throw InputError(std::string("cannot split a ") + to_string(type) + " into tetrahedra");
  const int n = cell_node_count(type);
  if (int(global_ids.size()) != n || int(corners.size()) != n)
    throw InputError(std::string("split into tetrahedra: a ") + to_string(type) + " has " +
                     std::to_string(n) + " nodes, got " + std::to_string(global_ids.size()) +
                     " ids and " + std::to_string(corners.size()) + " corners");
  out.tet_count = 0;
  out.uses_centre = false;
  out.mirrored = false;

  Point3 pts[9];  // corners, then the centre
  std::copy(corners.begin(), corners.end(), pts);
  for (int i = 0; i < n; ++i)
    if (!kernel::is_finite(pts[i]))
      throw InputError(describe_cell(type, global_ids) + ": corner " + std::to_string(i) +
                       " has a non-finite coordinate");

  const SplitPattern& p = split_patterns(type)[std::size_t(split_configuration(type, global_ids))];
  if (p.tet_count > 0) {
    out.tet_count = p.tet_count;
    std::copy_n(p.tets.begin(), p.tet_count, out.tets.begin());
    if (orient_all(pts, out)) return;
  }

  // No table entry, or a warped / non-convex cell: join the centre to every face triangle.
  // The face triangles are the same as the table's, so neighbours still agree.
  Point3 c{0, 0, 0};
  for (int i = 0; i < n; ++i) {
    c.x += pts[i].x;
    c.y += pts[i].y;
    c.z += pts[i].z;
  }
  c = {c.x / n, c.y / n, c.z / n};
  pts[n] = c;
  out.centre = c;
  out.uses_centre = true;
  out.tet_count = 0;
  const auto centre = std::uint8_t(n);
  for (const CellFace& f : cell_faces(type)) {
    // An outward triangle (a, b, c) has the centre below it: (a, c, b, centre) is positive.
    auto add = [&](std::uint8_t a, std::uint8_t b, std::uint8_t cc) {
      out.tets[std::size_t(out.tet_count++)] = {a, cc, b, centre};
    };
    if (f.size == 3) {
      add(f.corners[0], f.corners[1], f.corners[2]);
      continue;
    }
    const std::array<std::int64_t, 4> g{global_ids[f.corners[0]], global_ids[f.corners[1]],
                                        global_ids[f.corners[2]], global_ids[f.corners[3]]};
    for (const auto& t : quad_triangles(quad_diagonal(g)))
      add(f.corners[t[0]], f.corners[t[1]], f.corners[t[2]]);
  }
  DFN_ASSERT(out.tet_count <= kMaxSplitTetrahedra, "centre split overflows TetSplitOutput");
  if (orient_all(pts, out)) return;
  throw InputError(describe_cell(type, global_ids) +
                   ": flat, folded or too far from convex to split into tetrahedra, even "
                   "around its centre");
}

Mesh split_mesh_into_tetrahedra(const Mesh& mesh) {
  Mesh out;
  out.nodes = mesh.nodes;
  out.node_tags = mesh.node_tags;
  out.physical_groups = mesh.physical_groups;
  std::int64_t next_tag = 0;
  for (std::int64_t t : mesh.node_tags) next_tag = std::max(next_tag, t);
  ++next_tag;

  // Sized once for the usual case (hexahedra in 6, no centres); centres and 5-splits adjust.
  std::size_t cells = 0, corner_refs = 0;
  for (CellType t : mesh.cell_types) {
    const std::size_t k = t == CellType::Hexahedron ? 6 : t == CellType::Prism ? 3
                          : t == CellType::Pyramid || t == CellType::Quadrangle ? 2 : 1;
    const std::size_t per_piece = cell_dimension(t) == 3 ? 4
                                  : t == CellType::Quadrangle ? 3 : std::size_t(cell_node_count(t));
    cells += k;
    corner_refs += k * per_piece;
  }
  out.cell_types.reserve(cells);
  out.cell_offsets.reserve(cells + 1);
  out.cell_nodes.reserve(corner_refs);
  out.cell_physical.reserve(cells);
  out.cell_entity.reserve(cells);
  out.cell_coarse_id.reserve(cells);

  const bool has_coarse = !mesh.cell_coarse_id.empty();
  // Called after the cell's nodes were appended: records where the cell ends.
  auto push = [&](CellType t, int physical, int entity, std::int64_t coarse) {
    out.cell_types.push_back(t);
    out.cell_offsets.push_back(std::int64_t(out.cell_nodes.size()));
    out.cell_physical.push_back(physical);
    out.cell_entity.push_back(entity);
    out.cell_coarse_id.push_back(coarse);
  };

  TetSplitOutput split;
  std::int64_t ids[8];
  Point3 pts[8];
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const CellType type = mesh.cell_types[c];
    const std::int64_t* cn = mesh.cell(c);
    const int k = mesh.cell_size(c);
    const int physical = mesh.cell_physical[c];
    const std::int64_t source_coarse = has_coarse ? mesh.cell_coarse_id[c] : -1;
    if (cell_dimension(type) == 3) {
      for (int i = 0; i < k; ++i) {
        ids[i] = mesh.node_tag(std::size_t(cn[i]));
        pts[i] = mesh.nodes[std::size_t(cn[i])];
      }
      try {
        split_cell_into_tetrahedra(type, {ids, std::size_t(k)}, {pts, std::size_t(k)}, split);
      } catch (const InputError& e) {
        throw InputError("cell " + std::to_string(c) + " (tag " + std::to_string(mesh.cell_tag(c)) +
                         "): " + e.what());
      }
      const std::int64_t coarse = source_coarse >= 0 ? source_coarse : std::int64_t(c);
      std::int64_t centre = -1;
      if (split.uses_centre) {
        centre = std::int64_t(out.nodes.size());
        out.nodes.push_back(split.centre);
        if (!out.node_tags.empty()) out.node_tags.push_back(next_tag++);
      }
      // Whole-cell range appends: a handful of capacity checks per cell, not per corner.
      const std::size_t nt = std::size_t(split.tet_count);
      std::int64_t nodes[4 * kMaxSplitTetrahedra];
      for (std::size_t t = 0; t < nt; ++t)
        for (std::size_t l = 0; l < 4; ++l) {
          const std::uint8_t local = split.tets[t][l];
          nodes[4 * t + l] = local < k ? cn[local] : centre;
        }
      const std::int64_t start = std::int64_t(out.cell_nodes.size());
      out.cell_nodes.insert(out.cell_nodes.end(), nodes, nodes + 4 * nt);
      std::int64_t ends[kMaxSplitTetrahedra];
      for (std::size_t t = 0; t < nt; ++t) ends[t] = start + 4 * std::int64_t(t + 1);
      out.cell_offsets.insert(out.cell_offsets.end(), ends, ends + nt);
      out.cell_types.insert(out.cell_types.end(), nt, CellType::Tetrahedron);
      out.cell_physical.insert(out.cell_physical.end(), nt, physical);
      out.cell_entity.insert(out.cell_entity.end(), nt, int(coarse + 1));
      out.cell_coarse_id.insert(out.cell_coarse_id.end(), nt, coarse);
    } else if (type == CellType::Quadrangle) {
      const std::array<std::int64_t, 4> g{mesh.node_tag(std::size_t(cn[0])), mesh.node_tag(std::size_t(cn[1])),
                                          mesh.node_tag(std::size_t(cn[2])), mesh.node_tag(std::size_t(cn[3]))};
      std::array<std::array<std::uint8_t, 3>, 2> tris;
      try {
        tris = quad_triangles(quad_diagonal(g));
      } catch (const InputError& e) {
        throw InputError("cell " + std::to_string(c) + " (tag " + std::to_string(mesh.cell_tag(c)) +
                         "): " + e.what());
      }
      for (const auto& t : tris) {
        for (std::uint8_t l : t) out.cell_nodes.push_back(cn[l]);
        push(CellType::Triangle, physical, mesh.cell_entity[c], source_coarse);
      }
    } else {
      out.cell_nodes.insert(out.cell_nodes.end(), cn, cn + k);
      push(type, physical, mesh.cell_entity[c], source_coarse);
    }
  }
  return out;
}

}  // namespace dfn::mesher
