// maximizeLogSum's choice of back-end (docs/numerics.md §5.3, §5.6): Ipopt, or the structured
// interior point method for programs with a block-angular layout, with Ipopt as its fallback.
#include "safeset/opt/log_sum.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "ipopt_backend.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/opt/interior_point.hpp"

namespace safeset {

LogSumSolution maximizeLogSum(const LinearProgram& lp, std::span<const Term> log_terms, const LogSumOptions& options) {
  const bool structured = options.backend == LogSumBackend::StructuredInteriorPoint ||
                          (options.backend == LogSumBackend::Automatic && lp.numLinkingRows() > 0);
  if (!structured) return detail::maximizeLogSumWithIpopt(lp, log_terms, options);
  const Stopwatch start;
  InteriorPointOptions o;
  o.maximize = true;
  o.time_limit_seconds = options.time_limit_seconds;
  o.residual_tolerance = options.residual_tolerance;
  o.initial_point = options.initial_point;
  InteriorPointSolution ipm = solveInteriorPoint(lp, log_terms, o);
  const SolveStatus status = ipm.info.status;
  if (status == SolveStatus::Optimal || status == SolveStatus::Infeasible || status == SolveStatus::Unbounded) {
    LogSumSolution sol;
    sol.info = std::move(ipm.info);
    if (sol.info.optimal()) {
      sol.x = std::move(ipm.x);
      sol.row_activity = std::move(ipm.row_activity);
    }
    return sol;
  }
  LogSumOptions fallback = options;
  if (options.time_limit_seconds < kInf) fallback.time_limit_seconds = std::max(1e-3, options.time_limit_seconds - start.seconds());
  LogSumSolution sol = detail::maximizeLogSumWithIpopt(lp, log_terms, fallback);
  std::string message = "structured-ipm ended ";
  message += toString(status);
  message += " after ";
  message += std::to_string(ipm.info.iterations);
  message += " iterations, then ipopt: ";
  message += sol.info.message;
  sol.info.message = std::move(message);
  sol.info.solver = "structured-ipm>" + sol.info.solver;
  sol.info.build_seconds += ipm.info.build_seconds;
  sol.info.solve_seconds += ipm.info.solve_seconds;
  return sol;
}

}  // namespace safeset
