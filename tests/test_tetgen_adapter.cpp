// Tests of the TetGen adapter (mesher/tetgen): tetrahedralize_shell.
//
// Every mesh is checked by an independent exact checker written here from the definitions,
// in GMP rationals (support/exact_reference.h), not with the adapter's own check: the shell's
// points come first, unchanged; every tetrahedron is positively oriented; the tetrahedra's
// volumes sum exactly to the shell's volume (divergence theorem over the shell's
// triangles); each shell triangle is a face of exactly one tetrahedron and every other face
// of exactly two; no Steiner point lies on the shell.

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/tetgen/tetrahedralize_shell.h"
#include "support/exact_reference.h"

using dfn::kernel::Point3;
using namespace dfn::tetgen;
namespace ref = dfn::reference;
using Q = ref::Q;

namespace {

// ---------------------------------------------------------------------------------------
// Shells.

// Appends the quad a b c d (in this order around it) as two triangles.
void add_quad(Shell& s, int a, int b, int c, int d, bool other_diagonal = false) {
  if (!other_diagonal) {
    s.triangles.push_back({a, b, c});
    s.triangles.push_back({a, c, d});
  } else {
    s.triangles.push_back({a, b, d});
    s.triangles.push_back({b, c, d});
  }
}

// The box [0, L] x [0, W] x [0, H], each face an nx x ny x nz grid of squares split into two
// triangles, outward. nx = ny = nz = 1 gives the 12-triangle box; corner k of the unit grid
// is point k (bit 0: x, bit 1: y, bit 2: z).
Shell box(double L, double W, double H, int nx, int ny, int nz) {
  Shell s;
  std::map<std::array<int, 3>, int> id;
  const int N[3] = {nx, ny, nz};
  const double size[3] = {L, W, H};
  auto point = [&](const std::array<int, 3>& c) {
    auto [it, fresh] = id.emplace(c, int(s.points.size()));
    if (fresh) s.points.push_back({size[0] * c[0] / N[0], size[1] * c[1] / N[1], size[2] * c[2] / N[2]});
    return it->second;
  };
  for (int c = 0; c < 8; ++c) point({(c & 1) * nx, ((c >> 1) & 1) * ny, ((c >> 2) & 1) * nz});
  for (int ax = 0; ax < 3; ++ax)
    for (int side = 0; side < 2; ++side) {
      const int u = (ax + 1) % 3, v = (ax + 2) % 3;
      for (int a = 0; a < N[u]; ++a)
        for (int b = 0; b < N[v]; ++b) {
          auto corner = [&](int da, int db) {
            std::array<int, 3> c{};
            c[ax] = side ? N[ax] : 0;
            c[u] = a + da;
            c[v] = b + db;
            return point(c);
          };
          // (u, v, ax) is right-handed: counterclockwise in (u, v) faces +ax.
          if (side)
            add_quad(s, corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1));
          else
            add_quad(s, corner(0, 0), corner(0, 1), corner(1, 1), corner(1, 0));
        }
    }
  return s;
}

Shell unit_cube() { return box(1, 1, 1, 1, 1, 1); }

// A prism over the polygon `base` (counterclockwise, z = 0) up to z = h; caps triangulated by
// `cap` (counterclockwise triangles of base indices), sides split along (k, k+1').
Shell prism(const std::vector<std::array<double, 2>>& base,
            const std::vector<std::array<int, 3>>& cap, double h) {
  Shell s;
  const int n = int(base.size());
  for (int z = 0; z < 2; ++z)
    for (const auto& p : base) s.points.push_back({p[0], p[1], z * h});
  for (const auto& t : cap) {
    s.triangles.push_back({t[0], t[2], t[1]});
    s.triangles.push_back({n + t[0], n + t[1], n + t[2]});
  }
  for (int k = 0; k < n; ++k) add_quad(s, k, (k + 1) % n, n + (k + 1) % n, n + k);
  return s;
}

