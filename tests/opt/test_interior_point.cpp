// The structured interior point method (opt/interior_point.hpp) against Clp (solveLp) and
// Ipopt (maximizeLogSum), its certificates, limits and input checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/opt/interior_point.hpp"
#include "safeset/opt/log_sum.hpp"
#include "safeset/opt/lp_solver.hpp"

namespace safeset {
namespace {

// Random bounds of every kind: free, lower, upper, boxed, fixed around a feasible point x0.
// Every test below marked TEST_P runs once per Newton method (InteriorPointOptions::newton):
// solveIpm is solveInteriorPoint with the method of the running instance.
InteriorPointNewton g_newton = InteriorPointNewton::Automatic;

InteriorPointSolution solveIpm(const LinearProgram& lp, std::span<const Term> logs = {},
                               InteriorPointOptions options = {}) {
  options.newton = g_newton;
  return solveInteriorPoint(lp, logs, options);
}

class InteriorPointNewtonTest : public ::testing::TestWithParam<InteriorPointNewton> {
 protected:
  void SetUp() override { g_newton = GetParam(); }
  void TearDown() override { g_newton = InteriorPointNewton::Automatic; }
};

INSTANTIATE_TEST_SUITE_P(Newton, InteriorPointNewtonTest,
                         ::testing::Values(InteriorPointNewton::Automatic, InteriorPointNewton::Blocks,
                                           InteriorPointNewton::Supernodal, InteriorPointNewton::Reduced),
                         [](const ::testing::TestParamInfo<InteriorPointNewton>& param_info) {
                           switch (param_info.param) {
                             case InteriorPointNewton::Blocks: return std::string("Blocks");
                             case InteriorPointNewton::Supernodal: return std::string("Supernodal");
                             case InteriorPointNewton::Reduced: return std::string("Reduced");
                             default: return std::string("Automatic");
                           }
                         });

void randomBounds(std::mt19937& rng, double x0, double& lo, double& up, bool allow_fixed = true) {
  std::uniform_real_distribution<double> u(0.1, 2.0);
  const int kind = std::uniform_int_distribution<int>(0, allow_fixed ? 4 : 3)(rng);
  lo = -kInf;
  up = kInf;
  switch (kind) {
    case 0: break;                                      // free
    case 1: lo = x0 - u(rng); break;                    // lower
    case 2: up = x0 + u(rng); break;                    // upper
    case 3: lo = x0 - u(rng); up = x0 + u(rng); break;  // boxed
    default: lo = up = x0; break;                       // fixed
  }
}

// A feasible, bounded random LP with rows and bounds of every type: rows are built around a
// point x0 and the cost is A^T y + d for duals of the right signs (so the LP has an optimum).
LinearProgram randomLp(unsigned seed, int n, int m, double density = 0.4) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  LinearProgram lp;
  Vector x0(n);
  for (int j = 0; j < n; ++j) {
    x0[j] = g(rng);
    double lo, up;
    randomBounds(rng, x0[j], lo, up);
    lp.addVariable(lo, up);
  }
  Matrix a = Matrix::Zero(m, n);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      if (u01(rng) < density) a(i, j) = g(rng);
    }
    a(i, std::uniform_int_distribution<int>(0, n - 1)(rng)) = g(rng);
  }
  Vector ax = a * x0;
  Vector y(m);
  for (int i = 0; i < m; ++i) {
    double lo, up;
    randomBounds(rng, ax[i], lo, up, i % 7 == 0);
    std::vector<Term> row;
    for (int j = 0; j < n; ++j) {
      if (a(i, j) != 0.0) row.push_back({j, a(i, j)});
    }
    lp.addRow(row, lo, up);
    // Dual of the right sign for a bounded optimum: y > 0 needs a lower bound, < 0 an upper.
    const double mag = u01(rng);
    y[i] = lo > -kInf && up < kInf ? g(rng) : lo > -kInf ? mag : up < kInf ? -mag : 0.0;
  }
  Vector c = a.transpose() * y;
  for (int j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double lo = lp.colLower()[k], up = lp.colUpper()[k];
    const double mag = u01(rng);
    c[j] += lo > -kInf && up < kInf ? g(rng) : lo > -kInf ? mag : up < kInf ? -mag : 0.0;
    lp.setCost(j, c[j]);
  }
  lp.setObjectiveOffset(0.5);
  return lp;
}

