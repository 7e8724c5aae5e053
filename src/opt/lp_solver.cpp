// solveLp's back-ends (docs/numerics.md §5.1, §5.6): Clp, or, on request (StructuredBarrier), the
// structured interior point method with Clp as its fallback.
#include "safeset/opt/lp_solver.hpp"

#include <algorithm>
#include <limits>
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

namespace {

LpSolution fromInteriorPoint(InteriorPointSolution ipm) {
  LpSolution sol;
  sol.info = std::move(ipm.info);
  if (sol.info.optimal()) {
    sol.x = std::move(ipm.x);
    sol.row_activity = std::move(ipm.row_activity);
    sol.row_duals = std::move(ipm.row_duals);
    sol.reduced_costs = std::move(ipm.reduced_costs);
  }
  if (sol.info.status == SolveStatus::Infeasible) sol.farkas = std::move(ipm.farkas);
  return sol;
}

// `second` is the fallback's answer after `first` ended with `first_status`: its info names both.
void nameBoth(LpSolution& second, const SolveInfo& first) {
  std::string message = first.solver;
  message += " ended ";
  message += toString(first.status);
  message += " after ";
  message += std::to_string(first.iterations);
  message += " iterations (";
  message += first.message;
  message += "), then ";
  message += second.info.solver;
  message += ": ";
  message += second.info.message;
  second.info.message = std::move(message);
  second.info.solver = first.solver + ">" + second.info.solver;
  second.info.build_seconds += first.build_seconds;
  second.info.solve_seconds += first.solve_seconds;
}

double remaining(const LpOptions& options, const Stopwatch& start) {
  return options.time_limit_seconds < kInf ? std::max(1e-3, options.time_limit_seconds - start.seconds()) : kInf;
}

}  // namespace

bool answeredByStructuredBarrier(const SolveInfo& info) {
  const std::size_t last = info.solver.rfind('>');  // "a>b": b gave the answer
  return info.solver.compare(last == std::string::npos ? 0 : last + 1, std::string::npos, "structured-ipm") == 0;
}

LpOptions vertexSolutionOptions(LpOptions options) {
  if (options.algorithm == LpAlgorithm::Automatic) {
    options.structured_min_nonzeros = std::numeric_limits<Index>::max();
    options.crossover = true;
  }
  return options;
}

LpSolution solveLp(const LinearProgram& lp, const LpOptions& options) {
  detail::validateLpOptions(options);
  const Stopwatch start;
  const bool structured = options.algorithm == LpAlgorithm::StructuredBarrier ||
                          (options.algorithm == LpAlgorithm::Automatic && lp.numLinkingRows() > 0 &&
                           lp.numNonzeros() > options.structured_min_nonzeros);
  if (!structured) {
    LpSolution clp = detail::solveLpWithClp(lp, options);
    // Automatic: where Clp fails numerically on a program with a block-angular layout (Clp's
    // barrier on (3.15) with 100 generators for N = 6, 7 and on (3.16) for N = 7, o = 2 ended
    // with a rejected residual), the structured method is the second attempt.
    if (options.algorithm != LpAlgorithm::Automatic || lp.numLinkingRows() == 0 ||
        (clp.info.status != SolveStatus::NumericalFailure && clp.info.status != SolveStatus::IterationLimit))
      return clp;
    InteriorPointOptions o = interiorPointOptions(options);
    o.time_limit_seconds = remaining(options, start);
    LpSolution sol = fromInteriorPoint(solveInteriorPoint(lp, {}, o));
    nameBoth(sol, clp.info);
    return sol;
  }
  InteriorPointSolution ipm = solveInteriorPoint(lp, {}, interiorPointOptions(options));
  if (accepted(ipm.info.status)) return fromInteriorPoint(std::move(ipm));
  // Fall back to Clp with the time that remains; the answer says both attempts.
  const SolveInfo first = ipm.info;
  LpOptions fallback = options;
  fallback.algorithm = LpAlgorithm::Automatic;
  fallback.time_limit_seconds = remaining(options, start);
  LpSolution sol = detail::solveLpWithClp(lp, fallback);
  nameBoth(sol, first);
  return sol;
}

}  // namespace safeset