// The L-shaped prism: the L (0,0) (2,0) (2,1) (1,1) (1,2) (0,2), height 1. Volume 3.
Shell l_prism() {
  return prism({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {3, 4, 5}},
               1);
}

// Schönhardt's twisted prism: a triangle and its copy rotated by `twist` radians, one unit
// above; each side quad is split along the diagonal that the twist makes reflex.
Shell schoenhardt(double twist) {
  Shell s;
  for (int z = 0; z < 2; ++z)
    for (int k = 0; k < 3; ++k) {
      const double a = 2 * M_PI * k / 3 + z * twist;
      s.points.push_back({std::cos(a), std::sin(a), double(z)});
    }
  s.triangles = {{0, 2, 1}, {3, 4, 5}};
  for (int k = 0; k < 3; ++k) {
    const int a = k, b = (k + 1) % 3;
    s.triangles.push_back({a, b, 3 + b});
    s.triangles.push_back({a, 3 + b, 3 + a});
  }
  return s;
}

// ---------------------------------------------------------------------------------------
// The independent exact checker.

// Six times the signed volume of the tetrahedron (a, b, c, d), exactly.
Q det6(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const auto A = ref::to_q(a), B = ref::to_q(b), C = ref::to_q(c), D = ref::to_q(d);
  return ref::dot(ref::cross(ref::sub(B, A), ref::sub(C, A)), ref::sub(D, A));
}

// Six times the volume enclosed by the shell, by the divergence theorem (absolute value:
// the shell may be oriented either way).
Q shell_volume6(const Shell& s) {
  Q sum = 0;
  const Point3 o = s.points[0];
  for (const auto& t : s.triangles) sum += det6(o, s.points[t[0]], s.points[t[1]], s.points[t[2]]);
  return abs(sum);
}

std::array<std::int32_t, 3> sorted(std::int32_t a, std::int32_t b, std::int32_t c) {
  std::array<std::int32_t, 3> f{a, b, c};
  std::sort(f.begin(), f.end());
  return f;
}

// p on the closed triangle abc, exactly.
bool on_triangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  if (ref::orient3d(a, b, c, p) != 0) return false;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int s = ref::orient2d(a[u], a[v], b[u], b[v], c[u], c[v]);
    if (s == 0) continue;
    return ref::orient2d(a[u], a[v], b[u], b[v], p[u], p[v]) * s >= 0 &&
           ref::orient2d(b[u], b[v], c[u], c[v], p[u], p[v]) * s >= 0 &&
           ref::orient2d(c[u], c[v], a[u], a[v], p[u], p[v]) * s >= 0;
  }
  return false;
}

// Face counts of a tet list (unordered faces).
std::map<std::array<std::int32_t, 3>, int> face_counts(const std::vector<std::array<std::int32_t, 4>>& tets) {
  std::map<std::array<std::int32_t, 3>, int> count;
  for (const auto& t : tets) {
    ++count[sorted(t[0], t[1], t[2])];
    ++count[sorted(t[0], t[1], t[3])];
    ++count[sorted(t[0], t[2], t[3])];
    ++count[sorted(t[1], t[2], t[3])];
  }
  return count;
}

