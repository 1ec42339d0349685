// Tests of rolodex.h: the exact angular order of faces around an oriented edge.
//
// Expected values come from the right-hand rule (about +z, +x turns into +y at 90 degrees)
// or from an independent angle computation in long double (an orthonormal frame and atan2),
// never from the implementation's own output.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/rolodex.h"

using namespace dfn::kernel;

namespace {

constexpr double pi = std::numbers::pi;

// Independent angle of p about (o, d) from the half-plane of r: the components of p - o in
// the frame (e1, e2) with e1 the unit part of r - o orthogonal to the axis and e2 = a x e1.
long double reference_angle(const Point3& o, const Point3& d, const Point3& r, const Point3& p) {
  using L = long double;
  const L a[3] = {L(d.x) - o.x, L(d.y) - o.y, L(d.z) - o.z};
  const L an = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  const L ah[3] = {a[0] / an, a[1] / an, a[2] / an};
  const L u[3] = {L(r.x) - o.x, L(r.y) - o.y, L(r.z) - o.z};
  const L ua = u[0] * ah[0] + u[1] * ah[1] + u[2] * ah[2];
  L e1[3] = {u[0] - ua * ah[0], u[1] - ua * ah[1], u[2] - ua * ah[2]};
  const L e1n = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  for (L& c : e1) c /= e1n;
  const L e2[3] = {ah[1] * e1[2] - ah[2] * e1[1], ah[2] * e1[0] - ah[0] * e1[2],
                   ah[0] * e1[1] - ah[1] * e1[0]};
  const L v[3] = {L(p.x) - o.x, L(p.y) - o.y, L(p.z) - o.z};
  const L x = v[0] * e1[0] + v[1] * e1[1] + v[2] * e1[2];
  const L y = v[0] * e2[0] + v[1] * e2[1] + v[2] * e2[2];
  L t = std::atan2(y, x);
  if (t < 0) t += 2 * std::numbers::pi_v<long double>;
  return t;
}

// Distance of p - o from the axis direction, in long double (to keep random cases well
// separated from the axis).
long double distance_to_axis(const Point3& o, const Point3& d, const Point3& p) {
  using L = long double;
  const L a[3] = {L(d.x) - o.x, L(d.y) - o.y, L(d.z) - o.z};
  const L v[3] = {L(p.x) - o.x, L(p.y) - o.y, L(p.z) - o.z};
  const L c[3] = {a[1] * v[2] - a[2] * v[1], a[2] * v[0] - a[0] * v[2], a[0] * v[1] - a[1] * v[0]};
  return std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) /
         std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

Comparison reversed(Comparison c) { return static_cast<Comparison>(-static_cast<int>(c)); }

DihedralTurn complement(DihedralTurn t) {
  if (t == DihedralTurn::LessThanPi) return DihedralTurn::MoreThanPi;
  if (t == DihedralTurn::MoreThanPi) return DihedralTurn::LessThanPi;
  return t;
}

// A uniform integer in [lo, hi), whatever RapidCheck's current size (inRange alone would
// crowd small sizes at lo).
int uniform(int lo, int hi) { return *rc::gen::resize(100, rc::gen::inRange(lo, hi)); }

// A random double in [-1, 1] with 21 significant bits (exactly representable).
double gen_unit() { return uniform(-(1 << 20), (1 << 20) + 1) / double(1 << 20); }
Point3 gen_point() { return {gen_unit(), gen_unit(), gen_unit()}; }
int gen_small(int lo, int hi) { return uniform(lo, hi + 1); }
Point3 gen_int_point(int lo, int hi) {
  return {double(gen_small(lo, hi)), double(gen_small(lo, hi)), double(gen_small(lo, hi))};
}

Point3 add(const Point3& a, const Point3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Point3 scale(double s, const Point3& a) { return {s * a.x, s * a.y, s * a.z}; }

// A degenerate configuration, exact in doubles: an integer axis and reference, and face
// points o + alpha a + beta u + gamma n with small integers, where a = d - o, u = r - o and
// n = a x u. gamma = 0 puts the point on the reference plane (angle 0 or pi), beta = 0 on the
// plane through the axis orthogonal to it (angle pi/2 or 3 pi/2); proportional (beta, gamma)
// give exactly equal angles.
struct Config {
  Point3 o, d, r;
  std::vector<Point3> points;
};

Config gen_degenerate_config(int count) {
  Config c;
  c.o = gen_int_point(-3, 3);
  c.d = *rc::gen::suchThat(rc::gen::exec([] { return gen_int_point(-3, 3); }),
                           [&](const Point3& d) { return d != c.o; });
  c.r = *rc::gen::suchThat(rc::gen::exec([] { return gen_int_point(-3, 3); }),
                           [&](const Point3& r) { return !are_collinear(c.o, c.d, r); });
  const Point3 a = sub_inexact(c.d, c.o), u = sub_inexact(c.r, c.o), n = cross_inexact(a, u);
  for (int i = 0; i < count; ++i) {
    const int alpha = gen_small(-2, 2);
    int beta = gen_small(-2, 2), gamma = gen_small(-2, 2);
    if (beta == 0 && gamma == 0) beta = 1;
    c.points.push_back(add(c.o, add(scale(alpha, a), add(scale(beta, u), scale(gamma, n)))));
  }
  return c;
}

// The same, then scaled by a factor that is not a power of two and shifted: the rounding
// makes the points nearly, but no longer exactly, degenerate. Discards configurations whose
// rounding put a point on the axis line.
Config gen_rounded_config(int count) {
  Config c = gen_degenerate_config(count);
  const double s = *rc::gen::element(0.1, 3.7, 1e-7, 12345.678);
  const Point3 t{*rc::gen::element(0.0, 0.3, 1e6), *rc::gen::element(0.0, -0.7, 1e3), 0.1};
  auto f = [&](const Point3& p) { return add(scale(s, p), t); };
  c.o = f(c.o), c.d = f(c.d), c.r = f(c.r);
  for (Point3& p : c.points) p = f(p);
  RC_PRE(c.o != c.d && !are_collinear(c.o, c.d, c.r));
  for (const Point3& p : c.points) RC_PRE(!are_collinear(c.o, c.d, p));
  return c;
}

Config gen_random_config(int count) {
  Config c;
  c.o = gen_point();
  c.d = gen_point();
  c.r = gen_point();
  RC_PRE(c.o != c.d && !are_collinear(c.o, c.d, c.r));
  for (int i = 0; i < count; ++i) {
    c.points.push_back(gen_point());
    RC_PRE(!are_collinear(c.o, c.d, c.points.back()));
  }
  return c;
}

// The four strict weak order laws, checked on every pair and triple of the points.
void check_strict_weak_order(const Config& c) {
  const DihedralOrder less(c.o, c.d, c.r);
  const auto& p = c.points;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    RC_ASSERT(!less(p[i], p[i]));
    RC_ASSERT(less.compare(p[i], p[i]) == Comparison::Equal);
    for (std::size_t j = 0; j < n; ++j) {
      const Comparison cij = less.compare(p[i], p[j]);
      RC_ASSERT(less.compare(p[j], p[i]) == reversed(cij));
      RC_ASSERT(less(p[i], p[j]) == (cij == Comparison::Smaller));
      RC_ASSERT(!(less(p[i], p[j]) && less(p[j], p[i])));
      for (std::size_t k = 0; k < n; ++k) {
        if (less(p[i], p[j]) && less(p[j], p[k])) RC_ASSERT(less(p[i], p[k]));
        auto incomparable = [&](std::size_t x, std::size_t y) {
          return !less(p[x], p[y]) && !less(p[y], p[x]);
        };
        if (incomparable(i, j) && incomparable(j, k)) RC_ASSERT(incomparable(i, k));
      }
    }
  }
}

std::vector<std::size_t> sorted_faces(const Point3& o, const Point3& d, const Point3& r,
                                      const std::vector<Point3>& points) {
  std::vector<std::size_t> f(points.size());
  std::iota(f.begin(), f.end(), std::size_t{0});
  std::reverse(f.begin(), f.end());  // not already in index order
  sort_around_axis(o, d, r, points, f);
  return f;
}

// Is b a rotation of a?
template <class T>
bool is_rotation(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return false;
  if (a.empty()) return true;
  const auto it = std::find(a.begin(), a.end(), b.front());
  if (it == a.end()) return false;
  std::vector<T> r(a);
  std::rotate(r.begin(), r.begin() + (it - a.begin()), r.end());
  return r == b;
}

// The sorted faces as a sequence of equal-angle classes, each named by its smallest index.
std::vector<std::size_t> class_sequence(const DihedralOrder& order,
                                        const std::vector<Point3>& points,
                                        const std::vector<std::size_t>& sorted) {
  std::vector<std::size_t> seq;
  for (std::size_t f : sorted) {
    std::size_t rep = f;
    for (std::size_t g = 0; g < points.size(); ++g)
      if (order.compare(points[f], points[g]) == Comparison::Equal) rep = std::min(rep, g);
    if (seq.empty() || seq.back() != rep) seq.push_back(rep);
  }
  return seq;
}

}  // namespace

