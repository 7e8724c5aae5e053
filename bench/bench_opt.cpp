// Benchmarks of the opt layer: the Clp LP algorithms on a zonotope containment LP of the (2.15)
// shape, a sum-of-logs program of the same shape (largest inner box), the max-det IPM, the
// structured interior point method and the dense QP solver on condensed MPC problems. Medians
// are recorded in bench/README.md ("## opt"). Run with OPENBLAS_NUM_THREADS=1
// (docs/numerics.md §6.4).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/opt/dense_qp.hpp"
#include "safeset/opt/interior_point.hpp"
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

// ---- Structured interior point method (opt/interior_point.hpp) versus Clp -------------------

// (2.15) with many inner generators, in the layout of solveCertificateLp
// (src/sets/containment.cpp): Z1 = <c1, G1> (n x m1) in <c2, G2 diag(t)> ... with one scaling
// t: G2 (P_j - N_j) = g1_j per column j of [G1, c2 - c1] (local), (2.15c) sum_j (P_kj + N_kj)
// - t <= 0 (linking, marked), min t. m2 = 2n outer generators, random Gaussian data.
LinearProgram manyColumnContainmentLp(int n, int m1, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  const int m2 = 2 * n;
  Matrix g2(n, m2), g1(n, m1 + 1);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < m2; ++k) g2(i, k) = g(rng);
    for (int j = 0; j <= m1; ++j) g1(i, j) = g(rng) / std::sqrt(static_cast<double>(m1));
  }
  const Index cols = m1 + 1;
  LinearProgram lp;
  const VariableBlock p = lp.addVariables(m2 * cols, 0.0, kInf);
  const VariableBlock nn = lp.addVariables(m2 * cols, 0.0, kInf);
  const Index t = lp.addVariable(0.0, kInf, 1.0);
  Matrix block(n, 2 * m2);
  block << g2, -g2;
  std::vector<Index> vars(static_cast<std::size_t>(2 * m2));
  for (Index j = 0; j < cols; ++j) {
    for (Index k = 0; k < m2; ++k) {
      vars[static_cast<std::size_t>(k)] = p[j * m2 + k];
      vars[static_cast<std::size_t>(m2 + k)] = nn[j * m2 + k];
    }
    const Vector rhs = g1.col(j);
    lp.addDenseRows(block, vars, rhs, rhs);
  }
  const Index first = lp.numRows();
  std::vector<Term> terms;
  for (Index k = 0; k < m2; ++k) {
    terms.clear();
    for (Index j = 0; j < cols; ++j) {
      terms.push_back({p[j * m2 + k], 1.0});
      terms.push_back({nn[j * m2 + k], 1.0});
    }
    terms.push_back({t, -1.0});
    lp.addRow(terms, -kInf, 0.0);
  }
  lp.markLinking(first, m2);
  return lp;
}

constexpr int64_t kStructuredIpm = 0;
constexpr int64_t kClpBarrierNoCross = 1;
constexpr int64_t kClpBarrierCross = 2;
constexpr int64_t kStructuredIpm2Threads = 3;

SolveInfo solveWith(const LinearProgram& lp, int64_t solver, benchmark::State& state) {
  if (solver == kStructuredIpm || solver == kStructuredIpm2Threads) {
    InteriorPointOptions options;
    options.threads = solver == kStructuredIpm2Threads ? 2 : 1;
    const InteriorPointSolution sol = solveInteriorPoint(lp, {}, options);
    state.counters["blocks"] = static_cast<double>(sol.structure.num_blocks);
    state.counters["schur"] = static_cast<double>(sol.structure.schur_size);
    state.counters["block_s"] = sol.structure.block_seconds;
    state.counters["schur_s"] = sol.structure.schur_seconds;
    state.counters["supernodal"] = sol.structure.newton == InteriorPointNewton::Supernodal ? 1.0 : 0.0;
    state.counters["block_flops"] = sol.structure.block_flops;
    state.counters["super_flops"] = sol.structure.supernodal_flops;
    state.counters["factor_s"] = sol.structure.factor_seconds;
    state.counters["gap"] = sol.info.relative_gap;
    return sol.info;
  }
  LpOptions options;
  options.algorithm = LpAlgorithm::Barrier;
  options.crossover = solver == kClpBarrierCross;
  const LpSolution sol = solveLp(lp, options);
  state.counters["gap"] = sol.info.relative_gap;
  return sol.info;
}