// What is wrong with `m` as a tetrahedralization of `s` (see the file comment); empty when
// nothing is.
std::string mesh_defect(const Shell& s, const TetMesh& m) {
  auto str = [](auto... parts) {
    std::ostringstream os;
    (os << ... << parts);
    return os.str();
  };
  if (m.shell_point_count != std::int32_t(s.points.size())) return "wrong shell_point_count";
  if (m.points.size() < s.points.size()) return "fewer points than the shell";
  for (std::size_t i = 0; i < s.points.size(); ++i)
    if (m.points[i] != s.points[i]) return str("shell point ", i, " changed");
  if (m.tets.empty()) return "no tetrahedra";
  Q volume6 = 0;
  std::vector<char> used(m.points.size(), 0);
  for (std::size_t k = 0; k < m.tets.size(); ++k) {
    const auto& t = m.tets[k];
    for (auto v : t) {
      if (v < 0 || v >= std::int32_t(m.points.size())) return str("tet ", k, ": bad index ", v);
      used[v] = 1;
    }
    const Q d = det6(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
    if (sgn(d) <= 0) return str("tet ", k, " is not positively oriented");
    volume6 += d;
  }
  if (volume6 != shell_volume6(s)) return "tet volumes do not sum exactly to the shell's";
  for (std::size_t i = 0; i < used.size(); ++i)
    if (!used[i]) return str("point ", i, " in no tet");

  auto count = face_counts(m.tets);
  std::map<std::array<std::int32_t, 3>, int> shell_faces;
  for (const auto& t : s.triangles) ++shell_faces[sorted(t[0], t[1], t[2])];
  for (const auto& [f, k] : shell_faces)
    if (count[f] != 1)
      return str("shell triangle (", f[0], ", ", f[1], ", ", f[2], ") is a face of ", count[f],
                 " tets");
  for (const auto& [f, k] : count)
    if (k != (shell_faces.count(f) ? 1 : 2))
      return str("face (", f[0], ", ", f[1], ", ", f[2], ") is shared by ", k, " tets");
  for (std::size_t i = s.points.size(); i < m.points.size(); ++i)
    for (const auto& t : s.triangles)
      if (on_triangle(m.points[i], s.points[t[0]], s.points[t[1]], s.points[t[2]]))
        return str("Steiner point ", i, " lies on the shell");
  return {};
}

void check_mesh(const Shell& s, const TetMesh& m) { REQUIRE(mesh_defect(s, m) == ""); }

double min_gamma(const TetMesh& m) {
  double g = 1;
  for (const auto& t : m.tets)
    g = std::min(g, dfn::kernel::tetrahedron_gamma_gmsh(m.points[t[0]], m.points[t[1]],
                                                        m.points[t[2]], m.points[t[3]]));
  return g;
}

template <class Error>
std::string error_of(const Shell& s) {
  try {
    tetrahedralize_shell(s);
  } catch (const Error& e) {
    return e.what();
  }
  FAIL("no exception of the expected type");
  return {};
}

}  // namespace

// -----------------------------------------------------------------------------------------

TEST_CASE("unit cube of 12 triangles") {
  const Shell s = unit_cube();
  const TetMesh m = tetrahedralize_shell(s);
  check_mesh(s, m);
  CHECK(m.points.size() == 8);  // a cube needs no Steiner point
  double v = 0;
  for (const auto& t : m.tets)
    v += dfn::kernel::tetrahedron_volume_inexact(m.points[t[0]], m.points[t[1]], m.points[t[2]],
                                                 m.points[t[3]]);
  CHECK(std::abs(v - 1) <= 1e-14);
}

TEST_CASE("inward-oriented cube is accepted and meshed the same way") {
  Shell s = unit_cube();
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
  check_mesh(s, tetrahedralize_shell(s));
}

TEST_CASE("cube with 4x4 triangulated faces keeps every shell triangle") {
  const Shell s = box(1, 1, 1, 4, 4, 4);
  REQUIRE(s.points.size() == 98);
  REQUIRE(s.triangles.size() == 192);
  const TetMesh m = tetrahedralize_shell(s);
  check_mesh(s, m);
  double v = 0;
  for (const auto& t : m.tets)
    v += dfn::kernel::tetrahedron_volume_inexact(m.points[t[0]], m.points[t[1]], m.points[t[2]],
                                                 m.points[t[3]]);
  CHECK(std::abs(v - 1) <= 1e-13);
}

TEST_CASE("non-convex L-shaped prism") {
  const Shell s = l_prism();
  REQUIRE((shell_volume6(s) == 18));  // volume 3
  check_mesh(s, tetrahedralize_shell(s));
}

