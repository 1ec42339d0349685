// The stochastic network generator: its distributions (Kolmogorov-Smirnov tests on the sizes,
// the mean pole and Fisher's kappa estimate, uniform poles), shapes, P32, family domains and
// determinism. Every statistical test uses a fixed seed and a threshold at a stated
// significance level, and is shown to reject a slightly different law, so it can fail.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "dfnkit/generator/distributions.h"
#include "dfnkit/generator/generate_network.h"
#include "dfnkit/generator/random.h"
#include "dfnkit/kernel/error.h"

using namespace dfn;
using namespace dfn::generator;
using kernel::Point3;

namespace {

// Kolmogorov-Smirnov statistic of a sample against a continuous CDF.
template <class Cdf>
double ks_statistic(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  double d = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, f - double(i) / n, double(i + 1) / n - f});
  }
  return d;
}

// The asymptotic critical value of the one-sample KS statistic at significance 0.001:
// sqrt(-ln(0.001 / 2) / 2) / sqrt(n).
double ks_critical(std::size_t n) { return std::sqrt(-std::log(0.0005) / 2) / std::sqrt(double(n)); }

FamilySpec one_family(int count) {
  FamilySpec f;
  f.count = count;
  return f;
}

GeneratorParameters network_of(const FamilySpec& f, std::uint64_t seed, Box domain = {{0, 0, 0}, {10, 10, 10}}) {
  GeneratorParameters p;
  p.domain = domain;
  p.families = {f};
  p.seed = seed;
  return p;
}

Point3 centroid(const std::vector<Point3>& c) {
  Point3 s{0, 0, 0};
  for (const Point3& p : c) s = {s.x + p.x, s.y + p.y, s.z + p.z};
  const double n = double(c.size());
  return {s.x / n, s.y / n, s.z / n};
}

// The unit normal of a generated polygon, turned towards `towards`.
Point3 pole_of(const FractureSpec& f, const Point3& towards) {
  const Point3& c = f.corners[0];
  Point3 n = kernel::cross_inexact(kernel::sub_inexact(f.corners[1], c), kernel::sub_inexact(f.corners[2], c));
  const double len = kernel::norm_inexact(n);
  n = {n.x / len, n.y / len, n.z / len};
  if (kernel::dot_inexact(n, towards) < 0) n = {-n.x, -n.y, -n.z};
  return n;
}

double angle_degrees(const Point3& a, const Point3& b) {
  const double c = kernel::dot_inexact(a, b) / (kernel::norm_inexact(a) * kernel::norm_inexact(b));
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180 / std::numbers::pi;
}

}  // namespace

TEST_CASE("random streams: uniforms in (0, 1), streams and seeds differ, the same seed repeats") {
  RandomStream a(42), b(42), c(43), d(42, 1);
  int same_c = 0, same_d = 0;
  double sum = 0;
  for (int k = 0; k < 10000; ++k) {
    const double u = a.uniform_open();
    REQUIRE(u > 0);
    REQUIRE(u < 1);
    CHECK(u == b.uniform_open());
    same_c += u == c.uniform_open();
    same_d += u == d.uniform_open();
    sum += u;
  }
  CHECK(same_c == 0);
  CHECK(same_d == 0);
  // Mean of 10,000 uniforms: sd 0.0029; 5 sd.
  CHECK(std::abs(sum / 10000 - 0.5) < 0.015);
}

TEST_CASE("normal quantile inverts the normal CDF, into the tails") {
  for (double p : {1e-15, 1e-9, 1e-4, 0.01, 0.2, 0.5, 0.7, 0.99, 1 - 1e-9}) {
    const double z = normal_quantile(p);
    CHECK(normal_cdf(z) == Approx(p).epsilon(1e-10));
  }
  CHECK(normal_quantile(0.5) == 0);
  CHECK(normal_quantile(0.975) == Approx(1.959963984540054).epsilon(1e-12));
}

