#pragma once
/// Oracles for the dense QP tests (tests/opt, tests/mpc): the KKT conditions checked on the
/// caller's data, and Clp's QP solver (it takes one triangle of H: given the full matrix it
/// would double the off-diagonal entries, measured on a 2 × 2 example).
#include <gtest/gtest.h>

#include <ClpSimplex.hpp>
#include <cmath>
#include <vector>

#include "safeset/opt/dense_qp.hpp"

namespace safeset::test {

/// Loads the rows, bounds and linear cost of `qp` into `model` (Clp's infinities; the
/// nonzeros of the dense matrices column by column). `cost` empty: the QP's gradient.
inline void loadClpRows(const DenseQp& qp, ClpSimplex& model, const std::vector<double>& cost = {}) {
  const int n = static_cast<int>(qp.gradient.size());
  const int me = static_cast<int>(qp.eq_matrix.rows());
  const int mi = static_cast<int>(qp.ineq_matrix.rows());
  auto clpInf = [](double v) { return std::isinf(v) ? (v > 0 ? COIN_DBL_MAX : -COIN_DBL_MAX) : v; };
  std::vector<CoinBigIndex> start(static_cast<std::size_t>(n + 1), 0);
  std::vector<int> rows;
  std::vector<double> values;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < me; ++i) {
      if (qp.eq_matrix(i, j) == 0.0) continue;
      rows.push_back(i);
      values.push_back(qp.eq_matrix(i, j));
    }
    for (int i = 0; i < mi; ++i) {
      if (qp.ineq_matrix(i, j) == 0.0) continue;
      rows.push_back(me + i);
      values.push_back(qp.ineq_matrix(i, j));
    }
    start[static_cast<std::size_t>(j + 1)] = static_cast<CoinBigIndex>(rows.size());
  }
  std::vector<double> row_lower, row_upper, col_lower, col_upper;
  for (int i = 0; i < me; ++i) {
    row_lower.push_back(qp.eq_rhs[i]);
    row_upper.push_back(qp.eq_rhs[i]);
  }
  for (int i = 0; i < mi; ++i) {
    row_lower.push_back(clpInf(qp.ineq_lower[i]));
    row_upper.push_back(clpInf(qp.ineq_upper[i]));
  }
  for (int k = 0; k < n; ++k) {
    col_lower.push_back(qp.lower.size() > 0 ? clpInf(qp.lower[k]) : -COIN_DBL_MAX);
    col_upper.push_back(qp.upper.size() > 0 ? clpInf(qp.upper[k]) : COIN_DBL_MAX);
  }
  model.setLogLevel(0);
  model.loadProblem(n, me + mi, start.data(), rows.data(), values.data(), col_lower.data(), col_upper.data(),
                    cost.empty() ? qp.gradient.data() : cost.data(), row_lower.data(), row_upper.data());
}

/// The optimal objective by Clp's QP (primal simplex on the quadratic objective); NaN if Clp
/// does not report optimality.
inline double clpObjective(const DenseQp& qp) {
  const int n = static_cast<int>(qp.gradient.size());
  ClpSimplex model;
  loadClpRows(qp, model);
  // The lower triangle of H, column by column.
  std::vector<CoinBigIndex> q_start(static_cast<std::size_t>(n + 1), 0);
  std::vector<int> q_rows;
  std::vector<double> q_values;
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) {
      q_rows.push_back(i);
      q_values.push_back(qp.hessian(i, j));
    }
    q_start[static_cast<std::size_t>(j + 1)] = static_cast<CoinBigIndex>(q_rows.size());
  }
  model.loadQuadraticObjective(n, q_start.data(), q_rows.data(), q_values.data());
  model.primal();
  return model.isProvenOptimal() ? model.objectiveValue() : std::nan("");
}

/// Whether Clp's dual simplex proves the constraints of `qp` infeasible (the LP with zero cost).
inline bool clpProvesInfeasible(const DenseQp& qp) {
  ClpSimplex model;
  loadClpRows(qp, model, std::vector<double>(static_cast<std::size_t>(qp.gradient.size()), 0.0));
  model.dual();
  return model.isProvenPrimalInfeasible();
}