TEST_CASE("Schoenhardt's prism gets an interior Steiner point, shell kept") {
  const Shell s = schoenhardt(0.5);
  // Independently: each side diagonal (a, b') is reflex, i.e. the far corner a' of the
  // neighbouring triangle lies outside (above) the triangle (a, b, b'), outward oriented.
  for (int k = 0; k < 3; ++k) {
    const int a = k, b = (k + 1) % 3;
    REQUIRE(ref::orient3d(s.points[a], s.points[b], s.points[3 + b], s.points[3 + a]) > 0);
  }
  const TetMesh m = tetrahedralize_shell(s);
  check_mesh(s, m);
  REQUIRE(m.points.size() > s.points.size());
  for (std::size_t i = s.points.size(); i < m.points.size(); ++i) {
    // Strictly between the two caps, and (check_mesh) on no shell triangle; with the exact
    // volume equality and positive tets, it is strictly inside.
    CHECK(m.points[i].z > 0);
    CHECK(m.points[i].z < 1);
  }
  // Twisted the other way, the diagonals are convex: no Steiner point is needed.
  const Shell convex = schoenhardt(-0.5);
  const TetMesh mc = tetrahedralize_shell(convex);
  check_mesh(convex, mc);
  CHECK(mc.points.size() == 6);
}

TEST_CASE("a single tetrahedron gives exactly one tetrahedron") {
  Shell s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const TetMesh m = tetrahedralize_shell(s);
  check_mesh(s, m);
  REQUIRE(m.tets.size() == 1);
  REQUIRE(m.points.size() == 4);
  // The positive orientation is exact: orient3d of the one tet is +1 (reference).
  const auto& t = m.tets[0];
  CHECK(ref::orient3d(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) == 1);
}

TEST_CASE("a prism cut by a plane: the two sub-shells mesh conformingly") {
  // The unit cube cut by z = 1/2 + x/4 + y/8 (dyadic, so points on it are exact doubles).
  // The cut is a quad fanned around an interior point: 4 triangles shared by both parts.
  auto zc = [](double x, double y) { return 0.5 + 0.25 * x + 0.125 * y; };
  // Global points: bottom 0..3, cut 4..7 (over the same x, y), top 8..11, cut centre 12.
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // counterclockwise from above
  std::vector<Point3> all;
  for (auto& p : xy) all.push_back({p[0], p[1], 0});
  for (auto& p : xy) all.push_back({p[0], p[1], zc(p[0], p[1])});
  for (auto& p : xy) all.push_back({p[0], p[1], 1});
  all.push_back({0.5, 0.5, zc(0.5, 0.5)});
  for (int k = 0; k < 4; ++k) REQUIRE(ref::orient3d(all[4], all[5], all[6], all[4 + k]) == 0);
  REQUIRE(ref::orient3d(all[4], all[5], all[6], all[12]) == 0);

  // The part below the cut (lower) or above it, as triangles over global ids, outward.
  auto part_triangles = [](bool lower) {
    std::vector<std::array<int, 3>> tris;
    const int lo = lower ? 0 : 4, hi = lower ? 4 : 8;
    if (lower) {  // bottom, facing down; cut fan, facing up
      tris.push_back({0, 2, 1});
      tris.push_back({0, 3, 2});
      for (int k = 0; k < 4; ++k) tris.push_back({12, 4 + k, 4 + (k + 1) % 4});
    } else {  // cut fan, facing down; top, facing up
      for (int k = 0; k < 4; ++k) tris.push_back({12, 4 + (k + 1) % 4, 4 + k});
      tris.push_back({8, 9, 10});
      tris.push_back({8, 10, 11});
    }
    for (int k = 0; k < 4; ++k) {
      const int a = lo + k, b = lo + (k + 1) % 4;
      tris.push_back({a, b, hi + (k + 1) % 4});
      tris.push_back({a, hi + (k + 1) % 4, hi + k});
    }
    return tris;
  };
  // The same as a Shell with local point numbers.
  auto part = [&](bool lower, std::vector<int>& ids) {
    std::map<int, int> local;
    Shell s;
    ids.clear();
    for (const auto& t : part_triangles(lower)) {
      std::array<std::int32_t, 3> lt;
      for (int k = 0; k < 3; ++k) {
        auto [it, fresh] = local.emplace(t[k], int(ids.size()));
        if (fresh) {
          ids.push_back(t[k]);
          s.points.push_back(all[t[k]]);
        }
        lt[k] = it->second;
      }
      s.triangles.push_back(lt);
    }
    return s;
  };
  std::vector<int> ids_lo, ids_hi;
  const Shell lower = part(true, ids_lo), upper = part(false, ids_hi);
  const TetMesh ml = tetrahedralize_shell(lower), mu = tetrahedralize_shell(upper);
  check_mesh(lower, ml);
  check_mesh(upper, mu);

  // The union, merged by exact coordinates: faces on the cube's boundary once, all others
  // (the cut triangles included) twice; exact total volume 1.
  std::map<std::array<double, 3>, int> merged;
  std::vector<Point3> points;
  std::vector<std::array<std::int32_t, 4>> tets;
  for (const TetMesh* m : {&ml, &mu})
    for (const auto& t : m->tets) {
      std::array<std::int32_t, 4> g;
      for (int k = 0; k < 4; ++k) {
        const Point3& p = m->points[t[k]];
        auto [it, fresh] = merged.emplace(std::array<double, 3>{p.x, p.y, p.z}, int(points.size()));
        if (fresh) points.push_back(p);
        g[k] = it->second;
      }
      tets.push_back(g);
    }
  Q volume6 = 0;
  for (const auto& t : tets) volume6 += det6(points[t[0]], points[t[1]], points[t[2]], points[t[3]]);
  CHECK((volume6 == 6));
  int cut_faces = 0;
  for (const auto& [f, k] : face_counts(tets)) {
    const Point3 &a = points[f[0]], &b = points[f[1]], &c = points[f[2]];
    bool on_box = false;
    for (int axis = 0; axis < 3; ++axis)
      for (double side : {0.0, 1.0})
        on_box = on_box || (a[axis] == side && b[axis] == side && c[axis] == side);
    INFO("face " << f[0] << " " << f[1] << " " << f[2]);
    CHECK(k == (on_box ? 1 : 2));
    if (ref::orient3d(all[4], all[5], all[6], a) == 0 && ref::orient3d(all[4], all[5], all[6], b) == 0 &&
        ref::orient3d(all[4], all[5], all[6], c) == 0)
      ++cut_faces;
  }
  CHECK(cut_faces == 4);  // exactly the 4 shared cut triangles, unsplit
}

