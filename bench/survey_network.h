#pragma once
/// \file survey_network.h
/// The random networks of the fidelity survey (issue 10's goals), shared by the bench program
/// bench/random_survey.cpp and the property tests/test_survey_property.cpp. Not part of the
/// library: a generator of test inputs only.
///
/// make_network(seed, run) is deterministic (its own generator, no std distributions, whose
/// results differ between standard libraries): a box of one of the four cell types, 1 to 4
/// cells per axis with a random aspect, scale and offset; 1 to 10 convex polygons of 3 to 8
/// corners whose sizes go from a fraction of a cell to more than the box; each fracture's
/// limit drawn from the three; TolDist from 0 to 0.1 h (h the smallest cell extent; exactly 0
/// in about a fifth of the networks) and TolAngle from 0 to 15 degrees (exactly 0 in about a
/// fifth). About half of the networks place some fractures near-degenerately (Placement):
/// through coarse nodes, containing a coarse edge, on a coarse face, parallel to one at 1e-9 h
/// to 1e-3 h, sharing an edge line with an earlier fracture, coplanar with one and
/// overlapping it, with a corner on a coarse edge or face, or through a corner of the box.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "dfnkit/io/box.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/mesh/fracture_spec.h"

namespace dfn::survey {

using kernel::Point3;

/// How a fracture is placed relative to the coarse mesh or to an earlier fracture.
enum class Placement : std::uint8_t {
  Free,            ///< random centre, normal and size
  ThroughNodes,    ///< corners on coarse nodes (exactly), or a plane through one node
  ContainsEdge,    ///< a plane containing a coarse edge (the edge's line in its interior)
  OnFace,          ///< on the plane of an interior coarse face, exactly
  NearFace,        ///< parallel to a coarse face at 1e-9 h to 1e-3 h
  SharesEdgeLine,  ///< two corners of an earlier fracture's edge, another plane
  Coplanar,        ///< in an earlier fracture's plane, overlapping it
  VertexOnEdge,    ///< a corner exactly on a coarse edge
  VertexOnFace,    ///< a corner exactly on a coarse face
  BoxCorner,       ///< through a corner of the box (a corner there, or centred on it)
};

inline const char* to_string(Placement p) {
  constexpr const char* names[] = {"free",        "through-nodes", "contains-edge", "on-face",        "near-face",
                                   "shares-edge", "coplanar",      "vertex-on-edge", "vertex-on-face", "box-corner"};
  return names[static_cast<int>(p)];
}

/// splitmix64: small, fast, and the same on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  double range(double a, double b) { return a + (b - a) * uniform(); }
  double log_range(double a, double b) { return a * std::pow(b / a, uniform()); }
  int below(int n) { return int(next() % std::uint64_t(n)); }  ///< [0, n)
  bool chance(double p) { return uniform() < p; }

 private:
  std::uint64_t state_;
};

/// One network of the survey and the parameters to mesh it with.
struct Network {
  std::uint64_t seed = 0;
  int run = 0;
  io::BoxSpec box;
  FractureList fractures;
  double tol_dist = 0;   ///< length units
  double tol_angle = 0;  ///< radians
  double h = 0;          ///< the smallest cell extent
  std::vector<Placement> placements;  ///< per fracture
};

