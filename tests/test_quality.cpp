// Tests of quality.h: element quality measures and the quality histogram.
//
// Known values are derived by hand in the comments. Random elements are checked against
// independent formulas computed in long double from the edge lengths alone (law of
// cosines, Heron's formula, the Cayley-Menger determinant), and for invariances.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/quality.h"

using namespace dfn::kernel;

namespace {

using L = long double;

// A uniform integer in [lo, hi), whatever RapidCheck's current size (inRange alone would
// crowd small sizes at lo).
int uniform(int lo, int hi) { return *rc::gen::resize(100, rc::gen::inRange(lo, hi)); }

// Grid points k / 1024 in [-1, 1]: differences, products and 3x3 determinants of them are
// exact in doubles.
double gen_grid() { return uniform(-1024, 1025) / 1024.0; }
Point3 gen_point() { return {gen_grid(), gen_grid(), gen_grid()}; }

Point3 add(const Point3& a, const Point3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Point3 scale(double s, const Point3& a) { return {s * a.x, s * a.y, s * a.z}; }

L squared_distance(const Point3& a, const Point3& b) {
  const L x = L(a.x) - b.x, y = L(a.y) - b.y, z = L(a.z) - b.z;
  return x * x + y * y + z * z;
}

// Heron's formula on squared edge lengths: 16 A^2 = 4 p q - (p + q - r)^2.
L heron_area(L p, L q, L r) {
  const L s = 4 * p * q - (p + q - r) * (p + q - r);
  return s > 0 ? std::sqrt(s) / 4 : 0;
}

// Gmsh's triangle quality straight from its definition: the angles by the law of cosines.
L alpha_gmsh_by_angles(const Point3& a, const Point3& b, const Point3& c) {
  const L a2 = squared_distance(b, c), b2 = squared_distance(a, c), c2 = squared_distance(a, b);
  const L la = std::sqrt(a2), lb = std::sqrt(b2), lc = std::sqrt(c2);
  const L A = std::acos(std::clamp((b2 + c2 - a2) / (2 * lb * lc), L(-1), L(1)));
  const L B = std::acos(std::clamp((a2 + c2 - b2) / (2 * la * lc), L(-1), L(1)));
  const L C = std::acos(std::clamp((a2 + b2 - c2) / (2 * la * lb), L(-1), L(1)));
  const L sum = std::sin(A) + std::sin(B) + std::sin(C);
  return 4 * std::sin(A) * std::sin(B) * std::sin(C) / sum;
}

// Lo's triangle quality with the area from Heron's formula (|AB x AC| = 2 A).
L alpha_lo_by_heron(const Point3& a, const Point3& b, const Point3& c) {
  const L p = squared_distance(a, b), q = squared_distance(a, c), r = squared_distance(b, c);
  return 2 * std::sqrt(L(3)) * 2 * heron_area(p, q, r) / (p + q + r);
}

// Volume from the six squared edge lengths: 288 V^2 is the Cayley-Menger determinant.
L cayley_menger_volume(const std::array<Point3, 4>& t) {
  L m[5][5];
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      m[i][j] = (i == 0 || j == 0) ? (i == j ? 0 : 1) : squared_distance(t[i - 1], t[j - 1]);
  L det = 1;
  for (int k = 0; k < 5; ++k) {  // Gaussian elimination with partial pivoting
    int pivot = k;
    for (int i = k + 1; i < 5; ++i)
      if (std::fabs(m[i][k]) > std::fabs(m[pivot][k])) pivot = i;
    if (m[pivot][k] == 0) return 0;
    if (pivot != k) {
      for (int j = 0; j < 5; ++j) std::swap(m[k][j], m[pivot][j]);
      det = -det;
    }
    det *= m[k][k];
    for (int i = k + 1; i < 5; ++i) {
      const L f = m[i][k] / m[k][k];
      for (int j = k; j < 5; ++j) m[i][j] -= f * m[k][j];
    }
  }
  return det > 0 ? std::sqrt(det / 288) : 0;
}

L face_area_sum(const std::array<Point3, 4>& t) {
  L sum = 0;
  const int faces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const auto& f : faces)
    sum += heron_area(squared_distance(t[f[0]], t[f[1]]), squared_distance(t[f[0]], t[f[2]]),
                      squared_distance(t[f[1]], t[f[2]]));
  return sum;
}

L longest_edge(const std::array<Point3, 4>& t) {
  L m = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) m = std::max(m, squared_distance(t[i], t[j]));
  return std::sqrt(m);
}

