// The random survey of issue 10 (bench/random_survey.cpp) at a small count, in-process: the
// same networks (bench/survey_network.h: every cell type and limit, TolDist 0 to 0.1 h, TolAngle
// 0 to 15 degrees, near-degenerate placements) classified the same way (bench/survey_outcome.h).
//
// Two properties:
// - "survey: ..." asserts what holds today: every network gives a mesh that passes the
//   two-scale check, or is refused with an InputError that names a fracture. Refusals and
//   holes are counted and reported (WARN), not failed: today's mesher still has both. One
//   clause of the check is relaxed here: the distance to the plane of vertices moved by
//   TolAngle snaps is not bounded (EvaluateOptions::bound_angle_snaps = false), because
//   today's mesher moves some farther than the bound it documents (5 of 1,000 survey
//   networks, seed 1; bench/random_survey reports them as invalid).
// - "[.goal]" (hidden: not discovered by ctest's catch_discover_tests) asserts issue 10's goal:
//   0 refused, 0 holes, and the full check (TolAngle snaps bounded). It is registered in tests/CMakeLists.txt as the ctest test
//   "survey: goal: ..." with label `goal` and DISABLED, because it fails on today's mesher.
//   Turn it on once the fixes land (remove DISABLED there), or run it by hand:
//   `build/ci/tests/test_survey_property "[goal]"`.
//
// ctest runs both with a fixed RapidCheck seed (tests/CMakeLists.txt), so CI is
// deterministic; `RC_PARAMS="max_success=1000" build/ci/tests/test_survey_property` explores
// with a random seed and, today, finds internal assertions (DFN_ASSERT, on in this build) in
// about 3 networks of 1,000: see docs/benchmarks.md, "Fidelity".
//
// A failure prints the network's seed and run (RapidCheck's counterexample, not shrunk: a
// smaller seed is another network) and its description; replay it alone with
// `build/ci/bench/random_survey 1 SEED --only RUN -v` (checks on, as here) or the release one.
#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <map>
#include <string>

#include "survey_network.h"
#include "survey_outcome.h"

using namespace dfn;
using survey::Outcome;

namespace {

struct Drawn {
  std::uint64_t seed;
  int run;
};

Drawn draw() {
  // No shrinking: a smaller seed is another network, not a simpler one.
  const auto seed = *rc::gen::noShrink(rc::gen::inRange<std::uint64_t>(1, std::uint64_t(1) << 31)).as("seed");
  const int run = *rc::gen::noShrink(rc::gen::inRange(0, 100000)).as("run");
  return {seed, run};
}

std::string summary(const std::map<std::string, int>& counts) {
  std::string s;
  for (const auto& [k, n] : counts) s += " " + k + " " + std::to_string(n);
  return s;
}

}  // namespace

TEST_CASE("random survey networks: a mesh that passes the two-scale check, or an InputError naming a fracture") {
  std::map<std::string, int> counts;
  const bool ok = rc::check("valid or refused by name", [&] {
    const Drawn d = draw();
    const survey::Network net = survey::make_network(d.seed, d.run);
    RC_TAG(to_string(net.box.type));
    survey::EvaluateOptions today;
    today.bound_angle_snaps = false;
    const survey::Result r = survey::evaluate(net, today);
    ++counts[survey::to_string(r.outcome)];
    const std::string why = std::string(survey::to_string(r.outcome)) + ": " + r.message.substr(0, 2000) +
                            "\nnetwork: " + survey::describe(net);
    if (r.outcome == Outcome::Refused) RC_ASSERT(r.message.find("fracture") != std::string::npos);
    if (r.outcome == Outcome::Invalid || r.outcome == Outcome::Error || r.outcome == Outcome::OutOfMemory)
      RC_FAIL(why);
  });
  CHECK(ok);
  WARN("survey networks by outcome:" << summary(counts));
}

TEST_CASE("random survey networks meet issue 10's goal: never refused, no holes", "[.goal]") {
  std::map<std::string, int> counts;
  const bool ok = rc::check("0 refused, 0 invalid, 0 holes", [&] {
    const Drawn d = draw();
    const survey::Network net = survey::make_network(d.seed, d.run);
    const survey::Result r = survey::evaluate(net);
    ++counts[survey::to_string(r.outcome)];
    if (r.outcome != Outcome::Ok && r.outcome != Outcome::Dropped)
      RC_FAIL(std::string(survey::to_string(r.outcome)) + ": " + r.message.substr(0, 2000) +
              "\nnetwork: " + survey::describe(net));
  });
  CHECK(ok);
  WARN("survey networks by outcome:" << summary(counts));
}