namespace detail {

inline Point3 add(Point3 a, Point3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Point3 sub(Point3 a, Point3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Point3 mul(double s, Point3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Point3 a, Point3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Point3 cross(Point3 a, Point3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double norm(Point3 a) { return std::sqrt(dot(a, a)); }
inline Point3 unit(Point3 a) { return mul(1 / norm(a), a); }
inline double& at(Point3& p, int a) { return a == 0 ? p.x : a == 1 ? p.y : p.z; }
inline double at(const Point3& p, int a) { return a == 0 ? p.x : a == 1 ? p.y : p.z; }
inline Point3 axis(int a) { return {a == 0 ? 1.0 : 0.0, a == 1 ? 1.0 : 0.0, a == 2 ? 1.0 : 0.0}; }

/// Grid coordinate i along axis a, as the box generator computes it (box.h).
inline double grid(const io::BoxSpec& b, int a, int i) {
  const int n = b.cells[std::size_t(a)];
  if (i >= n) return at(b.max, a);
  return at(b.min, a) + ((at(b.max, a) - at(b.min, a)) * i) / n;
}

inline Point3 grid_node(const io::BoxSpec& b, int i, int j, int k) { return {grid(b, 0, i), grid(b, 1, j), grid(b, 2, k)}; }

inline Point3 random_node(const io::BoxSpec& b, Rng& r) {
  return grid_node(b, r.below(b.cells[0] + 1), r.below(b.cells[1] + 1), r.below(b.cells[2] + 1));
}

/// A random unit vector (rejection from the cube; bounded: the fallback is the z axis).
inline Point3 random_direction(Rng& r) {
  for (int attempt = 0; attempt < 64; ++attempt) {
    const Point3 v{r.range(-1, 1), r.range(-1, 1), r.range(-1, 1)};
    const double l = norm(v);
    if (l > 0.1 && l <= 1) return mul(1 / l, v);
  }
  return {0, 0, 1};
}

/// Two unit vectors spanning the plane of normal n.
inline std::array<Point3, 2> plane_basis(Point3 n) {
  n = unit(n);
  const Point3 seed = std::abs(n.x) < 0.9 ? Point3{1, 0, 0} : Point3{0, 1, 0};
  const Point3 u = unit(cross(n, seed));
  return {u, cross(n, u)};
}

/// `count` corners on an ellipse around c in the plane of (u, v): strictly convex, the
/// angles at least 0.4 of their even spacing apart. Corner 0 is at parameter `phase`.
inline std::vector<Point3> ellipse(Point3 c, Point3 u, Point3 v, double ru, double rv, int count, double phase,
                                   Rng& r) {
  std::vector<Point3> out;
  const double step = 2 * M_PI / count;
  for (int j = 0; j < count; ++j) {
    const double t = phase + step * (j + (j == 0 ? 0.0 : r.range(-0.3, 0.3)));
    out.push_back(add(c, add(mul(ru * std::cos(t), u), mul(rv * std::sin(t), v))));
  }
  return out;
}

struct Context {
  const io::BoxSpec& box;
  double h, diag;
  const std::vector<FractureSpec>& earlier;
  Rng& r;
};

inline double random_radius(const Context& x) { return x.r.log_range(0.05 * x.h, 2 * x.diag); }
inline int random_corner_count(Rng& r) { return 3 + r.below(6); }

/// A polygon in the plane of normal n around c, corner 0 at angle 0 (so that a caller can
/// put it exactly where it wants).
inline std::vector<Point3> polygon_around(Point3 c, Point3 n, double radius, const Context& x) {
  const auto [u, v] = plane_basis(n);
  const double rv = radius * x.r.range(0.3, 1.0);
  return ellipse(c, u, v, radius, rv, random_corner_count(x.r), 0.0, x.r);
}

inline std::vector<Point3> free_polygon(const Context& x) {
  Point3 c;
  for (int a = 0; a < 3; ++a) {
    const double lo = at(x.box.min, a), hi = at(x.box.max, a), m = 0.1 * (hi - lo);
    at(c, a) = x.r.range(lo - m, hi + m);
  }
  const auto [u, v] = plane_basis(random_direction(x.r));
  const double ru = random_radius(x);
  return ellipse(c, u, v, ru, ru * x.r.range(0.3, 1.0), random_corner_count(x.r), x.r.range(0, 2 * M_PI), x.r);
}

/// Corners on coarse nodes: a triangle of three nodes, or a rectangle of four nodes in a
/// plane containing one axis (exactly planar); else a polygon whose corner 0 is a node.
inline std::vector<Point3> through_nodes(const Context& x) {
  const auto& b = x.box;
  if (x.r.chance(0.4)) {
    for (int attempt = 0; attempt < 16; ++attempt) {
      const Point3 p = random_node(b, x.r), q = random_node(b, x.r), s = random_node(b, x.r);
      if (norm(cross(sub(q, p), sub(s, p))) > 1e-3 * x.h * x.h) return {p, q, s};
    }
  }
  if (x.r.chance(0.5)) {
    const int a = x.r.below(3), c1 = (a + 1) % 3, c2 = (a + 2) % 3;
    const int n = b.cells[std::size_t(a)], m1 = b.cells[std::size_t(c1)], m2 = b.cells[std::size_t(c2)];
    int i0 = x.r.below(n), i1 = i0 + 1 + x.r.below(n - i0);
    int j0 = x.r.below(m1 + 1), j1 = x.r.below(m1 + 1), k0 = x.r.below(m2 + 1), k1 = x.r.below(m2 + 1);
    if (j0 == j1 && k0 == k1) k1 = (k0 + 1) % (m2 + 1);
    auto node = [&](int i, int j, int k) {
      Point3 p;
      at(p, a) = grid(b, a, i);
      at(p, c1) = grid(b, c1, j);
      at(p, c2) = grid(b, c2, k);
      return p;
    };
    if (j0 != j1 || k0 != k1) return {node(i0, j0, k0), node(i1, j0, k0), node(i1, j1, k1), node(i0, j1, k1)};
  }
  const Point3 p = random_node(b, x.r);
  const Point3 n = random_direction(x.r);
  const double radius = x.r.log_range(0.3 * x.h, 2 * x.diag);
  const auto [u, v] = plane_basis(n);
  auto corners = polygon_around(sub(p, mul(radius, u)), n, radius, x);
  corners[0] = p;
  return corners;
}

/// A rectangle whose mid-line (along axis a) holds a coarse edge, in a plane of random angle
/// about that edge.
inline std::vector<Point3> contains_edge(const Context& x) {
  const auto& b = x.box;
  const int a = x.r.below(3), c1 = (a + 1) % 3, c2 = (a + 2) % 3;
  Point3 p = random_node(b, x.r);
  const int n = b.cells[std::size_t(a)];
  const int i = x.r.below(n);
  at(p, a) = grid(b, a, i);
  const double len = grid(b, a, i + 1) - grid(b, a, i), ext = len * x.r.range(0.1, 3.0);
  const double theta = x.r.chance(0.3) ? M_PI / 4 * x.r.below(4) : x.r.range(0, M_PI);
  const double w = x.r.log_range(0.2 * x.h, 2 * x.diag);
  Point3 W;
  at(W, a) = 0;
  at(W, c1) = w * std::cos(theta);
  at(W, c2) = w * std::sin(theta);
  Point3 lo = p, hi = p;
  at(lo, a) -= ext;
  at(hi, a) += len + ext;
  if (x.r.chance(0.3)) return {lo, hi, add(hi, W)};  // the edge on the polygon's boundary
  return {sub(lo, W), sub(hi, W), add(hi, W), add(lo, W)};
}

/// An axis `a` and grid index with an interior face plane (or -1 when no axis has one).
inline int interior_face_axis(const Context& x) {
  const int first = x.r.below(3);
  for (int d = 0; d < 3; ++d) {
    const int a = (first + d) % 3;
    if (x.box.cells[std::size_t(a)] >= 2) return a;
  }
  return -1;
}

/// A polygon in the plane x_a = grid coordinate + offset (offset 0: on the face, exactly).
inline std::vector<Point3> axis_plane_polygon(const Context& x, int a, double offset) {
  const int n = x.box.cells[std::size_t(a)];
  const double level = grid(x.box, a, n >= 2 ? 1 + x.r.below(n - 1) : x.r.below(n + 1)) + offset;
  const int c1 = (a + 1) % 3, c2 = (a + 2) % 3;
  Point3 c;
  at(c, a) = level;
  at(c, c1) = x.r.range(at(x.box.min, c1), at(x.box.max, c1));
  at(c, c2) = x.r.range(at(x.box.min, c2), at(x.box.max, c2));
  const double ru = random_radius(x);
  auto corners = ellipse(c, axis(c1), axis(c2), ru, ru * x.r.range(0.3, 1.0), random_corner_count(x.r),
                         x.r.range(0, 2 * M_PI), x.r);
  for (auto& q : corners) at(q, a) = level;  // exactly on the plane
  return corners;
}

inline std::vector<Point3> shares_edge(const Context& x) {
  const auto& prev = x.earlier[std::size_t(x.r.below(int(x.earlier.size())))].corners;
  const std::size_t j = std::size_t(x.r.below(int(prev.size())));
  const Point3 p = prev[j], q = prev[(j + 1) % prev.size()];
  const Point3 e = sub(q, p);
  Point3 w = cross(e, random_direction(x.r));
  if (norm(w) < 1e-6 * norm(e)) w = cross(e, Point3{0.6, 0.48, 0.64});  // not parallel to e for all e at once
  w = mul(x.r.log_range(0.1, 2.0) * norm(e) / norm(w), w);
  if (x.r.chance(0.5)) return {p, q, add(mul(0.5, add(p, q)), w)};
  return {p, q, add(q, w), add(p, w)};
}

inline std::vector<Point3> coplanar(const Context& x) {
  const auto& prev = x.earlier[std::size_t(x.r.below(int(x.earlier.size())))].corners;
  if (prev.size() > 3 && x.r.chance(0.5)) {  // three of its corners: the same points, exactly coplanar
    const std::size_t k = std::size_t(x.r.below(int(prev.size())));
    return {prev[k], prev[(k + 1) % prev.size()], prev[(k + 2) % prev.size()]};
  }
  const Point3 d1 = sub(prev[1], prev[0]), d2 = sub(prev[2], prev[0]);
  const Point3 shift = add(mul(x.r.range(-0.5, 0.5), d1), mul(x.r.range(-0.5, 0.5), d2));
  const double s = x.r.range(0.3, 1.2);
  Point3 c{0, 0, 0};
  for (const auto& q : prev) c = add(c, mul(1.0 / double(prev.size()), q));
  std::vector<Point3> out;
  for (const auto& q : prev) out.push_back(add(add(c, mul(s, sub(q, c))), shift));
  return out;
}

/// A polygon with corner 0 at p, in a random plane through p.
inline std::vector<Point3> corner_at(const Context& x, Point3 p, double radius) {
  const Point3 n = random_direction(x.r);
  const auto [u, v] = plane_basis(n);
  auto corners = polygon_around(sub(p, mul(radius, u)), n, radius, x);
  corners[0] = p;
  return corners;
}

inline std::vector<Point3> vertex_on(const Context& x, bool on_face) {
  const auto& b = x.box;
  const int a = x.r.below(3);
  Point3 p = random_node(b, x.r);
  const int i = x.r.below(b.cells[std::size_t(a)]);
  at(p, a) = grid(b, a, i) + x.r.range(0.05, 0.95) * (grid(b, a, i + 1) - grid(b, a, i));
  if (on_face) {
    const int c = (a + 1) % 3, k = x.r.below(b.cells[std::size_t(c)]);
    at(p, c) = grid(b, c, k) + x.r.range(0.05, 0.95) * (grid(b, c, k + 1) - grid(b, c, k));
  }
  return corner_at(x, p, x.r.log_range(0.3 * x.h, 2 * x.diag));
}

inline std::vector<Point3> box_corner(const Context& x) {
  const auto& b = x.box;
  const Point3 p = grid_node(b, x.r.below(2) * b.cells[0], x.r.below(2) * b.cells[1], x.r.below(2) * b.cells[2]);
  const double radius = x.r.log_range(0.3 * x.h, 2 * x.diag);
  if (x.r.chance(0.5)) return corner_at(x, p, radius);
  return polygon_around(p, random_direction(x.r), radius, x);
}

inline std::vector<Point3> place(Placement kind, const Context& x) {
  switch (kind) {
    case Placement::Free: return free_polygon(x);
    case Placement::ThroughNodes: return through_nodes(x);
    case Placement::ContainsEdge: return contains_edge(x);
    case Placement::OnFace:
    case Placement::NearFace: {
      const int a = interior_face_axis(x);
      if (a < 0) return free_polygon(x);
      const double offset = kind == Placement::OnFace
                                ? 0.0
                                : (x.r.chance(0.5) ? 1 : -1) * x.r.log_range(1e-9, 1e-3) * x.h;
      return axis_plane_polygon(x, a, offset);
    }
    case Placement::SharesEdgeLine: return shares_edge(x);
    case Placement::Coplanar: return coplanar(x);
    case Placement::VertexOnEdge: return vertex_on(x, false);
    case Placement::VertexOnFace: return vertex_on(x, true);
    case Placement::BoxCorner: return box_corner(x);
  }
  return free_polygon(x);
}

inline io::BoxSpec random_box(Rng& r) {
  io::BoxSpec b;
  const io::CellType types[] = {io::CellType::Hexahedron, io::CellType::Tetrahedron, io::CellType::Prism,
                                io::CellType::Pyramid};
  b.type = types[r.below(4)];
  b.cells = {1 + r.below(4), 1 + r.below(4), 1 + r.below(4)};
  const double scales[] = {1.0, 1.0, 1.0, 1e-3, 0.37, 100.0, 1e4};
  const double scale = scales[r.below(7)];
  const bool at_origin = r.chance(0.5);
  for (int a = 0; a < 3; ++a) {
    const double lo = at_origin ? 0.0 : scale * r.range(-2, 2);
    at(b.min, a) = lo;
    at(b.max, a) = lo + scale * r.log_range(0.3, 3.0);
  }
  return b;
}

inline Placement random_placement(Rng& r, bool degenerate, bool has_earlier) {
  if (!degenerate || r.chance(0.4)) return Placement::Free;
  const int k = 1 + r.below(9);
  const auto p = static_cast<Placement>(k);
  if (!has_earlier && (p == Placement::SharesEdgeLine || p == Placement::Coplanar)) return Placement::ThroughNodes;
  return p;
}

}  // namespace detail

/// The `run`-th network of survey `seed` (deterministic). Every polygon is validated with the
/// kernel's default options (a placement whose polygon fails validation, e.g. collinear
/// corners on nodes, is replaced by a free one).
inline Network make_network(std::uint64_t seed, int run) {
  using namespace detail;
  Rng r(seed * 0x9E3779B97F4A7C15ull + std::uint64_t(run) * 0xD1B54A32D192ED03ull + 1);
  Network net;
  net.seed = seed;
  net.run = run;
  net.box = random_box(r);
  net.h = 1e300;
  for (int a = 0; a < 3; ++a)
    net.h = std::min(net.h, (at(net.box.max, a) - at(net.box.min, a)) / net.box.cells[std::size_t(a)]);
  const double diag = norm(sub(net.box.max, net.box.min));
  net.tol_dist = r.chance(0.2) ? 0.0 : r.chance(0.1) ? 0.1 * net.h : r.log_range(1e-6, 0.1) * net.h;
  net.tol_angle = r.chance(0.2) ? 0.0 : r.chance(0.1) ? 15 * M_PI / 180 : r.range(0, 15) * M_PI / 180;
  const bool degenerate = r.chance(0.5);
  const int count = 1 + r.below(10);
  auto& list = net.fractures.fractures;
  for (int k = 0; k < count; ++k) {
    const Context x{net.box, net.h, diag, list, r};
    Placement kind = random_placement(r, degenerate, !list.empty());
    FractureSpec s;
    s.index = k;
    s.material_id = default_material_id(k);
    const FractureLimit limits[] = {FractureLimit::Recovered, FractureLimit::Extended, FractureLimit::Truncated};
    s.limit = limits[r.below(3)];
    for (int attempt = 0; attempt < 4; ++attempt) {  // bounded: the last attempt is a free polygon
      s.corners = place(attempt == 3 ? Placement::Free : kind, x);
      try {
        s.polygon = std::make_shared<const kernel::FracturePolygon>(validated_polygon(s));
        break;
      } catch (const kernel::InputError&) {
        s.polygon.reset();
        kind = Placement::Free;
      }
    }
    if (!s.polygon) continue;  // four invalid polygons in a row: leave this fracture out
    list.push_back(std::move(s));
    net.placements.push_back(kind);
  }
  return net;
}

/// One line: cell type, cells, box, fractures with their placements and limits, tolerances.
inline std::string describe(const Network& net) {
  std::string placements;
  for (std::size_t k = 0; k < net.placements.size(); ++k) {
    if (k) placements += ',';
    placements += to_string(net.placements[k]);
    placements += '/';
    placements += dfn::to_string(net.fractures.fractures[k].limit);
  }
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s %dx%dx%d box %.3g..%.3g, %zu fractures [%s], TolDist %.3g h, TolAngle %.3g deg",
                dfn::to_string(net.box.type), net.box.cells[0], net.box.cells[1], net.box.cells[2], net.box.min.x,
                net.box.max.x, net.fractures.fractures.size(), placements.c_str(), net.tol_dist / net.h,
                net.tol_angle * 180 / M_PI);
  return buf;
}

}  // namespace dfn::survey