TEST_CASE("sizes: the truncated power law passes Kolmogorov-Smirnov and a neighbour law fails it") {
  SizeSpec s;
  s.law = SizeLaw::PowerLaw;
  s.alpha = 2.6;
  s.r_min = 0.5;
  s.r_max = 20;
  RandomStream random(2026);
  std::vector<double> r(20000);
  for (double& x : r) {
    x = sample_radius(s, random);
    REQUIRE(x >= s.r_min);
    REQUIRE(x <= s.r_max);
  }
  const double critical = ks_critical(r.size());
  CHECK(ks_statistic(r, [&](double x) { return size_cdf(s, x); }) < critical);
  SizeSpec other = s;
  other.alpha = 2.8;
  CHECK(ks_statistic(r, [&](double x) { return size_cdf(other, x); }) > critical);
  // The quantile inverts the CDF.
  for (double u : {0.001, 0.3, 0.9, 0.999}) CHECK(size_cdf(s, size_quantile(s, u)) == Approx(u).epsilon(1e-12));
}

TEST_CASE("sizes: the log-normal law, plain and truncated, passes Kolmogorov-Smirnov") {
  SizeSpec s;
  s.law = SizeLaw::LogNormal;
  s.log_mean = 0.3;
  s.log_sd = 0.6;
  s.r_min = 0;
  s.r_max = std::numeric_limits<double>::infinity();
  SizeSpec truncated = s;
  truncated.r_min = 1.5;  // above the median: the upper-tail branch
  truncated.r_max = 4;
  SizeSpec low = s;
  low.r_min = 0.2;
  low.r_max = 1.0;
  for (const SizeSpec* law : {&s, &truncated, &low}) {
    RandomStream random(7);
    std::vector<double> r(20000);
    for (double& x : r) x = sample_radius(*law, random);
    CHECK(*std::min_element(r.begin(), r.end()) >= law->r_min);
    CHECK(*std::max_element(r.begin(), r.end()) <= law->r_max);
    CHECK(ks_statistic(r, [&](double x) { return size_cdf(*law, x); }) < ks_critical(r.size()));
    SizeSpec other = *law;
    other.log_sd = 0.66;
    CHECK(ks_statistic(r, [&](double x) { return size_cdf(other, x); }) > ks_critical(r.size()));
  }
}

TEST_CASE("network: radii of generated ellipses follow the family's power law (Kolmogorov-Smirnov)") {
  FamilySpec f = one_family(5000);
  f.size.law = SizeLaw::PowerLaw;
  f.size.alpha = 1.8;
  f.size.r_min = 0.1;
  f.size.r_max = 3;
  f.shape.vertices = 12;
  const GeneratedNetwork net = generate_network(network_of(f, 11));
  REQUIRE(net.fractures.fractures.size() == 5000);
  std::vector<double> r;
  for (const FractureSpec& s : net.fractures.fractures)
    r.push_back(kernel::distance_inexact(s.corners[0], centroid(s.corners)));
  CHECK(ks_statistic(r, [&](double x) { return size_cdf(f.size, x); }) < ks_critical(r.size()));
  SizeSpec other = f.size;
  other.alpha = 2.0;
  CHECK(ks_statistic(r, [&](double x) { return size_cdf(other, x); }) > ks_critical(r.size()));
}

TEST_CASE("orientation: Fisher poles have the mean pole and kappa's estimate (N-1)/(N-R)") {
  for (double kappa : {10.0, 50.0}) {
    FamilySpec f = one_family(5000);
    f.orientation.law = OrientationLaw::Fisher;
    f.orientation.kappa = kappa;
    f.orientation.trend = 120;
    f.orientation.plunge = 35;
    f.size.r_min = f.size.r_max = 0.2;
    const GeneratedNetwork net = generate_network(network_of(f, 5));
    const Point3 mean = pole_from_trend_plunge(120, 35);
    Point3 sum{0, 0, 0};
    for (const FractureSpec& s : net.fractures.fractures) {
      const Point3 n = pole_of(s, mean);
      sum = {sum.x + n.x, sum.y + n.y, sum.z + n.z};
    }
    const double n = double(net.fractures.fractures.size()), r = kernel::norm_inexact(sum);
    const double estimate = (n - 1) / (n - r);
    INFO("kappa " << kappa << " estimated " << estimate);
    // The estimate's sd is about kappa / sqrt(N) (1.4%): 5% is 3.5 sd.
    CHECK(std::abs(estimate / kappa - 1) < 0.05);
    // The mean direction's angular sd is about 1 / sqrt(kappa N) rad (under 0.26 degrees).
    CHECK(angle_degrees(sum, mean) < 1.0);
    double trend = 0, plunge = 0;
    trend_plunge_from_pole(sum, trend, plunge);
    CHECK(trend == Approx(120).margin(1.5));
    CHECK(plunge == Approx(35).margin(1.0));
    // And a wrong kappa is told apart: kappa * 1.2 is far outside.
    CHECK(std::abs(estimate / (1.2 * kappa) - 1) > 0.1);
  }
}

