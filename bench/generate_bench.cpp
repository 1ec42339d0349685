// Timing of the stochastic network generator (dfnkit::generator) on the networks of issue 11's
// goals: 1,000 fractures with power-law radii in a 40^3 box and 10,000 in a 64^3 box, with
// rejection off and FRAM-like rejection at h = 0.1 and h = 0.5. Counters: fractures,
// candidates, rejected, pair tests (contact queries after the grid prefilter).
//
//   build/release/bench/generate_bench --benchmark_min_time=1
//
// Figures in docs/benchmarks.md ("Network generator").
#include <benchmark/benchmark.h>

#include "dfnkit/generator/generate_network.h"

namespace {

using namespace dfn;
using namespace dfn::generator;

GeneratorParameters network(int count, double side, double h) {
  FamilySpec a;
  a.count = count / 2;
  a.orientation.law = OrientationLaw::Fisher;
  a.orientation.kappa = 10;
  a.orientation.trend = 30;
  a.orientation.plunge = 20;
  a.size.law = SizeLaw::PowerLaw;
  a.size.alpha = 2.5;
  a.size.r_min = 1;
  a.size.r_max = 10;
  FamilySpec b = a;
  b.count = count - count / 2;
  b.orientation.law = OrientationLaw::Uniform;
  b.shape.kind = ShapeKind::Rectangle;
  b.shape.aspect_ratio = 0.5;
  GeneratorParameters p;
  p.domain = {{0, 0, 0}, {side, side, side}};
  p.families = {a, b};
  p.seed = 2026;
  p.rejection.min_distance = h;
  return p;
}

void BM_Generate(benchmark::State& state) {
  const int count = int(state.range(0));
  const double side = count <= 1000 ? 40 : 64;
  const double h = double(state.range(1)) / 10;
  const GeneratorParameters p = network(count, side, h);
  GeneratorReport report;
  for (auto _ : state) {
    GeneratedNetwork net = generate_network(p);
    report = net.report;
    benchmark::DoNotOptimize(net);
  }
  state.counters["fractures"] = report.fractures;
  state.counters["candidates"] = double(report.candidates);
  state.counters["rejected"] = double(report.rejected);
  state.counters["pair_tests"] = double(report.pair_tests);
  state.counters["complete"] = report.complete;
}

}  // namespace

BENCHMARK(BM_Generate)
    ->ArgNames({"fractures", "h_tenths"})
    ->Args({1000, 0})
    ->Args({1000, 1})
    ->Args({1000, 5})
    ->Args({10000, 0})
    ->Args({10000, 1})
    ->Args({10000, 5})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
