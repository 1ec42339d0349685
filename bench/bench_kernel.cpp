// bench_kernel: throughput of the kernel's hot predicates and constructions, as the mesher
// calls them (thesis 3.2.2-3.2.3): node classification against a fracture plane, rib x
// fracture crossing tests, and rib-plane intersection points. Items/second are reported per
// point or per rib. How to build and run, and the numbers: docs/benchmarks.md.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/rib_plane.h"
#include "dfnkit/kernel/segment_polygon.h"
#include "dfnkit/kernel/sign.h"

namespace {

using dfn::kernel::FracturePolygon;
using dfn::kernel::PlaneClassifier;
using dfn::kernel::Point3;
using dfn::kernel::Side;

constexpr std::size_t kPoints = 1'000'000;
constexpr std::uint64_t kSeed = 20240611;

// A fracture whose four corners lie exactly on one plane (dyadic coordinates on the plane
// z = 0.375 + 0.25 x - 0.125 y), tilted against the axes, inside the unit box.
std::vector<Point3> planar_quad() {
  auto on_plane = [](double x, double y) { return Point3{x, y, 0.375 + 0.25 * x - 0.125 * y}; };
  return {on_plane(0.0625, 0.125), on_plane(0.875, 0.0625), on_plane(0.9375, 0.8125),
          on_plane(0.125, 0.9375)};
}

// A fracture as input files give them: a rectangle rotated by decimal angles and printed with
// decimal digits, so its fourth corner is off the plane of the other three by rounding and
// the kernel works with lifted (exactly constructed) corners.
std::vector<Point3> rounded_quad() {
  return {{0.1, 0.2, 0.3}, {0.8, 0.15, 0.55}, {0.85, 0.9, 0.7}, {0.15, 0.95, 0.45}};
}

std::vector<Point3> random_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Point3> p(n);
  for (Point3& q : p) q = {u(rng), u(rng), u(rng)};
  return p;
}

// The nodes of a regular n x n x n grid of the unit box, as a structured mesh stores them.
std::vector<Point3> grid_nodes(int n) {
  std::vector<Point3> p;
  p.reserve(std::size_t(n) * n * n);
  const double h = 1.0 / (n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) p.push_back({i * h, j * h, k * h});
  return p;
}

struct Rib {
  std::uint32_t s, t;
};

// The ribs (edges) of that grid: 3 n^2 (n - 1) of them; n = 70 gives 1,014,300.
std::vector<Rib> grid_ribs(int n) {
  std::vector<Rib> r;
  auto id = [n](int i, int j, int k) { return std::uint32_t((k * n + j) * n + i); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if (i + 1 < n) r.push_back({id(i, j, k), id(i + 1, j, k)});
        if (j + 1 < n) r.push_back({id(i, j, k), id(i, j + 1, k)});
        if (k + 1 < n) r.push_back({id(i, j, k), id(i, j, k + 1)});
      }
  return r;
}

constexpr int kGrid = 70;

// --- node classification ---------------------------------------------------------------

void BM_classify_batch(benchmark::State& state) {
  const FracturePolygon f(planar_quad());
  const PlaneClassifier& plane = f.plane();
  const std::vector<Point3> p = random_points(kPoints, kSeed);
  std::vector<Side> out(p.size());
  for (auto _ : state) {
    plane.classify(p.data(), p.size(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.size()));
}
BENCHMARK(BM_classify_batch)->Unit(benchmark::kMillisecond);

void BM_classify_one_by_one(benchmark::State& state) {
  const FracturePolygon f(planar_quad());
  const PlaneClassifier& plane = f.plane();
  const std::vector<Point3> p = random_points(kPoints, kSeed);
  std::vector<Side> out(p.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < p.size(); ++i) out[i] = plane.classify(p[i]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.size()));
}
BENCHMARK(BM_classify_one_by_one)->Unit(benchmark::kMillisecond);

void BM_orient3d_one_by_one(benchmark::State& state) {
  const FracturePolygon f(planar_quad());
  const Point3 a = f.plane().a(), b = f.plane().b(), c = f.plane().c();
  const std::vector<Point3> p = random_points(kPoints, kSeed);
  std::vector<Side> out(p.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < p.size(); ++i) out[i] = dfn::kernel::side_of_plane(a, b, c, p[i]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.size()));
}
BENCHMARK(BM_orient3d_one_by_one)->Unit(benchmark::kMillisecond);

