// LP back-end: COIN-OR Clp 1.17 (docs/numerics.md §5.1). One ClpSimplex per call, no shared state.
#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <CoinError.hpp>
#include <CoinFinite.hpp>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "clp_backend.hpp"
#include "residual.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/opt/interior_point.hpp"
#include "safeset/opt/lp_solver.hpp"

namespace safeset {

namespace {

using detail::checkResidual;
using detail::ResidualCheck;

// Clp marks infinite bounds with +-COIN_DBL_MAX.
std::vector<double> toClpBounds(const std::vector<double>& bounds) {
  std::vector<double> out(bounds);
  for (double& b : out) {
    if (b == kInf) b = COIN_DBL_MAX;
    if (b == -kInf) b = -COIN_DBL_MAX;
  }
  return out;
}

struct DualCheck {
  double max_abs = 0.0;       // worst multiplier of the wrong sign on an infinite bound
  double relative_gap = 0.0;  // |primal - dual objective| / (1 + |primal objective|)
  bool accepted = true;
  Vector reduced_costs;  // d = c - A^T y in the caller's sense
};

// Dual certificate of the minimisation of sigma * (c^T x + c0) (sigma = -1 for maximise):
// multipliers y' = sigma y, d' = sigma c - A^T y'. A positive multiplier belongs to a lower
// bound, a negative one to an upper bound; one on an infinite bound means the dual point is
// infeasible (this catches Clp's barrier declaring an unbounded LP optimal). The dual
// objective sums the multipliers times their bounds.
DualCheck checkDual(const LinearProgram& lp, const SparseMatrix& a, const Vector& x,
                    const Vector& y, double sigma, const LpOptions& options) {
  DualCheck check;
  const Index n = lp.numVariables();
  const Index m = lp.numRows();
  const Vector ys = sigma * y;
  const Eigen::Map<const Vector> c(lp.cost().data(), n);
  Vector ds = sigma * c;
  Vector scale = c.cwiseAbs();
  for (Index j = 0; j < n; ++j) {
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      ds[j] -= it.value() * ys[it.row()];
      scale[j] += std::abs(it.value() * ys[it.row()]);
    }
  }
  double dual_objective = sigma * lp.objectiveOffset();
  auto account = [&](double multiplier, double lower, double upper, double term_scale) {
    double wrong_sign = 0.0;
    if (multiplier > 0.0) {
      if (lower == -kInf)
        wrong_sign = multiplier;
      else
        dual_objective += multiplier * lower;
    } else if (multiplier < 0.0) {
      if (upper == kInf)
        wrong_sign = -multiplier;
      else
        dual_objective += multiplier * upper;
    }
    check.max_abs = std::max(check.max_abs, wrong_sign);
    if (!(wrong_sign <= options.dual_tolerance * (1.0 + term_scale))) check.accepted = false;
  };
  for (Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    account(ds[j], lp.colLower()[k], lp.colUpper()[k], scale[j]);
  }
  for (Index i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    account(ys[i], lp.rowLower()[k], lp.rowUpper()[k], 0.0);
  }
  const double primal_objective = sigma * (c.dot(x) + lp.objectiveOffset());
  check.relative_gap =
      std::abs(primal_objective - dual_objective) / (1.0 + std::abs(primal_objective));
  if (!(check.relative_gap <= options.gap_tolerance)) check.accepted = false;
  check.reduced_costs = sigma * ds;
  return check;
}

SolveStatus mapClpStatus(int status, int secondary) {
  switch (status) {
    case 0:
      return SolveStatus::Optimal;
    case 1:
      return SolveStatus::Infeasible;
    case 2:
      return SolveStatus::Unbounded;
    case 3:
      return secondary == 9 ? SolveStatus::TimeLimit : SolveStatus::IterationLimit;
    default:
      return SolveStatus::NumericalFailure;
  }
}

const char* algorithmName(LpAlgorithm algorithm, bool crossover) {
  switch (algorithm) {
    case LpAlgorithm::DualSimplex:
      return "clp-dual";
    case LpAlgorithm::PrimalSimplex:
      return "clp-primal";
    case LpAlgorithm::Barrier:
      return crossover ? "clp-barrier" : "clp-barrier-nocross";
    case LpAlgorithm::Automatic:
    case LpAlgorithm::StructuredBarrier:
      break;
  }
  return "clp";
}


// A program without variables: feasible iff every (empty) row admits 0.
LpSolution solveEmpty(const LinearProgram& lp) {
  LpSolution sol;
  sol.info.solver = "trivial";
  sol.info.num_constraints = lp.numRows();
  sol.row_activity = Vector::Zero(lp.numRows());
  bool feasible = true;
  for (Index i = 0; i < lp.numRows(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    feasible = feasible && lp.rowLower()[k] <= 0.0 && lp.rowUpper()[k] >= 0.0;
  }
  sol.info.status = feasible ? SolveStatus::Optimal : SolveStatus::Infeasible;
  sol.info.message = "program has no variables";
  sol.info.objective = lp.objectiveOffset();
  if (feasible) {
    sol.row_duals = Vector::Zero(lp.numRows());
    sol.reduced_costs = Vector::Zero(0);
  }
  return sol;
}

}  // namespace

double maxPrimalResidual(const LinearProgram& lp, const Eigen::Ref<const Vector>& x,
                         Vector* row_activity) {
  require(x.size() == lp.numVariables(), "maxPrimalResidual: x has " + std::to_string(x.size()) +
                                             " entries, the program " +
                                             std::to_string(lp.numVariables()) + " variables");
  Vector activity;
  const ResidualCheck check = checkResidual(lp, lp.constraintMatrix(), x, 1.0, activity);
  if (row_activity != nullptr) *row_activity = std::move(activity);
  return check.max_abs;
}

void detail::validateLpOptions(const LpOptions& o) {
  require(o.time_limit_seconds > 0.0, "LpOptions::time_limit_seconds must be > 0");
  require(o.max_iterations > 0, "LpOptions::max_iterations must be > 0");
  require(std::isfinite(o.primal_tolerance) && o.primal_tolerance > 0.0,
          "LpOptions::primal_tolerance must be finite and > 0");
  require(std::isfinite(o.residual_tolerance) && o.residual_tolerance > 0.0,
          "LpOptions::residual_tolerance must be finite and > 0");
  require(std::isfinite(o.dual_tolerance) && o.dual_tolerance > 0.0,
          "LpOptions::dual_tolerance must be finite and > 0");
  require(std::isfinite(o.gap_tolerance) && o.gap_tolerance > 0.0,
          "LpOptions::gap_tolerance must be finite and > 0");
  require(o.barrier_min_nonzeros >= 0, "LpOptions::barrier_min_nonzeros must be >= 0");
  require(o.structured_min_nonzeros >= 0, "LpOptions::structured_min_nonzeros must be >= 0");
}

LpSolution detail::solveLpWithClp(const LinearProgram& lp, const LpOptions& options) {
  validateLpOptions(options);
  if (lp.numVariables() == 0) return solveEmpty(lp);

  const Stopwatch build_start;
  const SparseMatrix a = lp.constraintMatrix();
  const int n = static_cast<int>(lp.numVariables());
  const int m = static_cast<int>(lp.numRows());
  const std::vector<double> col_lower = toClpBounds(lp.colLower());
  const std::vector<double> col_upper = toClpBounds(lp.colUpper());
  const std::vector<double> row_lower = toClpBounds(lp.rowLower());
  const std::vector<double> row_upper = toClpBounds(lp.rowUpper());

  ClpSimplex model;
  model.setLogLevel(0);
  // Eigen's compressed column-major storage is exactly Clp's gap-free CSC format.
  model.loadProblem(n, m, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), col_lower.data(),
                    col_upper.data(), lp.cost().data(), row_lower.data(), row_upper.data());
  model.setOptimizationDirection(options.maximize ? -1.0 : 1.0);
  if (std::isfinite(options.time_limit_seconds)) {
    model.setMaximumSeconds(options.time_limit_seconds);
  }
  model.setMaximumIterations(options.max_iterations);
  model.setPrimalTolerance(options.primal_tolerance);

