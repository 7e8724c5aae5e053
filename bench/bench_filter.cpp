// Benchmarks of the filter layer (Chapter 5): set-membership identification of the examples of
// Sec. 5.5 (training data in examples/identification/, scripts/make_identification_data.py),
// and the Fig. 5.4 measurement (identified volume vs number of samples for (5.5), (5.6) and the
// least-squares baseline, as counters). Results in bench/README.md ("## filter"). Run with
// OPENBLAS_NUM_THREADS=1 (docs/numerics.md §6.4).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "safeset/filter/filter_design.hpp"
#include "safeset/filter/identification.hpp"
#include "safeset/filter/model_update.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/filter/safety_filter.hpp"
#include "safeset/formats/mpc_result.hpp"
#include "safeset/formats/transition_csv.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/generator_rules.hpp"

namespace {

using namespace safeset;

/// CPU time of the calling thread, seconds.
double threadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

const TransitionData& exampleData(int which) {
  static const TransitionData msd = loadTransitionCsv(SAFESET_SOURCE_DIR "/examples/identification/msd_2d_noisy.csv");
  static const TransitionData unstable = loadTransitionCsv(SAFESET_SOURCE_DIR "/examples/identification/unstable_3d.csv");
  return which == 2 ? msd : unstable;
}

// Args: n_x of the example (2: MSD with W_D = [-0.1, 0.1]^2, 600 samples; 3: unstable 3-D,
// 100 samples), method. The zonotope method uses the G_fixed of Sec. 5.5 (20 directions on
// the half circle, 70 on the half sphere).
void BM_Identify(benchmark::State& state) {
  const int example = static_cast<int>(state.range(0));
  const auto method = static_cast<IdentificationMethod>(state.range(1));
  const TransitionData& data = exampleData(example);
  IdentificationOptions options;
  options.method = method;
  if (method == IdentificationMethod::Zonotope) {
    options.generators = example == 2 ? halfCircleGenerators(20) : halfSphereGenerators(3, 70, 1);
  }
  IdentifiedModel model;
  for (auto _ : state) {
    model = identifyModel(data, options);
    benchmark::DoNotOptimize(model);
  }
  state.SetLabel(std::string(toString(method)) + " " + reference(method) + ", N = " +
                 std::to_string(data.numSamples()));
  state.counters["generators"] = static_cast<double>(model.W.numGenerators());
  state.counters["margin"] = model.conformance.margin();
  if (model.volume) state.counters["volume"] = *model.volume;
}
BENCHMARK(BM_Identify)
    ->ArgsProduct({{2, 3}, {static_cast<int>(IdentificationMethod::Box), static_cast<int>(IdentificationMethod::Parallelotope),
                            static_cast<int>(IdentificationMethod::Zonotope),
                            static_cast<int>(IdentificationMethod::LeastSquares)}})
    ->Unit(benchmark::kMillisecond);

// Fig. 5.4: volumes of Ŵ_(5.5), Ŵ_(5.6), Ŵ_LLS from the first N samples of the 2-D data
// (true W_D = [-0.1, 0.1]^2, volume 0.04).
void BM_VolumeVsSamples(benchmark::State& state) {
  const Index n = state.range(0);
  const TransitionData& all = exampleData(2);
  const TransitionData data{all.x.leftCols(n), all.u.leftCols(n), all.x_next.leftCols(n)};
  double volumes[3] = {0, 0, 0};
  const IdentificationMethod methods[3] = {IdentificationMethod::Parallelotope, IdentificationMethod::Box,
                                           IdentificationMethod::LeastSquares};
  for (auto _ : state) {
    for (int i = 0; i < 3; ++i) {
      IdentificationOptions options;
      options.method = methods[i];
      volumes[i] = *identifyModel(data, options).volume;
    }
  }
  state.counters["vol_5.5"] = volumes[0];
  state.counters["vol_5.6"] = volumes[1];
  state.counters["vol_lls"] = volumes[2];
  state.counters["vol_true"] = 0.04;
}
BENCHMARK(BM_VolumeVsSamples)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Arg(600)
    ->Iterations(1)->Unit(benchmark::kMillisecond);

// The offline filter design of Sec. 5.5.1 on the model (5.6) identifies from the noise-free
// 2-D data (600 samples): K = [-4.12, -5.32], 20 directions on the half circle.
void BM_FilterDesignMsd2d(benchmark::State& state) {
  static const TransitionData data = loadTransitionCsv(SAFESET_SOURCE_DIR "/examples/identification/msd_2d.csv");
  const IdentifiedModel m = identifyModel(data, IdentificationOptions{});
  const LinearSystem system{TimeDomain::Discrete, m.A_D, m.B_D, Matrix::Identity(2, 2), 0.1};
  const SafeSetProblem problem{discretize(system, m.W), Interval(Vector{{-1.0, -0.4}}, Vector{{1.0, 1.0}}).toPolytope(),
                               Interval::symmetric(Vector::Constant(1, 2.5)).toPolytope(), Matrix{{-4.12, -5.32}},
                               Zonotope()};
  FilterDesignOptions options;
  options.fixed_generators = halfCircleGenerators(20);
  FilterDesign design;
  for (auto _ : state) {
    design = designSafetyFilter(problem, options);
    benchmark::DoNotOptimize(design);
  }
  state.counters["k_x0"] = design.steps;
  state.counters["erased"] = static_cast<double>(design.erased_generators);
  state.counters["generators"] = static_cast<double>(design.fixed_generators.cols());
  state.counters["cost"] = design.safe_set.cost;
}
BENCHMARK(BM_FilterDesignMsd2d)->Iterations(1)->Unit(benchmark::kMillisecond);

// The offline filter design of Sec. 5.5.2 on the model (5.6) identifies from the 3-D data: K of
// (5.11), 70 directions on the half sphere, k_x0 search up to 50, erasing s < 0.05.
void BM_FilterDesignUnstable3d(benchmark::State& state) {
  IdentificationOptions id_options;
  const IdentifiedModel m = identifyModel(exampleData(3), id_options);
  const LinearSystem system{TimeDomain::Discrete, m.A_D, m.B_D, Matrix::Identity(3, 3), 0.1};
  const SafeSetProblem problem{discretize(system, m.W), Interval::symmetric(Vector::Ones(3)).toPolytope(),
                               Interval::symmetric(Vector::Ones(2)).toPolytope(),
                               Matrix{{-2.45, -1.29, -2.40}, {-0.61, -0.03, -2.18}}, Zonotope()};
  FilterDesignOptions options;
  options.fixed_generators = halfSphereGenerators(3, 70, 1);
  FilterDesign design;
  for (auto _ : state) {
    design = designSafetyFilter(problem, options);
    benchmark::DoNotOptimize(design);
  }
  state.counters["k_x0"] = design.steps;
  state.counters["erased"] = static_cast<double>(design.erased_generators);
  state.counters["generators"] = static_cast<double>(design.fixed_generators.cols());
  state.counters["cost"] = design.safe_set.cost;
}
BENCHMARK(BM_FilterDesignUnstable3d)->Iterations(1)->Unit(benchmark::kMillisecond);

// The 3-D design of Sec. 5.5.2 on the model (5.6) identifies from the 100 samples (K of (5.11),
// 70 directions on the half sphere), made once for the benchmarks below.
const FilterModel& unstable3dModel() {
  static const std::unique_ptr<FilterModel> model = [] {
    const IdentifiedModel m = identifyModel(exampleData(3), IdentificationOptions{});
    const LinearSystem system{TimeDomain::Discrete, m.A_D, m.B_D, Matrix::Identity(3, 3), 0.1};
    auto out = std::make_unique<FilterModel>();
    out->problem = SafeSetProblem{discretize(system, m.W), Interval::symmetric(Vector::Ones(3)).toPolytope(),
                                  Interval::symmetric(Vector::Ones(2)).toPolytope(),
                                  Matrix{{-2.45, -1.29, -2.40}, {-0.61, -0.03, -2.18}}, Zonotope()};
    FilterDesignOptions options;
    options.fixed_generators = halfSphereGenerators(3, 70, 1);
    out->design = designSafetyFilter(out->problem, options);
    return out;
  }();
  return *model;
}

// One step of the online filter (Alg. 5.1: conformance check, u(t_k), (5.9) with its a-posteriori
// check, bookkeeping) on the 3-D design of Sec. 5.5.2, in closed loop with the identified model
// and w uniform in Ŵ_D (conformant: no updates), ũ uniform in U. The target of issue 14:
// median <= 20 us, max <= 200 us. Counters: median / p99 / max of the wall-clock time per step
// and of the thread's CPU time per step (cpu_*: without the time the thread was preempted), the
// CPU time of step 0 and the CPU maximum of the steps after it.
void BM_FilterStepUnstable3d(benchmark::State& state) {
  const FilterModel* model = &unstable3dModel();
  const SampledModel& sm = model->problem.model;
  SafetyFilter filter(model->problem, model->design);
  filter.reset(Vector::Zero(2));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vector x = Vector::Zero(3);
  std::vector<double> times, cpu_times;
  times.reserve(static_cast<std::size_t>(state.max_iterations));
  cpu_times.reserve(static_cast<std::size_t>(state.max_iterations));
  for (auto _ : state) {
    const Vector desired{{unit(rng), unit(rng)}};
    const double cpu_start = threadSeconds();
    const Stopwatch clock;
    const Vector u = filter.filter(x, desired);
    times.push_back(clock.seconds());
    cpu_times.push_back(threadSeconds() - cpu_start);
    Vector lambda(sm.disturbance.numGenerators());
    for (Index i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);
    x = sm.A_D * x + sm.B_D * u + sm.disturbance.center() + sm.disturbance.generators() * lambda;
  }
  // Step 0 also checks the hypotheses of Thm. 5.6 ({Â x(t_0) + B̂ u(t_0)} ⊕ Ŵ ⊆ Z_x*(t_0), an LP).
  state.counters["cpu_first_us"] = cpu_times.front() * 1e6;
  state.counters["cpu_max_after_first_us"] = *std::max_element(cpu_times.begin() + 1, cpu_times.end()) * 1e6;
  const TimeStats wall = timeStats(std::move(times));
  const TimeStats cpu = timeStats(std::move(cpu_times));
  state.counters["median_us"] = wall.median * 1e6;
  state.counters["p99_us"] = wall.p99 * 1e6;
  state.counters["max_us"] = wall.max * 1e6;
  state.counters["cpu_median_us"] = cpu.median * 1e6;
  state.counters["cpu_p99_us"] = cpu.p99 * 1e6;
  state.counters["cpu_max_us"] = cpu.max * 1e6;
  state.counters["interventions"] = filter.counts().interventions;
  state.counters["backup_steps"] = filter.counts().backup_steps;
  state.counters["infeasible"] = filter.counts().infeasible;
}
BENCHMARK(BM_FilterStepUnstable3d)->Iterations(20000)->Unit(benchmark::kMicrosecond);

// One online model update of Sec. 5.4.4 (updateFilterModel: the box enlarged, Alg. 3.1 re-check,
// (3.20) at the offline k_x0 with the kept G_fixed, Z_u (3.21), G_P, every set certified) on the
// 3-D design, the box enlarged by Arg / 1e4 in every upper bound (a typical violation moves one
// bound by 1e-4 to 1e-3). The target of issue 14: mean <= 5 ms (the dissertation: 57 ± 4 ms).
// Counters: the phases of the two syntheses in ms (model = building programs and reachable sets,
// solve = inside Clp, certify = the a-posteriori certificate).
void reportUpdate(benchmark::State& state, const FilterModel& updated) {
  const SynthesisTiming& small = updated.design.recurrent.timing;
  const SynthesisTiming& large = updated.design.safe_set.timing;
  state.counters["alg3.1_ms"] = 1e3 * small.total_seconds;
  state.counters["alg3.1_model_ms"] = 1e3 * small.model_seconds;
  state.counters["alg3.1_solve_ms"] = 1e3 * small.solve_seconds;
  state.counters["alg3.1_certify_ms"] = 1e3 * small.certify_seconds;
  state.counters["cop3.20_ms"] = 1e3 * large.total_seconds;
  state.counters["cop3.20_model_ms"] = 1e3 * large.model_seconds;
  state.counters["cop3.20_solve_ms"] = 1e3 * large.solve_seconds;
  state.counters["cop3.20_certify_ms"] = 1e3 * large.certify_seconds;
  for (const char* key : {"program_variables", "program_rows", "program_nonzeros"})
    state.counters[key] = updated.design.safe_set.values.at(key);
  state.counters["lp_iterations"] = static_cast<double>(updated.design.safe_set.solver.iterations);
  const auto reused = updated.design.safe_set.values.find("program_reused");
  if (reused != updated.design.safe_set.values.end()) state.counters["program_reused"] = reused->second;
}

void BM_FilterUpdateUnstable3d(benchmark::State& state) {
  const FilterModel& model = unstable3dModel();
  DisturbanceBox box = disturbanceBoxOf(model.problem.model.disturbance);
  box.upper.array() += static_cast<double>(state.range(0)) * 1e-4;
  FilterModel updated;
  for (auto _ : state) {
    updated = updateFilterModel(model, box, FilterDesignOptions{});
    benchmark::DoNotOptimize(updated);
  }
  reportUpdate(state, updated);
}
BENCHMARK(BM_FilterUpdateUnstable3d)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

// The same update as UpdatingSafetyFilter runs it (FilterDesignOptions::warm_start): the dual
// simplex from the basis of the previous update. The boxes alternate between two neighbours
// (upper bounds + Arg / 1e4 and + (Arg + 1) / 1e4), so every timed solve starts from the basis
// of a different right-hand side.
void BM_FilterUpdateUnstable3dWarm(benchmark::State& state) {
  const FilterModel& model = unstable3dModel();
  DisturbanceBox a = disturbanceBoxOf(model.problem.model.disturbance);
  DisturbanceBox b = a;
  a.upper.array() += static_cast<double>(state.range(0)) * 1e-4;
  b.upper.array() += static_cast<double>(state.range(0) + 1) * 1e-4;
  FilterDesignOptions options;
  options.warm_start = std::make_shared<ZeroTerminalProgramCache>();
  FilterModel updated = updateFilterModel(model, a, options);  // seeds the basis
  bool flip = false;
  for (auto _ : state) {
    updated = updateFilterModel(model, flip ? a : b, options);
    flip = !flip;
    benchmark::DoNotOptimize(updated);
  }
  reportUpdate(state, updated);
}
BENCHMARK(BM_FilterUpdateUnstable3dWarm)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
