// maximizeLogSum's choice of back-end (docs/numerics.md §5.3, §5.6): Ipopt, or the structured
// interior point method for programs with a block-angular layout, with Ipopt as its fallback.
#include "safeset/opt/log_sum.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "ipopt_backend.hpp"
#include "residual.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/opt/interior_point.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/opt/maxdet.hpp"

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
  // Both failed: keep the better of the two last points (the structured method's stalls at a
  // rounding floor of the dual residual with a feasible primal point, docs/numerics.md §10.7).
  const bool keep_structured = !sol.info.optimal() && sol.info.status != SolveStatus::Infeasible &&
                               sol.info.status != SolveStatus::Unbounded && ipm.x.size() > 0 &&
                               std::isfinite(ipm.info.max_primal_residual) &&
                               (sol.x.size() == 0 || !(sol.info.max_primal_residual <= ipm.info.max_primal_residual));
  if (keep_structured) {
    sol.x = std::move(ipm.x);
    sol.row_activity = std::move(ipm.row_activity);
    sol.info.max_primal_residual = ipm.info.max_primal_residual;
    sol.info.objective = ipm.info.objective;
  }
  std::string message = "structured-ipm ended ";
  message += toString(status);
  message += " after ";
  message += std::to_string(ipm.info.iterations);
  message += " iterations (";
  message += ipm.info.message;
  message += "), then ipopt: ";
  message += sol.info.message;
  if (keep_structured) message += "; the point is the structured method's last one";
  sol.info.message = std::move(message);
  sol.info.solver = "structured-ipm>" + sol.info.solver;
  sol.info.build_seconds += ipm.info.build_seconds;
  sol.info.solve_seconds += ipm.info.solve_seconds;
  return sol;
}

// Below this, max_x min_k x[v_k] counts as <= 0 (absolute: log arguments are scalings and
// generator lengths of order 1e-3..1e3 in the synthesis programs).
constexpr double kLogDomainTolerance = 1e-9;
// An optimum whose smallest log argument is at most this is re-checked by the LP below.
constexpr double kSuspiciousArgument = 1e-6;

// When no back-end found an optimum (diverging iterates, iteration limit, numerical failure),
// or the optimum has a log argument <= kSuspiciousArgument, asks whether the objective is finite anywhere: an LP maximises t over the program's rows
// and bounds with x[v_k] >= t for every log argument and, for a log det term, B_ii >= t (a
// necessary condition of B > 0), t <= 1. If t* <= kLogDomainTolerance no feasible point has
// every argument positive, so the objective is -inf on the whole feasible set: the program
// is reported Infeasible with t* as the evidence (an LP that proves the rows empty gives
// Infeasible too). Otherwise `sol` is returned unchanged.
LogSumSolution withLogDomainCheck(LogSumSolution sol, const LinearProgram& lp, std::span<const Term> log_terms,
                                  const LogDetTerm* log_det) {
  const SolveStatus status = sol.info.status;
  if (status == SolveStatus::Infeasible || status == SolveStatus::TimeLimit) return sol;
  if (status == SolveStatus::Optimal) {
    // An "optimum" with an argument at the scale of the acceptance tolerances may be a point
    // of the tolerance-relaxed domain only (Ipopt returns x ~ 1e-11 for x >= 0, x0 + x1 <= 0).
    double smallest = kInf;
    for (const Term& term : log_terms) smallest = std::min(smallest, sol.x[term.variable]);
    if (smallest > kSuspiciousArgument) return sol;
  }
  LinearProgram domain = lp;
  for (Index j = 0; j < domain.numVariables(); ++j) domain.setCost(j, 0.0);
  domain.setObjectiveOffset(0.0);
  const Index t = domain.addVariable(-kInf, 1.0, 1.0);
  auto atLeastT = [&](Index v) { domain.addRow({{v, 1.0}, {t, -1.0}}, 0.0, kInf); };
  for (const Term& term : log_terms) atLeastT(term.variable);
  if (log_det != nullptr)
    for (Index i = 0; i < log_det->n; ++i) atLeastT(log_det->sym_matrix[symmetricIndex(i, i)]);
  LpOptions max;
  max.maximize = true;
  const LpSolution lp_sol = solveLp(domain, max);
  std::string evidence;
  if (lp_sol.info.status == SolveStatus::Infeasible) {
    evidence = "the linear constraints are infeasible (LP)";
  } else if (lp_sol.info.optimal() && lp_sol.info.objective <= kLogDomainTolerance) {
    evidence = "no feasible point has every log argument > 0 (LP: max over the constraints of the smallest "
               "argument = " + detail::formatNumber(lp_sol.info.objective) + "), so the objective is -inf everywhere";
  } else {
    return sol;
  }
  sol.info.status = SolveStatus::Infeasible;
  sol.info.message = evidence + "; " + sol.info.message;
  sol.x.resize(0);
  sol.row_activity.resize(0);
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
  if (!useStructured(lp, options))
    return withLogDomainCheck(detail::maximizeLogSumWithIpopt(lp, log_terms, options), lp, log_terms, nullptr);
  const Stopwatch start;
  return withLogDomainCheck(
      structuredWithFallback(solveInteriorPoint(lp, log_terms, structuredOptions(options)), start, options,
                             [&](const LogSumOptions& o) { return detail::maximizeLogSumWithIpopt(lp, log_terms, o); }),
      lp, log_terms, nullptr);
}

LogSumSolution maximizeLogDetLogSum(const LinearProgram& lp, std::span<const Term> log_terms, const LogDetTerm& log_det,
                                    const LogSumOptions& options) {
  if (!useStructured(lp, options))
    return withLogDomainCheck(detail::maximizeLogDetLogSumWithIpopt(lp, log_terms, log_det, options), lp, log_terms,
                              &log_det);
  const Stopwatch start;
  return withLogDomainCheck(structuredWithFallback(solveInteriorPoint(lp, log_terms, log_det, structuredOptions(options)),
                                                   start, options,
                                                   [&](const LogSumOptions& o) {
                                                     return detail::maximizeLogDetLogSumWithIpopt(lp, log_terms,
                                                                                                  log_det, o);
                                                   }),
                            lp, log_terms, &log_det);
}

}  // namespace safeset
