#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/opt/log_sum.hpp"

namespace safeset {
namespace {

TEST(LogSum, WeightedSimplexHasClosedFormOptimum) {
  // max sum_i w_i log x_i  s.t.  a^T x <= b, x >= 0  =>  x_i = w_i b / (a_i sum(w)).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  const int n = 20;
  LinearProgram lp;
  const VariableBlock x = lp.addVariables(n, 0.0, kInf);
  std::vector<Term> row, logs;
  std::vector<double> a(n), w(n);
  double wsum = 0.0;
  for (int i = 0; i < n; ++i) {
    a[static_cast<std::size_t>(i)] = u(rng);
    w[static_cast<std::size_t>(i)] = u(rng);
    wsum += w[static_cast<std::size_t>(i)];
    row.push_back({x[i], a[static_cast<std::size_t>(i)]});
    logs.push_back({x[i], w[static_cast<std::size_t>(i)]});
  }
  const double b = 7.0;
  lp.addRow(row, -kInf, b);
  const LogSumSolution sol = maximizeLogSum(lp, logs);
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
  double expected = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double xi = w[k] * b / (a[k] * wsum);
    EXPECT_NEAR(sol.x[i], xi, 1e-6 * xi);
    expected += w[k] * std::log(xi);
  }
  EXPECT_NEAR(sol.info.objective, expected, 1e-8 * (1.0 + std::abs(expected)));
  EXPECT_LE(sol.info.max_primal_residual, 1e-9);
  EXPECT_GT(sol.info.iterations, 0);
}

TEST(LogSum, EqualityRowsRepeatedTermsAndLinearCost) {
  // max 2 log x + log y - z  s.t.  x + y = 3, z >= 0 free of logs  =>  x = 2, y = 1, z = 0.
  LinearProgram lp;
  const Index x = lp.addVariable();  // lower bound becomes 0 through the log
  const Index y = lp.addVariable();
  const Index z = lp.addVariable(0.0, kInf, -1.0);
  lp.addRow({{x, 1.0}, {y, 1.0}}, 3.0, 3.0);
  const std::vector<Term> logs = {{x, 1.0}, {y, 1.0}, {x, 1.0}};
  const LogSumSolution sol = maximizeLogSum(lp, logs);
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
  EXPECT_NEAR(sol.x[x], 2.0, 1e-7);
  EXPECT_NEAR(sol.x[y], 1.0, 1e-7);
  EXPECT_NEAR(sol.x[z], 0.0, 1e-7);
  EXPECT_NEAR(sol.info.objective, 2.0 * std::log(2.0), 1e-8);
  EXPECT_NEAR(sol.row_activity[0], 3.0, 1e-9);
}

TEST(LogSum, RandomPolytopeBeatsFeasibleSamples) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 8, m = 30;
  LinearProgram lp;
  const VariableBlock x = lp.addVariables(n, 0.0, kInf);
  Matrix a(m, n);
  Vector b(m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) a(i, j) = u(rng) + (i < n ? 2.0 * (i == j) : 0.5);
    b[i] = 1.0 + std::abs(u(rng));  // x = 0 strictly inside, so a neighbourhood is feasible
  }
  std::vector<Index> vars(n);
  std::vector<Term> logs;
  for (int j = 0; j < n; ++j) {
    vars[static_cast<std::size_t>(j)] = x[j];
    logs.push_back({x[j], 1.0});
  }
  lp.addDenseRows(a, vars, Vector::Constant(m, -kInf), b);
  const LogSumSolution sol = maximizeLogSum(lp, logs);
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
  EXPECT_LE(sol.info.max_primal_residual, 1e-9);
  EXPECT_LE((a * sol.x - b).maxCoeff(), 1e-9);
  // Feasible points on the segment towards the optimum from a small interior point: none beats it.
  std::uniform_real_distribution<double> p(0.01, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Vector y(n);
    for (int j = 0; j < n; ++j) y[j] = p(rng) * sol.x[j] * 1.2;
    if ((a * y - b).maxCoeff() > 0.0) continue;
    EXPECT_LE(y.array().log().sum(), sol.info.objective + 1e-9);
  }
}

