#include "dfnkit/io/box.h"

#include <array>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"

namespace dfn::io {

using dfn::kernel::InputError;

namespace {

// ---------------------------------------------------------------------------------------
// Tables. Local corner b = dx + 2 dy + 4 dz of a hexahedral cell; 8 stands for the cell's
// centre node (pyramid apex). Orientation and conformity are checked by tests/test_box.cpp.

constexpr int kCentre = 8;

// The hexahedron as itself: the model's corner of each bit position (cell_type.h).
constexpr const std::array<int, 8>& kHex = kHexCornerOfBits;

// Kuhn split along corner 0 -> 7: tetrahedron (0, e_a, e_a + e_b, 7) for each axis
// permutation (a, b, c); odd permutations swap their middle corners to stay positive.
constexpr int kTet[6][4] = {
    {0, 1, 3, 7},  // xyz
    {0, 5, 1, 7},  // xzy (odd)
    {0, 3, 2, 7},  // yxz (odd)
    {0, 2, 6, 7},  // yzx
    {0, 4, 5, 7},  // zxy
    {0, 6, 4, 7},  // zyx (odd)
};

// Vertical split through corners 0, 3, 4, 7; bottom triangles counter-clockwise seen from +z.
constexpr int kPrism[2][6] = {{0, 1, 3, 4, 5, 7}, {0, 3, 2, 4, 7, 6}};

// One pyramid per cell face, in BoxSide order; the base's right-hand normal points inwards,
// towards the apex, as Gmsh's positive pyramid has it.
constexpr int kPyramid[6][5] = {
    {0, 2, 6, 4, kCentre}, {1, 5, 7, 3, kCentre}, {0, 4, 5, 1, kCentre},
    {2, 3, 7, 6, kCentre}, {0, 1, 3, 2, kCentre}, {4, 6, 7, 5, kCentre},
};

// Each cell face on side s with an outward normal. q0 is the face's lowest corner and q2 its
// highest, so the split (q0, q1, q2), (q0, q2, q3) uses the same diagonal as kTet and kPrism.
constexpr int kSideQuad[6][4] = {
    {0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6},
};

constexpr const char* kAxis[3] = {"x", "y", "z"};

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

std::string num(std::int64_t v) { return std::to_string(v); }

// An integer-valued double in plain digits (a cell total may exceed int64).
std::string num_fixed(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 0);
  return std::string(buf, r.ptr);
}

// Asks Linux to back a large reserved array with transparent huge pages. A million-cell box
// writes hundreds of MB of fresh memory; with 4 KiB pages the page faults cost more than the
// generation itself (measured: 0.69 s vs 0.04 s for 192 MB on the build machine). Only a
// hint: no effect on results, ignored where unsupported.
template <class T>
void advise_huge_pages([[maybe_unused]] std::vector<T>& v) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(1) << 21;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + v.capacity() * sizeof(T)) & ~(kHuge - 1);
  if (last > first) (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

bool is_box_type(CellType t) { return box_cells_per_hexahedron(t) > 0; }

// The checks of check_box_spec that need no coordinates. `who` prefixes every message.
void check_scalars(const BoxSpec& s, const char* who) {
  const std::string w = std::string(who) + ": ";
  if (!is_box_type(s.type))
    throw InputError(w + "cell type " + to_string(s.type) +
                     " cannot fill a box; use hexahedron, tetrahedron, prism or pyramid");
  for (int a = 0; a < 3; ++a) {
    if (s.cells[a] < 1)
      throw InputError(w + "the cell count along " + kAxis[a] + " must be at least 1, got " +
                       num(std::int64_t(s.cells[a])));
    if (s.cells[a] > kMaxBoxCells)
      throw InputError(w + "the cell count along " + kAxis[a] + " is " +
                       num(std::int64_t(s.cells[a])) + ", more than the limit of " +
                       num(kMaxBoxCells) + " cells");
  }
  // Integers up to 10^8 each: the double product is exact below 2^53 and far above the
  // limit otherwise, so the comparison is right.
  const double total = double(s.cells[0]) * double(s.cells[1]) * double(s.cells[2]) *
                       double(box_cells_per_hexahedron(s.type));
  if (total > double(kMaxBoxCells))
    throw InputError(w + num(std::int64_t(s.cells[0])) + " x " + num(std::int64_t(s.cells[1])) +
                     " x " + num(std::int64_t(s.cells[2])) + " hexahedral cells make " +
                     num_fixed(total) + " " + to_string(s.type) +
                     " cells, more than the limit of " + num(kMaxBoxCells));
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(s.min[a]))
      throw InputError(w + "the lowest corner has a non-finite " + kAxis[a] +
                       " coordinate: " + num(s.min[a]));
    if (!std::isfinite(s.max[a]))
      throw InputError(w + "the highest corner has a non-finite " + kAxis[a] +
                       " coordinate: " + num(s.max[a]));
  }
  for (int a = 0; a < 3; ++a) {
    if (!(s.min[a] < s.max[a]))
      throw InputError(w + "the box is empty or inverted along " + kAxis[a] + ": min " +
                       num(s.min[a]) + " must be less than max " + num(s.max[a]));
    if (!std::isfinite(s.max[a] - s.min[a]))
      throw InputError(w + "the box's extent along " + kAxis[a] + " overflows a double: min " +
                       num(s.min[a]) + ", max " + num(s.max[a]));
  }
}