TEST_CASE("orientation: uniform poles are uniform on the sphere") {
  OrientationSpec o;
  o.law = OrientationLaw::Uniform;
  RandomStream random(99);
  const std::size_t n = 20000;
  std::vector<double> z(n), azimuth(n);
  Point3 sum{0, 0, 0};
  for (std::size_t k = 0; k < n; ++k) {
    const Point3 p = sample_pole(o, random);
    REQUIRE(kernel::norm_inexact(p) == Approx(1).epsilon(1e-14));
    z[k] = p.z;
    azimuth[k] = std::atan2(p.y, p.x);
    sum = {sum.x + p.x, sum.y + p.y, sum.z + p.z};
  }
  // On the uniform sphere z is uniform in [-1, 1] and the azimuth in [-pi, pi].
  CHECK(ks_statistic(z, [](double x) { return (x + 1) / 2; }) < ks_critical(n));
  CHECK(ks_statistic(azimuth, [](double x) { return (x + std::numbers::pi) / (2 * std::numbers::pi); }) <
        ks_critical(n));
  // 3 R^2 / N is chi-squared with 3 degrees of freedom: P(> 27) < 1e-5.
  const double r = kernel::norm_inexact(sum);
  CHECK(3 * r * r / double(n) < 27);
  // A Fisher law with small kappa is told apart from uniform.
  OrientationSpec weak;
  weak.law = OrientationLaw::Fisher;
  weak.kappa = 0.5;
  weak.plunge = 90;
  RandomStream again(99);
  for (std::size_t k = 0; k < n; ++k) z[k] = -sample_pole(weak, again).z;
  CHECK(ks_statistic(z, [](double x) { return (x + 1) / 2; }) > ks_critical(n));
}

TEST_CASE("shapes: rectangles and ellipses with an aspect ratio, on their plane, valid") {
  const Point3 pole = pole_from_trend_plunge(30, 60), centre{1, 2, 3};
  ShapeSpec rect;
  rect.kind = ShapeKind::Rectangle;
  rect.aspect_ratio = 0.5;
  const std::vector<Point3> r = fracture_corners(rect, 2, pole, 15, centre);
  REQUIRE(r.size() == 4);
  CHECK(kernel::distance_inexact(r[0], r[1]) == Approx(4));
  CHECK(kernel::distance_inexact(r[1], r[2]) == Approx(2));
  CHECK(angle_degrees(kernel::sub_inexact(r[1], r[0]), kernel::sub_inexact(r[2], r[1])) == Approx(90));
  ShapeSpec ell;
  ell.vertices = 16;
  ell.aspect_ratio = 0.25;
  const std::vector<Point3> e = fracture_corners(ell, 3, pole, 0, centre);
  REQUIRE(e.size() == 16);
  CHECK(kernel::distance_inexact(e[0], centre) == Approx(3));
  CHECK(kernel::distance_inexact(e[4], centre) == Approx(0.75));
  for (const std::vector<Point3>* c : {&r, &e}) {
    const kernel::FracturePolygon polygon(*c);
    CHECK(polygon.max_corner_offset_inexact() < 1e-14 * polygon.diameter_inexact());
    CHECK(angle_degrees(polygon.normal_inexact(), pole) == Approx(0).margin(1e-6));
  }
}

