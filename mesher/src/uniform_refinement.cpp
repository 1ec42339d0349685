// Uniform refinement (uniform_refinement.h) and the coarse mesh checks (coarse_mesh.h).
// Both live in this file so the mesher's source list needs no entry for coarse_mesh.

#include "dfnkit/mesher/uniform_refinement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "dfnkit/mesh/mesh_check.h"
#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/exact.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/mesher/coarse_mesh.h"

namespace dfn::mesher {

namespace {

using dfn::kernel::InputError;
using dfn::kernel::Point3;
using dfn::kernel::Sign;

// ---------------------------------------------------------------------------------------
// Refinement patterns.
//
// A pattern lists the nodes of the refined cell, each the mean of 1 (a corner), 2 (an edge
// midpoint), 4 (a quadrilateral face centre) or 8 (a hexahedron centre) parent corners,
// and the children as pattern node numbers in Gmsh corner order. The tables are generated
// below from lattice descriptions (hexahedron, quadrilateral, prism) or written out (the
// rest); tests/test_uniform_refinement.cpp checks orientation, volume and conformity of
// every child on real meshes.

struct PatternNode {
  std::int8_t count = 0;
  std::array<std::int8_t, 8> corner{};
};

struct Child {
  CellType type = CellType::Point;
  std::array<std::int8_t, 8> node{};
};

struct Pattern {
  int node_count = 0;
  std::array<PatternNode, 27> nodes{};
  int child_count = 0;
  std::array<Child, 10> children{};

  void add_node(std::initializer_list<int> corners) {
    PatternNode& n = nodes[std::size_t(node_count++)];
    for (int c : corners) n.corner[std::size_t(n.count++)] = std::int8_t(c);
  }
  void add_child(CellType t, std::initializer_list<int> ns) {
    Child& c = children[std::size_t(child_count++)];
    c.type = t;
    int k = 0;
    for (int v : ns) c.node[std::size_t(k++)] = std::int8_t(v);
  }
};

// Tetrahedron pattern nodes: 0-3 corners, then the midpoints of these edges.
constexpr int kTetEdges[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};
int tet_mid(int i, int j) {
  for (int e = 0; e < 6; ++e)
    if ((kTetEdges[e][0] == i && kTetEdges[e][1] == j) || (kTetEdges[e][0] == j && kTetEdges[e][1] == i))
      return 4 + e;
  return -1;
}
// The four tetrahedra around each octahedron diagonal (pattern nodes m01-m23, m02-m13,
// m03-m12), positively oriented (computed on the reference tetrahedron).
constexpr int kTetInner[3][4][4] = {
    {{4, 9, 5, 6}, {4, 9, 6, 7}, {4, 9, 7, 8}, {4, 9, 8, 5}},
    {{6, 8, 4, 5}, {6, 8, 5, 9}, {6, 8, 9, 7}, {6, 8, 7, 4}},
    {{7, 5, 4, 6}, {7, 5, 6, 9}, {7, 5, 9, 8}, {7, 5, 8, 4}},
};

struct Patterns {
  Pattern point, line, triangle, quad, hex, prism, pyramid;
  std::array<Pattern, 3> tet;  // by octahedron diagonal
};

Patterns make_patterns() {
  Patterns P;
  P.point.add_node({0});
  P.point.add_child(CellType::Point, {0});

  P.line.add_node({0});
  P.line.add_node({1});
  P.line.add_node({0, 1});
  P.line.add_child(CellType::Line, {0, 2});
  P.line.add_child(CellType::Line, {2, 1});

  // Triangle: corners, then m01, m12, m20; 3 corner triangles (homotheties about each
  // corner) and the medial one (a half turn of the parent: same orientation).
  Pattern& tri = P.triangle;
  for (int i = 0; i < 3; ++i) tri.add_node({i});
  tri.add_node({0, 1});
  tri.add_node({1, 2});
  tri.add_node({2, 0});
  tri.add_child(CellType::Triangle, {0, 3, 5});
  tri.add_child(CellType::Triangle, {3, 1, 4});
  tri.add_child(CellType::Triangle, {5, 4, 2});
  tri.add_child(CellType::Triangle, {3, 4, 5});

  // Quadrilateral: lattice (i, j) in {0,1,2}^2, node i + 3j; 1 = the middle of that axis.
  {
    Pattern& q = P.quad;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        PatternNode& n = q.nodes[std::size_t(q.node_count++)];
        for (int y = (j == 2); y <= (j != 0); ++y)
          for (int x = (i == 2); x <= (i != 0); ++x) n.corner[std::size_t(n.count++)] = std::int8_t(kQuadCornerOfBits[std::size_t(x + 2 * y)]);
      }
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 2; ++a) {
        Child& c = q.children[std::size_t(q.child_count++)];
        c.type = CellType::Quadrangle;
        for (int v = 0; v < 4; ++v) {
          const int bits = kQuadCornerOfBits[std::size_t(v)];
          c.node[std::size_t(v)] = std::int8_t((a + (bits & 1)) + 3 * (b + (bits >> 1)));
        }
      }
  }