// Grid coordinates along one axis (see box.h), checked to strictly increase.
std::vector<double> grid_coordinates(const BoxSpec& s, int a, const char* who) {
  const int n = s.cells[a];
  const double lo = s.min[a], hi = s.max[a], d = hi - lo;
  std::vector<double> x(std::size_t(n) + 1);
  // (d * i) / n: one rounding for the product (exact for small i and few-bit d) and one for
  // the quotient; both are monotone in i, so only rounding ties can make neighbours equal.
  for (int i = 0; i < n; ++i) x[i] = lo + (d * i) / n;
  x[n] = hi;  // the formula may miss hi by an ulp; the box must be tiled exactly
  for (int i = 0; i < n; ++i)
    if (!(x[i] < x[i + 1]))
      throw InputError(std::string(who) + ": " + num(std::int64_t(n)) + " cells along " + kAxis[a] +
                       " are too many for [" + num(lo) + ", " + num(hi) + "]: grid coordinates " +
                       num(x[i]) + " and " + num(x[i + 1]) +
                       " would coincide or cross in double precision");
  return x;
}

// Cell centres along one axis, checked to lie strictly inside their cells. Written as
// lo + (hi - lo) / 2 (not (lo + hi) / 2) so that it cannot overflow.
std::vector<double> centre_coordinates(const std::vector<double>& x, int a, const char* who) {
  std::vector<double> c(x.size() - 1);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    c[i] = x[i] + (x[i + 1] - x[i]) / 2;
    if (!(x[i] < c[i] && c[i] < x[i + 1]))
      throw InputError(std::string(who) + ": the cell [" + num(x[i]) + ", " + num(x[i + 1]) +
                       "] along " + kAxis[a] +
                       " is too thin for pyramids: its centre rounds onto a corner");
  }
  return c;
}

struct Grid {
  std::array<std::vector<double>, 3> node;    // grid coordinates per axis
  std::array<std::vector<double>, 3> centre;  // cell centres per axis (pyramids only)
};

Grid checked_grid(const BoxSpec& s, const char* who) {
  check_scalars(s, who);
  Grid g;
  for (int a = 0; a < 3; ++a) g.node[a] = grid_coordinates(s, a, who);
  if (s.type == CellType::Pyramid)
    for (int a = 0; a < 3; ++a) g.centre[a] = centre_coordinates(g.node[a], a, who);
  return g;
}

}  // namespace

const char* to_string(BoxSide s) {
  switch (s) {
    case BoxSide::XMin: return "xmin";
    case BoxSide::XMax: return "xmax";
    case BoxSide::YMin: return "ymin";
    case BoxSide::YMax: return "ymax";
    case BoxSide::ZMin: return "zmin";
    case BoxSide::ZMax: return "zmax";
  }
  return "?";
}