void expectAgreesWithClp(const LinearProgram& lp, const InteriorPointOptions& options = {}, bool maximize = false) {
  LpOptions lo;
  lo.maximize = maximize;
  lo.algorithm = LpAlgorithm::DualSimplex;
  const LpSolution ref = solveLp(lp, lo);
  ASSERT_EQ(ref.info.status, SolveStatus::Optimal) << ref.info.message;
  InteriorPointOptions o = options;
  o.maximize = maximize;
  const InteriorPointSolution sol = solveIpm(lp, {}, o);
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
  EXPECT_NEAR(sol.info.objective, ref.info.objective, 1e-6 * (1.0 + std::abs(ref.info.objective)));
  EXPECT_EQ(sol.info.solver, "structured-ipm");
  EXPECT_LE(sol.info.max_primal_residual, 1e-7 * (1.0 + sol.x.lpNorm<Eigen::Infinity>()));
  ASSERT_EQ(sol.row_duals.size(), lp.numRows());
  ASSERT_EQ(sol.reduced_costs.size(), lp.numVariables());
  // c = A^T y + d.
  const Eigen::Map<const Vector> c(lp.cost().data(), lp.numVariables());
  const Vector resid = c - lp.constraintMatrix().transpose() * sol.row_duals - sol.reduced_costs;
  EXPECT_LE(resid.lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + c.lpNorm<Eigen::Infinity>()));
}

TEST_P(InteriorPointNewtonTest, RandomLpsOfEveryRowAndBoundTypeAgreeWithClp) {
  for (unsigned seed = 1; seed <= 30; ++seed) {
    SCOPED_TRACE(seed);
    LinearProgram lp = randomLp(seed, 8 + static_cast<int>(seed % 5) * 6, 4 + static_cast<int>(seed % 7) * 3);
    const bool maximize = seed % 3 == 0;
    if (maximize) {  // max -c^T x has the same (bounded) optimum
      for (Index j = 0; j < lp.numVariables(); ++j) lp.setCost(j, -lp.cost()[static_cast<std::size_t>(j)]);
    }
    expectAgreesWithClp(lp, {}, maximize);
  }
}


// Random block-angular LP: `blocks` chains (each a few time steps of a few variables, rows
// linking step k and k+1), `links` linking rows touching variables of several blocks, and a
// few variables only in linking rows. Feasible and bounded by the construction of randomLp
// (x0 feasible, cost from duals of the right signs). Returns the first linking row.
struct BlockLp {
  LinearProgram lp;
  Index first_link = 0;
  Index num_links = 0;
};

BlockLp blockAngularLp(unsigned seed, int blocks, int steps, int width, int links) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  BlockLp out;
  LinearProgram& lp = out.lp;
  std::vector<double> x0;
  auto var = [&](double lo, double up, double x) {
    x0.push_back(x);
    return lp.addVariable(lo, up);
  };
  std::vector<double> ydual;
  std::vector<std::vector<Term>> rows;
  auto row = [&](std::vector<Term> terms, bool allow_fixed) {
    double ax = 0.0;
    for (const Term& t : terms) ax += t.coefficient * x0[static_cast<std::size_t>(t.variable)];
    double lo, up;
    randomBounds(rng, ax, lo, up, allow_fixed);
    const double mag = u01(rng);
    ydual.push_back(lo > -kInf && up < kInf ? g(rng) : lo > -kInf ? mag : up < kInf ? -mag : 0.0);
    rows.push_back(terms);
    return lp.addRow(terms, lo, up);
  };
  std::vector<Index> all;
  for (int b = 0; b < blocks; ++b) {
    std::vector<Index> prev;
    for (int k = 0; k < steps; ++k) {
      std::vector<Index> cur;
      for (int w = 0; w < width; ++w) {
        const double x = g(rng);
        double lo, up;
        randomBounds(rng, x, lo, up);
        cur.push_back(var(lo, up, x));
        all.push_back(cur.back());
      }
      // Dynamics-like rows: x_{k+1} = A x_k (+ noise) as equalities and inequalities.
      for (int w = 0; w < width; ++w) {
        std::vector<Term> terms{{cur[static_cast<std::size_t>(w)], 1.0}};
        for (const Index p : prev) {
          if (u01(rng) < 0.6) terms.push_back({p, g(rng)});
        }
        row(terms, true);
      }
      prev = cur;
    }
  }
  for (int e = 0; e < 3; ++e) {  // variables only in linking rows
    const double x = g(rng);
    all.push_back(var(x - 1.0, kInf, x));
  }
  out.first_link = lp.numRows();
  for (int l = 0; l < links; ++l) {
    std::vector<Term> terms;
    for (const Index j : all) {
      if (u01(rng) < 0.3) terms.push_back({j, g(rng)});
    }
    terms.push_back({all[all.size() - 1 - static_cast<std::size_t>(l % 3)], 1.0});
    row(terms, false);
  }
  out.num_links = links;
  // Cost c = A^T y + d.
  Vector c = Vector::Zero(lp.numVariables());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (const Term& t : rows[i]) c[t.variable] += ydual[i] * t.coefficient;
  }
  for (Index j = 0; j < lp.numVariables(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double lo = lp.colLower()[k], up = lp.colUpper()[k];
    const double mag = u01(rng);
    lp.setCost(j, c[j] + (lo > -kInf && up < kInf ? g(rng) : lo > -kInf ? mag : up < kInf ? -mag : 0.0));
  }
  return out;
}