  LpAlgorithm algorithm = options.algorithm;
  LpBasis* const basis = options.basis;
  const bool warm = basis != nullptr && basis->num_variables == n && basis->num_rows == m &&
                    basis->status.size() == static_cast<std::size_t>(n + m);
  if (warm) {
    // LpOptions::basis: the dual simplex from the stored basis, without presolve.
    model.copyinStatus(basis->status.data());
    algorithm = LpAlgorithm::DualSimplex;
  }
  if (algorithm == LpAlgorithm::Automatic || algorithm == LpAlgorithm::StructuredBarrier) {
    algorithm = lp.numNonzeros() > options.barrier_min_nonzeros ? LpAlgorithm::Barrier
                                                                : LpAlgorithm::DualSimplex;
  }
  ClpSolve solve_options;
  switch (algorithm) {
    case LpAlgorithm::DualSimplex:
      solve_options.setSolveType(ClpSolve::useDual);
      break;
    case LpAlgorithm::PrimalSimplex:
      solve_options.setSolveType(ClpSolve::usePrimal);
      break;
    case LpAlgorithm::Barrier:
    case LpAlgorithm::Automatic:
    case LpAlgorithm::StructuredBarrier:
      solve_options.setSolveType(options.crossover ? ClpSolve::useBarrier
                                                   : ClpSolve::useBarrierNoCross);
      break;
  }
  solve_options.setPresolveType(options.presolve && !warm ? ClpSolve::presolveOn : ClpSolve::presolveOff);