int box_cells_per_hexahedron(CellType t) {
  switch (t) {
    case CellType::Hexahedron: return 1;
    case CellType::Tetrahedron: return 6;
    case CellType::Prism: return 2;
    case CellType::Pyramid: return 6;
    default: return 0;
  }
}

void check_box_spec(const BoxSpec& spec) { (void)checked_grid(spec, "box"); }

Mesh generate_box(const BoxSpec& spec) {
  const Grid g = checked_grid(spec, "box");
  const std::int64_t n[3] = {spec.cells[0], spec.cells[1], spec.cells[2]};
  const std::int64_t sx = n[0] + 1, sxy = sx * (n[1] + 1);
  const std::int64_t n_grid = sxy * (n[2] + 1);
  const std::int64_t n_hex = n[0] * n[1] * n[2];
  const CellType type = spec.type;
  const bool pyramids = type == CellType::Pyramid;
  const int m = box_cells_per_hexahedron(type);
  const int npc = cell_node_count(type);
  const std::int64_t n3 = n_hex * m;
  // Grid node offset of each local corner from the cell's corner 0.
  const std::int64_t corner_offset[8] = {0, 1, sx, sx + 1, sxy, sxy + 1, sxy + sx, sxy + sx + 1};

  Mesh mesh;

  // Nodes: grid in (i, j, k) order, then pyramid centres in cell order.
  const std::size_t node_count = std::size_t(n_grid + (pyramids ? n_hex : 0));
  mesh.nodes.reserve(node_count);
  advise_huge_pages(mesh.nodes);
  {
    const auto& [x, y, z] = g.node;
    for (std::int64_t k = 0; k <= n[2]; ++k)
      for (std::int64_t j = 0; j <= n[1]; ++j)
        for (std::int64_t i = 0; i <= n[0]; ++i) mesh.nodes.push_back({x[i], y[j], z[k]});
    if (pyramids) {
      const auto& [cx, cy, cz] = g.centre;
      for (std::int64_t k = 0; k < n[2]; ++k)
        for (std::int64_t j = 0; j < n[1]; ++j)
          for (std::int64_t i = 0; i < n[0]; ++i) mesh.nodes.push_back({cx[i], cy[j], cz[k]});
    }
    DFN_ASSERT(mesh.nodes.size() == node_count, "box: node count");
  }

  // Boundary face counts, so that every array is sized once.
  std::int64_t n2 = 0, n2_nodes = 0;
  std::array<bool, 6> split{};
  if (spec.boundary_faces)
    for (int s = 0; s < 6; ++s) {
      const int a = s / 2;
      const std::int64_t faces = n[(a + 1) % 3] * n[(a + 2) % 3];
      split[s] = type == CellType::Tetrahedron || (type == CellType::Prism && a == 2);
      n2 += split[s] ? 2 * faces : faces;
      n2_nodes += split[s] ? 6 * faces : 4 * faces;
    }
  const std::size_t total = std::size_t(n3 + n2);
  // Reserve, then append: every array is written once (resize would zero-fill it first,
  // doubling the memory traffic of a million-cell box).
  mesh.cell_types.reserve(total);
  mesh.cell_offsets.reserve(total + 1);
  mesh.cell_nodes.reserve(std::size_t(n3 * npc + n2_nodes));
  mesh.cell_physical.reserve(total);
  mesh.cell_entity.reserve(total);
  mesh.cell_coarse_id.reserve(total);
  advise_huge_pages(mesh.cell_types);
  advise_huge_pages(mesh.cell_offsets);
  advise_huge_pages(mesh.cell_nodes);
  advise_huge_pages(mesh.cell_physical);
  advise_huge_pages(mesh.cell_entity);
  advise_huge_pages(mesh.cell_coarse_id);

  // 3D cells: the table of the type, as offsets from the cell's corner 0 (-1: centre node).
  {
    const int* table = type == CellType::Hexahedron    ? kHex.data()
                       : type == CellType::Tetrahedron ? &kTet[0][0]
                       : type == CellType::Prism       ? &kPrism[0][0]
                                                       : &kPyramid[0][0];
    const int per_hex = m * npc;
    std::int64_t rel[48];
    for (int t = 0; t < per_hex; ++t) rel[t] = table[t] == kCentre ? -1 : corner_offset[table[t]];
    std::int64_t buf[48];
    std::int64_t centre = n_grid;
    for (std::int64_t k = 0; k < n[2]; ++k)
      for (std::int64_t j = 0; j < n[1]; ++j) {
        std::int64_t base = sx * (j + (n[1] + 1) * k);
        for (std::int64_t i = 0; i < n[0]; ++i, ++base, ++centre) {
          for (int t = 0; t < per_hex; ++t) buf[t] = rel[t] >= 0 ? base + rel[t] : centre;
          mesh.cell_nodes.insert(mesh.cell_nodes.end(), buf, buf + per_hex);
        }
      }
    DFN_ASSERT(std::int64_t(mesh.cell_nodes.size()) == n3 * npc, "box: 3D cell node count");
    mesh.cell_types.assign(std::size_t(n3), type);
    mesh.cell_physical.assign(std::size_t(n3), kBoxMatrixTag);
    for (std::int64_t c = 0; c < n3; ++c) {
      mesh.cell_offsets.push_back((c + 1) * npc);  // cell_offsets starts as {0}
      mesh.cell_entity.push_back(int(c + 1));
      mesh.cell_coarse_id.push_back(c);
    }
  }
  mesh.physical_groups.push_back({3, kBoxMatrixTag, "matrix"});

  // Boundary faces, side by side.
  if (spec.boundary_faces) {
    auto emit = [&](CellType t, std::initializer_list<std::int64_t> nodes, int tag, int entity) {
      mesh.cell_types.push_back(t);
      mesh.cell_nodes.insert(mesh.cell_nodes.end(), nodes);
      mesh.cell_offsets.push_back(std::int64_t(mesh.cell_nodes.size()));
      mesh.cell_physical.push_back(tag);
      mesh.cell_entity.push_back(entity);
      mesh.cell_coarse_id.push_back(-1);
    };
    for (int s = 0; s < 6; ++s) {
      const BoxSide side = BoxSide(s);
      const int a = s / 2, u = a == 0 ? 1 : 0, v = a == 2 ? 1 : 2;  // other axes, u < v
      const int tag = box_side_physical_tag(side);
      const int entity = int(n3 + 1 + s);
      std::int64_t q_rel[4];
      for (int t = 0; t < 4; ++t) q_rel[t] = corner_offset[kSideQuad[s][t]];
      const std::int64_t stride[3] = {1, sx, sxy};
      const std::int64_t fixed = (s % 2 == 0 ? 0 : n[a] - 1) * stride[a];
      for (std::int64_t iv = 0; iv < n[v]; ++iv)
        for (std::int64_t iu = 0; iu < n[u]; ++iu) {
          const std::int64_t base = fixed + iu * stride[u] + iv * stride[v];
          const std::int64_t q[4] = {base + q_rel[0], base + q_rel[1], base + q_rel[2],
                                     base + q_rel[3]};
          if (split[s]) {
            emit(CellType::Triangle, {q[0], q[1], q[2]}, tag, entity);
            emit(CellType::Triangle, {q[0], q[2], q[3]}, tag, entity);
          } else {
            emit(CellType::Quadrangle, {q[0], q[1], q[2], q[3]}, tag, entity);
          }
        }
      mesh.physical_groups.push_back({2, tag, to_string(side)});
    }
  }
  DFN_ASSERT(mesh.cell_types.size() == total && mesh.cell_offsets.size() == total + 1 &&
                 mesh.cell_nodes.size() == mesh.cell_nodes.capacity() &&
                 mesh.cell_entity.size() == total && mesh.cell_coarse_id.size() == total &&
                 mesh.cell_physical.size() == total,
             "box: cell arrays sized as counted");
  return mesh;
}