TEST_P(InteriorPointNewtonTest, BlockAngularLpsAgreeWithClpMarkedUnmarkedAndWronglyMarked) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    const BlockLp unmarked = blockAngularLp(seed, 6 + static_cast<int>(seed), 4, 3, 1 + static_cast<int>(seed % 4));
    LinearProgram marked = unmarked.lp;
    marked.markLinking(unmarked.first_link, unmarked.num_links);
    expectAgreesWithClp(marked);
    const InteriorPointSolution sm = solveIpm(marked);
    EXPECT_GE(sm.structure.num_blocks, 6 + static_cast<Index>(seed));  // fixed-column rows may split a chain
    EXPECT_LE(sm.structure.num_linking_rows, unmarked.num_links);
    EXPECT_FALSE(sm.structure.poor_structure);
    expectAgreesWithClp(unmarked.lp);
    const InteriorPointSolution su = solveIpm(unmarked.lp);
    EXPECT_EQ(su.structure.num_linking_rows, 0);
    EXPECT_LT(su.structure.num_blocks, sm.structure.num_blocks);  // the linking rows join blocks
    // Wrong markings: every third row, and all rows.
    LinearProgram wrong = unmarked.lp;
    for (Index i = 0; i < wrong.numRows(); i += 3) wrong.markLinking(i);
    expectAgreesWithClp(wrong);
    LinearProgram all_linking = unmarked.lp;
    all_linking.markLinking(0, all_linking.numRows());
    expectAgreesWithClp(all_linking);
  }
}

TEST_P(InteriorPointNewtonTest, SparseBlockPathAndThreadsGiveTheSameAnswer) {
  BlockLp b = blockAngularLp(11, 10, 30, 4, 3);
  b.lp.markLinking(b.first_link, b.num_links);
  InteriorPointOptions dense;  // the default: dense unless a block is large or a sparse chain
  const InteriorPointSolution sd = solveIpm(b.lp, {}, dense);
  ASSERT_EQ(sd.info.status, SolveStatus::Optimal) << sd.info.message;
  InteriorPointOptions sparse;
  sparse.dense_block_max_rows = 0;
  const InteriorPointSolution ss = solveIpm(b.lp, {}, sparse);
  ASSERT_EQ(ss.info.status, SolveStatus::Optimal) << ss.info.message;
  EXPECT_EQ(ss.structure.num_sparse_blocks, ss.structure.num_blocks);
  EXPECT_NEAR(ss.info.objective, sd.info.objective, 1e-7 * (1.0 + std::abs(sd.info.objective)));
  expectAgreesWithClp(b.lp, sparse);
  // Threads: bit-identical answers (fixed chunks, fixed summation order).
  InteriorPointOptions two = dense;
  two.threads = 2;
  const InteriorPointSolution st = solveIpm(b.lp, {}, two);
  ASSERT_EQ(st.info.status, SolveStatus::Optimal);
  EXPECT_EQ(st.info.iterations, sd.info.iterations);
  EXPECT_EQ((st.x - sd.x).lpNorm<Eigen::Infinity>(), 0.0);
  // The poor-structure flag follows large_block_rows.
  InteriorPointOptions small;
  small.large_block_rows = 10;
  EXPECT_TRUE(solveIpm(b.lp, {}, small).structure.poor_structure);
}