  LpSolution sol;
  SolveInfo& info = sol.info;
  info.solver = algorithmName(algorithm, options.crossover);
  info.num_variables = n;
  info.num_constraints = m;
  info.num_nonzeros = a.nonZeros();
  info.build_seconds = build_start.seconds();

  const Stopwatch solve_start;
  try {
    if (warm) {
      model.dual(0);  // 0: keep the status arrays as the starting basis
    } else {
      model.initialSolve(solve_options);
    }
  } catch (const CoinError& e) {  // Clp reports internal failures by throwing
    info.solve_seconds = solve_start.seconds();
    info.status = SolveStatus::NumericalFailure;
    info.message = "clp threw: " + e.message();
    sol.row_activity.resize(0);
    return sol;
  }
  int iterations = model.numberIterations();
  const double sigma = options.maximize ? -1.0 : 1.0;

  // Reads Clp's answer and checks it on the unscaled data; returns whether it is accepted.
  Vector x;
  Vector y;
  ResidualCheck primal;
  DualCheck dual;
  SolveStatus status = SolveStatus::NumericalFailure;
  auto assess = [&] {
    status = mapClpStatus(model.status(), model.secondaryStatus());
    x = Eigen::Map<const Vector>(model.primalColumnSolution(), n);
    primal = checkResidual(lp, a, x, options.residual_tolerance, sol.row_activity);
    if (model.dualRowSolution() != nullptr) {
      y = Eigen::Map<const Vector>(model.dualRowSolution(), m);
      dual = checkDual(lp, a, x, y, sigma, options);
    } else {
      y.resize(0);
      dual = DualCheck{};
    }
    return primal.accepted && dual.accepted;
  };
  std::string message = "clp status " + std::to_string(model.status()) + ", secondary " +
                        std::to_string(model.secondaryStatus());
  const bool accepted_first = assess();
  // Clp's Farkas ray (dual simplex; its sign convention is not documented, so both signs are
  // tried) counts only if it passes isFarkasCertificate on the unscaled program.
  auto checkedRay = [&]() -> bool {
    const std::unique_ptr<double[]> ray(model.infeasibilityRay());
    if (ray == nullptr) return false;
    Vector r = Eigen::Map<const Vector>(ray.get(), m);
    const double s = r.size() > 0 ? r.lpNorm<Eigen::Infinity>() : 0.0;
    if (!(s > 0.0) || !std::isfinite(s)) return false;
    r /= s;
    for (const double sign : {1.0, -1.0}) {
      if (isFarkasCertificate(lp, sign * r, options.residual_tolerance)) {
        sol.farkas = sign * r;
        return true;
      }
    }
    return false;
  };
  // A ray of the first solve that passes the check settles an infeasibility claim.
  const bool certified = status == SolveStatus::Infeasible && checkedRay();
  if ((status == SolveStatus::Infeasible && !certified) || status == SolveStatus::Unbounded) {
    // Clp's infeasibility/unboundedness claims on its scaled model were wrong on badly scaled
    // synthesis programs (generators near 1e-6): confirm with the other simplex method on the
    // unscaled model before reporting them.
    message += "; confirming";
    model.scaling(0);
    try {
      if (algorithm == LpAlgorithm::PrimalSimplex) {
        info.solver += "+dual";
        model.dual();
      } else {
        info.solver += "+primal";
        model.primal();
      }
    } catch (const CoinError& e) {
      info.solve_seconds = solve_start.seconds();
      info.status = SolveStatus::NumericalFailure;
      info.message = message + "; clp threw: " + e.message();
      sol.row_activity.resize(0);
      return sol;
    }
    iterations += model.numberIterations();
    const bool accepted = assess();
    message += " -> clp status " + std::to_string(model.status());
    if (status == SolveStatus::Optimal && !accepted) {
      status = SolveStatus::NumericalFailure;
      message += " (rejected, primal residual " + detail::formatNumber(primal.max_abs) + ")";
    }
  } else if (!accepted_first && status == SolveStatus::Optimal) {
    // docs/numerics.md §6.2: Clp can declare optimality at a point that violates the unscaled rows, and
    // its barrier declares unbounded programs optimal. Retry once from that point with a
    // simplex method on the unscaled model; it either repairs the point or finds the status.
    message += "; rejected (primal residual " + detail::formatNumber(primal.max_abs) + ", dual " +
               detail::formatNumber(dual.max_abs) + ", gap " +
               detail::formatNumber(dual.relative_gap) + "), retried";
    model.scaling(0);
    try {
      if (algorithm == LpAlgorithm::DualSimplex) {
        info.solver += "+primal";
        model.primal();
      } else {
        info.solver += "+dual";
        model.dual();
      }
    } catch (const CoinError& e) {
      info.solve_seconds = solve_start.seconds();
      info.status = SolveStatus::NumericalFailure;
      info.message = message + "; clp threw: " + e.message();
      info.iterations = iterations;
      info.max_primal_residual = primal.max_abs;
      sol.x = std::move(x);
      return sol;
    }
    iterations += model.numberIterations();
    if (!assess() && status == SolveStatus::Optimal) {
      status = SolveStatus::NumericalFailure;
      message += "; still rejected (primal residual " + detail::formatNumber(primal.max_abs) +
                 ", dual " + detail::formatNumber(dual.max_abs) + ", gap " +
                 detail::formatNumber(dual.relative_gap) + ")";
    } else {
      message += " -> clp status " + std::to_string(model.status());
    }
  }
  if (status == SolveStatus::Infeasible) {
    // A verdict only with a checked certificate. Without one the answer is a numerical failure,
    // and the caller's fallback (the structured method, which reports Infeasible only with a
    // checked certificate, or the other simplex method) decides.
    bool checked = certified || checkedRay();
    if (!checked && !certified && algorithm != LpAlgorithm::PrimalSimplex) {
      // The confirmation above ran the primal simplex (after the dual simplex or the barrier),
      // which leaves no ray: the dual simplex from where it stopped.
      try {
        model.scaling(0);
        model.dual();
        iterations += model.numberIterations();
        checked = model.status() == 1 && checkedRay();
      } catch (const CoinError&) {
        checked = false;
      }
    }
    if (checked) {
      message += "; Farkas certificate checked";
    } else {
      status = SolveStatus::NumericalFailure;
      message += "; infeasible per clp, but no Farkas certificate passed the check";
    }
  }
  if (warm && status != SolveStatus::Optimal) {
    // The warm start did not end with an accepted optimum: the same program cold (its verdict
    // or optimum stands; the basis is replaced by the cold solve's if that is optimal).
    basis->status.clear();
    LpSolution cold = solveLpWithClp(lp, options);
    cold.info.message = "warm start ended " + std::string(toString(status)) + " (" + message + "); cold: " +
                        cold.info.message;
    cold.info.iterations += iterations;
    return cold;
  }
  if (basis != nullptr && status == SolveStatus::Optimal) {
    basis->num_variables = n;
    basis->num_rows = m;
    basis->status.assign(model.statusArray(), model.statusArray() + n + m);
  }
  if (warm) message += "; warm start from the stored basis";
  info.solve_seconds = solve_start.seconds();
  info.iterations = iterations;
  info.status = status;
  info.message = message;
  info.max_primal_residual = primal.max_abs;
  info.max_dual_residual = dual.max_abs;
  info.relative_gap = dual.relative_gap;

  if (status == SolveStatus::Infeasible || status == SolveStatus::Unbounded) {
    sol.row_activity.resize(0);
    return sol;
  }
  const Eigen::Map<const Vector> cost(lp.cost().data(), n);
  info.objective = cost.dot(x) + lp.objectiveOffset();
  sol.x = std::move(x);
  if (y.size() == m) {
    sol.row_duals = std::move(y);
    sol.reduced_costs = std::move(dual.reduced_costs);
  }
  return sol;
}

}  // namespace safeset