CellType cell_type_from_mmesh_type(std::string_view t) {
  if (t == "EHexahedral") return CellType::Hexahedron;
  if (t == "ETetrahedral") return CellType::Tetrahedron;
  if (t == "EPrismatic") return CellType::Prism;
  if (t == "EPyramidal") return CellType::Pyramid;
  std::string quoted = "\"";  // built by appending: GCC 12 warns falsely on "\"" + string
  quoted += t;
  quoted += '"';
  if (t == "EQuadrilateral" || t == "ETriangular")
    throw InputError("PZGenGrid: MMeshType " + quoted +
                     " is a 2D grid; a coarse mesh must be 3D: use EHexahedral, ETetrahedral, "
                     "EPrismatic or EPyramidal");
  if (t == "EHexaPyrMixed")
    throw InputError(
        "PZGenGrid: MMeshType \"EHexaPyrMixed\" is not supported; use "
        "EHexahedral, ETetrahedral, EPrismatic or EPyramidal");
  throw InputError("PZGenGrid: unknown MMeshType " + quoted +
                   "; expected EHexahedral, ETetrahedral, EPrismatic or EPyramidal");
}

CellType cell_type_from_box_name(std::string_view t) {
  if (t == "hex" || t == "hexahedron") return CellType::Hexahedron;
  if (t == "tet" || t == "tetrahedron") return CellType::Tetrahedron;
  if (t == "prism") return CellType::Prism;
  if (t == "pyramid") return CellType::Pyramid;
  std::string msg = "box: unknown cell type \"";
  msg += t;
  msg += "\"; expected hex, tet, prism or pyramid";
  throw InputError(msg);
}