// A program shaped like the (3.20) reachable-set LPs of ReachProgram: per generator column g a
// chain x_{g,t+1} = Phi x_{g,t} from x_{g,0} = s_g g0_g (s_g in [0, 2] scales the generator,
// the x free), bound variables u_{g,t,f} >= |c_f^T x_{g,t}| local to the chain, and the
// linking rows sum_g u_{g,t,f} <= 1 (one per face and time step, each touching every block).
// Maximise sum_g s_g.
LinearProgram reachChainLp(unsigned seed, int dim, int gens, int steps, int faces) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Matrix phi(dim, dim), c(faces, dim);
  for (int i = 0; i < dim; ++i) {
    for (int k = 0; k < dim; ++k) phi(i, k) = (i == k ? 0.9 : 0.0) + 0.15 * g(rng);
  }
  for (int f = 0; f < faces; ++f) {
    for (int k = 0; k < dim; ++k) c(f, k) = g(rng);
  }
  LinearProgram lp;
  std::vector<std::vector<Index>> u(static_cast<std::size_t>(steps * faces));
  for (int j = 0; j < gens; ++j) {
    const Index s = lp.addVariable(0.0, 2.0, 1.0);
    const VariableBlock x0 = lp.addVariables(dim, -kInf, kInf);
    for (int i = 0; i < dim; ++i) lp.addRow({{x0[i], 1.0}, {s, -g(rng)}}, 0.0, 0.0);
    VariableBlock x = x0;
    for (int t = 0; t < steps; ++t) {
      for (int f = 0; f < faces; ++f) {
        const Index uf = lp.addVariable(0.0, kInf);
        std::vector<Term> plus{{uf, 1.0}}, minus{{uf, 1.0}};
        for (int k = 0; k < dim; ++k) {
          plus.push_back({x[k], -c(f, k)});
          minus.push_back({x[k], c(f, k)});
        }
        lp.addRow(plus, 0.0, kInf);
        lp.addRow(minus, 0.0, kInf);
        u[static_cast<std::size_t>(t * faces + f)].push_back(uf);
      }
      if (t + 1 == steps) break;
      const VariableBlock next = lp.addVariables(dim, -kInf, kInf);
      for (int i = 0; i < dim; ++i) {
        std::vector<Term> row{{next[i], 1.0}};
        for (int k = 0; k < dim; ++k) row.push_back({x[k], -phi(i, k)});
        lp.addRow(row, 0.0, 0.0);
      }
      x = next;
    }
  }
  const Index first = lp.numRows();
  for (const auto& vars : u) {
    std::vector<Term> row;
    for (const Index v : vars) row.push_back({v, 1.0});
    lp.addRow(row, -kInf, 1.0);
  }
  lp.markLinking(first, lp.numRows() - first);
  return lp;
}

TEST_P(InteriorPointNewtonTest, ReachProgramLikeChainLpAgreesWithClp) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const int gens = 6 + 3 * static_cast<int>(seed), steps = 8, faces = 4;
    const LinearProgram lp = reachChainLp(seed, 3, gens, steps, faces);
    expectAgreesWithClp(lp, {}, true);
    InteriorPointOptions o;
    o.maximize = true;
    const InteriorPointSolution a = solveIpm(lp, {}, o);
    ASSERT_EQ(a.info.status, SolveStatus::Optimal) << a.info.message;
    EXPECT_EQ(a.structure.num_blocks, gens);
    EXPECT_EQ(a.structure.num_linking_rows, steps * faces);
    EXPECT_GT(a.structure.block_flops, 0.0);
    if (GetParam() == InteriorPointNewton::Automatic) {
      EXPECT_NE(a.structure.newton, InteriorPointNewton::Automatic);
    } else {
      EXPECT_EQ(a.structure.newton, GetParam());
    }
    if (a.structure.newton == InteriorPointNewton::Supernodal) {
      EXPECT_GT(a.structure.supernodal_flops, 0.0);
      EXPECT_GT(a.structure.factor_nonzeros, 0.0);
    }
    // Deterministic: the same answer on a second run.
    const InteriorPointSolution b = solveIpm(lp, {}, o);
    EXPECT_EQ(b.info.iterations, a.info.iterations);
    EXPECT_EQ((b.x - a.x).lpNorm<Eigen::Infinity>(), 0.0);
  }
}

// The (2.15) containment LP in the layout of solveCertificateLp (src/sets/containment.cpp):
// P, N >= 0 per column of [Gamma gamma], rows G2 (P_j - N_j) = g1_j (local to column j) and
// (2.15c) sum_j (P_kj + N_kj) - t <= 0 (linking), min t.
LinearProgram containmentLp(unsigned seed, int n, int m2, int m1, bool mark, double g1_scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Matrix g2(n, m2), g1(n, m1 + 1);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < m2; ++k) g2(i, k) = g(rng);
    for (int j = 0; j <= m1; ++j) g1(i, j) = 0.3 * g(rng);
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
    const Vector rhs = g1_scale * g1.col(j);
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
  if (mark) lp.markLinking(first, m2);
  return lp;
}