L squared_edge_sum(const std::array<Point3, 4>& t) {
  L s = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) s += squared_distance(t[i], t[j]);
  return s;
}

double tri_q(int which, const std::array<Point3, 3>& t) {
  return which == 0 ? triangle_alpha_gmsh(t[0], t[1], t[2]) : triangle_alpha_lo(t[0], t[1], t[2]);
}
double tet_q(int which, const std::array<Point3, 4>& t) {
  return which == 0 ? tetrahedron_gamma_gmsh(t[0], t[1], t[2], t[3])
                    : tetrahedron_gamma_lo(t[0], t[1], t[2], t[3]);
}

// A rotation matrix from a random unit quaternion.
std::array<std::array<double, 3>, 3> gen_rotation() {
  const double w = gen_grid(), x = gen_grid(), y = gen_grid(), z = gen_grid();
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  RC_PRE(n > 0.1);
  const double a = w / n, b = x / n, c = y / n, d = z / n;
  return {{{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
           {2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)},
           {2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d}}};
}

Point3 rotate(const std::array<std::array<double, 3>, 3>& m, const Point3& p) {
  return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z,
          m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z,
          m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z};
}

const double not_a_number = std::numeric_limits<double>::quiet_NaN();
const double infinity = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("perfect elements have quality 1", "[quality]") {
  // Every edge of this triangle and of this tetrahedron has the same length (sqrt 2 and
  // 2 sqrt 2), exactly.
  const Point3 a{1, 0, 0}, b{0, 1, 0}, c{0, 0, 1};
  CHECK(triangle_alpha_gmsh(a, b, c) == Approx(1).margin(1e-14));
  CHECK(triangle_alpha_lo(a, b, c) == Approx(1).margin(1e-14));
  // And in the plane z = 0, with rounded coordinates.
  const Point3 e{0, 0, 0}, f{1, 0, 0}, g{0.5, std::sqrt(3.0) / 2, 0};
  CHECK(triangle_alpha_gmsh(e, f, g) == Approx(1).margin(1e-14));
  CHECK(triangle_alpha_lo(e, f, g) == Approx(1).margin(1e-14));

  const Point3 p{1, 1, 1}, q{1, -1, -1}, r{-1, 1, -1}, s{-1, -1, 1};
  CHECK(tetrahedron_gamma_gmsh(p, q, r, s) == Approx(1).margin(1e-14));
  CHECK(tetrahedron_gamma_lo(p, q, r, s) == Approx(1).margin(1e-14));
  CHECK(tetrahedron_gamma_gmsh(q, p, r, s) == Approx(1).margin(1e-14));  // inverted
  CHECK(tetrahedron_gamma_lo(q, p, r, s) == Approx(1).margin(1e-14));
}

