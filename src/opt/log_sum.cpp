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

namespace {

bool useStructured(const LinearProgram& lp, const LogSumOptions& options) {
  return options.backend == LogSumBackend::StructuredInteriorPoint ||
         (options.backend == LogSumBackend::Automatic && lp.numLinkingRows() > 0);
}

// The structured method's answer, or Ipopt's (`ipopt`, given the remaining time) when the
// structured method ends without an accepted one; info names both attempts then.
template <class IpoptSolve>
LogSumSolution structuredWithFallback(InteriorPointSolution ipm, const Stopwatch& start, const LogSumOptions& options,
                                      IpoptSolve ipopt) {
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
  LogSumSolution sol = ipopt(fallback);
  std::string message = "structured-ipm ended ";
  message += toString(status);
  message += " after ";
  message += std::to_string(ipm.info.iterations);
  message += " iterations (";
  message += ipm.info.message;
  message += "), then ipopt: ";
  message += sol.info.message;
  sol.info.message = std::move(message);
  sol.info.solver = "structured-ipm>" + sol.info.solver;
  sol.info.build_seconds += ipm.info.build_seconds;
  sol.info.solve_seconds += ipm.info.solve_seconds;
  return sol;
}

InteriorPointOptions structuredOptions(const LogSumOptions& options) {
  InteriorPointOptions o;
  o.maximize = true;
  o.time_limit_seconds = options.time_limit_seconds;
  o.residual_tolerance = options.residual_tolerance;
  o.initial_point = options.initial_point;
  return o;
}

}  // namespace

LogSumSolution maximizeLogSum(const LinearProgram& lp, std::span<const Term> log_terms, const LogSumOptions& options) {
  if (!useStructured(lp, options)) return detail::maximizeLogSumWithIpopt(lp, log_terms, options);
  const Stopwatch start;
  return structuredWithFallback(solveInteriorPoint(lp, log_terms, structuredOptions(options)), start, options,
                                [&](const LogSumOptions& o) { return detail::maximizeLogSumWithIpopt(lp, log_terms, o); });
}

LogSumSolution maximizeLogDetLogSum(const LinearProgram& lp, std::span<const Term> log_terms, const LogDetTerm& log_det,
                                    const LogSumOptions& options) {
  if (!useStructured(lp, options)) return detail::maximizeLogDetLogSumWithIpopt(lp, log_terms, log_det, options);
  const Stopwatch start;
  return structuredWithFallback(solveInteriorPoint(lp, log_terms, log_det, structuredOptions(options)), start, options,
                                [&](const LogSumOptions& o) {
                                  return detail::maximizeLogDetLogSumWithIpopt(lp, log_terms, log_det, o);
                                });
}

}  // namespace safeset