TEST_P(InteriorPointNewtonTest, ContainmentLpAgreesWithClp) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const int n = 3 + static_cast<int>(seed), m2 = 2 * n, m1 = 10 * static_cast<int>(seed);
    const LinearProgram lp = containmentLp(seed, n, m2, m1, true);
    expectAgreesWithClp(lp);
    const InteriorPointSolution sol = solveIpm(lp);
    EXPECT_EQ(sol.structure.num_blocks, m1 + 1);
    EXPECT_EQ(sol.structure.largest_block_rows, n);
    EXPECT_EQ(sol.structure.largest_block_variables, 2 * m2);
    EXPECT_EQ(sol.structure.schur_size, m2);
    EXPECT_EQ(sol.structure.num_rowless_variables, 1 + m2);  // t and the (2.15c) slacks
    expectAgreesWithClp(containmentLp(seed, n, m2, m1, false));
  }
}

// ---- Log terms -------------------------------------------------------------------------------

void expectAgreesWithIpopt(const LinearProgram& lp, const std::vector<Term>& logs) {
  const LogSumSolution ref = maximizeLogSum(lp, logs);
  ASSERT_EQ(ref.info.status, SolveStatus::Optimal) << ref.info.message;
  InteriorPointOptions o;
  o.maximize = true;  // maximizeLogSum reads the cost in the maximisation sense
  const InteriorPointSolution sol = solveIpm(lp, logs, o);
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
  EXPECT_NEAR(sol.info.objective, ref.info.objective, 1e-6 * (1.0 + std::abs(ref.info.objective)));
  // The log variables are unique (strictly concave objective in them), the others need not be.
  for (const Term& t : logs) EXPECT_NEAR(sol.x[t.variable], ref.x[t.variable], 1e-5 * (1.0 + std::abs(ref.x[t.variable])));
}

TEST_P(InteriorPointNewtonTest, LogSumProgramsAgreeWithIpopt) {
  // Weighted simplex, repeated log variables, a free variable in the log domain.
  {
    LinearProgram lp;
    const Index x = lp.addVariable();
    const Index y = lp.addVariable();
    const Index z = lp.addVariable(0.0, kInf, -1.0);
    lp.addRow({{x, 1.0}, {y, 1.0}}, 3.0, 3.0);
    expectAgreesWithIpopt(lp, {{x, 1.0}, {y, 1.0}, {x, 1.0}});
    InteriorPointOptions o;
    o.maximize = true;
    const InteriorPointSolution sol = solveIpm(lp, std::vector<Term>{{x, 1.0}, {y, 1.0}, {x, 1.0}}, o);
    EXPECT_NEAR(sol.x[x], 2.0, 1e-7);
    EXPECT_NEAR(sol.x[z], 0.0, 1e-7);
    EXPECT_NEAR(sol.info.objective, 2.0 * std::log(2.0), 1e-8);
  }
  // Largest inner box of a random zonotope by (2.15) (bench_opt's BM_InnerBoxLogSum).
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    const int n = 3 + static_cast<int>(seed), m2 = 2 * n;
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
      logs.push_back({r[j], 1.0 + 0.1 * j});
      for (int i = 0; i < n; ++i) {
        row.clear();
        for (int k = 0; k < m2; ++k) {
          row.push_back({pos[j * m2 + k], g2(i, k)});
          row.push_back({neg[j * m2 + k], -g2(i, k)});
        }
        if (i == j) row.push_back({r[j], -1.0});
        lp.addRow(row, 0.0, 0.0);
      }
    }
    const Index first = lp.numRows();
    for (int k = 0; k < m2; ++k) {
      row.clear();
      for (int j = 0; j < n; ++j) {
        row.push_back({pos[j * m2 + k], 1.0});
        row.push_back({neg[j * m2 + k], 1.0});
      }
      lp.addRow(row, -kInf, 1.0);
    }
    expectAgreesWithIpopt(lp, logs);
    lp.markLinking(first, m2);
    expectAgreesWithIpopt(lp, logs);
  }
}

// ---- Certificates ----------------------------------------------------------------------------