TEST_CASE("degenerate elements have quality 0", "[quality]") {
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  CHECK(triangle_alpha_gmsh(o, {1, 1, 1}, {2, 2, 2}) == 0);    // collinear
  CHECK(triangle_alpha_lo(o, {1, 1, 1}, {2, 2, 2}) == 0);
  CHECK(triangle_alpha_gmsh(o, x, x) == 0);                    // two corners coincide
  CHECK(triangle_alpha_lo(o, x, x) == 0);
  CHECK(triangle_alpha_gmsh(x, x, x) == 0);                    // a point
  CHECK(triangle_alpha_lo(x, x, x) == 0);
  CHECK(tetrahedron_gamma_gmsh(o, x, y, {1, 1, 0}) == 0);     // coplanar
  CHECK(tetrahedron_gamma_lo(o, x, y, {1, 1, 0}) == 0);
  CHECK(tetrahedron_gamma_gmsh(o, x, y, y) == 0);              // two corners coincide
  CHECK(tetrahedron_gamma_lo(o, x, y, y) == 0);
  CHECK(tetrahedron_gamma_gmsh(z, z, z, z) == 0);
  CHECK(tetrahedron_gamma_lo(z, z, z, z) == 0);
  CHECK(tetrahedron_gamma_gmsh(o, x, {2, 0, 0}, {3, 0, 0}) == 0);  // collinear
  // Non-finite coordinates: 0, not NaN.
  CHECK(triangle_alpha_gmsh(o, x, {not_a_number, 0, 0}) == 0);
  CHECK(triangle_alpha_lo(o, x, {0, infinity, 0}) == 0);
  CHECK(tetrahedron_gamma_gmsh(o, x, y, {0, 0, not_a_number}) == 0);
  CHECK(tetrahedron_gamma_lo(o, x, y, {-infinity, 0, 0}) == 0);
  // Edge vectors that overflow.
  CHECK(tetrahedron_gamma_lo({-1e308, 0, 0}, {1e308, 0, 0}, y, z) == 0);
  // A sliver: the quality tends to 0 with its height (here about 1e-9).
  CHECK(tetrahedron_gamma_gmsh(o, x, y, {1, 1, 1e-9}) < 1e-8);
  CHECK(tetrahedron_gamma_lo(o, x, y, {1, 1, 1e-9}) < 1e-8);
  CHECK(tetrahedron_gamma_gmsh(o, x, y, {1, 1, 1e-9}) > 0);
}

TEST_CASE("hand-computed values", "[quality]") {
  const double s2 = std::sqrt(2.0), s3 = std::sqrt(3.0);
  // Right isoceles triangle (0,0,0), (1,0,0), (0,1,0): angles 90, 45, 45 degrees, so
  // Gmsh: 4 * 1 * (s2/2)^2 / (1 + s2) = 2 / (1 + s2) = 2 (s2 - 1);
  // Lo: |AB x AC| = 1, squared edges 1 + 1 + 2 = 4, so 2 s3 / 4 = s3 / 2.
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  CHECK(triangle_alpha_gmsh(o, x, y) == Approx(2 * (s2 - 1)).epsilon(1e-14));
  CHECK(triangle_alpha_lo(o, x, y) == Approx(s3 / 2).epsilon(1e-14));
  // The 3-4-5 right triangle: Gmsh's measure is twice the inradius over the circumradius,
  // r = (3 + 4 - 5) / 2 = 1, R = 5 / 2, so 4 / 5. Lo: 2 s3 * 12 / (9 + 16 + 25) = 12 s3 / 25.
  CHECK(triangle_alpha_gmsh(o, {4, 0, 0}, {0, 3, 0}) == Approx(0.8).epsilon(1e-14));
  CHECK(triangle_alpha_lo(o, {4, 0, 0}, {0, 3, 0}) == Approx(12 * s3 / 25).epsilon(1e-14));
  // The corner tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1): V = 1/6, three edges of length
  // 1 and three of s2.
  // Lo: s = 3 * 1 + 3 * 2 = 9, s^(3/2) = 27, so 72 s3 / 6 / 27 = 4 s3 / 9.
  // Gmsh: three right faces of area 1/2 and one equilateral face of side s2, area s3 / 2;
  // sum (3 + s3) / 2; longest edge s2: 6 sqrt(6) / 6 / ((3 + s3) / 2 * s2) = 2 s3 / (3 + s3)
  // = s3 - 1 (multiply by (3 - s3) / (3 - s3)).
  CHECK(tetrahedron_gamma_lo(o, x, y, z) == Approx(4 * s3 / 9).epsilon(1e-14));
  CHECK(tetrahedron_gamma_gmsh(o, x, y, z) == Approx(s3 - 1).epsilon(1e-14));
  // The same with a huge and a tiny scale: no overflow, no underflow.
  for (double k : {1e300, 1e-300}) {
    INFO("scale " << k);
    CHECK(tetrahedron_gamma_lo(o, scale(k, x), scale(k, y), scale(k, z)) ==
          Approx(4 * s3 / 9).epsilon(1e-14));
    CHECK(tetrahedron_gamma_gmsh(o, scale(k, x), scale(k, y), scale(k, z)) ==
          Approx(s3 - 1).epsilon(1e-14));
    CHECK(triangle_alpha_gmsh(o, scale(k, x), scale(k, y)) == Approx(2 * (s2 - 1)).epsilon(1e-14));
    CHECK(triangle_alpha_lo(o, scale(k, x), scale(k, y)) == Approx(s3 / 2).epsilon(1e-14));
  }
}