TEST_CASE("P32: a family stops once its area per volume passes p32, by less than one fracture") {
  FamilySpec f;
  f.p32 = 0.8;
  f.size.law = SizeLaw::PowerLaw;
  f.size.alpha = 2;
  f.size.r_min = 0.3;
  f.size.r_max = 2;
  f.domain = Box{{2, 2, 2}, {8, 6, 7}};  // volume 120
  const GeneratedNetwork net = generate_network(network_of(f, 3));
  const FamilyReport& r = net.report.families[0];
  REQUIRE(r.reached);
  REQUIRE(net.fractures.fractures.size() > 20);
  const kernel::FracturePolygon last(net.fractures.fractures.back().corners);
  double last_area = 0;
  for (std::size_t k = 1; k + 1 < last.size(); ++k)
    last_area += 0.5 * kernel::norm_inexact(kernel::cross_inexact(kernel::sub_inexact(last.corner(k), last.corner(0)),
                                                                  kernel::sub_inexact(last.corner(k + 1), last.corner(0))));
  CHECK(r.area >= 0.8 * 120);
  CHECK(r.area - last_area < 0.8 * 120);
  CHECK(r.p32 == Approx(r.area / 120));
  // The centres are in the family's domain, not the network's.
  for (const FractureSpec& s : net.fractures.fractures) {
    const Point3 c = centroid(s.corners);
    CHECK((c.x >= 2 - 1e-9 && c.x <= 8 + 1e-9 && c.y >= 2 - 1e-9 && c.y <= 6 + 1e-9 && c.z >= 2 - 1e-9 && c.z <= 7 + 1e-9));
  }
}

TEST_CASE("determinism: the same seed gives the same network to the bit, another seed another") {
  FamilySpec a = one_family(300);
  a.orientation.law = OrientationLaw::Fisher;
  a.orientation.kappa = 15;
  a.size.law = SizeLaw::LogNormal;
  a.size.r_min = 0;
  a.size.r_max = std::numeric_limits<double>::infinity();
  a.size.log_mean = -0.5;
  a.size.log_sd = 0.4;
  FamilySpec b = one_family(200);
  b.shape.kind = ShapeKind::Rectangle;
  b.size.r_min = b.size.r_max = 0.7;
  GeneratorParameters p = network_of(a, 123);
  p.families.push_back(b);
  p.rejection.min_distance = 0.01;
  auto bits = [](const GeneratedNetwork& n) {
    std::vector<double> v;
    for (const FractureSpec& f : n.fractures.fractures)
      for (const Point3& c : f.corners) v.insert(v.end(), {c.x, c.y, c.z});
    return v;
  };
  const GeneratedNetwork one = generate_network(p), two = generate_network(p);
  CHECK(bits(one) == bits(two));
  CHECK(one.family == two.family);
  CHECK(one.report.rejected == two.report.rejected);
  p.seed = 124;
  const GeneratedNetwork three = generate_network(p);
  CHECK(bits(one) != bits(three));
  // A family's candidates do not depend on the families before it: without rejection, the
  // second family alone is the same as after the first.
  GeneratorParameters q = network_of(a, 123);
  q.families.push_back(b);
  GeneratorParameters only_b = q;
  only_b.families = {a, b};
  only_b.families[0].count = 10;
  const GeneratedNetwork full = generate_network(q), short_first = generate_network(only_b);
  CHECK(full.fractures.fractures.back().corners == short_first.fractures.fractures.back().corners);
}

TEST_CASE("every generated fracture carries its validated polygon, index, limit and family") {
  FamilySpec f = one_family(50);
  f.size.r_min = f.size.r_max = 0.5;
  GeneratorParameters p = network_of(f, 8);
  p.limit = FractureLimit::Extended;
  const GeneratedNetwork net = generate_network(p);
  REQUIRE(net.fractures.domain == p.domain);
  for (std::size_t k = 0; k < net.fractures.fractures.size(); ++k) {
    const FractureSpec& s = net.fractures.fractures[k];
    CHECK(s.index == int(k));
    CHECK(s.limit == FractureLimit::Extended);
    CHECK(s.material_id == default_material_id(int(k)));
    REQUIRE(s.polygon);
    CHECK(s.polygon->corners() == s.corners);
    CHECK(net.family[k] == 0);
  }
}

TEST_CASE("invalid parameters are refused, naming the family and the field") {
  FamilySpec f = one_family(10);
  auto refused = [](const GeneratorParameters& p, const std::string& what) {
    try {
      generate_network(p);
    } catch (const kernel::InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(what) != std::string::npos);
      return true;
    }
    return false;
  };
  GeneratorParameters p = network_of(f, 1);
  p.families[0].orientation.law = OrientationLaw::Fisher;
  p.families[0].orientation.kappa = 0;
  CHECK(refused(p, "family 0: kappa"));
  p = network_of(f, 1);
  p.families[0].size.law = SizeLaw::PowerLaw;
  p.families[0].size.r_max = 0.5;
  CHECK(refused(p, "power law"));
  p = network_of(f, 1);
  p.families[0].p32 = 1;
  CHECK(refused(p, "exactly one intensity"));
  p = network_of(f, 1);
  p.families[0].shape.vertices = 2;
  CHECK(refused(p, "number_of_points"));
  p = network_of(f, 1);
  p.domain.max.y = -1;
  CHECK(refused(p, "domain min must be below max on y"));
  p = network_of(f, 1);
  p.families.clear();
  CHECK(refused(p, "no fracture family"));
}

