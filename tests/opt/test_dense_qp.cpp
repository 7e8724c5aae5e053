// Dense QP (Goldfarb–Idnani) tests. Every answer is checked by its KKT conditions, recomputed
// here on the caller's data (stationarity, feasibility, multiplier signs, complementarity: for a
// strictly convex QP they prove optimality); the objectives of random instances are compared
// with Clp's QP solver and with Ipopt, used only as oracles (opt/qp_oracles.hpp, opt/ipopt_qp_oracle.hpp;
// Clp takes one triangle of H: given the full matrix it would double the off-diagonal entries,
// measured on a 2 × 2 example).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/opt/dense_qp.hpp"
#include "opt/ipopt_qp_oracle.hpp"
#include "opt/qp_oracles.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::clpObjective;
using test::ipoptObjective;
using test::expectKkt;
using test::codeOf;
using test::invalidInputMessage;

Matrix mat(Index rows, Index cols, std::initializer_list<double> values) {
  Matrix m(rows, cols);
  auto it = values.begin();
  for (Index i = 0; i < rows; ++i) {
    for (Index j = 0; j < cols; ++j) m(i, j) = *it++;
  }
  return m;
}

Vector vec(std::initializer_list<double> values) {
  Vector v(static_cast<Index>(values.size()));
  Index i = 0;
  for (const double value : values) v[i++] = value;
  return v;
}

/// min 0.5 |x - target|^2 scaled by diag(weights): H = diag(w), g = -w .* target.
DenseQp weightedDistance(const Vector& weights, const Vector& target) {
  DenseQp qp;
  qp.hessian = weights.asDiagonal();
  qp.gradient = -weights.cwiseProduct(target);
  return qp;
}

void addRow(DenseQp& qp, const Vector& a, double lo, double hi) {
  const Index m = qp.ineq_matrix.rows();
  Matrix rows(m + 1, a.size());
  if (m > 0) rows.topRows(m) = qp.ineq_matrix;
  rows.row(m) = a.transpose();
  qp.ineq_matrix = rows;
  qp.ineq_lower.conservativeResize(m + 1);
  qp.ineq_upper.conservativeResize(m + 1);
  qp.ineq_lower[m] = lo;
  qp.ineq_upper[m] = hi;
}

void addEquality(DenseQp& qp, const Vector& a, double b) {
  const Index m = qp.eq_matrix.rows();
  Matrix rows(m + 1, a.size());
  if (m > 0) rows.topRows(m) = qp.eq_matrix;
  rows.row(m) = a.transpose();
  qp.eq_matrix = rows;
  qp.eq_rhs.conservativeResize(m + 1);
  qp.eq_rhs[m] = b;
}