TEST_CASE("axis-aligned cards at 0, 90, 180 and 270 degrees", "[rolodex]") {
  // About +z, right-handed: +x (the reference) is 0, +y is 90, -x is 180, -y is 270.
  const Point3 o{0, 0, 0}, d{0, 0, 1}, r{1, 0, 0};
  const DihedralOrder order(o, d, r);
  const Point3 c0{3, 0, -2}, c90{0, 1, 5}, c180{-1, 0, 0.5}, c270{0, -2, 0};
  CHECK(order.range(c0) == AngleRange::Zero);
  CHECK(order.range(c90) == AngleRange::BelowPi);
  CHECK(order.range(c180) == AngleRange::Pi);
  CHECK(order.range(c270) == AngleRange::AbovePi);
  CHECK(order.compare(c0, c90) == Comparison::Smaller);
  CHECK(order.compare(c90, c180) == Comparison::Smaller);
  CHECK(order.compare(c180, c270) == Comparison::Smaller);
  CHECK(order.compare(c270, c0) == Comparison::Larger);
  CHECK(compare_dihedral_angles(o, d, r, c270, c90) == Comparison::Larger);
  CHECK(classify_dihedral_angle(o, d, r, c90) == AngleRange::BelowPi);

  CHECK(dihedral_angle_inexact(o, d, r, c0) == Approx(0).margin(1e-15));
  CHECK(dihedral_angle_inexact(o, d, r, c90) == Approx(pi / 2).margin(1e-15));
  CHECK(dihedral_angle_inexact(o, d, r, c180) == Approx(pi).margin(1e-15));
  CHECK(dihedral_angle_inexact(o, d, r, c270) == Approx(3 * pi / 2).margin(1e-15));

  const std::vector<Point3> points{c270, c90, c0, c180};
  std::vector<std::size_t> faces{0, 1, 2, 3};
  sort_around_axis(o, d, r, points, faces);
  CHECK(faces == std::vector<std::size_t>{2, 1, 3, 0});

  std::vector<std::uint32_t> faces32{3, 2, 1, 0};
  sort_around_axis(order, points, faces32);
  CHECK(faces32 == std::vector<std::uint32_t>{2, 1, 3, 0});

  std::vector<Point3> sorted = points;
  std::sort(sorted.begin(), sorted.end(), order);
  CHECK(sorted == std::vector<Point3>{c0, c90, c180, c270});
}