TEST_CASE("a family that cannot reach its intensity stops after the stated attempts") {
  // Large fractures in a small box with a large h: after a few, every candidate is rejected.
  FamilySpec f = one_family(1000);
  f.size.r_min = f.size.r_max = 0.6;
  GeneratorParameters p = network_of(f, 4, {{0, 0, 0}, {1, 1, 1}});
  p.rejection.min_distance = 0.3;
  p.max_attempts_per_fracture = 50;
  const GeneratedNetwork net = generate_network(p);
  CHECK_FALSE(net.report.complete);
  CHECK_FALSE(net.report.families[0].reached);
  CHECK(net.report.families[0].accepted < 1000);
  CHECK(net.report.families[0].candidates <= std::int64_t(net.report.families[0].accepted + 1) * 50);
}

TEST_CASE("property: any valid family gives valid polygons of its shape, centred in its domain, with their count") {
  rc::prop("random families", [] {
    FamilySpec f;
    f.count = *rc::gen::inRange(0, 40);
    f.orientation.law = *rc::gen::element(OrientationLaw::Fisher, OrientationLaw::Uniform);
    f.orientation.kappa = std::ldexp(1.0, *rc::gen::inRange(-4, 12));
    f.orientation.trend = *rc::gen::inRange(-360, 720);
    f.orientation.plunge = *rc::gen::inRange(-90, 91);
    f.size.law = *rc::gen::element(SizeLaw::PowerLaw, SizeLaw::LogNormal, SizeLaw::Constant);
    f.size.r_min = std::ldexp(1.0, *rc::gen::inRange(-12, 3));
    f.size.r_max = f.size.r_min * (1 + *rc::gen::inRange(0, 1000));
    f.size.alpha = 0.25 * *rc::gen::inRange(1, 20);
    f.size.log_mean = std::log(f.size.r_min) + 0.1 * *rc::gen::inRange(-10, 30);
    f.size.log_sd = 0.05 * *rc::gen::inRange(1, 40);
    if (f.size.law == SizeLaw::LogNormal && f.size.r_max == f.size.r_min) f.size.r_max *= 2;
    f.shape.kind = *rc::gen::element(ShapeKind::Rectangle, ShapeKind::Ellipse);
    f.shape.vertices = *rc::gen::inRange(3, 65);
    f.shape.aspect_ratio = std::ldexp(1.0, *rc::gen::inRange(-4, 3));
    const double offset = *rc::gen::element(0.0, 1e3, -1e5);
    const Box domain{{offset, offset, offset}, {offset + 1, offset + 2, offset + 0.5}};
    GeneratorParameters p = network_of(f, *rc::gen::arbitrary<std::uint64_t>(), domain);
    const GeneratedNetwork net = generate_network(p);
    const std::size_t corners = f.shape.kind == ShapeKind::Rectangle ? 4 : std::size_t(f.shape.vertices);
    RC_ASSERT(net.fractures.fractures.size() + std::size_t(net.report.families[0].rejected_total()) ==
              std::size_t(net.report.candidates));
    // Without rejection every candidate is accepted: none fails the polygon validation.
    RC_ASSERT(net.report.families[0].accepted == *f.count);
    RC_ASSERT(net.report.rejected == 0);
    for (const FractureSpec& s : net.fractures.fractures) {
      RC_ASSERT(s.corners.size() == corners);
      // The readers' validation accepts them as they are.
      const kernel::FracturePolygon again(s.corners);
      RC_ASSERT(again.max_corner_offset_inexact() <= 1e-12 * again.diameter_inexact() + 1e-12 * std::abs(offset));
      const Point3 c = centroid(s.corners);
      const double slack = 1e-9 * (1 + std::abs(offset));
      for (int a = 0; a < 3; ++a) {
        RC_ASSERT(c[a] >= domain.min[a] - slack);
        RC_ASSERT(c[a] <= domain.max[a] + slack);
      }
    }
  });
}
