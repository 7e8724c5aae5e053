// Benchmarks of the synthesis layer: one run of each Chapter 3 method on the example problems
// (examples/*.yaml, so they match the CLI and the table report). Wall-clock medians over
// repetitions; the table report (bench/tables/table_report.cpp) puts single runs beside the
// dissertation's numbers. Run with OPENBLAS_NUM_THREADS=1.
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "safeset/jobs/reach_job.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/jobs/synth_job.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/small_disturbance_feedback.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "safeset/synthesis/large_safe_set.hpp"
#include "safeset/synthesis/scaled_state_feedback.hpp"
#include "safeset/synthesis/small_rci.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"

namespace {

using namespace safeset;

const SafeSetProblem& problem(const std::string& example) {
  static std::map<std::string, SafeSetProblem> cache;  // benchmarks run on one thread
  auto it = cache.find(example);
  if (it == cache.end()) {
    const ProblemSpec spec = loadSpec(std::string(SAFESET_SOURCE_DIR) + "/examples/" + example);
    it = cache.emplace(example, makeSafeSetProblem(spec)).first;
  }
  return it->second;
}

std::string msd(int N) { return "msd_chain/msd_" + std::to_string(N) + "_alg3.3.yaml"; }
const std::string kDiCt = "double_integrator_ct/alg3.1.yaml";

void report(benchmark::State& state, const SafeSetResult& r) {
  state.counters["model_s"] = r.timing.model_seconds;
  state.counters["solve_s"] = r.timing.solve_seconds;
  state.counters["certify_s"] = r.timing.certify_seconds;
}

void BM_Alg31_Msd(benchmark::State& state) {
  const SafeSetProblem& p = problem(msd(static_cast<int>(state.range(0))));
  SafeSetResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = smallStateFeedback(p));
  report(state, r);
}
BENCHMARK(BM_Alg31_Msd)->Arg(2)->Arg(4)->Arg(7)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Alg33_Msd(benchmark::State& state) {
  const SafeSetProblem& p = problem(msd(static_cast<int>(state.range(0))));
  const SafeSetResult small = smallStateFeedback(p);
  SafeSetResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = scaledStateFeedback(p, small));
  report(state, r);
}
BENCHMARK(BM_Alg33_Msd)->Arg(2)->Arg(4)->Arg(7)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Cop320_DoubleIntegrator(benchmark::State& state) {
  const SafeSetProblem& p = problem(kDiCt);
  const SafeSetResult small = smallStateFeedback(p);
  LargeSafeSetOptions o;
  o.steps = static_cast<int>(state.range(0));
  o.fixed_generators = halfCircleGenerators(10);
  SafeSetResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = largeZeroTerminal(p, small, o));
  report(state, r);
}
BENCHMARK(BM_Cop320_DoubleIntegrator)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Cop320_Msd(benchmark::State& state) {
  const SafeSetProblem& p = problem(msd(static_cast<int>(state.range(0))));
  const SafeSetResult small = smallStateFeedback(p);
  const SafeSetResult scaled = scaledStateFeedback(p, small);
  LargeSafeSetOptions o;
  o.steps = 10;
  o.cost = state.range(1) == 0 ? VolumeCost::Sum : VolumeCost::LogDet;
  o.fixed_generators = reduce(scaled.safe_set, 1, ReductionMethod::Pca).generators();
  SafeSetResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = largeZeroTerminal(p, small, o));
  report(state, r);
}
BENCHMARK(BM_Cop320_Msd)->Args({2, 0})->Args({2, 1})->Args({7, 0})->Args({7, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Cop323_DoubleIntegrator(benchmark::State& state) {
  const SafeSetProblem& p = problem(kDiCt);
  LargeSafeSetOptions o;
  o.steps = 1;
  o.cost = static_cast<VolumeCost>(state.range(0));
  o.fixed_generators = halfCircleGenerators(10);
  SafeSetResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = largeSelfReturning(p, o));
  report(state, r);
}
BENCHMARK(BM_Cop323_DoubleIntegrator)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Cop315_Msd(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const SafeSetProblem& p = problem(msd(N));
  SmallRciOptions o;
  o.generators = 100;
  o.scaling_point = Vector::Zero(2 * N);
  SafeSetResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = smallRci(p, o));
  report(state, r);
}
BENCHMARK(BM_Cop315_Msd)->Arg(2)->Arg(4)->Arg(7)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Alg32_Msd(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const SafeSetProblem& p = problem(msd(N));
  SmallDisturbanceFeedbackOptions o;
  o.steps = 3;
  o.order = 1;
  o.scaling_point = Vector::Zero(2 * N);
  SafeSetResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = smallDisturbanceFeedback(p, o));
  report(state, r);
}
BENCHMARK(BM_Alg32_Msd)->Arg(2)->Arg(4)->Arg(7)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