BoxSpec box_from_pzgengrid(const std::array<double, 3>& origin, const std::array<double, 3>& extent,
                           PzGenGridExtent kind, std::string_view mmesh_type,
                           const std::array<std::int64_t, 3>& nels) {
  const char* who = "PZGenGrid";
  BoxSpec spec;
  spec.type = cell_type_from_mmesh_type(mmesh_type);
  for (int a = 0; a < 3; ++a) {
    // Checked here, in the block's own terms, before narrowing to int.
    if (nels[a] < 1)
      throw InputError(std::string(who) + ": Nels[" + num(std::int64_t(a)) +
                       "] must be at least 1, got " + num(nels[a]));
    if (nels[a] > kMaxBoxCells)
      throw InputError(std::string(who) + ": Nels[" + num(std::int64_t(a)) + "] is " +
                       num(nels[a]) + ", more than the limit of " + num(kMaxBoxCells) + " cells");
    spec.cells[a] = int(nels[a]);
  }
  const char* ext_name = kind == PzGenGridExtent::Dimensions ? "Dimensions" : "the endpoint";
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(origin[a]))
      throw InputError(std::string(who) + ": the origin has a non-finite " + kAxis[a] +
                       " coordinate: " + num(origin[a]));
    if (!std::isfinite(extent[a]))
      throw InputError(std::string(who) + ": " + ext_name + " has a non-finite " + kAxis[a] +
                       " value: " + num(extent[a]));
  }
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = origin[a];
    if (kind == PzGenGridExtent::Dimensions) {
      if (!(extent[a] > 0))
        throw InputError(std::string(who) + ": Dimensions[" + num(std::int64_t(a)) +
                         "] must be positive, got " + num(extent[a]));
      hi[a] = origin[a] + extent[a];  // rounded once, to nearest
      if (!std::isfinite(hi[a]))
        throw InputError(std::string(who) + ": origin + Dimensions overflows along " + kAxis[a] +
                         ": " + num(origin[a]) + " + " + num(extent[a]));
      if (!(hi[a] > lo[a]))
        throw InputError(std::string(who) + ": Dimensions[" + num(std::int64_t(a)) +
                         "] = " + num(extent[a]) + " vanishes next to the origin " +
                         num(origin[a]) + " in double precision");
    } else {
      hi[a] = extent[a];
    }
  }
  spec.min = {lo[0], lo[1], lo[2]};
  spec.max = {hi[0], hi[1], hi[2]};
  spec.boundary_faces = true;
  (void)checked_grid(spec, who);
  return spec;
}

}  // namespace dfn::io