/// Checks the KKT conditions of an Optimal answer with relative tolerance `tol`: the answer
/// is then the unique optimum up to that accuracy.
inline void expectKkt(const DenseQp& qp, const DenseQpSolution& sol, double tol = 1e-9) {
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
  const Index n = qp.gradient.size();
  const Index me = qp.eq_matrix.rows();
  const Index mi = qp.ineq_matrix.rows();
  ASSERT_EQ(sol.x.size(), n);
  ASSERT_EQ(sol.eq_multipliers.size(), me);
  ASSERT_EQ(sol.ineq_multipliers.size(), mi);
  ASSERT_EQ(sol.bound_multipliers.size(), n);
  const Vector& x = sol.x;
  const double xscale = 1.0 + x.lpNorm<Eigen::Infinity>();

  Vector residual = qp.hessian * x + qp.gradient - sol.bound_multipliers;
  if (me > 0) residual -= qp.eq_matrix.transpose() * sol.eq_multipliers;
  if (mi > 0) residual -= qp.ineq_matrix.transpose() * sol.ineq_multipliers;
  const double gscale =
      1.0 + qp.gradient.lpNorm<Eigen::Infinity>() + qp.hessian.lpNorm<Eigen::Infinity>() * xscale;
  EXPECT_LE(residual.lpNorm<Eigen::Infinity>(), tol * gscale) << "stationarity";

  for (Index i = 0; i < me; ++i) {
    const double scale = 1.0 + std::abs(qp.eq_rhs[i]) + qp.eq_matrix.row(i).lpNorm<1>() * xscale;
    EXPECT_LE(std::abs(qp.eq_matrix.row(i).dot(x) - qp.eq_rhs[i]), tol * scale) << "equality " << i;
  }
  // One two-sided constraint lo <= value <= hi with multiplier y and row scale.
  auto checkSide = [&](double value, double lo, double hi, double y, double scale, const char* what,
                       Index i) {
    EXPECT_GE(value, lo - tol * (scale + std::abs(lo)))
        << what << " " << i << " below its lower side";
    EXPECT_LE(value, hi + tol * (scale + std::abs(hi)))
        << what << " " << i << " above its upper side";
    const double yscale = tol * (1.0 + sol.ineq_multipliers.lpNorm<Eigen::Infinity>() +
                                 sol.bound_multipliers.lpNorm<Eigen::Infinity>());
    if (y > yscale) {
      EXPECT_LE(std::abs(value - lo), tol * (scale + std::abs(lo)))
          << what << " " << i << ": y > 0 off the lower side";
    } else if (y < -yscale) {
      EXPECT_LE(std::abs(value - hi), tol * (scale + std::abs(hi)))
          << what << " " << i << ": y < 0 off the upper side";
    }
  };
  for (Index j = 0; j < mi; ++j) {
    const double scale = 1.0 + qp.ineq_matrix.row(j).lpNorm<1>() * xscale;
    checkSide(qp.ineq_matrix.row(j).dot(x), qp.ineq_lower[j], qp.ineq_upper[j],
              sol.ineq_multipliers[j], scale, "row", j);
  }
  for (Index k = 0; k < n; ++k) {
    const double lo = qp.lower.size() > 0 ? qp.lower[k] : -kInf;
    const double hi = qp.upper.size() > 0 ? qp.upper[k] : kInf;
    checkSide(x[k], lo, hi, sol.bound_multipliers[k], xscale, "variable", k);
  }
  // The active set is where the multipliers live, each at its side.
  for (const QpActiveConstraint& c : sol.active_set) {
    const bool row = c.kind == QpConstraintKind::Row;
    const double y = row ? sol.ineq_multipliers[c.index] : sol.bound_multipliers[c.index];
    if (c.upper) {
      EXPECT_LE(y, 0.0) << (row ? "row " : "variable ") << c.index;
    } else {
      EXPECT_GE(y, 0.0) << (row ? "row " : "variable ") << c.index;
    }
  }
  EXPECT_LE(sol.info.max_primal_residual, tol * gscale);
  EXPECT_LE(sol.info.max_dual_residual, tol * gscale);
  EXPECT_EQ(sol.info.solver, "dense-qp-gi");
  const double objective = 0.5 * x.dot(qp.hessian * x) + qp.gradient.dot(x);
  EXPECT_NEAR(sol.info.objective, objective, 1e-12 * (1.0 + std::abs(objective)));
}

}  // namespace safeset::test
