// Benchmarks of Chapter 6 (Section 6.5): per-step time of the traditional Alg. 6.1 and the
// anytime Alg. 6.2 on the dissertation's two CommonRoad scenarios, per participant, and the
// speed-up of 6.2 over 6.1, with the ego trajectory of the centre-line planner.
//   intersection DEU_Muc-3_1_T-1: 3 cars, N = 17, Alg. 6.2 with M1, M2, M3, Alg. 6.1 with M2, M3
//                (SPOT skips M1); the dissertation times t_1 (steps k = 0, 1; k = 1 counted);
//                the planner drives 10 m/s (safe at t_0 and t_1, as in the dissertation).
//   highway      DEU_A9-2_1_T-1: 2 cars, N = 17, both with M2, M3, k = 1..13 counted; the
//                planner drives 30 m/s (at 33 m/s the plan becomes unsafe from k = 8).
// Counters (averages over iterations, microseconds of wall time until the verdict per counted
// step): t61_us / t62_us overall, t61_p<id> / t62_p<id> per participant, speedup and
// speedup_p<id> = t61 / t62. Alg. 6.2 time is until its verdict (line 18); with refine = 1 the
// refinement (lines 19-23) still runs afterwards and feeds the next step's reuse, with
// refine = 0 the algorithm returns at the verdict (as Section 6.5 measured).
// Run: ./build/release/bench/bench_traffic --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/ego_trajectory.hpp"
#include "safeset/traffic/verification.hpp"

