// The structured interior point method (opt/interior_point.hpp) against Clp (solveLp) and
// Ipopt (maximizeLogSum), its certificates, limits and input checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/opt/interior_point.hpp"
#include "safeset/opt/log_sum.hpp"
#include "safeset/opt/lp_solver.hpp"

namespace safeset {
namespace {

// Random bounds of every kind: free, lower, upper, boxed, fixed around a feasible point x0.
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
  const InteriorPointSolution sol = solveInteriorPoint(lp, {}, o);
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

TEST(InteriorPoint, RandomLpsOfEveryRowAndBoundTypeAgreeWithClp) {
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

}  // namespace
}  // namespace safeset