TEST_CASE("bad shells throw ShellError naming the defect and the element") {
  SECTION("open shell") {
    Shell s = unit_cube();
    s.triangles.pop_back();
    const std::string what = error_of<ShellError>(s);
    CHECK_THAT(what, Catch::Contains("open edge") && Catch::Contains("not closed"));
  }
  SECTION("dangling index") {
    Shell s = unit_cube();
    s.triangles[3][1] = 8;
    const std::string what = error_of<ShellError>(s);
    CHECK_THAT(what, Catch::Contains("index out of range") && Catch::Contains("triangle 3") &&
                         Catch::Contains("point 8"));
    s.triangles[3][1] = -1;
    CHECK_THAT(error_of<ShellError>(s), Catch::Contains("index out of range"));
  }
  SECTION("degenerate triangle") {
    Shell s = unit_cube();
    s.points[1] = {0.5, 0.5, 0};  // on the segment from point 0 to point 3
    std::int64_t first = -1;     // the first triangle with collinear corners (reference)
    for (std::size_t t = 0; t < s.triangles.size() && first < 0; ++t)
      if (ref::collinear(s.points[s.triangles[t][0]], s.points[s.triangles[t][1]],
                         s.points[s.triangles[t][2]]))
        first = std::int64_t(t);
    REQUIRE(first >= 0);
    try {
      tetrahedralize_shell(s);
      FAIL("no exception");
    } catch (const ShellError& e) {
      CHECK(e.defect() == ShellDefect::DegenerateTriangle);
      CHECK(e.element() == first);
      CHECK_THAT(std::string(e.what()), Catch::Contains("collinear"));
    }
  }
  SECTION("inconsistent orientation") {
    Shell s = unit_cube();
    std::swap(s.triangles[5][1], s.triangles[5][2]);
    CHECK_THAT(error_of<ShellError>(s), Catch::Contains("inconsistent orientation"));
  }
  SECTION("non-manifold edge") {
    // Two tetrahedra glued along one edge (0, 1): that edge is in four triangles. (The
    // second is the first turned half a turn about the x axis, so also outward.)
    Shell s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}, {0, 0, -1}};
    s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                   {0, 4, 1}, {0, 1, 5}, {0, 5, 4}, {1, 4, 5}};
    CHECK_THAT(error_of<ShellError>(s), Catch::Contains("non-manifold edge"));
  }
  SECTION("duplicate, unused and non-finite points") {
    Shell s = unit_cube();
    s.points.push_back(s.points[2]);
    CHECK_THAT(error_of<ShellError>(s), Catch::Contains("duplicate point") && Catch::Contains("2 and 8"));
    s.points.back() = {5, 5, 5};
    CHECK_THAT(error_of<ShellError>(s), Catch::Contains("unused point") && Catch::Contains("point 8"));
    s.points.back() = {std::nan(""), 0, 0};
    CHECK_THAT(error_of<ShellError>(s), Catch::Contains("non-finite"));
  }
  SECTION("two bodies") {
    Shell s = unit_cube();
    const Shell t = box(1, 1, 1, 1, 1, 1);
    for (const auto& p : t.points) s.points.push_back({p.x + 3, p.y, p.z});
    for (const auto& tri : t.triangles) s.triangles.push_back({tri[0] + 8, tri[1] + 8, tri[2] + 8});
    CHECK_THAT(error_of<ShellError>(s), Catch::Contains("disconnected"));
  }
  SECTION("flat pillow") {
    // A square covered twice, with different diagonals on the two sides: closed,
    // consistently oriented, manifold, and of zero volume.
    Shell s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    s.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 0, 3}, {1, 3, 2}};
    CHECK_THAT(error_of<ShellError>(s), Catch::Contains("flat"));
  }
  SECTION("too small") {
    Shell s;
    CHECK_THAT(error_of<ShellError>(s), Catch::Contains("too small"));
  }
}

