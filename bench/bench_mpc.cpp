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
// BM_MpcSlowStepQuadrotor replays the slowest QP step of 20 runs (the full QP where (4.11)
// binds), with and without the stored infeasibility certificates.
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

/// The slowest QP step of 20 closed-loop runs of the quadrotor (the most dual iterations: a
/// full QP (4.13) where the contraction (4.11) binds, mostly one that ends infeasible), replayed:
/// each iteration copies the controller as it was before that step (not timed) and runs the
/// step. Arg: 1 with the stored infeasibility certificates, 0 without (both runs find the same
/// step: the plan sources do not depend on them). Counters: its dual iterations, CPU and wall
/// time of the step in microseconds, and whether a stored certificate decided it.
void BM_MpcSlowStepQuadrotor(benchmark::State& state) {
  const MpcDesign& d = quadrotorDesign();
  MpcControllerOptions options = quadrotorSpec().controller;
  options.deadline_seconds = kInf;
  options.certificates = state.range(0) != 0;
  const Zonotope W = d.model.W_aug.project(0, d.model.nx());
  const Vector x0 = quadrotorSpec().initial_state;
  // Pass 1 finds the step, pass 2 (the same random numbers) stops there.
  long slowest = -1;
  int most = -1;
  for (int pass = 0; pass < 2; ++pass) {
    MpcController controller(d, options);
    std::mt19937 rng(1);
    Vector x = x0;
    long index = 0;
    for (int run = 0; run < 20; ++run) {
      x = x0;
      controller.reset(x0 - randomPoint(d.errors.at(0), rng));
      for (int k = 0; k < 134; ++k, ++index) {
        const Vector y = d.output.C_D * x + randomPoint(d.output.V_D, rng);
        if (pass == 1 && index == slowest) {
          const MpcController saved = controller;
          double cpu_min = kInf, wall_min = kInf;
          for (auto _ : state) {
            state.PauseTiming();
            MpcController replay = saved;
            state.ResumeTiming();
            const double cpu_start = threadSeconds();
            const Stopwatch clock;
            benchmark::DoNotOptimize(replay.step(y));
            wall_min = std::min(wall_min, clock.seconds());
            cpu_min = std::min(cpu_min, threadSeconds() - cpu_start);
            state.counters["qp_iterations"] = replay.lastStep().qp_iterations;
            state.counters["certificate"] = replay.lastStep().certificate ? 1.0 : 0.0;
            state.counters["infeasible"] = replay.lastStep().source == MpcPlanSource::Infeasible ? 1.0 : 0.0;
          }
          state.counters["min_cpu_us"] = cpu_min * 1e6;
          state.counters["min_wall_us"] = wall_min * 1e6;
          state.counters["run"] = run;
          state.counters["k"] = k;
          return;
        }
        const Vector u = controller.step(y);
        if (pass == 0 && controller.lastStep().qp_iterations > most) {
          most = controller.lastStep().qp_iterations;
          slowest = index;
        }
        x = d.model.A_D * x + d.model.B_D * u + randomPoint(W, rng);
      }
    }
  }
}
BENCHMARK(BM_MpcSlowStepQuadrotor)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond)->Iterations(50);

}  // namespace

BENCHMARK_MAIN();