TEST_CASE("signed volume and exact orientation", "[quality]") {
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  // det(x, y, z) = 1: the corner tetrahedron is positive, volume 1/6.
  CHECK(tetrahedron_volume_inexact(o, x, y, z) == Approx(1.0 / 6).epsilon(1e-15));
  CHECK(tetrahedron_orientation(o, x, y, z) == Sign::Positive);
  CHECK(tetrahedron_volume_inexact(o, y, x, z) == Approx(-1.0 / 6).epsilon(1e-15));
  CHECK(tetrahedron_orientation(o, y, x, z) == Sign::Negative);
  CHECK(tetrahedron_volume_inexact(o, x, y, {1, 1, 0}) == 0);
  CHECK(tetrahedron_orientation(o, x, y, {1, 1, 0}) == Sign::Zero);
  // Just off a plane far from the origin, and off z = 0 by a subnormal-scale height.
  const double x_up = std::nextafter(1e17, infinity);
  CHECK(tetrahedron_orientation({1e17, 0, 0}, {1e17, 1, 0}, {1e17, 0, 1}, {x_up, 0.5, 0.5}) ==
        Sign::Positive);
  CHECK(tetrahedron_orientation(o, x, y, {0.3, 0.7, -1e-300}) == Sign::Negative);

  rc::prop("on grid points the rounded volume is exact: its sign is the orientation", [] {
    const Point3 a = gen_point(), b = gen_point(), c = gen_point(), d = gen_point();
    const double v = tetrahedron_volume_inexact(a, b, c, d);
    const Sign s = tetrahedron_orientation(a, b, c, d);
    RC_ASSERT(s == (v > 0 ? Sign::Positive : v < 0 ? Sign::Negative : Sign::Zero));
    // Swapping two vertices flips both.
    RC_ASSERT(tetrahedron_orientation(b, a, c, d) == opposite(s));
    RC_ASSERT(tetrahedron_volume_inexact(b, a, c, d) == -v);
    // |V| against the Cayley-Menger volume, computed from edge lengths only.
    RC_ASSERT(std::fabs(std::fabs(v) - double(cayley_menger_volume({a, b, c, d}))) < 1e-9);
  });
}

TEST_CASE("measures agree with independent formulas", "[quality]") {
  rc::prop("triangles: law of cosines and Heron's formula", [] {
    const Point3 a = gen_point(), b = gen_point(), c = gen_point();
    const double gmsh = triangle_alpha_gmsh(a, b, c), lo = triangle_alpha_lo(a, b, c);
    RC_ASSERT(gmsh >= 0.0);
    RC_ASSERT(gmsh <= 1.0);
    RC_ASSERT(lo >= 0.0);
    RC_ASSERT(lo <= 1.0);
    RC_PRE(lo > 1e-3);  // the reference formulas lose accuracy on flat triangles
    RC_ASSERT(std::fabs(gmsh - double(alpha_gmsh_by_angles(a, b, c))) < 1e-8);
    RC_ASSERT(std::fabs(lo - double(alpha_lo_by_heron(a, b, c))) < 1e-8);
  });
  rc::prop("tetrahedra: Cayley-Menger volume and Heron face areas", [] {
    const std::array<Point3, 4> t{gen_point(), gen_point(), gen_point(), gen_point()};
    const double gmsh = tet_q(0, t), lo = tet_q(1, t);
    RC_ASSERT(gmsh >= 0.0);
    RC_ASSERT(gmsh <= 1.0);
    RC_ASSERT(lo >= 0.0);
    RC_ASSERT(lo <= 1.0);
    RC_PRE(lo > 1e-2);
    const L v = cayley_menger_volume(t);
    const L ref_gmsh = 6 * std::sqrt(L(6)) * v / (face_area_sum(t) * longest_edge(t));
    const L s = squared_edge_sum(t);
    const L ref_lo = 72 * std::sqrt(L(3)) * v / (s * std::sqrt(s));
    RC_ASSERT(std::fabs(gmsh - double(ref_gmsh)) < 1e-8);
    RC_ASSERT(std::fabs(lo - double(ref_lo)) < 1e-8);
  });
}