TEST_CASE("cards around a tilted axis", "[rolodex]") {
  // Axis direction a = (1, 1, 1), reference u = r - o = (1, -1, 0) (orthogonal to a).
  // a x u = (1, 1, -2) is u turned by +90 degrees about a.
  const Point3 o{1, 2, 3}, d{2, 3, 4}, r{2, 1, 3};
  const Point3 c90{2, 3, 1}, c180{0, 3, 3}, c270{0, 1, 5};
  // o + u + (a x u) = (3, 2, 1): |a x u| = sqrt 6, |u| = sqrt 2, so tan(angle) = sqrt 3.
  const Point3 c60{3, 2, 1};
  const DihedralOrder order(o, d, r);
  CHECK(order.range(r) == AngleRange::Zero);
  CHECK(order.range(c90) == AngleRange::BelowPi);
  CHECK(order.range(c180) == AngleRange::Pi);
  CHECK(order.range(c270) == AngleRange::AbovePi);
  CHECK(order.compare(c60, c90) == Comparison::Smaller);
  CHECK(dihedral_angle_inexact(o, d, r, c90) == Approx(pi / 2).margin(1e-14));
  CHECK(dihedral_angle_inexact(o, d, r, c60) == Approx(pi / 3).margin(1e-14));
  CHECK(dihedral_angle_inexact(o, d, r, c270) == Approx(3 * pi / 2).margin(1e-14));
  // A point shifted along the axis keeps its angle.
  CHECK(order.compare(c90, Point3{5, 6, 4}) == Comparison::Equal);
}