TEST_CASE("a self-intersecting shell throws TetgenError") {
  // The cube with corner 7 pulled through the bottom face: its triangles cross the bottom.
  Shell s = unit_cube();
  s.points[7] = {0.5, 0.5, -1};
  try {
    tetrahedralize_shell(s);
    FAIL("no exception");
  } catch (const TetgenError& e) {
    CHECK(e.code() == 3);
    CHECK_THAT(std::string(e.what()), Catch::Contains("self-intersection"));
  }
  // TetGen failing must leave it usable: the next call works.
  check_mesh(unit_cube(), tetrahedralize_shell(unit_cube()));
}

TEST_CASE("an internal assertion of TetGen is a TetgenError, not an abort") {
  // A folded shell from a random network (before TolAngle snaps were bounded): TetGen 1.5
  // stops on an assert (in insphere_s()).
  Shell s;
  s.points = {
      {0.031795136097482649, 0.33333333333333331, 0.038337452423841595},
      {0.034757639556123668, 0.33333333333333331, 0.034757639556123668},
      {0.027127590808585882, 0.31991535872883781, 0.027127590808585882},
      {0, 0.31243360170802886, 0.050512443656195984},
      {0, 0.27220959214796075, 0},
      {0.19400551740379801, 0.23737342579770834, 0.19400551740379801},
      {0, 0, 0},
      {0.27738229682524151, 0.18492153121682767, 0.27738229682524151},
      {0.14251680081378848, 0.16796712891392143, 0.25195069337088216},
      {0, 0.15005085494185277, 0.22507628241277919},
      {0.041469024531025571, 0.33333333333333331, 0.041469024531025571}};
  s.triangles = {{0, 1, 2}, {3, 0, 2}, {4, 3, 2}, {2, 5, 6}, {2, 6, 4}, {5, 7, 6}, {8, 6, 7}, {8, 9, 6}, {5, 10, 9}, {5, 9, 8}, {8, 7, 5}, {3, 6, 9}, {3, 4, 6}, {3, 9, 0}, {9, 10, 0}, {1, 10, 2}, {10, 5, 2}, {0, 10, 1}};
  try {
    tetrahedralize_shell(s);
    FAIL("no exception");
  } catch (const TetgenError& e) {
    CHECK(e.code() == 11);
    CHECK_THAT(std::string(e.what()), Catch::Contains("internal assertion"));
  } catch (const ShellError& e) {
    FAIL("the shell passes validation: " << e.what());
  }
  // And TetGen stays usable, twice over (abort() must be trappable again).
  check_mesh(unit_cube(), tetrahedralize_shell(unit_cube()));
  CHECK_THROWS_AS(tetrahedralize_shell(s), TetgenError);
  check_mesh(unit_cube(), tetrahedralize_shell(unit_cube()));
}