  // Hexahedron: lattice (i, j, k) in {0,1,2}^3, node i + 3j + 9k. The centre's corners are
  // listed bottom ring then top ring, which its coordinate formula relies on.
  {
    Pattern& h = P.hex;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          PatternNode& n = h.nodes[std::size_t(h.node_count++)];
          for (int z = (k == 2); z <= (k != 0); ++z)
            for (int y = (j == 2); y <= (j != 0); ++y)
              for (int x = (i == 2); x <= (i != 0); ++x)
                n.corner[std::size_t(n.count++)] = std::int8_t(kHexCornerOfBits[std::size_t(x + 2 * y + 4 * z)]);
        }
    for (int c3 = 0; c3 < 2; ++c3)
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          Child& c = h.children[std::size_t(h.child_count++)];
          c.type = CellType::Hexahedron;
          for (int v = 0; v < 8; ++v) {
            const int bits = kHexCornerOfBits[std::size_t(v)];
            c.node[std::size_t(v)] =
                std::int8_t((a + (bits & 1)) + 3 * (b + ((bits >> 1) & 1)) + 9 * (c3 + (bits >> 2)));
          }
        }
  }

  // Prism: the refined triangle (6 nodes, as above) on three levels (bottom, middle, top),
  // node t + 6 level; children are the triangle's children extruded over each half.
  {
    Pattern& p = P.prism;
    const std::array<std::array<int, 2>, 6> tri_corners{{{0, -1}, {1, -1}, {2, -1}, {0, 1}, {1, 2}, {2, 0}}};
    for (int level = 0; level < 3; ++level)
      for (int t = 0; t < 6; ++t) {
        PatternNode& n = p.nodes[std::size_t(p.node_count++)];
        for (int l = (level == 2); l <= (level != 0); ++l)
          for (int v : tri_corners[std::size_t(t)])
            if (v >= 0) n.corner[std::size_t(n.count++)] = std::int8_t(v + 3 * l);
      }
    for (int layer = 0; layer < 2; ++layer)
      for (int t = 0; t < tri.child_count; ++t) {
        const auto& tc = tri.children[std::size_t(t)].node;
        const int lo = 6 * layer, hi = 6 * (layer + 1);
        p.add_child(CellType::Prism, {tc[0] + lo, tc[1] + lo, tc[2] + lo, tc[0] + hi, tc[1] + hi, tc[2] + hi});
      }
  }

  // Pyramid: corners 0-4; base edge midpoints 5 + k = m(k, k+1); lateral midpoints
  // 9 + k = m(k, apex); 13 = base centre.
  {
    Pattern& y = P.pyramid;
    for (int i = 0; i < 5; ++i) y.add_node({i});
    for (int k = 0; k < 4; ++k) y.add_node({k, (k + 1) % 4});
    for (int k = 0; k < 4; ++k) y.add_node({k, 4});
    y.add_node({0, 1, 2, 3});
    for (int k = 0; k < 4; ++k)  // homothety about base corner k
      y.add_child(CellType::Pyramid, {k, 5 + k, 13, 5 + (k + 3) % 4, 9 + k});
    y.add_child(CellType::Pyramid, {9, 10, 11, 12, 4});   // homothety about the apex
    y.add_child(CellType::Pyramid, {9, 12, 11, 10, 13});  // upside down: base reversed
    for (int k = 0; k < 4; ++k)  // one under each base edge, between two corner pyramids
      y.add_child(CellType::Tetrahedron, {5 + k, 9 + k, 9 + (k + 1) % 4, 13});
  }

  // Tetrahedron: corner k's child is the homothety about corner k (corner i -> m(i, k)).
  for (int d = 0; d < 3; ++d) {
    Pattern& t = P.tet[std::size_t(d)];
    for (int i = 0; i < 4; ++i) t.add_node({i});
    for (const auto& e : kTetEdges) t.add_node({e[0], e[1]});
    for (int k = 0; k < 4; ++k) {
      Child& c = t.children[std::size_t(t.child_count++)];
      c.type = CellType::Tetrahedron;
      for (int i = 0; i < 4; ++i) c.node[std::size_t(i)] = std::int8_t(i == k ? k : tet_mid(i, k));
    }
    for (const auto& inner : kTetInner[d])
      t.add_child(CellType::Tetrahedron, {inner[0], inner[1], inner[2], inner[3]});
  }
  return P;
}