// A proposal for PlaneClassifier, measured here before it is made (docs/benchmarks.md): the
// same filter, same constants and same order of operations, but without data-dependent
// branches on the fast path (max and abs as maxsd/andpd, the sign as two comparisons), and a
// batch that classifies everything first and fixes the few uncertain points afterwards, so
// that the compiler can vectorise the first loop. Checked against the kernel's answers.
class BranchFreeClassifier {
 public:
  explicit BranchFreeClassifier(const PlaneClassifier& k) : a_(k.a()), b_(k.b()), c_(k.c()) {
    const double qx = b_.x - a_.x, qy = b_.y - a_.y, qz = b_.z - a_.z;
    const double rx = c_.x - a_.x, ry = c_.y - a_.y, rz = c_.z - a_.z;
    nz_ = qx * ry - qy * rx;
    ny_ = -(qx * rz - qz * rx);
    nx_ = qy * rz - qz * ry;
    const double A = std::max({std::fabs(qx), std::fabs(qy), std::fabs(qz)});
    const double B = std::max({std::fabs(rx), std::fabs(ry), std::fabs(rz)});
    if (std::min(A, B) >= 1e-97 && std::max(A, B) < 1e102) {
      bound_ = 5.1107127829973299e-15 * A * B;
      min_safe_ = 1e-97;
      max_safe_ = 1e102;
    } else {
      min_safe_ = HUGE_VAL;
      max_safe_ = 0;
    }
  }
  // 1 above, -1 below, 0 when the filter cannot decide (the exact predicate must).
  int fast(const Point3& p) const {
    const double px = p.x - a_.x, py = p.y - a_.y, pz = p.z - a_.z;
    const double m = std::max(std::max(std::fabs(px), std::fabs(py)), std::fabs(pz));
    const double det = (nz_ * pz + ny_ * py) + nx_ * px;
    const double eps = bound_ * m;
    const int in_range = (m >= min_safe_) & (m < max_safe_);
    return in_range * (int(det > eps) - int(det < -eps));
  }
  void classify(const Point3* p, std::size_t n, Side* out) const {
    std::size_t undecided = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const int s = fast(p[i]);
      out[i] = static_cast<Side>(s);
      undecided += s == 0;
    }
    if (undecided == 0) return;
    for (std::size_t i = 0; i < n; ++i)
      if (out[i] == Side::On) out[i] = dfn::kernel::side_of_plane(a_, b_, c_, p[i]);
  }

 private:
  Point3 a_, b_, c_;
  double nx_ = 0, ny_ = 0, nz_ = 0, bound_ = 0, min_safe_ = 0, max_safe_ = 0;
};