TEST_CASE("options: switches and range checks") {
  TetrahedralizeOptions o;
  CHECK(tetgen_switches(o) == "pYMzQ");
  o.quality = true;
  CHECK(tetgen_switches(o) == "pYMzQq2/0");
  o.max_radius_edge_ratio = 1.5;
  o.min_dihedral_degrees = 12.5;
  CHECK(tetgen_switches(o) == "pYMzQq1.5/12.5");
  o.quality = false;
  o.max_volume = 0.25;
  CHECK(tetgen_switches(o) == "pYMzQq1.5/12.5a0.25");
  o.max_volume = -1;
  CHECK_THROWS_AS(tetgen_switches(o), dfn::kernel::InputError);
  o.max_volume = 0;
  o.quality = true;
  o.max_radius_edge_ratio = 0.5;
  CHECK_THROWS_AS(tetrahedralize_shell(unit_cube(), o), dfn::kernel::InputError);
  o.max_radius_edge_ratio = 2;
  o.min_dihedral_degrees = 90;
  CHECK_THROWS_AS(tetgen_switches(o), dfn::kernel::InputError);
}

TEST_CASE("quality refinement raises the minimum gamma of an elongated box") {
  // A 4 x 1 x 1 box with square faces of side 1/4: without refinement TetGen's boundary
  // recovery leaves poor interior tetrahedra; -q with a 15 degree dihedral bound adds
  // interior Steiner points and improves the worst one (measured: 0.18 -> 0.28).
  const Shell s = box(4, 1, 1, 16, 4, 4);
  const TetMesh plain = tetrahedralize_shell(s);
  TetrahedralizeOptions o;
  o.quality = true;
  o.min_dihedral_degrees = 15;
  const TetMesh refined = tetrahedralize_shell(s, o);
  check_mesh(s, plain);
  check_mesh(s, refined);
  CHECK(refined.points.size() > plain.points.size());
  CHECK(min_gamma(refined) > min_gamma(plain) + 0.05);
}

TEST_CASE("a volume bound adds interior points and keeps the shell") {
  const Shell s = box(1, 1, 1, 4, 4, 4);
  TetrahedralizeOptions o;
  o.max_volume = 0.001;
  const TetMesh m = tetrahedralize_shell(s, o);
  check_mesh(s, m);
  CHECK(m.points.size() > s.points.size() + 50);
}

TEST_CASE("two threads meshing different shells agree with the sequential results") {
  const Shell a = box(1, 1, 1, 4, 4, 4), b = l_prism(), c = schoenhardt(0.5);
  TetrahedralizeOptions qa;
  qa.max_volume = 0.01;
  const TetMesh ra = tetrahedralize_shell(a, qa), rb = tetrahedralize_shell(b, qa),
                rc = tetrahedralize_shell(c);
  std::atomic<int> mismatches{0};
  auto same = [](const TetMesh& x, const TetMesh& y) { return x.points == y.points && x.tets == y.tets; };
  std::thread t1([&] {
    for (int i = 0; i < 40; ++i)
      if (!same(tetrahedralize_shell(a, qa), ra)) ++mismatches;
  });
  std::thread t2([&] {
    for (int i = 0; i < 200; ++i) {
      if (!same(tetrahedralize_shell(b, qa), rb)) ++mismatches;
      if (!same(tetrahedralize_shell(c), rc)) ++mismatches;
    }
  });
  t1.join();
  t2.join();
  CHECK(mismatches == 0);
}