/// Random strictly convex QP, feasible by construction around a random point x_f: two-sided
/// rows with random gaps (a fifth of the sides infinite), equalities through x_f, bounds around
/// it; the unconstrained minimum lies far outside, so many constraints end up active.
DenseQp randomQp(Index n, Index me, Index mi, bool bounds, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> gap(0.05, 1.0);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  auto gaussian = [&](Index rows, Index cols) {
    Matrix m(rows, cols);
    for (Index j = 0; j < cols; ++j) {
      for (Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
    }
    return m;
  };
  DenseQp qp;
  const Matrix factor = gaussian(n, n);
  qp.hessian = factor * factor.transpose() / static_cast<double>(n) + 0.1 * Matrix::Identity(n, n);
  const Vector feasible = gaussian(n, 1);
  qp.gradient = -qp.hessian * (feasible + 3.0 * gaussian(n, 1));
  qp.eq_matrix = gaussian(me, n);
  qp.eq_rhs = qp.eq_matrix * feasible;
  qp.ineq_matrix = gaussian(mi, n);
  const Vector activity = qp.ineq_matrix * feasible;
  qp.ineq_lower.resize(mi);
  qp.ineq_upper.resize(mi);
  for (Index j = 0; j < mi; ++j) {
    qp.ineq_lower[j] = coin(rng) < 0.2 ? -kInf : activity[j] - gap(rng);
    qp.ineq_upper[j] = coin(rng) < 0.2 ? kInf : activity[j] + gap(rng);
  }
  if (bounds) {
    qp.lower.resize(n);
    qp.upper.resize(n);
    for (Index k = 0; k < n; ++k) {
      qp.lower[k] = coin(rng) < 0.2 ? -kInf : feasible[k] - 2.0 * gap(rng);
      qp.upper[k] = coin(rng) < 0.2 ? kInf : feasible[k] + 2.0 * gap(rng);
    }
  }
  return qp;
}

// ---- small hand-checked programs ------------------------------------------------------------

TEST(DenseQp, UnconstrainedMinimum) {
  const DenseQp qp = weightedDistance(vec({2.0, 4.0}), vec({1.0, -1.0}));
  const DenseQpSolution sol = solveDenseQp(qp);
  expectKkt(qp, sol, 1e-13);
  EXPECT_NEAR(sol.x[0], 1.0, 1e-14);
  EXPECT_NEAR(sol.x[1], -1.0, 1e-14);
  EXPECT_NEAR(sol.info.objective, -3.0, 1e-14);
  EXPECT_EQ(sol.info.iterations, 0);
  EXPECT_TRUE(sol.active_set.empty());
}

TEST(DenseQp, OneActiveBound) {
  // min (x1 - 1)^2 + (x2 - 2)^2 with x2 <= 1: x = (1, 1), H x + g = (0, -2) = y_bound.
  DenseQp qp = weightedDistance(vec({2.0, 2.0}), vec({1.0, 2.0}));
  qp.upper = vec({kInf, 1.0});
  const DenseQpSolution sol = solveDenseQp(qp);
  expectKkt(qp, sol, 1e-13);
  EXPECT_NEAR(sol.x[0], 1.0, 1e-14);
  EXPECT_NEAR(sol.x[1], 1.0, 1e-14);
  EXPECT_NEAR(sol.bound_multipliers[1], -2.0, 1e-13);
  EXPECT_EQ(sol.bound_multipliers[0], 0.0);
  ASSERT_EQ(sol.active_set.size(), 1u);
  EXPECT_EQ(sol.active_set[0], (QpActiveConstraint{QpConstraintKind::Bound, 1, true}));
  EXPECT_EQ(sol.info.iterations, 1);
}

TEST(DenseQp, EqualityOnly) {
  // min 0.5 |x|^2 with x1 + x2 = 2: x = (1, 1), x = A^T y gives y = 1.
  DenseQp qp = weightedDistance(vec({1.0, 1.0}), vec({0.0, 0.0}));
  addEquality(qp, vec({1.0, 1.0}), 2.0);
  const DenseQpSolution sol = solveDenseQp(qp);
  expectKkt(qp, sol, 1e-13);
  EXPECT_NEAR(sol.x[0], 1.0, 1e-14);
  EXPECT_NEAR(sol.x[1], 1.0, 1e-14);
  EXPECT_NEAR(sol.eq_multipliers[0], 1.0, 1e-14);
  EXPECT_EQ(sol.info.iterations, 0);
  EXPECT_TRUE(sol.active_set.empty());
}

TEST(DenseQp, RowAtItsUpperSideAndTwoSidedRows) {
  // min 0.5 |x - (3, 3)|^2 with 0 <= x1 + x2 <= 2: x = (1, 1) at the upper side, y = -2.
  DenseQp qp = weightedDistance(vec({1.0, 1.0}), vec({3.0, 3.0}));
  addRow(qp, vec({1.0, 1.0}), 0.0, 2.0);
  DenseQpSolution sol = solveDenseQp(qp);
  expectKkt(qp, sol, 1e-13);
  EXPECT_NEAR(sol.x[0], 1.0, 1e-14);
  EXPECT_NEAR(sol.ineq_multipliers[0], -2.0, 1e-13);
  ASSERT_EQ(sol.active_set.size(), 1u);
  EXPECT_EQ(sol.active_set[0], (QpActiveConstraint{QpConstraintKind::Row, 0, true}));
  // From the other side the lower side is active, never both.
  qp.gradient = -vec({-3.0, -3.0});
  sol = solveDenseQp(qp);
  expectKkt(qp, sol, 1e-13);
  EXPECT_NEAR(sol.x[0], 0.0, 1e-14);
  EXPECT_NEAR(sol.ineq_multipliers[0], 3.0, 1e-13);
  ASSERT_EQ(sol.active_set.size(), 1u);
  EXPECT_FALSE(sol.active_set[0].upper);
}

TEST(DenseQp, FixedRowsAndVariablesAreEqualities) {
  // l == u and lo == hi are equalities: multipliers of either sign, never in the active set.
  DenseQp qp = weightedDistance(vec({1.0, 1.0, 1.0}), vec({1.0, 1.0, 1.0}));
  addRow(qp, vec({1.0, 1.0, 0.0}), 3.0, 3.0);  // pulls x1 + x2 up from 2
  qp.lower = vec({-kInf, -kInf, -0.5});
  qp.upper = vec({kInf, kInf, -0.5});  // x3 = -0.5 pulls x3 down from 1
  const DenseQpSolution sol = solveDenseQp(qp);
  expectKkt(qp, sol, 1e-13);
  EXPECT_NEAR(sol.x[0], 1.5, 1e-14);
  EXPECT_NEAR(sol.x[2], -0.5, 1e-14);
  EXPECT_NEAR(sol.ineq_multipliers[0], 0.5, 1e-13);
  EXPECT_NEAR(sol.bound_multipliers[2], -1.5, 1e-13);
  EXPECT_TRUE(sol.active_set.empty());
  EXPECT_EQ(sol.info.iterations, 0);
}

TEST(DenseQp, DegenerateAndRedundantConstraints) {
  // min (x1 - 2)^2 + (x2 - 2)^2 with x1 <= 1 (twice), x2 <= 1, x1 + x2 <= 2 and the implied
  // 2 x1 + 2 x2 <= 5: three constraints meet at the optimum (1, 1); the multipliers are not
  // unique, x is.
  DenseQp qp = weightedDistance(vec({2.0, 2.0}), vec({2.0, 2.0}));
  addRow(qp, vec({1.0, 0.0}), -kInf, 1.0);
  addRow(qp, vec({1.0, 0.0}), -kInf, 1.0);
  addRow(qp, vec({0.0, 1.0}), -kInf, 1.0);
  addRow(qp, vec({1.0, 1.0}), -kInf, 2.0);
  addRow(qp, vec({2.0, 2.0}), -kInf, 5.0);
  addRow(qp, vec({0.0, 0.0}), -1.0, 1.0);  // a zero row that 0 satisfies: no constraint
  const DenseQpSolution sol = solveDenseQp(qp);
  expectKkt(qp, sol, 1e-12);
  EXPECT_NEAR(sol.x[0], 1.0, 1e-13);
  EXPECT_NEAR(sol.x[1], 1.0, 1e-13);
  EXPECT_NEAR(sol.info.objective, 2.0 - 8.0, 1e-12);
  EXPECT_LE(sol.active_set.size(), 2u);  // two independent normals span the plane
}

TEST(DenseQp, DependentEqualities) {
  DenseQp qp = weightedDistance(vec({1.0, 1.0, 1.0}), vec({0.0, 0.0, 0.0}));
  addEquality(qp, vec({1.0, 1.0, 0.0}), 2.0);
  addEquality(qp, vec({2.0, 2.0, 0.0}), 4.0);  // the same plane
  addEquality(qp, vec({0.0, 0.0, 0.0}), 0.0);  // a zero row
  addEquality(qp, vec({1.0, 1.0, 1.0}), 3.0);
  const DenseQpSolution sol = solveDenseQp(qp);
  expectKkt(qp, sol, 1e-12);
  EXPECT_NEAR(sol.x[0], 1.0, 1e-13);
  EXPECT_NEAR(sol.x[2], 1.0, 1e-13);

  addEquality(qp, vec({-1.0, -1.0, 0.0}), -2.5);  // contradicts the first
  const DenseQpSolution contradiction = solveDenseQp(qp);
  EXPECT_EQ(contradiction.info.status, SolveStatus::Infeasible);
  EXPECT_EQ(contradiction.x.size(), 0);
}

TEST(DenseQp, Infeasible) {
  // x1 >= 1 and x1 <= 0 as two rows.
  DenseQp qp = weightedDistance(vec({1.0, 1.0}), vec({0.0, 0.0}));
  addRow(qp, vec({1.0, 0.0}), 1.0, kInf);
  addRow(qp, vec({1.0, 0.0}), -kInf, 0.0);
  DenseQpSolution sol = solveDenseQp(qp);
  EXPECT_EQ(sol.info.status, SolveStatus::Infeasible) << sol.info.message;
  EXPECT_EQ(sol.x.size(), 0);
  EXPECT_FALSE(sol.info.message.empty());

  // x1 + x2 >= 3 with the bounds x <= 1: only a combination of three constraints is empty.
  qp = weightedDistance(vec({1.0, 1.0}), vec({0.0, 0.0}));
  addRow(qp, vec({1.0, 1.0}), 3.0, kInf);
  qp.upper = vec({1.0, 1.0});
  sol = solveDenseQp(qp);
  EXPECT_EQ(sol.info.status, SolveStatus::Infeasible) << sol.info.message;

  // An equality against a row, and a zero row that excludes 0.
  qp = weightedDistance(vec({1.0, 1.0}), vec({0.0, 0.0}));
  addEquality(qp, vec({1.0, 1.0}), 1.0);
  addRow(qp, vec({1.0, 1.0}), 2.0, 4.0);
  EXPECT_EQ(solveDenseQp(qp).info.status, SolveStatus::Infeasible);
  qp = weightedDistance(vec({1.0, 1.0}), vec({0.0, 0.0}));
  addRow(qp, vec({0.0, 0.0}), 1.0, 2.0);
  EXPECT_EQ(solveDenseQp(qp).info.status, SolveStatus::Infeasible);
}

TEST(DenseQp, InvalidInput) {
  const DenseQp good = weightedDistance(vec({1.0, 1.0}), vec({0.0, 0.0}));
  auto solveWith = [&](auto change) {
    return invalidInputMessage([&] {
      DenseQp qp = good;
      change(qp);
      (void)solveDenseQp(qp);
    });
  };
  EXPECT_NE(solveWith([](DenseQp& qp) {
              qp.hessian = mat(2, 2, {1.0, 0.0, 0.0, -1.0});
            }).find("positive definite"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              qp.hessian = mat(2, 2, {1.0, 1.0, 1.0, 1.0});
            }).find("positive definite"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              qp.hessian = mat(2, 2, {1.0, 0.5, 0.0, 1.0});
            }).find("symmetric"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              qp.hessian = mat(2, 3, {1.0, 0.0, 0.0, 0.0, 1.0, 0.0});
            }).find("square"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) { qp.hessian(0, 0) = std::nan(""); }).find("NaN"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) { qp.gradient = vec({1.0}); }).find("gradient"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) { qp.gradient[1] = kInf; }).find("gradient"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              addRow(qp, vec({1.0, std::nan("")}), 0.0, 1.0);
            }).find("ineq_matrix"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              addRow(qp, vec({1.0, 1.0}), 2.0, 1.0);
            }).find("lower"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              addRow(qp, vec({1.0, 1.0}), kInf, kInf);
            }).find("+inf"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              addRow(qp, vec({1.0, 1.0}), std::nan(""), 1.0);
            }).find("NaN"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              addRow(qp, vec({1.0, 1.0}), 0.0, 1.0);
              qp.ineq_upper.resize(0);
            }).find("ineq_upper"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              qp.ineq_matrix = Matrix::Ones(1, 3);
              qp.ineq_lower = vec({0.0});
              qp.ineq_upper = vec({1.0});
            }).find("columns"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              qp.eq_matrix = Matrix::Ones(1, 2);
              qp.eq_rhs = vec({kInf});
            }).find("eq_rhs"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) { qp.lower = vec({0.0}); }).find("lower"), std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              qp.lower = vec({0.0, 2.0});
              qp.upper = vec({1.0, 1.0});
            }).find("variable 1"),
            std::string::npos);
  EXPECT_NE(solveWith([](DenseQp& qp) {
              qp.upper = vec({-kInf, 1.0});
            }).find("-inf"),
            std::string::npos);

  auto withOptions = [&](auto change) {
    return invalidInputMessage([&] {
      DenseQpOptions options;
      change(options);
      (void)solveDenseQp(good, options);
    });
  };
  EXPECT_NE(withOptions([](DenseQpOptions& o) { o.tolerance = 0.0; }).find("tolerance"),
            std::string::npos);
  EXPECT_NE(withOptions([](DenseQpOptions& o) { o.tolerance = std::nan(""); }).find("tolerance"),
            std::string::npos);
  EXPECT_NE(withOptions([](DenseQpOptions& o) { o.max_iterations = -1; }).find("max_iterations"),
            std::string::npos);
  EXPECT_NE(withOptions([](DenseQpOptions& o) { o.time_limit_seconds = -1.0; }).find("time_limit"),
            std::string::npos);
  EXPECT_NE(withOptions([](DenseQpOptions& o) {
              o.time_limit_seconds = std::nan("");
            }).find("time_limit"),
            std::string::npos);
  EXPECT_NE(withOptions([](DenseQpOptions& o) {
              o.warm_start = {{QpConstraintKind::Row, 0, false}};
            }).find("row 0"),
            std::string::npos);
  EXPECT_NE(withOptions([](DenseQpOptions& o) {
              o.warm_start = {{QpConstraintKind::Bound, 2, true}};
            }).find("variable 2"),
            std::string::npos);

  DenseQpSolver empty;
  DenseQp no_hessian = good;
  no_hessian.hessian.resize(0, 0);
  EXPECT_EQ(codeOf([&] { (void)empty.solve(no_hessian); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { empty.setup(Matrix(0, 0)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(empty.numVariables(), 0);
}

// ---- random instances -------------------------------------------------------------------------

struct Shape {
  Index n, me, mi;
  bool bounds;
  int seeds;
};

TEST(DenseQp, RandomInstancesSatisfyKktAndMatchClp) {
  const std::vector<Shape> shapes = {
      {2, 0, 4, true, 20},  {5, 1, 10, true, 20},  {10, 0, 30, false, 10}, {10, 3, 30, true, 10},
      {20, 2, 60, true, 6}, {40, 5, 150, true, 4}, {60, 0, 300, true, 3},  {60, 10, 300, false, 3}};
  int compared = 0;
  for (const Shape& shape : shapes) {
    for (int seed = 0; seed < shape.seeds; ++seed) {
      SCOPED_TRACE(testing::Message() << "n " << shape.n << " me " << shape.me << " mi " << shape.mi
                                      << " seed " << seed);
      const DenseQp qp =
          randomQp(shape.n, shape.me, shape.mi, shape.bounds,
                   100u * static_cast<unsigned>(shape.n) + static_cast<unsigned>(seed));
      const DenseQpSolution sol = solveDenseQp(qp);
      expectKkt(qp, sol);
      if (seed < 2) {  // the oracle on a subset (its simplex is slow on the larger ones)
        const double reference = clpObjective(qp);
        ASSERT_FALSE(std::isnan(reference));
        EXPECT_NEAR(sol.info.objective, reference, 1e-7 * (1.0 + std::abs(reference)));
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 16);
}

TEST(DenseQp, RandomInstancesMatchIpopt) {
  // An independent interior point method (Ipopt, exact Hessian, tol 1e-10) on random programs
  // with equalities, two-sided rows and bounds: the same optimal objective to 1e-6 relative
  // (Ipopt's answers were up to 2e-7 relative off: its barrier and scaling tolerances; the dense
  // QP's answers pass the KKT check, a proof of optimality).
  const std::vector<Shape> shapes = {{3, 0, 6, true, 3}, {8, 1, 20, false, 3}, {15, 2, 45, true, 3}, {30, 3, 100, true, 3}};
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Shape& shape = shapes[s];
    for (unsigned seed = 0; seed < static_cast<unsigned>(shape.seeds); ++seed) {
      const DenseQp qp = randomQp(shape.n, shape.me, shape.mi, shape.bounds, 700 + 10 * static_cast<unsigned>(s) + seed);
      const DenseQpSolution answer = solveDenseQp(qp);
      ASSERT_EQ(answer.info.status, SolveStatus::Optimal) << answer.info.message;
      expectKkt(qp, answer);
      const std::optional<double> reference = ipoptObjective(qp);
      ASSERT_TRUE(reference.has_value()) << "Ipopt failed on shape " << s << ", seed " << seed;
      EXPECT_NEAR(answer.info.objective, *reference, 1e-6 * (1.0 + std::abs(*reference)))
          << "shape " << s << ", seed " << seed;
    }
  }
}

TEST(DenseQp, BadlyScaledRowsAndHessian) {
  // Rows scaled by 1e-4 .. 1e4 and a Hessian with eigenvalues from 1e-3 to 1e3: the unit
  // normals make the answer independent of the row scaling.
  DenseQp qp = randomQp(15, 2, 40, true, 7);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> exponent(-4.0, 4.0);
  for (Index j = 0; j < qp.ineq_matrix.rows(); ++j) {
    const double scale = std::pow(10.0, exponent(rng));
    qp.ineq_matrix.row(j) *= scale;
    qp.ineq_lower[j] *= scale;
    qp.ineq_upper[j] *= scale;
  }
  const DenseQpSolution unscaled_answer = solveDenseQp(randomQp(15, 2, 40, true, 7));
  const DenseQpSolution sol = solveDenseQp(qp);
  expectKkt(qp, sol);
  EXPECT_LE((sol.x - unscaled_answer.x).lpNorm<Eigen::Infinity>(), 1e-9);

  Vector spectrum(15);
  for (Index i = 0; i < 15; ++i) {
    spectrum[i] = std::pow(10.0, -3.0 + 6.0 * static_cast<double>(i) / 14.0);
  }
  const Matrix rotation =
      Eigen::HouseholderQR<Matrix>(randomQp(15, 0, 0, false, 9).hessian).householderQ();
  qp.hessian = rotation * spectrum.asDiagonal() * rotation.transpose();
  qp.hessian = 0.5 * (qp.hessian + qp.hessian.transpose()).eval();
  expectKkt(qp, solveDenseQp(qp), 1e-8);
}

// ---- reuse, warm start, limits -----------------------------------------------------------------

TEST(DenseQp, SolverReusesItsFactorisation) {
  const DenseQp first = randomQp(20, 2, 60, true, 11);
  DenseQpSolver solver(first.hessian);
  EXPECT_EQ(solver.numVariables(), 20);
  DenseQp data = first;
  data.hessian.resize(0, 0);  // the Hessian of setup()
  DenseQpSolution sol;
  std::mt19937 rng(12);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 5; ++k) {
    for (Index i = 0; i < data.gradient.size(); ++i) data.gradient[i] = 3.0 * normal(rng);
    solver.solve(data, {}, sol);  // reuses sol's storage
    DenseQp full = data;
    full.hessian = first.hessian;
    expectKkt(full, sol);
    const DenseQpSolution reference = solveDenseQp(full);
    EXPECT_LE((sol.x - reference.x).lpNorm<Eigen::Infinity>(), 1e-12);
  }
  // A different Hessian in the problem replaces the factorisation.
  const DenseQp other = randomQp(20, 2, 60, true, 13);
  expectKkt(other, solver.solve(other));
  DenseQpSolver copy = solver;
  expectKkt(other, copy.solve(other));
  const DenseQp smaller = randomQp(5, 0, 8, true, 14);
  expectKkt(smaller, solver.solve(smaller));
  EXPECT_EQ(solver.numVariables(), 5);
}

TEST(DenseQp, FixedMatricesGiveTheSameAnswers) {
  // setup(const DenseQp&) fixes H and the matrices; the programs then bring only vectors. Rows
  // with a band of nonzeros (blocks of the activity products), a zero row, a zero and a
  // dependent equality row: the answers equal those of the full programs.
  DenseQp base = randomQp(24, 3, 80, true, 20);
  const Vector feasible = solveDenseQp(base).x;  // satisfies the equalities and bounds
  for (Index j = 0; j < 80; ++j) {
    const Index first = (j * 7) % 20;
    const Index end = std::min<Index>(24, first + 3 + j % 9);
    for (Index c = 0; c < 24; ++c)
      if (c < first || c >= end) base.ineq_matrix(j, c) = 0.0;
    const double activity = base.ineq_matrix.row(j).dot(feasible);
    base.ineq_lower[j] = j % 5 == 0 ? -kInf : activity - 0.05 - 0.01 * static_cast<double>(j % 7);
    base.ineq_upper[j] = j % 4 == 0 ? kInf : activity + 0.05 + 0.01 * static_cast<double>(j % 3);
  }
  base.ineq_matrix.row(41).setZero();
  base.ineq_lower[41] = -1.0;
  base.ineq_upper[41] = 1.0;
  base.eq_matrix.conservativeResize(5, Eigen::NoChange);
  base.eq_matrix.row(3).setZero();
  base.eq_matrix.row(4) = base.eq_matrix.row(0) + 2.0 * base.eq_matrix.row(1);
  base.eq_rhs.conservativeResize(5);
  base.eq_rhs[3] = 0.0;
  base.eq_rhs[4] = base.eq_rhs[0] + 2.0 * base.eq_rhs[1];
  DenseQpSolver fixed;
  fixed.setup(base);
  EXPECT_TRUE(fixed.hasFixedMatrices());
  EXPECT_EQ(fixed.numVariables(), 24);
  DenseQp vectors = base;
  vectors.hessian.resize(0, 0);
  vectors.eq_matrix.resize(0, 0);
  vectors.ineq_matrix.resize(0, 0);
  DenseQpSolver generic(base.hessian);
  DenseQpOptions options;
  DenseQpSolution answer;
  std::mt19937 rng(21);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 8; ++k) {
    for (Index i = 0; i < vectors.gradient.size(); ++i) vectors.gradient[i] = 3.0 * normal(rng);
    base.gradient = vectors.gradient;
    fixed.solve(vectors, options, answer);
    ASSERT_EQ(answer.info.status, SolveStatus::Optimal) << answer.info.message;
    expectKkt(base, answer);
    const DenseQpSolution reference = generic.solve(base, options);
    EXPECT_LE((answer.x - reference.x).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_EQ(answer.info.iterations, reference.info.iterations);
    options.warm_start = answer.active_set;  // both solvers warm-started alike
  }
  // Infeasible and invalid vectors are still detected.
  DenseQp contradiction = vectors;
  contradiction.eq_rhs[4] += 1.0;
  EXPECT_EQ(fixed.solve(contradiction).info.status, SolveStatus::Infeasible);
  DenseQp wrong = vectors;
  wrong.ineq_lower.resize(79);
  EXPECT_EQ(codeOf([&] { (void)fixed.solve(wrong); }), ErrorCode::InvalidInput);
  DenseQp bad = base;
  bad.ineq_matrix(0, 0) = std::nan("");
  EXPECT_EQ(codeOf([&] { fixed.setup(bad); }), ErrorCode::InvalidInput);
  DenseQpSolver copy = fixed;
  EXPECT_TRUE(copy.hasFixedMatrices());
  expectKkt(base, copy.solve(vectors));
  // A program with its own matrices is solved with those; a different Hessian replaces the
  // factorisation and drops the fixed matrices.
  expectKkt(base, fixed.solve(base));
  EXPECT_TRUE(fixed.hasFixedMatrices());
  const DenseQp other = randomQp(24, 2, 60, true, 22);
  expectKkt(other, fixed.solve(other));
  EXPECT_FALSE(fixed.hasFixedMatrices());
}

/// ρ = Σ w σ a of a certificate on the data of qp, and checks of its terms' signs.
Vector certificateCombination(const DenseQp& qp, const std::vector<QpCertificateTerm>& certificate) {
  Vector rho = Vector::Zero(qp.gradient.size());
  double largest = 0.0;
  for (const QpCertificateTerm& t : certificate) {
    largest = std::max(largest, std::abs(t.weight));
    const double w = t.upper ? -t.weight : t.weight;
    if (t.equality_row) {
      rho += w * qp.eq_matrix.row(t.index).transpose();
      continue;
    }
    const bool equality = t.kind == QpConstraintKind::Row ? qp.ineq_lower[t.index] == qp.ineq_upper[t.index]
                                                          : qp.lower[t.index] == qp.upper[t.index];
    if (!equality) {
      EXPECT_GE(t.weight, 0.0) << "an inequality side with a negative weight";
    }
    if (t.kind == QpConstraintKind::Row) {
      rho += w * qp.ineq_matrix.row(t.index).transpose();
    } else {
      rho[t.index] += w;
    }
  }
  EXPECT_DOUBLE_EQ(largest, 1.0);
  return rho;
}

TEST(DenseQp, InfeasibleProgramsComeWithAFarkasCertificate) {
  // Random programs made infeasible by a row -Σ λ_i a_i x >= ... that contradicts a nonnegative
  // combination of other rows and bounds (by construction), with equalities: the certificate's
  // combination vanishes to its residual bound and its value is positive far beyond it; with
  // the matrices fixed, it proves other right-hand sides infeasible and none that are feasible.
  int checked = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    DenseQp qp = randomQp(12 + seed, 2, 30, seed % 2 == 0, 500 + seed);
    const DenseQpSolution feasible = solveDenseQp(qp);
    ASSERT_EQ(feasible.info.status, SolveStatus::Optimal);
    EXPECT_TRUE(feasible.certificate.empty());
    // Rows 0..4 with finite upper sides: a x <= u; the new row says Σ a x >= Σ u + 1.
    Vector combined = Vector::Zero(qp.gradient.size());
    double bound = 1.0;
    int used = 0;
    for (Index j = 0; j < 30 && used < 5; ++j) {
      if (!(qp.ineq_upper[j] < kInf)) continue;
      combined += qp.ineq_matrix.row(j).transpose();
      bound += qp.ineq_upper[j];
      ++used;
    }
    addRow(qp, combined, bound, kInf);
    const DenseQpSolution answer = solveDenseQp(qp);
    ASSERT_EQ(answer.info.status, SolveStatus::Infeasible) << "seed " << seed;
    ASSERT_FALSE(answer.certificate.empty());
    const Vector rho = certificateCombination(qp, answer.certificate);
    EXPECT_LE(rho.lpNorm<1>(), answer.certificate_residual * (1.0 + 1e-12) + 1e-300);
    EXPECT_LE(answer.certificate_residual, 1e-9);
    double magnitude = 0.0;
    const double value = certificateValue(qp, answer.certificate, &magnitude);
    EXPECT_GT(value, 1e-6) << "seed " << seed;
    // The fixed matrices: a larger contradiction is proven, a removed one is not.
    DenseQpSolver fixed;
    fixed.setup(qp);
    DenseQp vectors = qp;
    vectors.hessian.resize(0, 0);
    vectors.eq_matrix.resize(0, 0);
    vectors.ineq_matrix.resize(0, 0);
    const DenseQpSolution same = fixed.solve(vectors);
    ASSERT_EQ(same.info.status, SolveStatus::Infeasible);
    vectors.ineq_lower[30] = bound + 5.0;
    EXPECT_GT(certificateValue(vectors, same.certificate), certificateValue(qp, same.certificate));
    vectors.ineq_lower[30] = bound - 1.0 - 100.0 * combined.lpNorm<1>();  // now feasible: no proof
    EXPECT_EQ(fixed.solve(vectors).info.status, SolveStatus::Optimal);
    EXPECT_LE(certificateValue(vectors, same.certificate), same.certificate_residual * 1e3);
    ++checked;
  }
  EXPECT_EQ(checked, 12);
  // A zero row that excludes 0: the row alone.
  DenseQp zero = weightedDistance(vec({1.0, 1.0}), vec({0.0, 0.0}));
  addRow(zero, vec({0.0, 0.0}), 1.0, 2.0);
  const DenseQpSolution z = solveDenseQp(zero);
  ASSERT_EQ(z.info.status, SolveStatus::Infeasible);
  ASSERT_EQ(z.certificate.size(), 1U);
  EXPECT_DOUBLE_EQ(certificateValue(zero, z.certificate), 1.0);
  // Infinite sides give no proof; indices out of range are invalid.
  DenseQp open = zero;
  open.ineq_lower[0] = -kInf;
  EXPECT_EQ(certificateValue(open, z.certificate), -kInf);
  DenseQp none = weightedDistance(vec({1.0, 1.0}), vec({0.0, 0.0}));
  EXPECT_EQ(codeOf([&] { (void)certificateValue(none, z.certificate); }), ErrorCode::InvalidInput);
}

TEST(DenseQp, RowFactorsGiveTheSameAnswers) {
  // ineq_matrix = left · right with a sparse, block-structured left (rows on r = 18 images of
  // x): setup(matrices, left, right) computes the activities from the factors; the answers and
  // iteration counts are those of setup(matrices) up to rounding.
  const Index n = 20, r = 18, mi = 90;
  DenseQp base = randomQp(n, 3, mi, true, 41);
  std::mt19937 rng(42);
  std::normal_distribution<double> normal;
  Matrix right(r, n);
  for (Index i = 0; i < r; ++i)
    for (Index c = 0; c < n; ++c) right(i, c) = c <= i + 2 ? normal(rng) : 0.0;  // banded images
  Matrix left = Matrix::Zero(mi, r);
  for (Index j = 0; j < mi; ++j) {
    const Index block = (j / 10) * 2;
    for (Index c = block; c < std::min(r, block + 3); ++c) left(j, c) = normal(rng);
  }
  base.ineq_matrix = left * right;
  base.ineq_lower.setConstant(-kInf);
  base.ineq_upper.setConstant(kInf);
  const Vector feasible = solveDenseQp(base).x;  // meets the equalities and bounds
  ASSERT_EQ(feasible.size(), n);
  for (Index j = 0; j < mi; ++j) {
    const double activity = base.ineq_matrix.row(j).dot(feasible);
    base.ineq_lower[j] = j % 3 == 0 ? -kInf : activity - 0.1;
    base.ineq_upper[j] = j % 4 == 0 ? kInf : activity + 0.05;
  }
  DenseQpSolver plain, factored;
  plain.setup(base);
  factored.setup(base, left, right);
  EXPECT_TRUE(factored.hasFixedMatrices());
  DenseQp vectors = base;
  vectors.hessian.resize(0, 0);
  vectors.eq_matrix.resize(0, 0);
  vectors.ineq_matrix.resize(0, 0);
  DenseQpOptions options;
  DenseQpSolution a, b;
  for (int k = 0; k < 8; ++k) {
    for (Index i = 0; i < n; ++i) vectors.gradient[i] = 4.0 * normal(rng);
    base.gradient = vectors.gradient;
    plain.solve(vectors, options, a);
    factored.solve(vectors, options, b);
    ASSERT_EQ(b.info.status, SolveStatus::Optimal) << b.info.message;
    expectKkt(base, b);
    EXPECT_LE((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_EQ(a.info.iterations, b.info.iterations);
    EXPECT_EQ(a.active_set, b.active_set);
    options.warm_start = b.active_set;
  }
  // Factors that do not multiply to ineq_matrix, or of the wrong size, are invalid.
  Matrix off = left;
  off(5, 1) += 1e-6;
  EXPECT_EQ(codeOf([&] { factored.setup(base, off, right); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { factored.setup(base, left.leftCols(r - 1), right); }), ErrorCode::InvalidInput);
  Matrix nan = right;
  nan(0, 0) = std::nan("");
  EXPECT_EQ(codeOf([&] { factored.setup(base, left, nan); }), ErrorCode::InvalidInput);
}

TEST(DenseQp, WarmStartFromTheOptimalActiveSetTakesNoIterations) {
  for (unsigned seed = 0; seed < 5; ++seed) {
    const DenseQp qp = randomQp(30, 3, 120, true, 200 + seed);
    DenseQpSolver solver(qp.hessian);
    const DenseQpSolution cold = solver.solve(qp);
    expectKkt(qp, cold);
    ASSERT_GT(cold.info.iterations, 0);
    DenseQpOptions options;
    options.warm_start = cold.active_set;
    const DenseQpSolution warm = solver.solve(qp, options);
    expectKkt(qp, warm);
    EXPECT_LT(warm.info.iterations, cold.info.iterations);
    EXPECT_EQ(warm.info.iterations, 0);
    EXPECT_EQ(warm.warm_start_kept, static_cast<Index>(cold.active_set.size()));
    EXPECT_LE((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-10);
  }
}

TEST(DenseQp, WarmStartAlongAnMpcLikeSequence) {
  // The same H, a slowly drifting gradient and right-hand sides, each solve started from the
  // previous active set: every answer optimal, and fewer iterations in total than cold starts.
  const DenseQp base = randomQp(40, 4, 160, true, 300);
  DenseQpSolver solver(base.hessian);
  DenseQp qp = base;
  DenseQpOptions options;
  DenseQpSolution warm;
  int cold_iterations = 0;
  int warm_iterations = 0;
  std::mt19937 rng(301);
  std::normal_distribution<double> normal;
  for (int step = 0; step < 20; ++step) {
    for (Index i = 0; i < qp.gradient.size(); ++i) qp.gradient[i] += 0.05 * normal(rng);
    const double shift = 0.01 * normal(rng);
    qp.ineq_lower.array() += shift;
    qp.ineq_upper.array() += shift;
    const DenseQpSolution cold = solver.solve(qp);
    expectKkt(qp, cold);
    solver.solve(qp, options, warm);
    expectKkt(qp, warm);
    EXPECT_LE((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-9);
    cold_iterations += cold.info.iterations;
    warm_iterations += warm.info.iterations;
    options.warm_start = warm.active_set;
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(DenseQp, WarmStartSkipsUnusableEntries) {
  // Every side of every row and bound (both sides at once, infinite sides, dependent normals):
  // the start keeps an independent, dual feasible subset and the answer is still optimal.
  const DenseQp qp = randomQp(10, 2, 30, true, 400);
  DenseQpOptions options;
  for (Index j = 0; j < qp.ineq_matrix.rows(); ++j) {
    options.warm_start.push_back({QpConstraintKind::Row, j, false});
    options.warm_start.push_back({QpConstraintKind::Row, j, true});
  }
  for (Index k = 0; k < 10; ++k) options.warm_start.push_back({QpConstraintKind::Bound, k, true});
  const DenseQpSolution sol = solveDenseQp(qp, options);
  expectKkt(qp, sol);
  EXPECT_LE(sol.warm_start_kept, 10 - 2);
  const DenseQpSolution cold = solveDenseQp(qp);
  EXPECT_LE((sol.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-10);

  // Bounds absent in this problem: the entries are skipped.
  DenseQp no_bounds = qp;
  no_bounds.lower.resize(0);
  no_bounds.upper.resize(0);
  expectKkt(no_bounds, solveDenseQp(no_bounds, options));
}

TEST(DenseQp, ExpiredDeadlineIsTimeLimit) {
  const DenseQp qp = randomQp(20, 2, 60, true, 500);
  DenseQpOptions options;
  options.time_limit_seconds = 0.0;
  DenseQpSolution sol = solveDenseQp(qp, options);
  EXPECT_EQ(sol.info.status, SolveStatus::TimeLimit);
  EXPECT_FALSE(sol.info.optimal());
  EXPECT_EQ(sol.info.iterations, 0);
  EXPECT_EQ(sol.x.size(), 20);  // the start point, reported but not claimed optimal

  options = {};
  options.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  sol = solveDenseQp(qp, options);
  EXPECT_EQ(sol.info.status, SolveStatus::TimeLimit);
}

TEST(DenseQp, IterationLimitReturnsADualFeasibleIterate) {
  const DenseQp qp = randomQp(20, 2, 60, true, 600);
  const DenseQpSolution optimum = solveDenseQp(qp);
  ASSERT_GT(optimum.info.iterations, 3);
  DenseQpOptions options;
  options.max_iterations = 3;
  const DenseQpSolution sol = solveDenseQp(qp, options);
  EXPECT_EQ(sol.info.status, SolveStatus::IterationLimit);
  EXPECT_EQ(sol.info.iterations, 3);
  // Each iterate minimises the objective on its active set: a lower bound of the optimum, and
  // stationary with its (nonnegative) multipliers.
  EXPECT_LE(sol.info.objective, optimum.info.objective + 1e-12);
  EXPECT_GT(sol.info.max_primal_residual, 0.0);
  EXPECT_LE(sol.info.max_dual_residual, 1e-9);
  // Continuing from its active set reaches the optimum.
  DenseQpOptions resume;
  resume.warm_start = sol.active_set;
  const DenseQpSolution resumed = solveDenseQp(qp, resume);
  expectKkt(qp, resumed);
  EXPECT_LE((resumed.x - optimum.x).lpNorm<Eigen::Infinity>(), 1e-10);
}

}  // namespace
}  // namespace safeset