TEST_CASE("faces in one half-plane compare equal", "[rolodex]") {
  const Point3 o{0, 0, 0}, d{0, 0, 1}, r{1, 0, 0};
  const DihedralOrder order(o, d, r);
  CHECK(order.compare({2, 2, 0}, {1, 1, 7}) == Comparison::Equal);
  CHECK(order.compare({-1, -3, 0}, {-2, -6, -1}) == Comparison::Equal);
  // 45 degrees against atan(2) = 63.4 degrees; 225 against 243.4.
  CHECK(order.compare({1, 1, 0}, {1, 2, 0}) == Comparison::Smaller);
  CHECK(order.compare({-1, -2, 0}, {-1, -1, 0}) == Comparison::Larger);
  // Opposite half-planes of one plane through the axis are not equal.
  CHECK(order.compare({1, 1, 0}, {-1, -1, 0}) == Comparison::Smaller);
}

TEST_CASE("faces at exactly pi", "[rolodex]") {
  const Point3 o{0, 0, 0}, d{0, 0, 1}, r{1, 0, 0};
  const DihedralOrder order(o, d, r);
  const Point3 p{-3, 0, 2}, q{-1, 0, -4};
  CHECK(order.range(p) == AngleRange::Pi);
  CHECK(order.compare(p, q) == Comparison::Equal);
  CHECK(order.compare(Point3{-1, 1, 0}, p) == Comparison::Smaller);  // 135 degrees
  CHECK(order.compare(Point3{-1, -1, 0}, p) == Comparison::Larger);  // 225 degrees
  CHECK(dihedral_turn(o, d, r, p) == DihedralTurn::Pi);
}

TEST_CASE("the reference itself is at angle zero", "[rolodex]") {
  const Point3 o{0.5, -1, 2}, d{0.25, 3, 1}, r{7, 1, -1};
  const DihedralOrder order(o, d, r);
  CHECK(order.range(r) == AngleRange::Zero);
  CHECK(order.compare(r, r) == Comparison::Equal);
  CHECK(dihedral_angle_inexact(o, d, r, r) == 0);
  // Any point o + s (r - o) + t (d - o), s > 0, is in the reference half-plane.
  const Point3 same{o.x + 2 * (r.x - o.x) - (d.x - o.x), o.y + 2 * (r.y - o.y) - (d.y - o.y),
                    o.z + 2 * (r.z - o.z) - (d.z - o.z)};
  CHECK(order.range(same) == AngleRange::Zero);
  CHECK(order.compare(r, same) == Comparison::Equal);
  CHECK(order.compare(r, Point3{0, 0, 0}) == Comparison::Smaller);
  CHECK(dihedral_turn(o, d, r, same) == DihedralTurn::Zero);
}

TEST_CASE("reversing the axis mirrors the angles", "[rolodex]") {
  const Point3 o{0, 0, 0}, d{0, 0, 1}, r{1, 0, 0};
  const DihedralOrder reverse(d, o, r);
  CHECK(reverse.range({0, 1, 0}) == AngleRange::AbovePi);
  CHECK(reverse.range({0, -1, 0}) == AngleRange::BelowPi);
  CHECK(reverse.range({-1, 0, 0}) == AngleRange::Pi);
  CHECK(dihedral_angle_inexact(d, o, r, {0, 1, 0}) == Approx(3 * pi / 2).margin(1e-15));
}