// -----------------------------------------------------------------------------------------
// Properties.

namespace {

// An integer in [lo, hi], independent of RapidCheck's size.
int uniform(int lo, int hi) { return *rc::gen::resize(100, rc::gen::inRange(lo, hi + 1)); }

// A random affine image of the cube [-1, 1]^3 or of the octahedron |x|+|y|+|z| <= 1, with
// small integer matrix entries and translation (exact points), and random quad diagonals.
Shell random_convex_shell() {
  std::array<std::array<int, 3>, 3> A;
  long det = 0;
  while (det == 0) {
    for (auto& row : A)
      for (auto& e : row) e = uniform(-4, 4);
    det = long(A[0][0]) * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
          long(A[0][1]) * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
          long(A[0][2]) * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  }
  const std::array<int, 3> shift{uniform(-8, 8), uniform(-8, 8), uniform(-8, 8)};
  const double scale = std::ldexp(1.0, uniform(-20, 20));
  auto image = [&](double x, double y, double z) {
    const double p[3] = {x, y, z};
    double q[3];
    for (int r = 0; r < 3; ++r) q[r] = scale * (A[r][0] * p[0] + A[r][1] * p[1] + A[r][2] * p[2] + shift[r]);
    return Point3{q[0], q[1], q[2]};
  };
  Shell s;
  if (*rc::gen::arbitrary<bool>()) {
    const Shell c = unit_cube();
    for (const auto& p : c.points) s.points.push_back(image(2 * p.x - 1, 2 * p.y - 1, 2 * p.z - 1));
    // The cube's quads again, each with a random diagonal.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) add_quad(s, q[0], q[1], q[2], q[3], *rc::gen::arbitrary<bool>());
  } else {
    const double v[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& p : v) s.points.push_back(image(p[0], p[1], p[2]));
    for (int sx : {0, 1})
      for (int sy : {2, 3})
        for (int sz : {4, 5}) {
          // Outward when the octant's sign pattern is even, else reversed.
          const bool even = ((sx == 1) + (sy == 3) + (sz == 5)) % 2 == 0;
          if (even)
            s.triangles.push_back({sx, sy, sz});
          else
            s.triangles.push_back({sx, sz, sy});
        }
  }
  return s;
}

}  // namespace

TEST_CASE("property: random convex polyhedra are meshed exactly") {
  rc::prop("volume conserved exactly, shell kept, tets positive", [] {
    const Shell s = random_convex_shell();
    const TetMesh m = tetrahedralize_shell(s);
    RC_ASSERT(mesh_defect(s, m) == "");
    // A convex polyhedron never needs a Steiner point, but TetGen's boundary recovery is a
    // heuristic and sometimes adds (and keeps) one in the interior; that is allowed.
    RC_CLASSIFY(m.points.size() > s.points.size(), "with interior Steiner points");
  });
}

TEST_CASE("property: random boxes with random grids, with and without quality") {
  rc::prop("box meshes check exactly", [] {
    const double L = uniform(1, 8), W = uniform(1, 8), H = uniform(1, 8);
    const Shell s = box(L, W, H, uniform(1, 4), uniform(1, 4), uniform(1, 4));
    TetrahedralizeOptions o;
    o.quality = *rc::gen::arbitrary<bool>();
    o.min_dihedral_degrees = o.quality ? uniform(0, 12) : 0;
    RC_ASSERT(mesh_defect(s, tetrahedralize_shell(s, o)) == "");
  });
}