const Patterns& patterns() {
  static const Patterns p = make_patterns();
  return p;
}

const Pattern& pattern_of(CellType t) {
  const Patterns& P = patterns();
  switch (t) {
    case CellType::Point: return P.point;
    case CellType::Line: return P.line;
    case CellType::Triangle: return P.triangle;
    case CellType::Quadrangle: return P.quad;
    case CellType::Tetrahedron: return P.tet[0];
    case CellType::Hexahedron: return P.hex;
    case CellType::Prism: return P.prism;
    case CellType::Pyramid: return P.pyramid;
  }
  DFN_ASSERT(false, "unknown cell type");
  return P.point;
}

// ---------------------------------------------------------------------------------------
// Shared new nodes.

struct EdgeKey {
  std::int64_t a, b;  // a < b
  friend bool operator==(const EdgeKey&, const EdgeKey&) = default;
};
struct FaceKey {
  std::array<std::int64_t, 4> n;  // sorted
  friend bool operator==(const FaceKey&, const FaceKey&) = default;
};
inline std::uint64_t mix(std::uint64_t h) {  // splitmix64's finaliser
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  return h ^ (h >> 31);
}
struct EdgeHash {
  std::size_t operator()(const EdgeKey& k) const {
    return std::size_t(mix(std::uint64_t(k.a) * 0x9e3779b97f4a7c15ULL + std::uint64_t(k.b)));
  }
};
struct FaceHash {
  std::size_t operator()(const FaceKey& k) const {
    std::uint64_t h = 0;
    for (std::int64_t v : k.n) h = mix(h * 0x9e3779b97f4a7c15ULL + std::uint64_t(v));
    return std::size_t(h);
  }
};

// Halving keeps a coordinate shared by both ends exactly (x + x = 2x, times 0.5 = x).
inline Point3 midpoint(const Point3& a, const Point3& b) {
  return {(a.x + b.x) * 0.5, (a.y + b.y) * 0.5, (a.z + b.z) * 0.5};
}

// ---------------------------------------------------------------------------------------
// The octahedron's diagonal. With 2 m_ij = v_i + v_j, the squared diagonals differ by
// dot products of corner differences: |m01 - m23|^2 - |m02 - m13|^2 = (v1 - v2).(v0 - v3),
// and likewise for the other pairs. Deciding on the parent's corners (not the rounded
// midpoints) makes symmetric ties (every Kuhn tetrahedron has one) exact ties, broken by
// the fixed order. The sign is exact: a floating-point filter, then exact expansions
// (Shewchuk's error-free transformations; heap-free), and CGAL's exact numbers only for
// magnitudes where those could underflow or overflow.

inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}
inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x, av = x + bv;
  y = (a - av) + (bv - b);
}
inline void split(double a, double& hi, double& lo) {
  const double c = 134217729.0 * a;  // 2^27 + 1
  hi = c - (c - a);
  lo = a - hi;
}
// Dekker's product: exact unless it under- or overflows; fused multiply-adds, if the
// compiler contracts, compute the same exact partial products.
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  double ah, al, bh, bl;
  split(a, ah, al);
  split(b, bh, bl);
  y = al * bl - (((x - ah * bh) - al * bh) - ah * bl);
}

// Exact sign of (p - q) . (r - s).
Sign sign_dot_of_differences(const Point3& p, const Point3& q, const Point3& r, const Point3& s) {
  double sum = 0, magnitude = 0;
  for (int i = 0; i < 3; ++i) {
    const double t = (p[i] - q[i]) * (r[i] - s[i]);
    sum += t;
    magnitude += std::abs(t);
  }
  // Each term carries at most 3 roundings and the sum 2 more: 8 units of 2^-53 covers them.
  constexpr double kUnit = 1.1102230246251565e-16;
  constexpr double kTiny = 1e-290;
  if (std::abs(sum) > 8 * kUnit * magnitude && std::abs(sum) > kTiny)
    return sum > 0 ? Sign::Positive : Sign::Negative;

  // Dekker's products stay exact when every nonzero coordinate is within [1e-100, 1e150]:
  // the smallest partial product is then far above the underflow threshold.
  double largest = 0, smallest = 1e300;
  for (const Point3* a : {&p, &q, &r, &s})
    for (int i = 0; i < 3; ++i) {
      const double v = std::abs((*a)[i]);
      largest = std::max(largest, v);
      if (v != 0) smallest = std::min(smallest, v);
    }
  if (largest < 1e150 && smallest > 1e-100) {
    // Error-free: each difference is hi + lo, each product of two such is 8 doubles.
    std::array<double, 24> terms{};
    std::size_t n = 0;
    for (int i = 0; i < 3; ++i) {
      double a[2], b[2];
      two_diff(p[i], q[i], a[0], a[1]);
      two_diff(r[i], s[i], b[0], b[1]);
      for (double x : a)
        for (double y : b) two_product(x, y, terms[n], terms[n + 1]), n += 2;
    }
    // Grow a nonoverlapping expansion one term at a time; its largest component (the last
    // nonzero one) has the sign of the exact sum.
    std::array<double, 25> h{};
    std::size_t len = 0;
    for (double t : terms) {
      double q2 = t;
      std::size_t out = 0;
      for (std::size_t k = 0; k < len; ++k) {
        double x, y;
        two_sum(q2, h[k], x, y);
        q2 = x;
        if (y != 0) h[out++] = y;
      }
      if (q2 != 0) h[out++] = q2;
      len = out;
    }
    if (len == 0) return Sign::Zero;
    return h[len - 1] > 0 ? Sign::Positive : Sign::Negative;
  }
  using dfn::kernel::ExactNumber;
  ExactNumber exact = 0;
  for (int i = 0; i < 3; ++i)
    exact += (ExactNumber(p[i]) - ExactNumber(q[i])) * (ExactNumber(r[i]) - ExactNumber(s[i]));
  return dfn::kernel::to_sign(CGAL::sign(exact));
}

// Which octahedron diagonal to cut along: 0 (m01-m23), 1 (m02-m13) or 2 (m03-m12), the
// shortest, ties to the lowest number.
int shortest_octahedron_diagonal(const Point3& v0, const Point3& v1, const Point3& v2, const Point3& v3) {
  // |D0|^2 - |D1|^2 ~ (v1 - v2).(v0 - v3); |D0|^2 - |D2|^2 ~ (v1 - v3).(v0 - v2);
  // |D1|^2 - |D2|^2 ~ (v2 - v3).(v0 - v1).
  int best = 0;
  if (sign_dot_of_differences(v1, v2, v0, v3) == Sign::Positive) best = 1;
  if (best == 0 ? sign_dot_of_differences(v1, v3, v0, v2) == Sign::Positive
                : sign_dot_of_differences(v2, v3, v0, v1) == Sign::Positive)
    best = 2;
  return best;
}