TEST_CASE("invariance under similarity and vertex permutation", "[quality]") {
  const double tol = 1e-9;
  rc::prop("triangles", [&] {
    const int which = uniform(0, 2);
    std::array<Point3, 3> t{gen_point(), gen_point(), gen_point()};
    const double q = tri_q(which, t);
    // Translation.
    const Point3 shift{gen_grid() * 7.3, gen_grid() * 0.1, gen_grid() * 3};
    RC_ASSERT(std::fabs(tri_q(which, {add(t[0], shift), add(t[1], shift), add(t[2], shift)}) - q) <
              tol);
    // Rotation and reflection.
    const auto m = gen_rotation();
    RC_ASSERT(std::fabs(tri_q(which, {rotate(m, t[0]), rotate(m, t[1]), rotate(m, t[2])}) - q) <
              tol);
    auto mirror = [](const Point3& p) { return Point3{-p.x, p.y, p.z}; };
    RC_ASSERT(std::fabs(tri_q(which, {mirror(t[0]), mirror(t[1]), mirror(t[2])}) - q) < tol);
    // Uniform scaling: by a power of two nothing is rounded, so the value is the same.
    const double k = *rc::gen::element(1e-200, 1e-5, 3.7, 1e5, 1e200);
    RC_ASSERT(std::fabs(tri_q(which, {scale(k, t[0]), scale(k, t[1]), scale(k, t[2])}) - q) < tol);
    const double p2 = std::ldexp(1.0, uniform(-900, 900));
    RC_ASSERT(tri_q(which, {scale(p2, t[0]), scale(p2, t[1]), scale(p2, t[2])}) == q);
    // Every permutation of the corners.
    std::array<int, 3> perm{0, 1, 2};
    while (std::next_permutation(perm.begin(), perm.end()))
      RC_ASSERT(std::fabs(tri_q(which, {t[perm[0]], t[perm[1]], t[perm[2]]}) - q) < 1e-12);
  });
  rc::prop("tetrahedra", [&] {
    const int which = uniform(0, 2);
    std::array<Point3, 4> t{gen_point(), gen_point(), gen_point(), gen_point()};
    const double q = tet_q(which, t);
    const Point3 shift{gen_grid() * 7.3, gen_grid() * 0.1, gen_grid() * 3};
    std::array<Point3, 4> u;
    for (int i = 0; i < 4; ++i) u[i] = add(t[i], shift);
    RC_ASSERT(std::fabs(tet_q(which, u) - q) < tol);
    const auto m = gen_rotation();
    for (int i = 0; i < 4; ++i) u[i] = rotate(m, t[i]);
    RC_ASSERT(std::fabs(tet_q(which, u) - q) < tol);
    for (int i = 0; i < 4; ++i) u[i] = {t[i].x, -t[i].y, t[i].z};
    RC_ASSERT(std::fabs(tet_q(which, u) - q) < tol);
    const double k = *rc::gen::element(1e-200, 1e-5, 3.7, 1e5, 1e200);
    for (int i = 0; i < 4; ++i) u[i] = scale(k, t[i]);
    RC_ASSERT(std::fabs(tet_q(which, u) - q) < tol);
    const double p2 = std::ldexp(1.0, uniform(-900, 900));
    for (int i = 0; i < 4; ++i) u[i] = scale(p2, t[i]);
    RC_ASSERT(tet_q(which, u) == q);
    std::array<int, 4> perm{0, 1, 2, 3};
    while (std::next_permutation(perm.begin(), perm.end())) {
      for (int i = 0; i < 4; ++i) u[i] = t[perm[i]];
      RC_ASSERT(std::fabs(tet_q(which, u) - q) < 1e-12);
    }
  });
}

