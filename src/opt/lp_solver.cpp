// solveLp's back-ends (docs/numerics.md §5.1, §5.6): Clp, or, on request (StructuredBarrier), the
// structured interior point method with Clp as its fallback.
#include "safeset/opt/lp_solver.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "clp_backend.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/opt/interior_point.hpp"

namespace safeset {
namespace {


InteriorPointOptions interiorPointOptions(const LpOptions& options) {
  InteriorPointOptions o;
  o.maximize = options.maximize;
  o.time_limit_seconds = options.time_limit_seconds;
  o.residual_tolerance = options.residual_tolerance;
  o.dual_tolerance = options.dual_tolerance;
  o.gap_tolerance = options.gap_tolerance;
  return o;
}

/// An answer the caller can use as it is: an optimum that passed the recomputed checks, or a
/// verdict with a verified certificate (solveInteriorPoint reports those statuses only then).
bool accepted(SolveStatus status) {
  return status == SolveStatus::Optimal || status == SolveStatus::Infeasible || status == SolveStatus::Unbounded;
}

}  // namespace

LpSolution solveLp(const LinearProgram& lp, const LpOptions& options) {
  if (options.algorithm != LpAlgorithm::StructuredBarrier) return detail::solveLpWithClp(lp, options);
  const Stopwatch start;
  InteriorPointSolution ipm = solveInteriorPoint(lp, {}, interiorPointOptions(options));
  if (accepted(ipm.info.status)) {
    LpSolution sol;
    sol.info = std::move(ipm.info);
    if (sol.info.optimal()) {
      sol.x = std::move(ipm.x);
      sol.row_activity = std::move(ipm.row_activity);
      sol.row_duals = std::move(ipm.row_duals);
      sol.reduced_costs = std::move(ipm.reduced_costs);
    }
    return sol;
  }
  // Fall back to Clp with the time that remains; the answer says both attempts.
  LpOptions fallback = options;
  fallback.algorithm = LpAlgorithm::Automatic;
  if (options.time_limit_seconds < kInf) fallback.time_limit_seconds = std::max(1e-3, options.time_limit_seconds - start.seconds());
  LpSolution sol = detail::solveLpWithClp(lp, fallback);
  std::string message = "structured-ipm ended ";
  message += toString(ipm.info.status);
  message += " after ";
  message += std::to_string(ipm.info.iterations);
  message += " iterations, then ";
  message += sol.info.solver;
  message += ": ";
  message += sol.info.message;
  sol.info.message = std::move(message);
  sol.info.solver = "structured-ipm>" + sol.info.solver;
  sol.info.build_seconds += ipm.info.build_seconds;
  sol.info.solve_seconds += ipm.info.solve_seconds;
  return sol;
}

}  // namespace safeset
