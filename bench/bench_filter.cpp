// Benchmarks of the filter layer (Chapter 5): set-membership identification of the examples of
// Sec. 5.5 (training data in examples/identification/, scripts/make_identification_data.py),
// and the Fig. 5.4 measurement (identified volume vs number of samples for (5.5), (5.6) and the
// least-squares baseline, as counters). Results in bench/README.md ("## filter"). Run with
// OPENBLAS_NUM_THREADS=1 (docs/numerics.md §6.4).
#include <benchmark/benchmark.h>

#include <string>

#include "safeset/filter/identification.hpp"
#include "safeset/formats/transition_csv.hpp"
#include "safeset/synthesis/generator_rules.hpp"

namespace {

using namespace safeset;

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

}  // namespace

BENCHMARK_MAIN();
