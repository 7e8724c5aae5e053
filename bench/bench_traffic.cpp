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
// refine = 0 the algorithm returns at the verdict (as Section 6.5 measured). BM_SpeedUp/case/refine/
// broad_phase: broad_phase = 0 builds the models for every participant (as the dissertation).
// Run: ./build/release/bench/bench_traffic --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/ego_trajectory.hpp"
#include "safeset/traffic/verification.hpp"
#include "traffic/bundled_plans.hpp"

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

ScenarioVerificationOptions options(const Case& c, VerificationAlgorithm algorithm, bool refine, bool parallel,
                                    bool broad_phase = true) {
  ScenarioVerificationOptions o;
  o.algorithm = algorithm;
  o.steps = c.steps;
  o.horizon = 17;
  o.models = algorithm == VerificationAlgorithm::Anytime ? c.anytime_models : c.traditional_models;
  o.refine = refine;
  o.parallel = parallel;
  o.broad_phase = broad_phase;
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
  const bool broad_phase = state.range(2) != 0;
  const Loaded& data = load(c);
  double t61 = 0.0, t62 = 0.0;
  std::map<int, double> p61, p62;
  bool agree = true;
  for (auto _ : state) {
    const ScenarioVerification a = verifyScenario(
        data.scenario, data.trajectory, options(c, VerificationAlgorithm::Traditional, refine, false, broad_phase));
    const ScenarioVerification b = verifyScenario(data.scenario, data.trajectory,
                                                  options(c, VerificationAlgorithm::Anytime, refine, false, broad_phase));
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
  state.SetLabel(std::string(c.file) + (refine ? " refine" : " stop-at-verdict") +
                 (broad_phase ? "" : " no-broad-phase"));
}
BENCHMARK(BM_SpeedUp)->ArgsProduct({{0, 1, 2}, {1, 0}, {1, 0}})->Unit(benchmark::kMicrosecond);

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

/// Unsafe verdicts on every bundled scenario (beyond Section 6.5): the planner (or a straight
/// drive, testing::planOrStraight) at 1.5, 1, 0.5 or 2.5 times the initial speed or at 5, 15,
/// 30 m/s (the first that is unsafe at some step), 8 steps, default models,
/// refinement on. Counters over the steps both algorithms find unsafe: t61_unsafe_us and
/// t62_unsafe_us (mean wall time per step until the verdict), ratio = t62 / t61 (target <= 1),
/// unsafe_steps.
void BM_UnsafeVerdicts(benchmark::State& state) {
  static const std::vector<std::string> files = safeset::traffic::testing::bundledScenarios(SAFESET_SOURCE_DIR);
  const std::string& file = files[static_cast<std::size_t>(state.range(0))];
  static std::map<std::string, Loaded> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    Scenario s = readCommonRoad(file);
    const PlanningProblem& p = s.planning_problems.front();
    // The first speed factor whose plan is unsafe at some step.
    ScenarioVerificationOptions probe;
    probe.first_time_step = p.initial.time_step;
    probe.steps = 8;
    const double v0 = p.initial.velocity;
    for (const double speed : {1.5 * v0, v0, 0.5 * v0, 2.5 * v0, 5.0, 15.0, 30.0}) {
      EgoTrajectory t = safeset::traffic::testing::planOrStraight(s, p, 8, 17, speed);
      const ScenarioVerification v = verifyScenario(s, t, probe);
      const bool unsafe = std::any_of(v.steps.begin(), v.steps.end(), [](const StepVerification& k) { return !k.safe; });
      if (unsafe || speed == 30.0) {
        it = cache.emplace(file, Loaded{s, std::move(t)}).first;
        break;
      }
    }
  }
  const Loaded& data = it->second;
  ScenarioVerificationOptions o;
  o.first_time_step = data.scenario.planning_problems.front().initial.time_step;
  o.steps = 8;
  double t61 = 0.0, t62 = 0.0;
  int unsafe = 0;
  for (auto _ : state) {
    o.algorithm = VerificationAlgorithm::Traditional;
    const ScenarioVerification a = verifyScenario(data.scenario, data.trajectory, o);
    o.algorithm = VerificationAlgorithm::Anytime;
    const ScenarioVerification b = verifyScenario(data.scenario, data.trajectory, o);
    for (std::size_t k = 0; k < a.steps.size(); ++k) {
      if (a.steps[k].safe || b.steps[k].safe) continue;
      t61 += a.steps[k].verdict_seconds;
      t62 += b.steps[k].verdict_seconds;
      ++unsafe;
    }
    benchmark::DoNotOptimize(b.steps.data());
  }
  const double n = std::max(1, unsafe);
  state.counters["t61_unsafe_us"] = 1e6 * t61 / n;
  state.counters["t62_unsafe_us"] = 1e6 * t62 / n;
  state.counters["ratio"] = t61 > 0.0 ? t62 / t61 : 0.0;
  state.counters["unsafe_steps"] = unsafe / static_cast<double>(state.iterations());
  state.SetLabel(std::filesystem::path(file).filename().string());
}
BENCHMARK(BM_UnsafeVerdicts)->DenseRange(0, 10)->Unit(benchmark::kMillisecond);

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