// One refinement step. parent[i] = the cell of `in` that output cell i comes from.
Mesh refine_once(const Mesh& in, std::vector<std::int64_t>& parent) {
  const std::size_t m = in.cell_count();
  std::size_t out_cells = 0, out_entries = 0, edge_uses = 0, face_uses = 0;
  for (std::size_t c = 0; c < m; ++c) {
    const Pattern& p = pattern_of(in.cell_types[c]);
    out_cells += std::size_t(p.child_count);
    for (int k = 0; k < p.child_count; ++k) out_entries += std::size_t(cell_node_count(p.children[std::size_t(k)].type));
    for (int k = 0; k < p.node_count; ++k) {
      edge_uses += p.nodes[std::size_t(k)].count == 2;
      face_uses += p.nodes[std::size_t(k)].count == 4;
    }
  }

  Mesh out;
  out.nodes = in.nodes;
  out.nodes.reserve(in.node_count() + edge_uses / 2 + face_uses / 2 + m);
  out.cell_types.reserve(out_cells);
  out.cell_offsets.reserve(out_cells + 1);
  out.cell_nodes.reserve(out_entries);
  out.cell_physical.reserve(out_cells);
  out.cell_entity.reserve(out_cells);
  out.physical_groups = in.physical_groups;
  parent.clear();
  parent.reserve(out_cells);

  // Interior edges are used by several cells; half the uses is a fair first guess.
  std::unordered_map<EdgeKey, std::int64_t, EdgeHash> edges;
  edges.reserve(edge_uses / 2 + 16);
  std::unordered_map<FaceKey, std::int64_t, FaceHash> faces;
  faces.reserve(face_uses / 2 + 16);

  auto add_node = [&](const Point3& p) {
    if (!dfn::kernel::is_finite(p))
      throw InputError("refine_uniformly: a new node's coordinates overflow (coordinates near the largest double)");
    out.nodes.push_back(p);
    return std::int64_t(out.nodes.size()) - 1;
  };
  auto edge_node = [&](std::int64_t a, std::int64_t b) {
    if (a > b) std::swap(a, b);
    auto [it, fresh] = edges.try_emplace(EdgeKey{a, b}, -1);
    if (fresh) it->second = add_node(midpoint(out.nodes[std::size_t(a)], out.nodes[std::size_t(b)]));
    return it->second;
  };
  auto face_node = [&](const std::int64_t* corners) {
    FaceKey key{{corners[0], corners[1], corners[2], corners[3]}};
    std::sort(key.n.begin(), key.n.end());
    auto [it, fresh] = faces.try_emplace(key, -1);
    if (fresh) {
      const auto P = [&](int k) -> const Point3& { return out.nodes[std::size_t(key.n[std::size_t(k)])]; };
      it->second = add_node(midpoint(midpoint(P(0), P(1)), midpoint(P(2), P(3))));
    }
    return it->second;
  };

  std::array<std::int64_t, 27> local{};
  std::array<std::int64_t, 8> corners{};
  for (std::size_t c = 0; c < m; ++c) {
    const CellType t = in.cell_types[c];
    const Pattern* p = &pattern_of(t);
    const std::int64_t* n = in.cell(c);
    for (int k = 0; k < p->node_count; ++k) {
      const PatternNode& pn = p->nodes[std::size_t(k)];
      for (int q = 0; q < pn.count; ++q) corners[std::size_t(q)] = n[pn.corner[std::size_t(q)]];
      switch (pn.count) {
        case 1: local[std::size_t(k)] = corners[0]; break;
        case 2: local[std::size_t(k)] = edge_node(corners[0], corners[1]); break;
        case 4: local[std::size_t(k)] = face_node(corners.data()); break;
        default: {
          DFN_ASSERT(pn.count == 8, "pattern node of 1, 2, 4 or 8 corners");
          const auto P = [&](int q) -> const Point3& { return out.nodes[std::size_t(corners[std::size_t(q)])]; };
          local[std::size_t(k)] = add_node(midpoint(midpoint(midpoint(P(0), P(1)), midpoint(P(2), P(3))),
                                                    midpoint(midpoint(P(4), P(5)), midpoint(P(6), P(7)))));
        }
      }
    }
    if (t == CellType::Tetrahedron) {
      const auto P = [&](int k) -> const Point3& { return in.nodes[std::size_t(n[k])]; };
      p = &patterns().tet[std::size_t(shortest_octahedron_diagonal(P(0), P(1), P(2), P(3)))];
    }
    for (int k = 0; k < p->child_count; ++k) {
      const Child& ch = p->children[std::size_t(k)];
      out.cell_types.push_back(ch.type);
      const int count = cell_node_count(ch.type);
      for (int v = 0; v < count; ++v) out.cell_nodes.push_back(local[std::size_t(ch.node[std::size_t(v)])]);
      out.cell_offsets.push_back(std::int64_t(out.cell_nodes.size()));
      out.cell_physical.push_back(in.cell_physical[c]);
      out.cell_entity.push_back(in.cell_entity[c]);
      parent.push_back(std::int64_t(c));
    }
  }
  DFN_ASSERT(out.cell_count() == out_cells, "child count as counted");
  return out;
}

}  // namespace