TEST_P(InteriorPointNewtonTest, InfeasibleProgramsGiveVerifiedFarkasCertificates) {
  {  // x + y >= 3, x - y = 0, 0 <= x, y <= 1
    LinearProgram lp;
    const Index x = lp.addVariable(0.0, 1.0, 1.0);
    const Index y = lp.addVariable(0.0, 1.0);
    lp.addRow({{x, 1.0}, {y, 1.0}}, 3.0, kInf);
    lp.addRow({{x, 1.0}, {y, -1.0}}, 0.0, 0.0);
    const InteriorPointSolution sol = solveIpm(lp);
    ASSERT_EQ(sol.info.status, SolveStatus::Infeasible) << sol.info.message;
    EXPECT_TRUE(isFarkasCertificate(lp, sol.farkas));
    EXPECT_EQ(sol.x.size(), 0);
  }
  {  // free variables: x + y <= -1, x + y >= 1
    LinearProgram lp;
    const Index x = lp.addVariable();
    const Index y = lp.addVariable();
    lp.addRow({{x, 1.0}, {y, 1.0}}, -kInf, -1.0);
    lp.addRow({{x, 1.0}, {y, 1.0}}, 1.0, kInf);
    lp.addRow({{x, 1.0}, {y, -2.0}}, 0.0, 5.0);
    const InteriorPointSolution sol = solveIpm(lp);
    ASSERT_EQ(sol.info.status, SolveStatus::Infeasible) << sol.info.message;
    EXPECT_TRUE(isFarkasCertificate(lp, sol.farkas));
  }
  {  // a row over fixed variables only that excludes its value
    LinearProgram lp;
    const Index x = lp.addVariable(2.0, 2.0);
    const Index y = lp.addVariable(0.0, 1.0);
    lp.addRow({{x, 1.0}}, 3.0, kInf);
    lp.addRow({{y, 1.0}}, 0.0, 1.0);
    const InteriorPointSolution sol = solveIpm(lp);
    ASSERT_EQ(sol.info.status, SolveStatus::Infeasible) << sol.info.message;
    EXPECT_TRUE(isFarkasCertificate(lp, sol.farkas));
  }
}

TEST_P(InteriorPointNewtonTest, UnboundedProgramsGiveVerifiedRays) {
  {  // min -x - y  s.t.  x - y <= 1, x, y >= 0
    LinearProgram lp;
    const Index x = lp.addVariable(0.0, kInf, -1.0);
    const Index y = lp.addVariable(0.0, kInf, -1.0);
    lp.addRow({{x, 1.0}, {y, -1.0}}, -kInf, 1.0);
    const InteriorPointSolution sol = solveIpm(lp);
    ASSERT_EQ(sol.info.status, SolveStatus::Unbounded) << sol.info.message;
    EXPECT_TRUE(isUnboundedRay(lp, sol.ray));
    EXPECT_EQ(sol.x.size(), 0);
  }
  {  // max x + 2 z, free z with an equality row, x boxed
    LinearProgram lp;
    const Index x = lp.addVariable(0.0, 1.0, 1.0);
    const Index z = lp.addVariable(-kInf, kInf, 2.0);
    const Index w = lp.addVariable(-kInf, kInf);
    lp.addRow({{z, 1.0}, {w, -1.0}}, 0.0, 0.0);
    lp.addRow({{x, 1.0}, {w, 1.0}}, -5.0, kInf);
    InteriorPointOptions o;
    o.maximize = true;
    const InteriorPointSolution sol = solveIpm(lp, {}, o);
    ASSERT_EQ(sol.info.status, SolveStatus::Unbounded) << sol.info.message;
    EXPECT_TRUE(isUnboundedRay(lp, sol.ray, true));
    EXPECT_FALSE(isUnboundedRay(lp, sol.ray, false));
  }
  {  // log terms: max log x + log y  s.t.  x - y = 0 (no linear cost, the logs grow)
    LinearProgram lp;
    const Index x = lp.addVariable();
    const Index y = lp.addVariable();
    lp.addRow({{x, 1.0}, {y, -1.0}}, 0.0, 0.0);
    const std::vector<Term> logs{{x, 1.0}, {y, 1.0}};
    InteriorPointOptions o;
    o.maximize = true;
    const InteriorPointSolution sol = solveIpm(lp, logs, o);
    ASSERT_EQ(sol.info.status, SolveStatus::Unbounded) << sol.info.message;
    EXPECT_TRUE(isUnboundedRay(lp, sol.ray, true, logs));
    EXPECT_FALSE(isUnboundedRay(lp, sol.ray, true));  // without the logs nothing improves
  }
}