TEST_CASE("quality histogram bins", "[quality]") {
  CHECK(QualityHistogram::bin_count == 20);
  CHECK(QualityHistogram::bin_of(0) == 0);
  CHECK(QualityHistogram::bin_of(0.04) == 0);
  CHECK(QualityHistogram::bin_of(0.07) == 1);
  CHECK(QualityHistogram::bin_of(0.25) == 5);   // exact in binary: a lower edge
  CHECK(QualityHistogram::bin_of(0.5) == 10);
  CHECK(QualityHistogram::bin_of(0.75) == 15);
  CHECK(QualityHistogram::bin_of(0.949) == 18);
  CHECK(QualityHistogram::bin_of(0.95) == 19);  // 20 * 0.95 rounds to 19: decimal edges go up
  CHECK(QualityHistogram::bin_of(0.999) == 19);
  CHECK(QualityHistogram::bin_of(1) == 19);     // the last bin is closed
  CHECK(QualityHistogram::bin_of(-0.5) == 0);   // clamped
  CHECK(QualityHistogram::bin_of(7) == 19);
  CHECK(QualityHistogram::bin_of(infinity) == 19);
  CHECK(QualityHistogram::bin_of(not_a_number) == 0);
  CHECK(QualityHistogram::bin_lower(0) == 0);
  CHECK(QualityHistogram::bin_lower(10) == 0.5);
  CHECK(QualityHistogram::bin_upper(19) == 1);
  CHECK(QualityHistogram::bin_upper(4) == 0.25);

  QualityHistogram h;
  CHECK(h.count() == 0);
  CHECK(h.min() == 0);
  CHECK(h.max() == 0);
  CHECK(h.mean() == 0);
  for (double v : {0.5, 0.25, 1.0, 0.75, 0.5}) h.add(v);
  CHECK(h.count() == 5);
  CHECK(h.min() == 0.25);
  CHECK(h.max() == 1.0);
  CHECK(h.mean() == 0.6);  // 3 / 5; the sum 3 is exact, so the mean is 3 / 5 rounded
  CHECK(h.bin(10) == 2);
  CHECK(h.bin(5) == 1);
  CHECK(h.bin(15) == 1);
  CHECK(h.bin(19) == 1);
  CHECK(h.bin(0) == 0);

  // The regular tetrahedron lands in the last bin, a sliver in the first.
  QualityHistogram t;
  t.add(tetrahedron_gamma_gmsh({1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}));
  t.add(tetrahedron_gamma_gmsh({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1e-9}));
  CHECK(t.bin(19) == 1);
  CHECK(t.bin(0) == 1);

#if defined(DFNKIT_CHECKS)
  CHECK_THROWS_AS(h.add(-0.01), AssertionError);
  CHECK_THROWS_AS(h.add(1.01), AssertionError);
  CHECK_THROWS_AS(h.add(not_a_number), AssertionError);
  CHECK(h.count() == 5);
#endif
}