int uniform_children_count(CellType t) { return pattern_of(t).child_count; }

Mesh refine_uniformly(const Mesh& mesh, int levels, std::vector<std::int64_t>* parent_of_cell) {
  std::string why;
  if (!mesh.is_valid(&why)) throw InputError("refine_uniformly: the mesh is not valid: " + why);
  if (levels < 0) throw InputError("refine_uniformly: levels is " + std::to_string(levels) + ", must be >= 0");
  {  // size of the result, before any allocation
    std::array<double, kCellTypeCount> count{};
    for (CellType t : mesh.cell_types) ++count[std::size_t(t)];
    for (int l = 0; l < levels; ++l) {
      std::array<double, kCellTypeCount> next{};
      for (int t = 0; t < kCellTypeCount; ++t) {
        const Pattern& p = pattern_of(CellType(t));
        for (int k = 0; k < p.child_count; ++k) next[std::size_t(p.children[std::size_t(k)].type)] += count[std::size_t(t)];
      }
      count = next;
      double total = 0;
      for (double v : count) total += v;
      if (total > double(kMaxRefinedCells))
        throw InputError("refine_uniformly: " + std::to_string(levels) + " levels would give more than " +
                         std::to_string(kMaxRefinedCells) + " cells (" + std::to_string(mesh.cell_count()) +
                         " cells now)");
    }
  }

  std::vector<std::int64_t> origin(mesh.cell_count());
  for (std::size_t c = 0; c < origin.size(); ++c) origin[c] = std::int64_t(c);
  if (levels == 0) {
    if (parent_of_cell) *parent_of_cell = std::move(origin);
    return mesh;
  }

  Mesh current;
  std::vector<std::int64_t> parent;
  for (int l = 0; l < levels; ++l) {
    Mesh next = refine_once(l == 0 ? mesh : current, parent);
    for (std::int64_t& p : parent) p = origin[std::size_t(p)];
    origin.swap(parent);
    current = std::move(next);
  }

  // The refined level counts as coarse.
  current.cell_coarse_id.assign(current.cell_count(), -1);
  std::int64_t coarse = 0;
  for (std::size_t c = 0; c < current.cell_count(); ++c)
    if (cell_dimension(current.cell_types[c]) == 3) {
      current.cell_coarse_id[c] = coarse;
      DFN_ASSERT(coarse < std::int64_t(INT32_MAX), "entity tags are ints; kMaxRefinedCells keeps them small");
      current.cell_entity[c] = int(coarse + 1);
      ++coarse;
    }

  if (!mesh.node_tags.empty()) {
    current.node_tags = mesh.node_tags;
    std::int64_t next_tag = *std::max_element(mesh.node_tags.begin(), mesh.node_tags.end());
    current.node_tags.reserve(current.node_count());
    while (current.node_tags.size() < current.node_count()) current.node_tags.push_back(++next_tag);
  }
  DFN_ASSERT(current.is_valid(), "refined mesh is valid");
  if (parent_of_cell) *parent_of_cell = std::move(origin);
  return current;
}

