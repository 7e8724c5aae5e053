// Benchmarks of the opt layer: the Clp LP algorithms on a zonotope containment LP of the (2.15)
// shape, a sum-of-logs program of the same shape (largest inner box), and the max-det IPM. Medians
// are recorded in bench/README.md ("## opt"). Run with OPENBLAS_NUM_THREADS=1 (docs/numerics.md §6.4).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/log_sum.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/opt/maxdet.hpp"

namespace {

using namespace safeset;

// Z1 = <c1, G1> (n x m1) in <c2, G2 diag(s)> (n x m2), sufficient condition (2.15):
//   G1 = G2 Gamma,  c2 - c1 = G2 gamma,  |[Gamma gamma]| 1 <= s,
// with the split Gamma = P - N, gamma = p - q (P, N, p, q >= 0; docs/numerics.md §5.2: faster than an
// epigraph). Cost 1^T s. m1 = n, m2 = 2n; G2 has full row rank, so the LP is feasible.
struct ContainmentLp {
  LinearProgram lp;
  VariableBlock s;
};

ContainmentLp containmentLp(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  const int m1 = n, m2 = 2 * n;
  Matrix g1(n, m1), g2(n, m2);
  Vector dc(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m1; ++j) g1(i, j) = g(rng);
    for (int j = 0; j < m2; ++j) g2(i, j) = g(rng);
    dc[i] = g(rng);
  }
  ContainmentLp c;
  LinearProgram& lp = c.lp;
  const VariableBlock pos = lp.addVariables(m2 * (m1 + 1), 0.0, kInf);  // [P p], column-major
  const VariableBlock neg = lp.addVariables(m2 * (m1 + 1), 0.0, kInf);  // [N q]
  c.s = lp.addVariables(m2, 0.0, kInf);
  for (int k = 0; k < m2; ++k) lp.setCost(c.s[k], 1.0);
  std::vector<Term> row;
  for (int col = 0; col <= m1; ++col) {  // G2 [Gamma gamma] = [G1, c2 - c1]
    for (int i = 0; i < n; ++i) {
      row.clear();
      for (int k = 0; k < m2; ++k) {
        row.push_back({pos[col * m2 + k], g2(i, k)});
        row.push_back({neg[col * m2 + k], -g2(i, k)});
      }
      const double rhs = col < m1 ? g1(i, col) : dc[i];
      lp.addRow(row, rhs, rhs);
    }
  }
  for (int k = 0; k < m2; ++k) {  // sum_j (P + N)_kj + p_k + q_k - s_k <= 0
    row.clear();
    for (int col = 0; col <= m1; ++col) {
      row.push_back({pos[col * m2 + k], 1.0});
      row.push_back({neg[col * m2 + k], 1.0});
    }
    row.push_back({c.s[k], -1.0});
    lp.addRow(row, -kInf, 0.0);
  }
  return c;
}

void recordInfo(benchmark::State& state, const SolveInfo& info) {
  state.counters["vars"] = static_cast<double>(info.num_variables);
  state.counters["rows"] = static_cast<double>(info.num_constraints);
  state.counters["nnz"] = static_cast<double>(info.num_nonzeros);
  state.counters["iter"] = info.iterations;
  state.counters["resid"] = info.max_primal_residual;
  state.counters["build_ms"] = 1e3 * info.build_seconds;
  if (!info.optimal()) state.SkipWithError(("not optimal: " + info.message).c_str());
}

void BM_ContainmentLp(benchmark::State& state) {
  const ContainmentLp c = containmentLp(static_cast<int>(state.range(0)), 1);
  LpOptions options;
  options.algorithm = static_cast<LpAlgorithm>(state.range(1));
  options.crossover = state.range(2) != 0;
  SolveInfo info;
  for (auto _ : state) {
    const LpSolution sol = solveLp(c.lp, options);
    benchmark::DoNotOptimize(sol.x.data());
    info = sol.info;
  }
  state.SetLabel(info.solver);
  recordInfo(state, info);
}

constexpr auto kDual = static_cast<int64_t>(LpAlgorithm::DualSimplex);
constexpr auto kPrimal = static_cast<int64_t>(LpAlgorithm::PrimalSimplex);
constexpr auto kBarrier = static_cast<int64_t>(LpAlgorithm::Barrier);
constexpr auto kAuto = static_cast<int64_t>(LpAlgorithm::Automatic);

