// The online step of the robust output-feedback MPC (Alg. 4.1, mpc/mpc_controller.hpp) on the
// quadrotor of Sec. 4.5.2 (examples/mpc/quadrotor.yaml; the design is built once, its time is
// reported by BM_MpcDesignQuadrotor). Each iteration is one step(y(t_k)) of a closed loop of the
// sampled plant x+ = A_D x + B_D u + w_D with random w_D ∈ W_D and noise; a run restarts every
// 134 steps (20 s). Counters: the QP sizes, the share of steps that ran the QP, the median /
// p99 / max step time in microseconds (the targets: max <= 1 ms, median <= 0.2 ms),
// the max step time and dual iterations of the steps whose QP was accepted (optimized_*) and of
// those that fell back to the shifted plan (fallback_*: infeasible QPs, the (4.11) shortcut),
// and the same statistics of the thread's CPU time per step (cpu_*_us: without the time the
// thread was preempted, which dominates wall-clock maxima on a loaded machine).
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <random>
#include <vector>

#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/mpc_result.hpp"
#include "safeset/formats/mpc_spec.hpp"
#include "safeset/mpc/mpc_controller.hpp"

namespace {

using namespace safeset;

const MpcSpec& quadrotorSpec() {
  static const MpcSpec spec = parseMpcSpec(loadSpec(std::string(SAFESET_SOURCE_DIR) + "/examples/mpc/quadrotor.yaml"));
  return spec;
}

const MpcDesign& quadrotorDesign() {
  static const MpcDesign design = designMpc(quadrotorSpec().problem, quadrotorSpec().design);
  return design;
}

/// CPU time of the calling thread, seconds.
double threadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Vector randomPoint(const Zonotope& z, std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Vector lambda(z.numGenerators());
  for (Index j = 0; j < lambda.size(); ++j) lambda(j) = uniform(rng);
  return z.center() + z.generators() * lambda;
}

void BM_MpcDesignQuadrotor(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(designMpc(quadrotorSpec().problem, quadrotorSpec().design));
}
BENCHMARK(BM_MpcDesignQuadrotor)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_MpcStepQuadrotor(benchmark::State& state) {
  const MpcDesign& d = quadrotorDesign();
  MpcControllerOptions options = quadrotorSpec().controller;
  options.deadline_seconds = kInf;  // measure the full solve
  MpcController controller(d, options);
  const Zonotope W = d.model.W_aug.project(0, d.model.nx());
  std::mt19937 rng(1);
  const Vector x0 = quadrotorSpec().initial_state;
  Vector x = x0;
  controller.reset(x0 - randomPoint(d.errors.at(0), rng));
  std::vector<double> times, cpu_times;
  long qp_steps = 0;
  double optimized_max = 0.0, fallback_max = 0.0;
  int optimized_iterations = 0, fallback_iterations = 0;
  for (auto _ : state) {
    if (controller.time() == 134) {
      x = x0;
      controller.reset(x0 - randomPoint(d.errors.at(0), rng));
    }
    const Vector y = d.output.C_D * x + randomPoint(d.output.V_D, rng);
    const double cpu_start = threadSeconds();
    const Stopwatch clock;
    const Vector u = controller.step(y);
    times.push_back(clock.seconds());
    cpu_times.push_back(threadSeconds() - cpu_start);
    const MpcStepInfo& info = controller.lastStep();
    if (info.source != MpcPlanSource::Terminal && info.source != MpcPlanSource::Initial) {
      ++qp_steps;
      const bool accepted = info.source == MpcPlanSource::Optimized;
      double& max_time = accepted ? optimized_max : fallback_max;
      int& max_iterations = accepted ? optimized_iterations : fallback_iterations;
      max_time = std::max(max_time, times.back());
      max_iterations = std::max(max_iterations, info.qp_iterations);
    }
    x = d.model.A_D * x + d.model.B_D * u + randomPoint(W, rng);
  }
  const TimeStats s = timeStats(times);
  const MpcQpSize size = controller.qpSize();
  state.counters["qp_variables"] = static_cast<double>(size.variables);
  state.counters["qp_rows"] = static_cast<double>(size.inequalities);
  state.counters["qp_equalities"] = static_cast<double>(size.equalities);
  state.counters["qp_share"] = static_cast<double>(qp_steps) / static_cast<double>(times.size());
  state.counters["median_us"] = s.median * 1e6;
  state.counters["p99_us"] = s.p99 * 1e6;
  state.counters["max_us"] = s.max * 1e6;
  const TimeStats cpu = timeStats(cpu_times);
  state.counters["cpu_median_us"] = cpu.median * 1e6;
  state.counters["cpu_p99_us"] = cpu.p99 * 1e6;
  state.counters["cpu_max_us"] = cpu.max * 1e6;
  state.counters["optimized_max_us"] = optimized_max * 1e6;
  state.counters["optimized_max_iterations"] = optimized_iterations;
  state.counters["fallback_max_us"] = fallback_max * 1e6;
  state.counters["fallback_max_iterations"] = fallback_iterations;
}
BENCHMARK(BM_MpcStepQuadrotor)->Unit(benchmark::kMicrosecond)->Iterations(134 * 20);

}  // namespace

BENCHMARK_MAIN();