// =======================================================================================
// Coarse mesh checks (coarse_mesh.h).

namespace {

struct FaceRecord {
  std::array<std::int64_t, 4> key;  // sorted node indices; -1 first for triangles
  std::int64_t cell;
  std::int8_t local;
};

std::array<std::int64_t, 4> sorted_key(const std::int64_t* n, int count) {
  std::array<std::int64_t, 4> key{-1, -1, -1, -1};
  for (int k = 0; k < count; ++k) key[std::size_t(k)] = n[k];
  std::sort(key.begin(), key.end());
  return key;
}

constexpr std::size_t kMaxWarnings = 10;

}  // namespace

CoarseMesh prepare_coarse_mesh(const Mesh& mesh) {
  std::string why;
  if (!mesh.is_valid(&why)) throw InputError("coarse mesh: the mesh arrays are inconsistent: " + why);
  auto cell_name = [&](std::int64_t c) {
    return std::string(to_string(mesh.cell_types[std::size_t(c)])) + " " +
           std::to_string(mesh.cell_tag(std::size_t(c))) + " (cell index " + std::to_string(c) + ")";
  };
  auto node_name = [&](std::int64_t i) { return "node " + std::to_string(mesh.node_tag(std::size_t(i))); };

  CoarseMesh r;
  std::map<int, int> volume_tags, boundary_tags;  // physical tag -> present
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const int dim = cell_dimension(mesh.cell_types[c]);
    if (dim == 3) {
      r.volume_cells.push_back(std::int64_t(c));
      if (mesh.cell_physical[c] != 0) volume_tags[mesh.cell_physical[c]] = 1;
    } else if (dim == 2) {
      r.boundary_cells.push_back(std::int64_t(c));
      if (mesh.cell_physical[c] != 0) boundary_tags[mesh.cell_physical[c]] = 1;
    }
  }
  if (r.volume_cells.empty())
    throw InputError("coarse mesh: it has no 3D cell (" + std::to_string(mesh.cell_count()) +
                     " cells, none a tetrahedron, hexahedron, prism or pyramid); the mesher needs a volume mesh");

  // Orientation, corner by corner, exactly. (Every 3D CellType is one of the four the
  // mesher takes, so there is no type to reject here.)
  for (std::int64_t c : r.volume_cells) {
    const CellType t = mesh.cell_types[std::size_t(c)];
    const std::int64_t* n = mesh.cell(std::size_t(c));
    const auto P = [&](int k) -> const Point3& { return mesh.nodes[std::size_t(n[k])]; };
    const CornerTetrahedra& ct = corner_tetrahedra(t);
    for (int k = 0; k < ct.count; ++k) {
      const int* q = ct.tets[k];
      const Sign s = dfn::kernel::orient3d(P(q[0]), P(q[1]), P(q[2]), P(q[3]));
      if (s != Sign::Positive)
        throw InputError("coarse mesh: " + cell_name(c) + " is " +
                         (s == Sign::Zero ? "degenerate" : "inverted") + " at its corner " +
                         std::to_string(q[0]) + " (" + node_name(n[q[0]]) + "): the corner tetrahedron (" +
                         std::to_string(q[0]) + ", " + std::to_string(q[1]) + ", " + std::to_string(q[2]) +
                         ", " + std::to_string(q[3]) + ") has " +
                         (s == Sign::Zero ? "zero" : "negative") + " volume");
    }
  }

  // Faces: shared by at most two cells; quadrilaterals checked for planarity once each.
  std::vector<FaceRecord> faces;
  for (std::int64_t c : r.volume_cells) {
    const FaceTable& ft = outward_faces(mesh.cell_types[std::size_t(c)]);
    const std::int64_t* n = mesh.cell(std::size_t(c));
    for (int f = 0; f < ft.count; ++f) {
      std::int64_t fn[4];
      const int count = ft.nodes[f][3] < 0 ? 3 : 4;
      for (int k = 0; k < count; ++k) fn[k] = n[ft.nodes[f][k]];
      faces.push_back({sorted_key(fn, count), c, std::int8_t(f)});
    }
  }
  std::sort(faces.begin(), faces.end(), [](const FaceRecord& a, const FaceRecord& b) {
    return std::tie(a.key, a.cell, a.local) < std::tie(b.key, b.cell, b.local);
  });
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i > 2) {
      std::string cells;
      for (std::size_t k = i; k < j && k < i + 4; ++k) cells += (k > i ? ", " : "") + cell_name(faces[k].cell);
      if (j - i > 4) cells += ", ...";
      throw InputError("coarse mesh: a face is shared by " + std::to_string(j - i) +
                       " cells, not at most 2 (the cells overlap): " + cells);
    }
    const FaceRecord& f = faces[i];
    if (f.key[0] >= 0) {  // a quadrilateral
      const std::int64_t* n = mesh.cell(std::size_t(f.cell));
      const int* l = outward_faces(mesh.cell_types[std::size_t(f.cell)]).nodes[f.local];
      const auto P = [&](int k) -> const Point3& { return mesh.nodes[std::size_t(n[l[k]])]; };
      if (dfn::kernel::orient3d(P(0), P(1), P(2), P(3)) != Sign::Zero) {
        ++r.non_planar_faces;
        if (r.warnings.size() < kMaxWarnings)
          r.warnings.push_back("a quadrilateral face of " + cell_name(f.cell) + " (" + node_name(n[l[0]]) + ", " +
                               node_name(n[l[1]]) + ", " + node_name(n[l[2]]) + ", " + node_name(n[l[3]]) +
                               ") is not planar");
      }
    }
    i = j;
  }

  // 2D cells must be faces of the volume mesh, or the mesher could not keep their groups.
  for (std::int64_t c : r.boundary_cells) {
    const FaceRecord probe{sorted_key(mesh.cell(std::size_t(c)), mesh.cell_size(std::size_t(c))), -1, 0};
    const auto it = std::lower_bound(faces.begin(), faces.end(), probe, [](const FaceRecord& a, const FaceRecord& b) {
      return a.key < b.key;
    });
    if (it == faces.end() || it->key != probe.key)
      throw InputError("coarse mesh: " + cell_name(c) + " (physical tag " +
                       std::to_string(mesh.cell_physical[std::size_t(c)]) + ") is not a face of any 3D cell");
  }

  // Duplicate nodes and conformity of the boundary surface.
  const MeshCheckReport report = check_mesh(mesh, 1);
  const std::string first = report.problems.empty() ? std::string() : ": " + report.problems.front();
  if (report.duplicate_nodes)
    throw InputError("coarse mesh: " + std::to_string(report.duplicate_nodes) + " duplicate node(s)" + first);
  if (report.open_boundary_edges || report.folded_boundary_edges)
    throw InputError("coarse mesh: not conforming (" + std::to_string(report.open_boundary_edges) +
                     " open and " + std::to_string(report.folded_boundary_edges) + " folded boundary edges)" + first);
  DFN_ASSERT(report.ok(), "every check_mesh error was turned into an InputError above");

  auto groups = [&](const std::map<int, int>& tags, int dim) {
    std::vector<PhysicalGroup> out;
    for (const auto& [tag, present] : tags) {
      PhysicalGroup g{dim, tag, {}};
      for (const PhysicalGroup& pg : mesh.physical_groups)
        if (pg.dim == dim && pg.tag == tag) g.name = pg.name;
      out.push_back(std::move(g));
    }
    return out;
  };
  r.volume_groups = groups(volume_tags, 3);
  r.boundary_groups = groups(boundary_tags, 2);
  r.mesh = mesh;
  return r;
}

}  // namespace dfn::mesher