void BM_classify_batch_branch_free_proposal(benchmark::State& state) {
  const FracturePolygon f(planar_quad());
  const PlaneClassifier& plane = f.plane();
  const std::vector<Point3> p = random_points(kPoints, kSeed);
  const BranchFreeClassifier proposal(plane);
  std::vector<Side> out(p.size()), want(p.size());
  plane.classify(p.data(), p.size(), want.data());
  proposal.classify(p.data(), p.size(), out.data());
  if (out != want) state.SkipWithError("the proposal disagrees with PlaneClassifier");
  for (auto _ : state) {
    proposal.classify(p.data(), p.size(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.size()));
}
BENCHMARK(BM_classify_batch_branch_free_proposal)->Unit(benchmark::kMillisecond);

// Grid nodes (71^3, h = 1/70) against the horizontal plane z = 35 h: one layer of nodes lies
// exactly on it, and each of those needs the exact fallback (the filter cannot certify zero).
void BM_classify_batch_grid_on_plane(benchmark::State& state) {
  const std::vector<Point3> p = grid_nodes(kGrid + 1);  // 71^3 = 357,911 nodes, h = 1/70
  const double z0 = p[std::size_t(35) * (kGrid + 1) * (kGrid + 1)].z;
  const PlaneClassifier plane({0, 0, z0}, {1, 0, z0}, {0, 1, z0});
  std::vector<Side> out(p.size());
  for (auto _ : state) {
    plane.classify(p.data(), p.size(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  std::int64_t on = 0;
  for (Side s : out) on += s == Side::On;
  state.counters["on_plane_fraction"] = double(on) / double(p.size());
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.size()));
}
BENCHMARK(BM_classify_batch_grid_on_plane)->Unit(benchmark::kMillisecond);

void BM_classify_batch_grid_on_plane_branch_free_proposal(benchmark::State& state) {
  const std::vector<Point3> p = grid_nodes(kGrid + 1);
  const double z0 = p[std::size_t(35) * (kGrid + 1) * (kGrid + 1)].z;
  const PlaneClassifier plane({0, 0, z0}, {1, 0, z0}, {0, 1, z0});
  const BranchFreeClassifier proposal(plane);
  std::vector<Side> out(p.size()), want(p.size());
  plane.classify(p.data(), p.size(), want.data());
  proposal.classify(p.data(), p.size(), out.data());
  if (out != want) state.SkipWithError("the proposal disagrees with PlaneClassifier");
  for (auto _ : state) {
    proposal.classify(p.data(), p.size(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.size()));
}
BENCHMARK(BM_classify_batch_grid_on_plane_branch_free_proposal)->Unit(benchmark::kMillisecond);

// --- rib x fracture crossing -----------------------------------------------------------

// Ribs with both ends uniform in the unit box: about half of them straddle the plane and
// need the orient3d tests against the edges.
template <bool Rounded>
void BM_crossing_random_ribs(benchmark::State& state) {
  const FracturePolygon f(Rounded ? rounded_quad() : planar_quad());
  const std::vector<Point3> s = random_points(kPoints, kSeed), t = random_points(kPoints, kSeed + 1);
  std::int64_t meets = 0;
  for (auto _ : state) {
    meets = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      meets += dfn::kernel::segment_crosses_polygon(f, s[i], t[i]).meets();
    benchmark::DoNotOptimize(meets);
  }
  state.counters["meeting_fraction"] = double(meets) / double(s.size());
  state.counters["exactly_planar"] = f.is_exactly_planar();
  state.SetItemsProcessed(state.iterations() * std::int64_t(s.size()));
}
BENCHMARK(BM_crossing_random_ribs<false>)->Name("BM_crossing_random_ribs/planar_quad")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_crossing_random_ribs<true>)->Name("BM_crossing_random_ribs/rounded_quad")
    ->Unit(benchmark::kMillisecond);

// The ribs of a regular grid as the mesher sees them: the nodes are classified once (not
// timed here), then every rib is tested with its two known sides. Most ribs do not reach the
// plane and cost one comparison; the cut ones cost the edge tests.
template <bool Rounded>
void BM_crossing_grid_ribs(benchmark::State& state) {
  const FracturePolygon f(Rounded ? rounded_quad() : planar_quad());
  const std::vector<Point3> p = grid_nodes(kGrid);
  const std::vector<Rib> ribs = grid_ribs(kGrid);
  std::vector<Side> side(p.size());
  f.plane().classify(p.data(), p.size(), side.data());
  std::int64_t meets = 0, cut = 0;
  for (auto _ : state) {
    meets = 0;
    for (const Rib& r : ribs)
      meets += dfn::kernel::segment_crosses_polygon(f, p[r.s], p[r.t], side[r.s], side[r.t]).meets();
    benchmark::DoNotOptimize(meets);
  }
  for (const Rib& r : ribs) cut += side[r.s] != side[r.t];
  state.counters["ribs"] = double(ribs.size());
  state.counters["cut_fraction"] = double(cut) / double(ribs.size());
  state.counters["meeting_fraction"] = double(meets) / double(ribs.size());
  state.SetItemsProcessed(state.iterations() * std::int64_t(ribs.size()));
}
BENCHMARK(BM_crossing_grid_ribs<false>)->Name("BM_crossing_grid_ribs/planar_quad")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_crossing_grid_ribs<true>)->Name("BM_crossing_grid_ribs/rounded_quad")
    ->Unit(benchmark::kMillisecond);

// Same ribs, sides computed inside the crossing test (the three-argument overload).
void BM_crossing_grid_ribs_unclassified(benchmark::State& state) {
  const FracturePolygon f(planar_quad());
  const std::vector<Point3> p = grid_nodes(kGrid);
  const std::vector<Rib> ribs = grid_ribs(kGrid);
  std::int64_t meets = 0;
  for (auto _ : state) {
    meets = 0;
    for (const Rib& r : ribs) meets += dfn::kernel::segment_crosses_polygon(f, p[r.s], p[r.t]).meets();
    benchmark::DoNotOptimize(meets);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(ribs.size()));
}
BENCHMARK(BM_crossing_grid_ribs_unclassified)->Name("BM_crossing_grid_ribs_unclassified/planar_quad")
    ->Unit(benchmark::kMillisecond);

// --- rib-plane intersection points ----------------------------------------------------

// One exact construction, rounded once, per grid rib that the plane cuts (ends strictly on
// opposite sides, or one end on it). Items are cut ribs.
template <bool Snap>
void BM_rib_plane_per_cut_rib(benchmark::State& state) {
  const FracturePolygon f(planar_quad());
  const std::vector<Point3> p = grid_nodes(kGrid);
  const std::vector<Rib> all = grid_ribs(kGrid);
  std::vector<Side> side(p.size());
  f.plane().classify(p.data(), p.size(), side.data());
  std::vector<Rib> cut;
  for (const Rib& r : all)
    if (side[r.s] != side[r.t]) cut.push_back(r);
  const double tol = 0.1 / (kGrid - 1);
  for (auto _ : state) {
    for (const Rib& r : cut) {
      if constexpr (Snap) {
        benchmark::DoNotOptimize(dfn::kernel::query_rib_snap(f.plane(), p[r.s], p[r.t], tol));
      } else {
        benchmark::DoNotOptimize(dfn::kernel::construct_rib_plane_intersection(f.plane(), p[r.s], p[r.t]));
      }
    }
  }
  state.counters["cut_ribs"] = double(cut.size());
  state.SetItemsProcessed(state.iterations() * std::int64_t(cut.size()));
}
BENCHMARK(BM_rib_plane_per_cut_rib<false>)->Name("BM_rib_plane_intersection_per_cut_rib")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_rib_plane_per_cut_rib<true>)->Name("BM_rib_snap_query_per_cut_rib")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