TEST_CASE("dihedral turn between two faces", "[rolodex]") {
  const Point3 o{0, 0, 0}, d{0, 0, 1}, p{1, 0, 0};
  CHECK(dihedral_turn(o, d, p, {0, 1, 0}) == DihedralTurn::LessThanPi);
  CHECK(dihedral_turn(o, d, p, {-1, 0, 3}) == DihedralTurn::Pi);
  CHECK(dihedral_turn(o, d, p, {0, -1, 0}) == DihedralTurn::MoreThanPi);
  CHECK(dihedral_turn(o, d, p, {2, 0, 5}) == DihedralTurn::Zero);
  CHECK(dihedral_turn(d, o, p, {0, 1, 0}) == DihedralTurn::MoreThanPi);
  CHECK(dihedral_turn(o, d, {0, 1, 0}, p) == DihedralTurn::MoreThanPi);
  // 179 degrees and 181 degrees, off by a little.
  CHECK(dihedral_turn(o, d, p, {-1, 1e-9, 0}) == DihedralTurn::LessThanPi);
  CHECK(dihedral_turn(o, d, p, {-1, -1e-9, 0}) == DihedralTurn::MoreThanPi);
  // Ties on coordinate planes through the axis: each needs its own projection to 2D.
  CHECK(dihedral_turn({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 2, 0}) == DihedralTurn::Zero);
  CHECK(dihedral_turn({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, -2, 0}) == DihedralTurn::Pi);
  CHECK(dihedral_turn({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {2, 0, -3}) == DihedralTurn::Zero);
  CHECK(dihedral_turn({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, -2, 3}) == DihedralTurn::Pi);
  CHECK(dihedral_turn({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 5, 2}) == DihedralTurn::Zero);
}

TEST_CASE("extreme coordinates: 1e300 and 1e-300", "[rolodex]") {
  // The axis-aligned cards with coordinates in {0, 1, 2, 4} times S, products that are exact
  // in doubles; the scaled configuration has the same angles as the unscaled one.
  for (const double s : {1e300, 1e-300, 4.9e-324 * 1024}) {
    INFO("scale " << s);
    const Point3 o{s, s, s}, d{s, s, 2 * s}, r{2 * s, s, s};
    const Point3 c0{4 * s, s, 4 * s}, c90{s, 2 * s, s}, c180{0, s, 4 * s}, c270{s, 0, s};
    const DihedralOrder order(o, d, r);
    CHECK(order.range(c0) == AngleRange::Zero);
    CHECK(order.range(c90) == AngleRange::BelowPi);
    CHECK(order.range(c180) == AngleRange::Pi);
    CHECK(order.range(c270) == AngleRange::AbovePi);
    const Point3 c45{2 * s, 2 * s, 0};
    CHECK(order.compare(c45, c90) == Comparison::Smaller);
    CHECK(order.compare(c0, c45) == Comparison::Smaller);
    CHECK(dihedral_turn(o, d, c90, c270) == DihedralTurn::Pi);
    CHECK(dihedral_angle_inexact(o, d, r, c90) == Approx(pi / 2).margin(1e-14));
  }
  // Mixed magnitudes: a tiny axis, a huge reference.
  const Point3 o{0, 0, 0}, d{0, 0, 1e-300}, r{1e300, 0, 0};
  CHECK(classify_dihedral_angle(o, d, r, {1e-300, 1e300, 1}) == AngleRange::BelowPi);
  CHECK(classify_dihedral_angle(o, d, r, {-1e300, 1e-300, -1e300}) == AngleRange::BelowPi);
  CHECK(classify_dihedral_angle(o, d, r, {-1e300, 0, 1e300}) == AngleRange::Pi);
}

TEST_CASE("differences of one ulp", "[rolodex]") {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const Point3 o{0, 0, 0}, d{0, 0, 1}, r{1, 0, 0};
  const DihedralOrder order(o, d, r);
  // Just above 0, just below 2 pi, and on either side of pi.
  CHECK(order.range({1, tiny, 0}) == AngleRange::BelowPi);
  CHECK(order.range({1, -tiny, 0}) == AngleRange::AbovePi);
  CHECK(order.range({-1, tiny, 0}) == AngleRange::BelowPi);
  CHECK(order.range({-1, -tiny, 0}) == AngleRange::AbovePi);
  CHECK(order.range({-1, 0, 0}) == AngleRange::Pi);
  // atan(tiny / 1) > atan(tiny / 2); atan(2 tiny) > atan(tiny).
  CHECK(order.compare({1, tiny, 0}, {2, tiny, 0}) == Comparison::Larger);
  CHECK(order.compare({1, tiny, 0}, {1, 2 * tiny, 0}) == Comparison::Smaller);
  // Slopes that differ by one ulp.
  const double y = 0.3, y_up = std::nextafter(y, 1.0), x_up = std::nextafter(1.0, 2.0);
  CHECK(order.compare({1, y, 0}, {1, y_up, 0}) == Comparison::Smaller);
  CHECK(order.compare({1, y, 0}, {x_up, y, 0}) == Comparison::Larger);
  CHECK(order.compare({1, y, 0}, {1, y, 1e300}) == Comparison::Equal);
  CHECK(dihedral_turn(o, d, {1, y, 0}, {-1, -y, 0}) == DihedralTurn::Pi);
  CHECK(dihedral_turn(o, d, {1, y, 0}, {-1, -y_up, 0}) == DihedralTurn::MoreThanPi);
  CHECK(dihedral_turn(o, d, {1, y_up, 0}, {-1, -y, 0}) == DihedralTurn::LessThanPi);

  // Sorting them gives the hand order: 0 = r, then increasing slopes, pi, then near 2 pi.
  const std::vector<Point3> points{
      {1, -tiny, 0},  // 0: just below 2 pi
      {-1, 0, 0},     // 1: pi
      {1, y_up, 0},   // 2: atan(y_up)
      {1, tiny, 0},   // 3: just above 0
      {1, y, 0},      // 4: atan(y)
      {2, 0, 3},      // 5: 0
      {x_up, y, 0},   // 6: just below atan(y)
      {-1, tiny, 0},  // 7: just below pi
  };
  std::vector<std::size_t> faces(points.size());
  std::iota(faces.begin(), faces.end(), std::size_t{0});
  sort_around_axis(order, points, faces);
  CHECK(faces == std::vector<std::size_t>{5, 3, 6, 4, 2, 7, 1, 0});

  // An axis one ulp long.
  const Point3 o2{1, 1, 1}, d2{1, 1, std::nextafter(1.0, 2.0)}, r2{2, 1, 1};
  CHECK(classify_dihedral_angle(o2, d2, r2, {1, 2, 1}) == AngleRange::BelowPi);
  CHECK(classify_dihedral_angle(o2, d2, r2, {0, 1, 5}) == AngleRange::Pi);
  CHECK(classify_dihedral_angle(o2, d2, r2, {1, std::nextafter(1.0, 0.0), 1}) ==
        AngleRange::AbovePi);
}

#if defined(DFNKIT_CHECKS)
TEST_CASE("degenerate input violates a precondition", "[rolodex]") {
  const Point3 o{0, 0, 0}, d{0, 0, 1}, r{1, 0, 0};
  CHECK_THROWS_AS(DihedralOrder(o, o, r), AssertionError);
  CHECK_THROWS_AS(DihedralOrder(o, d, Point3{0, 0, 5}), AssertionError);
  const DihedralOrder order(o, d, r);
  CHECK_THROWS_AS(order.range(Point3{0, 0, -3}), AssertionError);
  CHECK_THROWS_AS(order.compare(Point3{0, 1, 0}, Point3{0, 0, 2}), AssertionError);
  CHECK_THROWS_AS(dihedral_turn(o, d, Point3{0, 0, 2}, r), AssertionError);
  CHECK_THROWS_AS(dihedral_turn(o, d, r, Point3{0, 0, 2}), AssertionError);
  CHECK_THROWS_AS(dihedral_turn(o, o, r, Point3{0, 1, 2}), AssertionError);
  const std::vector<Point3> points{{1, 1, 0}, {0, 0, 7}};
  std::vector<std::size_t> faces{0, 1};
  CHECK_THROWS_AS(sort_around_axis(o, d, r, points, faces), AssertionError);
  std::vector<std::size_t> bad_index{0, 2};
  CHECK_THROWS_AS(sort_around_axis(o, d, r, points, bad_index), AssertionError);
}
#endif

TEST_CASE("agrees with atan2 on well-separated random input", "[rolodex]") {
  rc::prop("range, comparison, turn and inexact angle match an independent atan2", [] {
    const Point3 o = gen_point(), d = gen_point(), r = gen_point(), p = gen_point(),
                 q = gen_point();
    RC_PRE(distance_inexact(o, d) > 0.1);
    for (const Point3* x : {&r, &p, &q}) RC_PRE(distance_to_axis(o, d, *x) > 0.05L);
    const long double tp = reference_angle(o, d, r, p), tq = reference_angle(o, d, r, q);
    const long double sep = 1e-6L, lpi = std::numbers::pi_v<long double>;
    for (long double t : {tp, tq})
      for (long double edge : {0.0L, lpi, 2 * lpi}) RC_PRE(std::fabs(t - edge) > sep);
    RC_PRE(std::fabs(tp - tq) > sep && std::fabs(std::fabs(tp - tq) - lpi) > sep);

    const DihedralOrder order(o, d, r);
    RC_ASSERT(order.range(p) == (tp < lpi ? AngleRange::BelowPi : AngleRange::AbovePi));
    RC_ASSERT(order.compare(p, q) == (tp < tq ? Comparison::Smaller : Comparison::Larger));
    RC_ASSERT(std::fabs(dihedral_angle_inexact(o, d, r, p) - double(tp)) < 1e-9);
    long double turn = tq - tp;
    if (turn < 0) turn += 2 * lpi;
    RC_ASSERT(dihedral_turn(o, d, p, q) ==
              (turn < lpi ? DihedralTurn::LessThanPi : DihedralTurn::MoreThanPi));
  });
}

TEST_CASE("the comparator is a strict weak order", "[rolodex]") {
  rc::prop("random points", [] { check_strict_weak_order(gen_random_config(7)); });
  rc::prop("points built on the reference plane and the axis-orthogonal plane",
           [] { check_strict_weak_order(gen_degenerate_config(9)); });
  rc::prop("nearly degenerate points (degenerate ones, rounded)",
           [] { check_strict_weak_order(gen_rounded_config(9)); });
}

TEST_CASE("degenerate configurations agree with their construction", "[rolodex]") {
  // In gen_degenerate_config, the angle is that of (beta, gamma) in the frame (u, n), n being
  // u turned by +90 degrees about the axis: its range follows from the signs of beta, gamma.
  rc::prop("range from the signs of the construction coefficients", [] {
    const Point3 o = gen_int_point(-3, 3), d = gen_int_point(-3, 3), r = gen_int_point(-3, 3);
    RC_PRE(o != d && !are_collinear(o, d, r));
    const Point3 a = sub_inexact(d, o), u = sub_inexact(r, o), n = cross_inexact(a, u);
    const int alpha = gen_small(-3, 3), beta = gen_small(-3, 3), gamma = gen_small(-3, 3);
    RC_PRE(beta != 0 || gamma != 0);
    const Point3 p = add(o, add(scale(alpha, a), add(scale(beta, u), scale(gamma, n))));
    const AngleRange expected = gamma > 0   ? AngleRange::BelowPi
                                : gamma < 0 ? AngleRange::AbovePi
                                : beta > 0  ? AngleRange::Zero
                                            : AngleRange::Pi;
    RC_ASSERT(classify_dihedral_angle(o, d, r, p) == expected);
    RC_ASSERT(dihedral_turn(o, d, r, p) ==
              (expected == AngleRange::Zero      ? DihedralTurn::Zero
               : expected == AngleRange::BelowPi ? DihedralTurn::LessThanPi
               : expected == AngleRange::Pi      ? DihedralTurn::Pi
                                                 : DihedralTurn::MoreThanPi));
  });
}

TEST_CASE("sorting around the axis", "[rolodex]") {
  rc::prop("the result is a sorted permutation, ties by index", [] {
    const bool degenerate = *rc::gen::arbitrary<bool>();
    const Config c = degenerate ? gen_degenerate_config(12) : gen_random_config(12);
    const DihedralOrder order(c.o, c.d, c.r);
    const auto f = sorted_faces(c.o, c.d, c.r, c.points);
    std::vector<std::size_t> check(f);
    std::sort(check.begin(), check.end());
    std::vector<std::size_t> all(c.points.size());
    std::iota(all.begin(), all.end(), std::size_t{0});
    RC_ASSERT(check == all);
    for (std::size_t i = 0; i + 1 < f.size(); ++i) {
      const Comparison cmp = order.compare(c.points[f[i]], c.points[f[i + 1]]);
      RC_ASSERT(cmp != Comparison::Larger);
      if (cmp == Comparison::Equal) RC_ASSERT(f[i] < f[i + 1]);
    }
  });

  rc::prop("changing the reference rotates the cyclic sequence", [] {
    const bool degenerate = *rc::gen::arbitrary<bool>();
    const Config c = degenerate ? gen_degenerate_config(10) : gen_random_config(10);
    // The new reference: one of the faces, or a point of the degenerate lattice.
    const Point3 r2 = *rc::gen::elementOf(c.points);
    const auto first = sorted_faces(c.o, c.d, c.r, c.points);
    const auto second = sorted_faces(c.o, c.d, r2, c.points);
    RC_ASSERT(is_rotation(first, second));
    // The faces in the new reference's half-plane come first.
    RC_ASSERT(DihedralOrder(c.o, c.d, r2).range(c.points[second.front()]) == AngleRange::Zero);
  });

  rc::prop("reversing the axis reverses the cyclic order", [] {
    const bool degenerate = *rc::gen::arbitrary<bool>();
    const Config c = degenerate ? gen_degenerate_config(10) : gen_random_config(10);
    const DihedralOrder forward(c.o, c.d, c.r);
    const auto a = class_sequence(forward, c.points, sorted_faces(c.o, c.d, c.r, c.points));
    const auto b = class_sequence(forward, c.points, sorted_faces(c.d, c.o, c.r, c.points));
    std::vector<std::size_t> a_reversed(a.rbegin(), a.rend());
    RC_ASSERT(is_rotation(a_reversed, b));
  });

  rc::prop("the turn is complementary under swapping faces or the axis ends", [] {
    const Config c = gen_degenerate_config(2);
    const Point3 &p = c.points[0], &q = c.points[1];
    const DihedralTurn t = dihedral_turn(c.o, c.d, p, q);
    RC_ASSERT(dihedral_turn(c.o, c.d, q, p) == complement(t));
    RC_ASSERT(dihedral_turn(c.d, c.o, p, q) == complement(t));
    RC_ASSERT((t == DihedralTurn::Zero) ==
              (DihedralOrder(c.o, c.d, c.r).compare(p, q) == Comparison::Equal));
  });
}

TEST_CASE("enum names are distinct", "[rolodex]") {
  std::set<std::string> ranges, turns;
  for (AngleRange r : {AngleRange::Zero, AngleRange::BelowPi, AngleRange::Pi, AngleRange::AbovePi})
    ranges.insert(to_string(r));
  for (DihedralTurn t : {DihedralTurn::Zero, DihedralTurn::LessThanPi, DihedralTurn::Pi,
                         DihedralTurn::MoreThanPi})
    turns.insert(to_string(t));
  CHECK(ranges.size() == 4);
  CHECK(turns.size() == 4);
  CHECK(ranges.count("?") == 0);
  CHECK(turns.count("?") == 0);
}