void BM_ContainmentLpManyColumns(benchmark::State& state) {
  const LinearProgram lp = manyColumnContainmentLp(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 7);
  SolveInfo info;
  for (auto _ : state) {
    info = solveWith(lp, state.range(2), state);
  }
  state.SetLabel(info.solver);
  state.counters["obj"] = info.objective;
  recordInfo(state, info);
}

BENCHMARK(BM_ContainmentLpManyColumns)
    ->ArgNames({"n", "m1", "solver"})
    ->Args({10, 200, kStructuredIpm})
    ->Args({10, 200, kClpBarrierNoCross})
    ->Args({10, 200, kClpBarrierCross})
    ->Args({20, 500, kStructuredIpm})
    ->Args({20, 500, kClpBarrierNoCross})
    ->Args({20, 500, kClpBarrierCross})
    ->Args({20, 1000, kStructuredIpm})
    ->Args({20, 1000, kClpBarrierNoCross})
    ->Args({40, 500, kStructuredIpm})
    ->Args({40, 500, kClpBarrierNoCross})
    ->Args({40, 500, kStructuredIpm2Threads})
    ->Args({40, 3000, kStructuredIpm})
    ->Args({40, 3000, kStructuredIpm2Threads})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Clp's barrier on the largest case: minutes (run alone, --benchmark_filter=ManyColumnsClpLarge).
BENCHMARK(BM_ContainmentLpManyColumns)
    ->Name("BM_ContainmentLpManyColumnsClpLarge")
    ->ArgNames({"n", "m1", "solver"})
    ->Args({40, 3000, kClpBarrierNoCross})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Random block-angular family: `blocks` chains of `steps` time steps with `width` variables
// each (rows x_{k+1} = A x_k + B u_k-like, banded in time; equalities and boxes), coupled by
// `links` dense linking rows (sums over all blocks, like (2.14) row sums), min a random cost
// that is bounded by the boxes.
LinearProgram blockAngularFamily(int blocks, int steps, int width, int links, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LinearProgram lp;
  std::vector<Index> all;
  for (int b = 0; b < blocks; ++b) {
    const VariableBlock x = lp.addVariables(static_cast<Index>(steps + 1) * width);        // free states
    const VariableBlock in = lp.addVariables(static_cast<Index>(steps) * width, -1.0, 1.0);  // boxed inputs
    std::vector<Term> row;
    for (int w = 0; w < width; ++w) lp.addRow({{x[w], 1.0}}, u(rng), u(rng) + 2.0);  // initial box
    for (int k = 0; k < steps; ++k) {
      for (int w = 0; w < width; ++w) {  // x_{k+1,w} = 0.9 x_{k,w} + 0.1 x_{k,w+1} + u_{k,w}
        row.clear();
        row.push_back({x[(k + 1) * width + w], 1.0});
        row.push_back({x[k * width + w], -0.9});
        row.push_back({x[k * width + (w + 1) % width], -0.1});
        row.push_back({in[k * width + w], -1.0});
        lp.addRow(row, 0.0, 0.0);
        lp.addRow({{x[(k + 1) * width + w], 1.0}}, -5.0, 5.0);  // state box
      }
    }
    for (Index j = 0; j < x.size; ++j) all.push_back(x[j]);
    for (Index j = 0; j < in.size; ++j) {
      all.push_back(in[j]);
      lp.setCost(in[j], g(rng));
    }
    for (Index j = 0; j < x.size; ++j) lp.setCost(x[j], 0.1 * g(rng));
  }
  const Index first = lp.numRows();
  std::vector<Term> row;
  for (int l = 0; l < links; ++l) {
    row.clear();
    for (std::size_t j = static_cast<std::size_t>(l); j < all.size(); j += static_cast<std::size_t>(links)) {
      row.push_back({all[j], u(rng)});
    }
    lp.addRow(row, -1.0 * static_cast<double>(blocks), 1.0 * static_cast<double>(blocks));
  }
  lp.markLinking(first, links);
  return lp;
}

void BM_BlockAngularLp(benchmark::State& state) {
  const LinearProgram lp = blockAngularFamily(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 4,
                                              static_cast<int>(state.range(2)), 9);
  SolveInfo info;
  for (auto _ : state) {
    info = solveWith(lp, state.range(3), state);
  }
  state.SetLabel(info.solver);
  state.counters["obj"] = info.objective;
  recordInfo(state, info);
}

BENCHMARK(BM_BlockAngularLp)
    ->ArgNames({"blocks", "steps", "links", "solver"})
    ->Args({100, 20, 20, kStructuredIpm})
    ->Args({100, 20, 20, kClpBarrierNoCross})
    ->Args({400, 50, 50, kStructuredIpm})
    ->Args({400, 50, 50, kClpBarrierNoCross})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// ---- Dense QPs (Goldfarb–Idnani, opt/dense_qp.hpp, docs/numerics.md §5.5) ----------------------