TEST(InteriorPoint, CertificateCheckersRejectWrongCertificates) {
  LinearProgram lp;  // x + y >= 3 with x, y in [0, 1]: infeasible
  const Index x = lp.addVariable(0.0, 1.0, -1.0);
  const Index y = lp.addVariable(0.0, 1.0);
  lp.addRow({{x, 1.0}, {y, 1.0}}, 3.0, kInf);
  EXPECT_TRUE(isFarkasCertificate(lp, Vector::Constant(1, 2.0)));
  EXPECT_FALSE(isFarkasCertificate(lp, Vector::Constant(1, -1.0)));  // wrong sign: no row upper bound
  EXPECT_FALSE(isFarkasCertificate(lp, Vector::Zero(1)));
  EXPECT_FALSE(isFarkasCertificate(lp, Vector::Constant(1, std::nan(""))));
  EXPECT_THROW((void)isFarkasCertificate(lp, Vector::Zero(2)), Error);
  LinearProgram feasible;  // x + y >= 1.5: feasible, no certificate exists
  const Index u = feasible.addVariable(0.0, 1.0);
  const Index v = feasible.addVariable(0.0, 1.0);
  feasible.addRow({{u, 1.0}, {v, 1.0}}, 1.5, kInf);
  EXPECT_FALSE(isFarkasCertificate(feasible, Vector::Constant(1, 1.0)));

  LinearProgram ray;  // min -x s.t. x - y <= 1, y <= 4, x >= 0
  const Index rx = ray.addVariable(0.0, kInf, -1.0);
  const Index ry = ray.addVariable(-kInf, 4.0);
  ray.addRow({{rx, 1.0}, {ry, -1.0}}, -kInf, 1.0);
  EXPECT_FALSE(isUnboundedRay(ray, Vector::Unit(2, 0)));      // violates the row
  EXPECT_FALSE(isUnboundedRay(ray, -Vector::Unit(2, 1)));     // feasible, but no improvement
  EXPECT_FALSE(isUnboundedRay(ray, Vector::Unit(2, 1)));      // violates y <= 4
  EXPECT_FALSE(isUnboundedRay(ray, Vector::Zero(2)));
  LinearProgram open = ray;
  open.setBounds(ry, -kInf, kInf);
  EXPECT_TRUE(isUnboundedRay(open, Vector::Ones(2)));
  EXPECT_FALSE(isUnboundedRay(open, Vector::Ones(2), true));  // maximising -x gets worse
}

// ---- Limits, warm start, degenerate and bad input ---------------------------------------------

TEST_P(InteriorPointNewtonTest, TimeAndIterationLimitsReturnTheLastPoint) {
  const LinearProgram lp = containmentLp(4, 5, 10, 20, true);
  InteriorPointOptions o;
  o.time_limit_seconds = 1e-12;
  const InteriorPointSolution timed = solveIpm(lp, {}, o);
  EXPECT_EQ(timed.info.status, SolveStatus::TimeLimit) << timed.info.message;
  EXPECT_EQ(timed.x.size(), lp.numVariables());
  InteriorPointOptions it;
  it.max_iterations = 2;
  const InteriorPointSolution limited = solveIpm(lp, {}, it);
  EXPECT_EQ(limited.info.status, SolveStatus::IterationLimit) << limited.info.message;
  EXPECT_EQ(limited.info.iterations, 2);
  EXPECT_EQ(limited.x.size(), lp.numVariables());
  EXPECT_TRUE(limited.x.allFinite());
}

TEST_P(InteriorPointNewtonTest, WarmStartFromANeighbouringOptimumNeedsFewerIterations) {
  // The k_x0 search solves neighbours: here the same (2.15) LP with inner generators 2% larger.
  const LinearProgram lp = containmentLp(5, 6, 12, 30, true);
  const InteriorPointSolution base = solveIpm(lp);
  ASSERT_EQ(base.info.status, SolveStatus::Optimal);
  const LinearProgram neighbour = containmentLp(5, 6, 12, 30, true, 1.02);
  const InteriorPointSolution cold = solveIpm(neighbour);
  ASSERT_EQ(cold.info.status, SolveStatus::Optimal);
  InteriorPointOptions warm;
  warm.initial_point = base.x;
  const InteriorPointSolution primal_only = solveIpm(neighbour, {}, warm);
  ASSERT_EQ(primal_only.info.status, SolveStatus::Optimal) << primal_only.info.message;
  EXPECT_NEAR(primal_only.info.objective, cold.info.objective, 1e-7 * (1.0 + std::abs(cold.info.objective)));
  EXPECT_LT(primal_only.info.iterations, cold.info.iterations);
  warm.initial_row_duals = base.row_duals;
  const InteriorPointSolution both = solveIpm(neighbour, {}, warm);
  ASSERT_EQ(both.info.status, SolveStatus::Optimal) << both.info.message;
  EXPECT_NEAR(both.info.objective, cold.info.objective, 1e-7 * (1.0 + std::abs(cold.info.objective)));
  EXPECT_LT(both.info.iterations, cold.info.iterations);
  RecordProperty("cold_iterations", cold.info.iterations);
  RecordProperty("warm_primal_iterations", primal_only.info.iterations);
  RecordProperty("warm_primal_dual_iterations", both.info.iterations);
}