namespace {

using namespace safeset::traffic;

struct Case {
  const char* file;
  int steps;     // k = 0..steps-1, k >= 1 counted
  double speed;  // planner speed, m/s (0: the initial speed)
  std::vector<OccupancyModelKind> anytime_models, traditional_models;
};

const Case& benchmarkCase(int index) {
  static const Case kCases[] = {
      // 10 m/s instead of the initial 11.1 m/s: the plan is safe at t_0 and t_1 as in Section 6.5.
      {"DEU_Muc-3_1_T-1.xml", 2, 10.0,
       {OccupancyModelKind::InfiniteAcceleration, OccupancyModelKind::AccelerationBased, OccupancyModelKind::LaneFollowing},
       {OccupancyModelKind::AccelerationBased, OccupancyModelKind::LaneFollowing}},
      // 30 m/s instead of the initial 33 m/s: the whole lane change is safe, as in Section 6.5.
      {"DEU_A9-2_1_T-1.xml", 14, 30.0,
       {OccupancyModelKind::AccelerationBased, OccupancyModelKind::LaneFollowing},
       {OccupancyModelKind::AccelerationBased, OccupancyModelKind::LaneFollowing}},
      // The intersection over 13 steps at the initial speed (not timed in the dissertation).
      {"DEU_Muc-3_1_T-1.xml", 14, 0.0,
       {OccupancyModelKind::InfiniteAcceleration, OccupancyModelKind::AccelerationBased, OccupancyModelKind::LaneFollowing},
       {OccupancyModelKind::AccelerationBased, OccupancyModelKind::LaneFollowing}},
  };
  return kCases[index];
}

struct Loaded {
  Scenario scenario;
  EgoTrajectory trajectory;
};

const Loaded& load(const Case& c) {
  static std::map<std::string, Loaded> cache;
  const std::string key = std::string(c.file) + "/" + std::to_string(c.steps) + "/" + std::to_string(c.speed);
  auto it = cache.find(key);
  if (it == cache.end()) {
    Scenario s = readCommonRoad(std::string(SAFESET_SOURCE_DIR) + "/data/commonroad/2018b/" + c.file);
    CenterLinePlannerOptions planner;
    planner.speed = c.speed;
    EgoTrajectory t = planCenterLineTrajectory(s, s.planning_problems.front(), c.steps, 17, planner);
    it = cache.emplace(key, Loaded{std::move(s), std::move(t)}).first;
  }
  return it->second;
}

ScenarioVerificationOptions options(const Case& c, VerificationAlgorithm algorithm, bool refine, bool parallel) {
  ScenarioVerificationOptions o;
  o.algorithm = algorithm;
  o.steps = c.steps;
  o.horizon = 17;
  o.models = algorithm == VerificationAlgorithm::Anytime ? c.anytime_models : c.traditional_models;
  o.refine = refine;
  o.parallel = parallel;
  return o;
}

/// Sum of verdict times over the counted steps (k >= 1), overall and per participant.
void accumulate(const ScenarioVerification& v, double& overall, std::map<int, double>& per) {
  for (const StepVerification& s : v.steps) {
    if (s.k == 0) continue;
    overall += s.verdict_seconds;
    for (const ParticipantVerdict& p : s.participants) per[p.participant_id] += p.verdict_seconds;
  }
}

/// Both algorithms alternately in every iteration; the counters give the speed-ups.
void BM_SpeedUp(benchmark::State& state) {
  const Case& c = benchmarkCase(static_cast<int>(state.range(0)));
  const bool refine = state.range(1) != 0;
  const Loaded& data = load(c);
  double t61 = 0.0, t62 = 0.0;
  std::map<int, double> p61, p62;
  bool agree = true;
  for (auto _ : state) {
    const ScenarioVerification a = verifyScenario(data.scenario, data.trajectory,
                                                  options(c, VerificationAlgorithm::Traditional, refine, false));
    const ScenarioVerification b =
        verifyScenario(data.scenario, data.trajectory, options(c, VerificationAlgorithm::Anytime, refine, false));
    accumulate(a, t61, p61);
    accumulate(b, t62, p62);
    for (std::size_t k = 0; k < a.steps.size(); ++k) agree = agree && a.steps[k].safe == b.steps[k].safe;
    benchmark::DoNotOptimize(b.steps.data());
  }
  const double counted = static_cast<double>(state.iterations()) * (c.steps - 1);
  state.counters["t61_us"] = 1e6 * t61 / counted;
  state.counters["t62_us"] = 1e6 * t62 / counted;
  state.counters["speedup"] = t61 / t62;
  for (const auto& [id, t] : p61) {
    state.counters["t61_p" + std::to_string(id)] = 1e6 * t / counted;
    state.counters["t62_p" + std::to_string(id)] = 1e6 * p62[id] / counted;
    state.counters["speedup_p" + std::to_string(id)] = t / p62[id];
  }
  state.counters["agree"] = agree ? 1.0 : 0.0;
  state.SetLabel(std::string(c.file) + (refine ? " refine" : " stop-at-verdict"));
}
BENCHMARK(BM_SpeedUp)->ArgsProduct({{0, 1, 2}, {1, 0}})->Unit(benchmark::kMicrosecond);

/// One whole run (all steps, ego occupancies included) of one algorithm, sequential or with one
/// thread per participant and step.
void BM_Run(benchmark::State& state) {
  const Case& c = benchmarkCase(static_cast<int>(state.range(0)));
  const auto algorithm = state.range(1) == 0 ? VerificationAlgorithm::Traditional : VerificationAlgorithm::Anytime;
  const bool parallel = state.range(2) != 0;
  const Loaded& data = load(c);
  for (auto _ : state) {
    const ScenarioVerification v = verifyScenario(data.scenario, data.trajectory, options(c, algorithm, true, parallel));
    benchmark::DoNotOptimize(v.steps.data());
  }
  // Wall time per step (real time: the parallel variant works in other threads).
  state.counters["s_per_step"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * c.steps, benchmark::Counter::kIsRate |
                                                                              benchmark::Counter::kInvert);
  state.SetLabel(std::string(c.file) + (algorithm == VerificationAlgorithm::Anytime ? " Alg. 6.2" : " Alg. 6.1") +
                 (parallel ? " parallel" : ""));
}
BENCHMARK(BM_Run)->ArgsProduct({{1, 2}, {0, 1}, {0, 1}})->UseRealTime()->Unit(benchmark::kMicrosecond);

/// The ego occupancies T_k of one step (N = 17).
void BM_EgoOccupancy(benchmark::State& state) {
  const Loaded& data = load(benchmarkCase(static_cast<int>(state.range(0))));
  const safeset::traffic::EgoBody body;
  for (auto _ : state) {
    auto t = egoOccupancies(data.trajectory, 0.1, 17, data.scenario.dt, body);
    benchmark::DoNotOptimize(t.data());
  }
}
BENCHMARK(BM_EgoOccupancy)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
