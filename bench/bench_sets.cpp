// Benchmarks of the sets layer: order reduction, Minkowski sum, the (2.14) margin and the
// (2.15) containment LP. Random data with fixed seeds. Run with OPENBLAS_NUM_THREADS=1.
#include <benchmark/benchmark.h>

#include <random>

#include "safeset/sets/containment.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/sets/zonotope.hpp"

namespace {

using safeset::Index;
using safeset::Matrix;
using safeset::Vector;
using safeset::Zonotope;

Zonotope randomZonotope(unsigned seed, Index n, Index m, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  Vector c(n);
  Matrix g(n, m);
  for (Index i = 0; i < n; ++i) c(i) = normal(rng);
  for (Index j = 0; j < m; ++j)
    for (Index i = 0; i < n; ++i) g(i, j) = normal(rng);
  return Zonotope(c, g);
}

void reduceBench(benchmark::State& state, safeset::ReductionMethod method) {
  const Index n = state.range(0);
  const Zonotope z = randomZonotope(1, n, 5 * n);  // order 5
  for (auto _ : state) benchmark::DoNotOptimize(safeset::reduce(z, 1.0, method));
  state.counters["gen"] = static_cast<double>(z.numGenerators());
}
void BM_ReduceGirard(benchmark::State& state) { reduceBench(state, safeset::ReductionMethod::Girard); }
void BM_ReducePca(benchmark::State& state) { reduceBench(state, safeset::ReductionMethod::Pca); }
BENCHMARK(BM_ReduceGirard)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReducePca)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_MinkowskiSum(benchmark::State& state) {
  const Index n = state.range(0);
  const Zonotope a = randomZonotope(2, n, 5 * n);
  const Zonotope b = randomZonotope(3, n, 5 * n);
  for (auto _ : state) benchmark::DoNotOptimize(a + b);
}
BENCHMARK(BM_MinkowskiSum)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_ContainmentMargin214(benchmark::State& state) {
  // Order-5 zonotope in a box given as 2n half-spaces.
  const Index n = state.range(0);
  const Zonotope z = randomZonotope(4, n, 5 * n);
  const safeset::HPolytope box =
      safeset::Interval(-Vector::Constant(n, 100.0), Vector::Constant(n, 100.0)).toPolytope();
  for (auto _ : state) benchmark::DoNotOptimize(safeset::containmentMargin(box, z));
}
BENCHMARK(BM_ContainmentMargin214)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_ContainmentLp215(benchmark::State& state) {
  // Inner and outer of order state.range(1); inner is a shrunk perturbed copy of outer, so the
  // LP is feasible.
  const Index n = state.range(0);
  const Index m = state.range(1) * n;
  const Zonotope outer = randomZonotope(5, n, m);
  const Zonotope noise = randomZonotope(6, n, m, 0.05);
  const Zonotope inner(outer.center() + 0.05 * noise.center(),
                       0.5 * outer.generators() + noise.generators());
  safeset::ContainmentOptions options;
  options.lp.algorithm = static_cast<safeset::LpAlgorithm>(state.range(2));
  safeset::ZonotopeContainment c;
  for (auto _ : state) {
    c = safeset::containedIn(inner, outer, options);
    benchmark::DoNotOptimize(c);
  }
  state.counters["vars"] = static_cast<double>(c.info.num_variables);
  state.counters["rows"] = static_cast<double>(c.info.num_constraints);
  state.counters["nnz"] = static_cast<double>(c.info.num_nonzeros);
  state.counters["scaling"] = c.scaling;
}
// Third argument: LpAlgorithm (0 Automatic, 1 DualSimplex, 2 PrimalSimplex, 3 Barrier).
// n = 50 at order 5 (125k variables, 6.4M nonzeros) takes ~35 s CPU with the barrier and is
// left out; see bench/README.md.
BENCHMARK(BM_ContainmentLp215)
    ->ArgsProduct({{10}, {2, 5}, {0, 1, 2, 3}})
    ->Args({50, 2, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
