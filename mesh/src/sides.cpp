#include "dfnkit/mesh/sides.h"

#include <initializer_list>
#include <stdexcept>

#include "dfnkit/kernel/orient.h"

namespace dfn {
namespace {

struct Table {
  int dim = 0;
  int corners = 0;
  int sides = 0;
  int first[5] = {};  // first side of each dimension; first[dim + 1..4] = sides
  std::uint8_t side_dim[27] = {};
  std::uint8_t offset[28] = {};  // into corner_list
  std::uint8_t corner_list[128] = {};
  std::array<double, 3> ref[8] = {};
  bool outward[27] = {};
};

using List = std::initializer_list<std::initializer_list<std::uint8_t>>;

// Sides in NeoPZ order: the corners, then `lower` (edges, then faces, each given by its
// corners), then the interior with all corners. A point's only side is its corner.
Table make(int dim, int corners, List lower, std::initializer_list<std::array<double, 3>> ref) {
  Table t;
  t.dim = dim;
  t.corners = corners;
  int n = 0, pos = 0;
  auto add = [&](int d, std::initializer_list<std::uint8_t> cs) {
    t.side_dim[n] = std::uint8_t(d);
    t.offset[n] = std::uint8_t(pos);
    for (auto c : cs) t.corner_list[pos++] = c;
    ++n;
  };
  for (int k = 0; k < corners; ++k) add(0, {std::uint8_t(k)});
  for (const auto& side : lower) add(side.size() == 2 ? 1 : 2, side);
  if (dim > 0) {
    t.side_dim[n] = std::uint8_t(dim);
    t.offset[n] = std::uint8_t(pos);
    for (int k = 0; k < corners; ++k) t.corner_list[pos++] = std::uint8_t(k);
    ++n;
  }
  t.sides = n;
  t.offset[n] = std::uint8_t(pos);
  for (int d = 0; d <= 4; ++d) {
    int s = 0;
    while (s < n && t.side_dim[s] < d) ++s;
    t.first[d] = s;
  }
  int k = 0;
  for (const auto& p : ref) t.ref[k++] = p;
  // Faces of a 3D topology: is the corner loop's normal outward? Decided exactly against the
  // reference centroid, which lies below an outward loop's plane.
  if (dim == 3) {
    kernel::Point3 c{0, 0, 0};
    for (int i = 0; i < corners; ++i) {
      c.x += t.ref[i][0];
      c.y += t.ref[i][1];
      c.z += t.ref[i][2];
    }
    c = {c.x / corners, c.y / corners, c.z / corners};
    for (int s = t.first[2]; s < t.first[3]; ++s) {
      const std::uint8_t* cl = t.corner_list + t.offset[s];
      auto p = [&](int i) { return kernel::Point3{t.ref[cl[i]][0], t.ref[cl[i]][1], t.ref[cl[i]][2]}; };
      t.outward[s] = kernel::orient3d(p(0), p(1), p(2), c) == kernel::Sign::Negative;
    }
  }
  return t;
}

std::array<Table, kCellTypeCount> build() {
  std::array<Table, kCellTypeCount> t;
  auto at = [&t](CellType c) -> Table& { return t[std::size_t(c)]; };
  at(CellType::Point) = make(0, 1, {}, {{0, 0, 0}});
  at(CellType::Line) = make(1, 2, {}, {{0, 0, 0}, {1, 0, 0}});
  at(CellType::Triangle) = make(2, 3, {{0, 1}, {1, 2}, {2, 0}}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  at(CellType::Quadrangle) = make(2, 4, {{0, 1}, {1, 2}, {2, 3}, {3, 0}}, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  at(CellType::Tetrahedron) = make(3, 4,
              {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3},
               {0, 1, 2}, {0, 1, 3}, {1, 2, 3}, {0, 2, 3}},
              {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  at(CellType::Pyramid) = make(3, 5,
              {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {1, 4}, {2, 4}, {3, 4},
               {0, 1, 2, 3}, {0, 1, 4}, {1, 2, 4}, {3, 2, 4}, {0, 3, 4}},
              {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0, 0, 1}});
  at(CellType::Prism) = make(3, 6,
              {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 4}, {2, 5}, {3, 4}, {4, 5}, {5, 3},
               {0, 1, 2}, {0, 1, 4, 3}, {1, 2, 5, 4}, {0, 2, 5, 3}, {3, 4, 5}},
              {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
  at(CellType::Hexahedron) = make(3, 8,
              {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {1, 5}, {2, 6}, {3, 7},
               {4, 5}, {5, 6}, {6, 7}, {7, 4},
               {0, 1, 2, 3}, {0, 1, 5, 4}, {1, 2, 6, 5}, {3, 2, 6, 7}, {0, 3, 7, 4}, {4, 5, 6, 7}},
              {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}});
  return t;
}

const Table& table(CellType t) {
  static const std::array<Table, kCellTypeCount> all = build();
  return all[static_cast<int>(t)];
}

void check_side(const Table& tb, int s) {
  if (s < 0 || s >= tb.sides) throw std::out_of_range("dfnkit: side index out of range");
}

}  // namespace

int side_count(CellType t) { return table(t).sides; }
int side_count(CellType t, int d) {
  const Table& tb = table(t);
  if (d < 0 || d > 3) return 0;
  return tb.first[d + 1] - tb.first[d];
}
int first_side(CellType t, int d) {
  if (d < 0 || d > 4) throw std::out_of_range("dfnkit: dimension out of range");
  return table(t).first[d];
}
int side_dimension(CellType t, int s) {
  const Table& tb = table(t);
  check_side(tb, s);
  return tb.side_dim[s];
}
CellType side_topology(CellType t, int s) {
  const Table& tb = table(t);
  check_side(tb, s);
  if (s == tb.sides - 1) return t;
  switch (tb.side_dim[s]) {
    case 0: return CellType::Point;
    case 1: return CellType::Line;
    default: return tb.offset[s + 1] - tb.offset[s] == 3 ? CellType::Triangle : CellType::Quadrangle;
  }
}
std::span<const std::uint8_t> side_corners(CellType t, int s) {
  const Table& tb = table(t);
  check_side(tb, s);
  return {tb.corner_list + tb.offset[s], std::size_t(tb.offset[s + 1] - tb.offset[s])};
}
int edge_between(CellType t, int a, int b) {
  const Table& tb = table(t);
  for (int s = tb.first[1]; s < tb.first[2]; ++s) {
    const std::uint8_t* c = tb.corner_list + tb.offset[s];
    if ((c[0] == a && c[1] == b) || (c[0] == b && c[1] == a)) return s;
  }
  return -1;
}
bool face_points_outward(CellType t, int f) {
  const Table& tb = table(t);
  check_side(tb, f);
  if (tb.dim != 3 || tb.side_dim[f] != 2) throw std::invalid_argument("dfnkit: not a face side of a volume");
  return tb.outward[f];
}
std::array<double, 3> reference_corner(CellType t, int k) {
  const Table& tb = table(t);
  if (k < 0 || k >= tb.corners) throw std::out_of_range("dfnkit: corner index out of range");
  return tb.ref[k];
}

}  // namespace dfn