// Condensed tracking MPC: x_{k+1} = A x_k + B u_k with n_x = 6, n_u = 2, horizon 30 (60 inputs),
// A = 1.01 Q (Q a random orthogonal matrix: slowly growing oscillations), B random Gaussian;
// cost sum_k |x_k - r|^2 + 0.1 |u_k|^2 for a constant reference r = reference_scale * (random
// Gaussian), outputs -1 <= C x_k <= 1 with C = [I; 4 random rows] (300 two-sided rows), inputs
// -1 <= u <= 1 (bounds). The steps follow the closed loop from a state near the boundary, with a
// Gaussian disturbance added to every state; each QP's warm start is the active set of the
// previous step's answer.
struct MpcSequence {
  DenseQp qp;  // H, the rows, the bounds; gradient and row sides are those of the last step set
  std::vector<Vector> gradient, row_lower, row_upper;
  std::vector<DenseQpOptions> warm;  // warm start of step k: the answer of step k - 1
};

MpcSequence mpcSequence(double reference_scale, double disturbance, int steps, unsigned seed) {
  constexpr int nx = 6, nu = 2, horizon = 30, extra_outputs = 4, ny = nx + extra_outputs;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  auto gaussian = [&](Index rows, Index cols) {
    Matrix m(rows, cols);
    for (Index j = 0; j < cols; ++j) {
      for (Index i = 0; i < rows; ++i) m(i, j) = g(rng);
    }
    return m;
  };
  const Matrix a = 1.01 * Matrix(Eigen::HouseholderQR<Matrix>(gaussian(nx, nx)).householderQ());
  const Matrix b = gaussian(nx, nu);
  Matrix c(ny, nx);
  c << Matrix::Identity(nx, nx), gaussian(extra_outputs, nx) / std::sqrt(static_cast<double>(nx));
  const Vector reference = reference_scale * gaussian(nx, 1);
  // Stacked predictions x_{1..N} = Phi x0 + Gamma u.
  const Index n = nu * horizon;
  Matrix gamma = Matrix::Zero(nx * horizon, n);
  Matrix phi(nx * horizon, nx);
  Matrix power = Matrix::Identity(nx, nx);
  for (Index k = 0; k < horizon; ++k) {
    if (k > 0) gamma.block(k * nx, 0, nx, k * nu) = a * gamma.block((k - 1) * nx, 0, nx, k * nu);
    gamma.block(k * nx, k * nu, nx, nu) = b;
    power = a * power;
    phi.middleRows(k * nx, nx) = power;
  }
  MpcSequence seq;
  seq.qp.hessian = gamma.transpose() * gamma + 0.1 * Matrix::Identity(n, n);
  seq.qp.ineq_matrix.resize(ny * horizon, n);
  for (Index k = 0; k < horizon; ++k) {
    seq.qp.ineq_matrix.middleRows(k * ny, ny) = c * gamma.middleRows(k * nx, nx);
  }
  seq.qp.lower = Vector::Constant(n, -1.0);
  seq.qp.upper = Vector::Constant(n, 1.0);
  const Vector targets = reference.replicate(horizon, 1);

  DenseQpSolver solver(seq.qp.hessian);
  const Vector direction = gaussian(nx, 1);
  Vector x0 = 0.95 * direction / (c * direction).cwiseAbs().maxCoeff();
  DenseQpOptions options;
  for (int step = 0; step < steps; ++step) {
    const Vector free_response = phi * x0;
    seq.qp.gradient = gamma.transpose() * (free_response - targets);
    seq.qp.ineq_lower.resize(ny * horizon);
    seq.qp.ineq_upper.resize(ny * horizon);
    for (Index k = 0; k < horizon; ++k) {
      const Vector output = c * free_response.segment(k * nx, nx);
      seq.qp.ineq_lower.segment(k * ny, ny) = -Vector::Ones(ny) - output;
      seq.qp.ineq_upper.segment(k * ny, ny) = Vector::Ones(ny) - output;
    }
    const DenseQpSolution answer = solver.solve(seq.qp);
    if (!answer.info.optimal()) break;  // the sequence ends where the closed loop fails
    seq.gradient.push_back(seq.qp.gradient);
    seq.row_lower.push_back(seq.qp.ineq_lower);
    seq.row_upper.push_back(seq.qp.ineq_upper);
    seq.warm.push_back(options);
    options.warm_start = answer.active_set;
    x0 = a * x0 + b * answer.x.head(nu) + disturbance * gaussian(nx, 1);
  }
  return seq;
}

