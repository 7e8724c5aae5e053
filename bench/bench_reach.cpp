// Benchmarks of the reach layer: discretize() (matrix exponential, adaptive Taylor order, W~,
// F) and one reachability step (2.22a) + (2.22b) of an augmented zonotope, at n_x = 10, 50, 200
// with n_u = n_x / 5, a random stable A, E = I, W a box and dt = 0.1. Fixed seeds.
// Run with OPENBLAS_NUM_THREADS=1.
#include <benchmark/benchmark.h>

#include <random>

#include "safeset/core/decompositions.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/sets/interval.hpp"

namespace {

using safeset::Index;
using safeset::Matrix;
using safeset::Vector;
using safeset::Zonotope;

Matrix randomMatrix(std::mt19937_64& rng, Index rows, Index cols) {
  std::normal_distribution<double> normal;
  Matrix m(rows, cols);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

/// Random stable plant: A = S - I with ||S||_2 <= 0.9 scaled (eigenvalues in the open left
/// half-plane), B and E = I.
safeset::LinearSystem randomStablePlant(Index nx) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(nx));
  safeset::LinearSystem s;
  const Matrix S = randomMatrix(rng, nx, nx);
  s.A = 0.9 * S / S.operatorNorm() - Matrix::Identity(nx, nx);
  s.B = randomMatrix(rng, nx, std::max<Index>(1, nx / 5));
  s.E = Matrix::Identity(nx, nx);
  s.dt = 0.1;
  return s;
}

Zonotope disturbanceBox(Index nx) {
  return safeset::Interval::symmetric(Vector::Constant(nx, 0.1)).toZonotope();
}

void BM_Discretize(benchmark::State& state) {
  const Index nx = state.range(0);
  const safeset::LinearSystem s = randomStablePlant(nx);
  const Zonotope w = disturbanceBox(nx);
  int eta = 0;
  Index gens = 0;
  for (auto _ : state) {
    const safeset::SampledModel m = safeset::discretize(s, w);
    eta = m.taylor_order;
    gens = m.W_aug.numGenerators();
    benchmark::DoNotOptimize(m.W_aug.center().data());
  }
  state.counters["eta"] = eta;
  state.counters["gen_W~"] = static_cast<double>(gens);
}
BENCHMARK(BM_Discretize)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);

/// One step from an augmented set with n~ generators: R(dt) (2.22a) and R([0, dt]) (2.22b).
void BM_ReachStep(benchmark::State& state) {
  const Index nx = state.range(0);
  const safeset::SampledModel m = safeset::discretize(randomStablePlant(nx), disturbanceBox(nx));
  std::mt19937_64 rng(7);
  const Index n = m.naug();
  const Zonotope z0(randomMatrix(rng, n, 1).col(0), 0.1 * randomMatrix(rng, n, n));
  Index gens = 0;
  for (auto _ : state) {
    const Zonotope tp = safeset::reachTimePoint(m, z0);
    const Zonotope ti = safeset::reachTimeInterval(m, z0);
    gens = ti.numGenerators();
    benchmark::DoNotOptimize(tp.center().data());
    benchmark::DoNotOptimize(ti.center().data());
  }
  state.counters["gen_in"] = static_cast<double>(z0.numGenerators());
  state.counters["gen_interval"] = static_cast<double>(gens);
}
BENCHMARK(BM_ReachStep)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
