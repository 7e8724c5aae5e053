// Crowded scenes (beyond Section 6.5, which times 2-3 cars): the traditional Alg. 6.1 and the
// anytime Alg. 6.2 per step on a synthetic straight 4-lane highway (crowdedHighwayXml) with
// N = 10, 100, 300, 1000 other cars, 3 steps (k = 0, 1, 2), N = 17 intervals, the default
// models (6.1: M2, M3; 6.2: M1, M2, M3), refinement on.
//   safe plan:   every car at the ego's 30 m/s, at least 80 m ahead of or behind it;
//   unsafe plan: the same plus one car 15 m ahead in the ego's lane at 18 m/s.
// Counters: us_per_step = wall time until the verdict per step over k = 1, 2 (reuse possible),
// us_per_step_all over k = 0..2, us_per_participant_step = us_per_step / N, discarded = mean
// number of participants per step that the broad phase removed, safe_steps.
// Run: ./build/release/bench/bench_traffic_crowded --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <tuple>

#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/crowded_scenario.hpp"
#include "safeset/traffic/ego_trajectory.hpp"
#include "safeset/traffic/verification.hpp"

namespace {

using namespace safeset::traffic;

constexpr int kSteps = 3;
constexpr int kHorizon = 17;

struct Loaded {
  Scenario scenario;
  EgoTrajectory trajectory;
};

const Loaded& load(int participants, bool unsafe) {
  static std::map<std::pair<int, bool>, Loaded> cache;
  auto it = cache.find({participants, unsafe});
  if (it == cache.end()) {
    CrowdedHighwayOptions o;
    o.participants = participants;
    o.unsafe = unsafe;
    o.recorded_steps = kSteps;
    Scenario s = parseCommonRoad(crowdedHighwayXml(o), "crowded.xml");
    EgoTrajectory t = planCenterLineTrajectory(s, s.planning_problems.front(), kSteps, kHorizon);
    it = cache.emplace(std::pair{participants, unsafe}, Loaded{std::move(s), std::move(t)}).first;
  }
  return it->second;
}

void BM_Crowded(benchmark::State& state) {
  const int participants = static_cast<int>(state.range(0));
  const auto algorithm = state.range(1) == 61 ? VerificationAlgorithm::Traditional : VerificationAlgorithm::Anytime;
  const bool unsafe = state.range(2) != 0;
  const Loaded& data = load(participants, unsafe);
  ScenarioVerificationOptions o;
  o.algorithm = algorithm;
  o.steps = kSteps;
  o.horizon = kHorizon;
  double reuse_seconds = 0.0, all_seconds = 0.0;
  int safe_steps = 0, discarded = 0;
  for (auto _ : state) {
    const ScenarioVerification v = verifyScenario(data.scenario, data.trajectory, o);
    for (const StepVerification& s : v.steps) {
      all_seconds += s.verdict_seconds;
      if (s.k > 0) reuse_seconds += s.verdict_seconds;
      safe_steps += s.safe ? 1 : 0;
      discarded += s.discarded_participants;
    }
    benchmark::DoNotOptimize(v.steps.data());
  }
  const auto iterations = static_cast<double>(state.iterations());
  state.counters["us_per_step"] = 1e6 * reuse_seconds / (iterations * (kSteps - 1));
  state.counters["us_per_step_all"] = 1e6 * all_seconds / (iterations * kSteps);
  state.counters["us_per_participant_step"] =
      state.counters["us_per_step"] / static_cast<double>(data.scenario.obstacles.size());
  state.counters["safe_steps"] = safe_steps / iterations;
  state.counters["discarded"] = discarded / (iterations * kSteps);
  state.SetLabel(std::to_string(data.scenario.obstacles.size()) + " cars, " +
                 (algorithm == VerificationAlgorithm::Anytime ? "Alg. 6.2" : "Alg. 6.1") + (unsafe ? ", unsafe" : ", safe"));
}
BENCHMARK(BM_Crowded)
    ->ArgsProduct({{10, 100, 300, 1000}, {61, 62}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