// Arguments: reference scale in tenths (5: r inside the output box, 1-4 active constraints in
// the transients the disturbance causes; 10: r partly outside, outputs pinned to the box along
// the horizon, 50-56 active constraints), warm start (0/1). Disturbance 0.2. One solver for the
// sequence (set up once, as in the MPC); each benchmark iteration solves the next of the 50
// steps, cold or from the previous step's active set.
void BM_DenseQpMpc(benchmark::State& state) {
  MpcSequence seq = mpcSequence(0.1 * static_cast<double>(state.range(0)), 0.2, 50, 21);
  const bool warm = state.range(1) != 0;
  const auto steps = seq.gradient.size();
  if (steps < 50) state.SkipWithError("closed loop left the feasible region");
  DenseQpSolver solver(seq.qp.hessian);
  DenseQp& qp = seq.qp;
  qp.hessian.resize(0, 0);  // the solver's
  const DenseQpOptions cold;
  DenseQpSolution sol;
  std::size_t k = 0;
  double iterations = 0.0, active = 0.0, kept = 0.0, residual = 0.0;
  for (auto _ : state) {
    qp.gradient = seq.gradient[k];
    qp.ineq_lower = seq.row_lower[k];
    qp.ineq_upper = seq.row_upper[k];
    solver.solve(qp, warm ? seq.warm[k] : cold, sol);
    benchmark::DoNotOptimize(sol.x.data());
    if (!sol.info.optimal()) state.SkipWithError(("not optimal: " + sol.info.message).c_str());
    iterations += sol.info.iterations;
    active += static_cast<double>(sol.active_set.size());
    kept += static_cast<double>(sol.warm_start_kept);
    residual = std::max(residual, sol.info.max_primal_residual);
    k = (k + 1) % steps;
  }
  const double count = static_cast<double>(state.iterations());
  state.counters["iter"] = iterations / count;
  state.counters["active"] = active / count;
  state.counters["kept"] = kept / count;
  state.counters["resid"] = residual;
}
BENCHMARK(BM_DenseQpMpc)
    ->ArgNames({"ref", "warm"})
    ->Args({5, 0})
    ->Args({5, 1})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Unit(benchmark::kMicrosecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// A random strictly convex QP with 60 variables, 300 two-sided rows (a fifth of the sides
// infinite) and bounds, feasible around a random point, whose unconstrained minimum lies far
// outside (as tests/opt/test_dense_qp.cpp): ~60 active constraints, the hard case.
void BM_DenseQpRandom(benchmark::State& state) {
  const Index n = 60, rows = 300;
  std::mt19937 rng(31);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> gap(0.05, 1.0), coin(0.0, 1.0);
  auto gaussian = [&](Index r, Index c) {
    Matrix m(r, c);
    for (Index j = 0; j < c; ++j) {
      for (Index i = 0; i < r; ++i) m(i, j) = g(rng);
    }
    return m;
  };
  DenseQp qp;
  const Matrix factor = gaussian(n, n);
  qp.hessian = factor * factor.transpose() / static_cast<double>(n) + 0.1 * Matrix::Identity(n, n);
  const Vector feasible = gaussian(n, 1);
  qp.gradient = -qp.hessian * (feasible + 3.0 * gaussian(n, 1));
  qp.ineq_matrix = gaussian(rows, n);
  const Vector activity = qp.ineq_matrix * feasible;
  qp.ineq_lower.resize(rows);
  qp.ineq_upper.resize(rows);
  for (Index j = 0; j < rows; ++j) {
    qp.ineq_lower[j] = coin(rng) < 0.2 ? -kInf : activity[j] - gap(rng);
    qp.ineq_upper[j] = coin(rng) < 0.2 ? kInf : activity[j] + gap(rng);
  }
  qp.lower = feasible - Vector::Constant(n, 1.0);
  qp.upper = feasible + Vector::Constant(n, 1.0);
  DenseQpSolver solver(qp.hessian);
  DenseQpSolution sol;
  for (auto _ : state) {
    solver.solve(qp, {}, sol);
    benchmark::DoNotOptimize(sol.x.data());
  }
  if (!sol.info.optimal()) state.SkipWithError(("not optimal: " + sol.info.message).c_str());
  state.counters["iter"] = sol.info.iterations;
  state.counters["active"] = static_cast<double>(sol.active_set.size());
  state.counters["resid"] = sol.info.max_primal_residual;
}
BENCHMARK(BM_DenseQpRandom)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime()->UseRealTime();

BENCHMARK_MAIN();