BENCHMARK(BM_ContainmentLp)
    ->ArgNames({"n", "alg", "cross"})
    ->Args({5, kDual, 1})
    ->Args({5, kBarrier, 1})
    ->Args({10, kDual, 1})
    ->Args({10, kPrimal, 1})
    ->Args({10, kBarrier, 1})
    ->Args({10, kBarrier, 0})
    ->Args({10, kAuto, 1})
    ->Args({20, kDual, 1})
    ->Args({20, kBarrier, 1})
    ->Args({20, kAuto, 1})
    ->Args({50, kPrimal, 1})
    ->Args({50, kBarrier, 1})
    ->Args({50, kBarrier, 0})
    ->Args({50, kAuto, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Dual simplex at n = 50 takes tens of seconds; one iteration only.
BENCHMARK(BM_ContainmentLp)
    ->ArgNames({"n", "alg", "cross"})
    ->Args({50, kDual, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Largest box <c, diag(r)> inside a zonotope <c, G2> (n x 2n) by (2.15), volume through the
// geometric mean of r (docs/numerics.md §3.8): diag(r) = G2 Gamma, |Gamma| 1 <= 1 with Gamma = P - N.
void BM_InnerBoxLogSum(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int m2 = 2 * n;
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Matrix g2(n, m2);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < m2; ++k) g2(i, k) = g(rng);
  }
  LinearProgram lp;
  const VariableBlock pos = lp.addVariables(m2 * n, 0.0, kInf);
  const VariableBlock neg = lp.addVariables(m2 * n, 0.0, kInf);
  const VariableBlock r = lp.addVariables(n, 0.0, kInf);
  std::vector<Term> row, logs;
  for (int j = 0; j < n; ++j) {
    logs.push_back({r[j], 1.0});
    for (int i = 0; i < n; ++i) {  // (G2 Gamma)_ij - delta_ij r_j = 0
      row.clear();
      for (int k = 0; k < m2; ++k) {
        row.push_back({pos[j * m2 + k], g2(i, k)});
        row.push_back({neg[j * m2 + k], -g2(i, k)});
      }
      if (i == j) row.push_back({r[j], -1.0});
      lp.addRow(row, 0.0, 0.0);
    }
  }
  for (int k = 0; k < m2; ++k) {
    row.clear();
    for (int j = 0; j < n; ++j) {
      row.push_back({pos[j * m2 + k], 1.0});
      row.push_back({neg[j * m2 + k], 1.0});
    }
    lp.addRow(row, -kInf, 1.0);
  }
  SolveInfo info;
  for (auto _ : state) {
    const LogSumSolution sol = maximizeLogSum(lp, logs);
    benchmark::DoNotOptimize(sol.x.data());
    info = sol.info;
  }
  recordInfo(state, info);
}
BENCHMARK(BM_InnerBoxLogSum)
    ->ArgNames({"n"})
    ->Arg(10)
    ->Arg(20)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Sum of logs at n = 50 (10k variables, 510k nonzeros) takes 10–15 s of Ipopt.
BENCHMARK(BM_InnerBoxLogSum)
    ->ArgNames({"n"})
    ->Arg(50)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Max-det: largest ellipsoid {c + B u : |u| <= 1} with c +- B e_j in a random polytope of
// 5n facets (10 n^2 rows, n + n(n+1)/2 variables).
MaxDetProblem ellipsoidProblem(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.5, 1.5);
  const int facets = 5 * n;
  Matrix a(facets, n);
  Vector b(facets);
  for (int k = 0; k < facets; ++k) {
    for (int i = 0; i < n; ++i) a(k, i) = g(rng);
    a.row(k).normalize();
    b[k] = u(rng);
  }
  MaxDetProblem p;
  p.n = n;
  const VariableBlock centre = p.lp.addVariables(n);
  p.sym_matrix = addSymmetricMatrix(p.lp, n);
  std::vector<Term> row;
  for (int k = 0; k < facets; ++k) {
    for (int j = 0; j < n; ++j) {
      for (const double sign : {1.0, -1.0}) {
        row.clear();
        for (int i = 0; i < n; ++i) {
          row.push_back({centre[i], a(k, i)});
          row.push_back({p.sym_matrix[symmetricIndex(i, j)], sign * a(k, i)});
        }
        p.lp.addRow(row, -kInf, b[k]);
      }
    }
  }
  return p;
}

void BM_MaxDetEllipsoid(benchmark::State& state) {
  const MaxDetProblem p = ellipsoidProblem(static_cast<int>(state.range(0)), 2);
  SolveInfo info;
  for (auto _ : state) {
    const MaxDetSolution sol = solveMaxDet(p);
    benchmark::DoNotOptimize(sol.x.data());
    info = sol.info;
  }
  recordInfo(state, info);
  state.counters["gap"] = info.relative_gap;
}
BENCHMARK(BM_MaxDetEllipsoid)
    ->ArgNames({"n"})
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