TEST_P(InteriorPointNewtonTest, DegenerateAndEmptyPrograms) {
  {  // no variables, feasible and infeasible rows
    LinearProgram lp;
    const InteriorPointSolution sol = solveIpm(lp);
    EXPECT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
    LinearProgram rows;
    rows.addRow(std::span<const Term>{}, -1.0, 1.0);
    EXPECT_EQ(solveIpm(rows).info.status, SolveStatus::Optimal);
    rows.addRow(std::span<const Term>{}, 1.0, 2.0);
    const InteriorPointSolution inf = solveIpm(rows);
    ASSERT_EQ(inf.info.status, SolveStatus::Infeasible);
    EXPECT_TRUE(isFarkasCertificate(rows, inf.farkas));
  }
  {  // no rows: bounds only
    LinearProgram lp;
    lp.addVariable(-1.0, 2.0, 1.0);
    lp.addVariable(0.0, kInf, 3.0);
    lp.addVariable(-kInf, 5.0, -2.0);
    lp.addVariable(-kInf, kInf, 0.0);
    lp.setObjectiveOffset(1.0);
    const InteriorPointSolution sol = solveIpm(lp);
    ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
    EXPECT_NEAR(sol.info.objective, 1.0 - 1.0 - 10.0, 1e-7);
  }
  {  // everything fixed
    LinearProgram lp;
    const Index x = lp.addVariable(1.0, 1.0, 2.0);
    const Index y = lp.addVariable(3.0, 3.0, 1.0);
    lp.addRow({{x, 1.0}, {y, 1.0}}, 4.0, 4.0);
    const InteriorPointSolution sol = solveIpm(lp);
    ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
    EXPECT_NEAR(sol.info.objective, 5.0, 1e-12);
  }
  {  // dependent equality rows (duplicated, and a sum of two), a free row, a degenerate vertex
    LinearProgram lp;
    const Index x = lp.addVariable(0.0, kInf, 1.0);
    const Index y = lp.addVariable(0.0, kInf, 1.0);
    const Index z = lp.addVariable(0.0, kInf, 0.0);
    lp.addRow({{x, 1.0}, {y, 1.0}}, 1.0, 1.0);
    lp.addRow({{x, 1.0}, {y, 1.0}}, 1.0, 1.0);
    lp.addRow({{z, 1.0}}, 2.0, 2.0);
    lp.addRow({{x, 1.0}, {y, 1.0}, {z, 1.0}}, 3.0, 3.0);
    lp.addRow({{x, 1.0}, {z, 5.0}}, -kInf, kInf);
    lp.addRow({{x, 1.0}, {y, -1.0}}, -kInf, 1.0);  // active at x = 1, y = 0 only: degenerate
    expectAgreesWithClp(lp);
  }
}

TEST(InteriorPoint, BadInputIsInvalidInput) {
  LinearProgram lp;
  const Index x = lp.addVariable(0.0, 1.0, 1.0);
  lp.addRow({{x, 1.0}}, 0.5, kInf);
  auto expectInvalid = [&](const InteriorPointOptions& o, std::vector<Term> logs = {}) {
    try {
      (void)solveInteriorPoint(lp, logs, o);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << e.what();
    }
  };
  InteriorPointOptions o;
  o.tolerance = std::nan("");
  expectInvalid(o);
  o = {};
  o.tolerance = 0.0;
  expectInvalid(o);
  o = {};
  o.max_iterations = 0;
  expectInvalid(o);
  o = {};
  o.time_limit_seconds = std::nan("");
  expectInvalid(o);
  o = {};
  o.residual_tolerance = -1.0;
  expectInvalid(o);
  o = {};
  o.threads = 0;
  expectInvalid(o);
  o = {};
  o.warm_start_shift = 0.0;
  expectInvalid(o);
  o = {};
  o.newton = static_cast<InteriorPointNewton>(7);
  expectInvalid(o);
  o = {};
  o.initial_point = Vector::Zero(2);
  expectInvalid(o);
  o.initial_point = Vector::Constant(1, std::nan(""));
  expectInvalid(o);
  o = {};
  o.initial_row_duals = Vector::Zero(3);
  expectInvalid(o);
  expectInvalid({}, {{x, -1.0}});
  expectInvalid({}, {{x, std::nan("")}});
  expectInvalid({}, {{5, 1.0}});
  LinearProgram neg;
  const Index v = neg.addVariable(-2.0, -1.0);
  try {
    (void)solveIpm(neg, std::vector<Term>{{v, 1.0}});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
  }
  // A good solve after all that: finite answers.
  const InteriorPointSolution sol = solveIpm(lp);
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal);
  EXPECT_NEAR(sol.x[x], 0.5, 1e-8);
}

}  // namespace
}  // namespace safeset