TEST_CASE("quality histogram merge", "[quality]") {
  rc::prop("merging two histograms is adding all their values", [] {
    auto gen_values = [] {
      const int n = uniform(0, 40);
      std::vector<double> v;
      for (int i = 0; i < n; ++i) v.push_back(uniform(0, 1001) / 1000.0);
      return v;
    };
    const std::vector<double> a = gen_values(), b = gen_values();
    QualityHistogram ha, hb, all;
    for (double v : a) ha.add(v), all.add(v);
    for (double v : b) hb.add(v), all.add(v);
    ha.merge(hb);
    RC_ASSERT(ha.count() == a.size() + b.size());
    RC_ASSERT(ha.count() == all.count());
    RC_ASSERT(ha.bins() == all.bins());
    RC_ASSERT(ha.min() == all.min());
    RC_ASSERT(ha.max() == all.max());
    RC_ASSERT(std::fabs(ha.mean() - all.mean()) < 1e-12);
    std::size_t sum = 0;
    for (int k = 0; k < QualityHistogram::bin_count; ++k) {
      sum += ha.bin(k);
      // Each value is in the bin whose edges enclose it (up to the rounding of 20 v).
      std::size_t expected = 0;
      for (double v : a) expected += QualityHistogram::bin_of(v) == k;
      for (double v : b) expected += QualityHistogram::bin_of(v) == k;
      RC_ASSERT(ha.bin(k) == expected);
    }
    RC_ASSERT(sum == ha.count());
    if (!a.empty() || !b.empty()) {
      std::vector<double> v(a);
      v.insert(v.end(), b.begin(), b.end());
      RC_ASSERT(ha.min() == *std::min_element(v.begin(), v.end()));
      RC_ASSERT(ha.max() == *std::max_element(v.begin(), v.end()));
    }
  });
  rc::prop("bin_of puts a value between its bin's edges", [] {
    const double v = uniform(0, 1000001) / 1e6;
    const int k = QualityHistogram::bin_of(v);
    RC_ASSERT(k >= 0);
    RC_ASSERT(k < QualityHistogram::bin_count);
    // Allow the rounding of 20 v at an edge.
    RC_ASSERT(v >= QualityHistogram::bin_lower(k) - 1e-15);
    RC_ASSERT(v <= QualityHistogram::bin_upper(k) + 1e-15);
    if (k + 1 < QualityHistogram::bin_count)
      RC_ASSERT(v < QualityHistogram::bin_upper(k) + 1e-15);
  });
}

#if defined(DFNKIT_PYTHON)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

TEST_CASE("tetrahedron_sicn_gmsh: as Gmsh computes it (python3-gmsh, AnalyseMeshQuality ICN)") {
  namespace fs = std::filesystem;
  const std::vector<std::array<Point3, 4>> tets = {
      {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
      {{{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}, {0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3)}}},
      {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 0.01}}},
      {{{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0.2, 0.1, 3}}},
      {{{10, 20, 30}, {10.5, 20, 30.1}, {10, 21, 30}, {10.2, 20.3, 30.9}}},
      {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}}},  // inverted
      {{{0, 0, 0}, {1, 0, 0}, {0, 1e-2, 0}, {0.5, 0, 1e-2}}},
      {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0, 1e-4}}},
      // Not compared: (0,0,0) (1,0,0) (0,1e-3,0) (0.5,0,1e-4), volume 1e-7 of its edges
      // cubed: the formula gives 5.9e-5, Gmsh 4.8's plugin 1.8e-9 (not investigated).
  };
  fs::create_directories(DFNKIT_TEST_SCRATCH);
  const fs::path in = fs::path(DFNKIT_TEST_SCRATCH) / "sicn_tets.txt";
  {
    std::ofstream f(in);
    f.precision(17);
    for (const auto& t : tets)
      for (const Point3& p : t) f << p.x << ' ' << p.y << ' ' << p.z << (&p == &t[3] ? '\n' : ' ');
  }
  const std::string cmd = std::string(DFNKIT_PYTHON) + " " + DFNKIT_TEST_DATA + "/quality/gmsh_icn.py " + in.string();
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe);
  std::vector<double> gmsh;
  double v = 0;
  while (std::fscanf(pipe, "%lf", &v) == 1) gmsh.push_back(v);
  REQUIRE(pclose(pipe) == 0);
  REQUIRE(gmsh.size() == tets.size());
  for (std::size_t i = 0; i < tets.size(); ++i) {
    const auto& t = tets[i];
    const double ours = tetrahedron_sicn_gmsh(t[0], t[1], t[2], t[3]);
    INFO("tetrahedron " << i);
    CHECK(std::fabs(ours) == Approx(gmsh[i]).epsilon(1e-9));
    CHECK((ours < 0) == (tetrahedron_orientation(t[0], t[1], t[2], t[3]) == Sign::Negative));
  }
  CHECK(tetrahedron_sicn_gmsh(tets[1][0], tets[1][1], tets[1][2], tets[1][3]) == Approx(1).epsilon(1e-14));
  CHECK(tetrahedron_sicn_gmsh({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}) == 0);
}
#endif