TEST(LogSum, InfeasibleAndUnbounded) {
  LinearProgram infeasible;
  const Index x = infeasible.addVariable();
  infeasible.addRow({{x, 1.0}}, -kInf, -1.0);
  const std::vector<Term> logs = {{x, 1.0}};
  EXPECT_EQ(maximizeLogSum(infeasible, logs).info.status, SolveStatus::Infeasible);

  LinearProgram unbounded;
  const Index y = unbounded.addVariable();
  const Index z = unbounded.addVariable();
  unbounded.addRow({{y, 1.0}, {z, -1.0}}, -kInf, 1.0);
  const std::vector<Term> logs_y = {{y, 1.0}};
  const LogSumSolution sol = maximizeLogSum(unbounded, logs_y);
  EXPECT_EQ(sol.info.status, SolveStatus::Unbounded) << sol.info.message;

  // Large but bounded: x <= 1e7 with a linear reward keeps the optimum at the bound.
  LinearProgram large;
  const Index v = large.addVariable(0.0, 1e7, 1e-9);
  const std::vector<Term> logs_v = {{v, 1.0}};
  const LogSumSolution big = maximizeLogSum(large, logs_v);
  ASSERT_EQ(big.info.status, SolveStatus::Optimal) << big.info.message;
  EXPECT_NEAR(big.x[v], 1e7, 1.0);
}

TEST(LogSum, EmptyLogDomainIsInfeasibleWithBothBackends) {
  // Feasible rows, but the only feasible point is x = 0 (x >= 0, x0 + x1 <= 0): the
  // objective is -inf everywhere. A linking row makes Automatic take the structured method.
  LinearProgram lp;
  const Index x0 = lp.addVariable(0.0, kInf);
  const Index x1 = lp.addVariable(0.0, kInf);
  const Index r = lp.addRow({{x0, 1.0}, {x1, 1.0}}, -kInf, 0.0);
  lp.markLinking(r);
  const std::vector<Term> logs = {{x0, 1.0}, {x1, 1.0}};
  for (const LogSumBackend backend : {LogSumBackend::Automatic, LogSumBackend::Ipopt}) {
    LogSumOptions options;
    options.backend = backend;
    const LogSumSolution sol = maximizeLogSum(lp, logs, options);
    EXPECT_EQ(sol.info.status, SolveStatus::Infeasible) << sol.info.message;
    EXPECT_NE(sol.info.message.find("no feasible point has every log argument > 0"), std::string::npos)
        << sol.info.message;
    EXPECT_EQ(sol.x.size(), 0);
  }
}

TEST(LogSum, RejectsInvalidInput) {
  LinearProgram lp;
  const Index x = lp.addVariable(-1.0, 0.0);
  const Index y = lp.addVariable(0.0, 1.0);
  const std::vector<Term> bad_domain = {{x, 1.0}};
  const std::vector<Term> bad_weight = {{y, -1.0}};
  const std::vector<Term> bad_index = {{5, 1.0}};
  for (const auto* terms : {&bad_domain, &bad_weight, &bad_index}) {
    try {
      (void)maximizeLogSum(lp, *terms);
      ADD_FAILURE() << "expected InvalidInput";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
    }
  }
}

TEST(LogSum, ConcurrentCallsAreSerialisedSafely) {
  LinearProgram lp;
  const Index x = lp.addVariable();
  const Index y = lp.addVariable();
  lp.addRow({{x, 1.0}, {y, 1.0}}, -kInf, 2.0);
  const std::vector<Term> logs = {{x, 1.0}, {y, 1.0}};
  std::vector<double> objective(4, 1.0);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < objective.size(); ++t) {
    threads.emplace_back([&, t] { objective[t] = maximizeLogSum(lp, logs).info.objective; });
  }
  for (std::thread& th : threads) th.join();
  for (const double v : objective) EXPECT_NEAR(v, 0.0, 1e-8);
}

}  // namespace
}  // namespace safeset
