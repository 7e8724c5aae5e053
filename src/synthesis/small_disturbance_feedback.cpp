#include "safeset/synthesis/small_disturbance_feedback.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "certify_retry.hpp"
#include "lp_fallback.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/synthesis/containment_rows.hpp"
#include "safeset/synthesis/reach_program.hpp"

namespace safeset {
namespace {

/// Lower bound of the generator scaling of (3.16b): strictly positive so that (2.15) in
/// (3.16d) is well posed, tiny against the unit-length directions reduce() returns.
constexpr double kMinScaling = 1e-9;

struct Bookkeeping {
  SafeSetResult& result;
  void add(const SolveInfo& info, double model_seconds, bool accepted) {
    result.timing.model_seconds += model_seconds;
    result.timing.solve_seconds += info.solve_seconds + info.build_seconds;
    ++result.solver.programs;
    result.solver.iterations += info.iterations;
    if (accepted) result.solver.max_primal_residual = std::max(result.solver.max_primal_residual, info.max_primal_residual);
  }
};

ReachProgramOptions reachOptions(const SmallDisturbanceFeedbackOptions& options) {
  ReachProgramOptions reach;
  reach.controller = ControllerKind::DisturbanceFeedback;
  reach.steps = options.steps;
  reach.disturbance_order = options.disturbance_order;
  return reach;
}

/// (3.17) from the fixed Z_x(t_0) = <c_fixed, G_fixed>, then (3.18): the reduced
/// Π_x R~(t_{k_x0}) at the optimum.
Zonotope directionsFromExpansion(const SafeSetProblem& problem, const Zonotope& fixed, const Vector& scaling_point,
                                 const SmallDisturbanceFeedbackOptions& options, Bookkeeping& book) {
  const Stopwatch start;
  const Index nx = problem.model.nx();
  const double backoff = options.tolerances.constraint_backoff;
  LinearProgram lp;
  const InitialSetParameterization initial{.kind = InitialSetParameterization::Kind::Fixed,
                                           .fixed_generators = fixed.generators(),
                                           .fixed_center = std::optional<Vector>(fixed.center())};
  ReachProgram program(lp, problem.model, initial, reachOptions(options));
  const Index s_x = lp.addVariable(0.0, kInf, 1.0);  // (3.17a,b)
  for (int k = 0; k <= options.steps; ++k)            // (3.17c)
    addScaledPolytopeContainmentRows(lp, program.timePoint(k).project(0, nx), problem.state_constraints,
                                     scaling_point, s_x, backoff);
  program.constrainInputPoints(problem.input_constraints, 0, options.steps, backoff);  // (3.17d)
  const double model_seconds = start.seconds();

  const LpSolution sol = detail::solveLpWithFallback(lp, options.lp);
  book.add(sol.info, model_seconds, sol.info.optimal());
  if (sol.info.status == SolveStatus::Infeasible)
    throw Error(ErrorCode::Infeasible, "alg3.2: (3.17) is infeasible (the inputs cannot keep the reachable sets in U; "
                                       "move the scaling point or lower steps)");
  if (!sol.info.optimal())
    throw Error(ErrorCode::SolverFailure, std::string("alg3.2: (3.17) LP ended with ") + toString(sol.info.status) +
                                              ": " + sol.info.message);
  reportProgress(options.progress, "alg3.2: (3.17) s_X = " + std::to_string(sol.x(s_x)));
  // (3.18): the whole DF set at t_{k_x0}, disturbance columns included (constant part {0}).
  const Zonotope reached = program.timePoint(options.steps).project(0, nx).evaluate(sol.x);
  return reduce(reached.withoutZeroGenerators(), static_cast<double>(options.order), options.reduction);
}

struct ScaledAttempt {
  bool feasible = false;
  SolveInfo info;
  double s_x = 0.0;
  Zonotope set;
  SafeSetController controller;
  Zonotope disturbance_set;
};

/// (3.16) with the directions G_fixed.
ScaledAttempt solveScaled(const SafeSetProblem& problem, const Matrix& directions, const Vector& scaling_point,
                          const SmallDisturbanceFeedbackOptions& options, double backoff, Bookkeeping& book) {
  const Stopwatch start;
  const Index nx = problem.model.nx();
  LinearProgram lp;
  InitialSetParameterization initial;
  initial.kind = InitialSetParameterization::Kind::GeneratorScaled;  // (3.16c)
  initial.fixed_generators = directions;
  initial.min_scaling = kMinScaling;  // (3.16b)
  ReachProgram program(lp, problem.model, initial, reachOptions(options));
  const Index s_x = lp.addVariable(0.0, kInf, 1.0);  // (3.16a,e)
  program.addTerminalInInitialSet(backoff);          // (3.16d)
  addScaledPolytopeContainmentRows(lp, program.timePoint(0).project(0, nx), problem.state_constraints,
                                   scaling_point, s_x, backoff);  // (3.16f)
  program.constrainIntervals(problem.state_constraints, problem.input_constraints, backoff);  // (3.16g,h)
  const double model_seconds = start.seconds();

  const LpSolution sol = detail::solveLpWithFallback(lp, options.lp);
  book.add(sol.info, model_seconds, sol.info.optimal());
  ScaledAttempt attempt;
  attempt.info = sol.info;
  if (sol.info.status == SolveStatus::Infeasible) return attempt;
  if (!sol.info.optimal())
    throw Error(ErrorCode::SolverFailure, std::string("alg3.2: (3.16) LP ended with ") + toString(sol.info.status) +
                                              ": " + sol.info.message);
  attempt.feasible = true;
  attempt.s_x = sol.x(s_x);
  attempt.set = program.initialSetAt(sol.x);
  attempt.controller = program.controllerAt(sol.x);
  attempt.disturbance_set = program.disturbanceSet();
  return attempt;
}

}  // namespace

SafeSetResult smallDisturbanceFeedback(const SafeSetProblem& problem,
                                              const SmallDisturbanceFeedbackOptions& options) {
  const Stopwatch start;
  requireProblemShape(problem, "alg3.2", false);
  require(options.order >= 1, "alg3.2: order must be >= 1");
  require(options.steps >= 1, "alg3.2: steps must be >= 1");
  require(options.max_iterations >= 1, "alg3.2: max_iterations must be >= 1");
  require(options.disturbance_order >= 0, "alg3.2: disturbance_order must be >= 0 (0: no reduction)");
  const Vector scaling_point = scalingPointIn(problem.state_constraints, options.scaling_point, "alg3.2");

  SafeSetResult result;
  result.method = "alg3.2";
  Bookkeeping book{result};
  Zonotope fixed = Zonotope::point(scaling_point);  // line 1
  ScaledAttempt found;
  int iteration = 0;
  while (!found.feasible) {  // lines 3-9
    if (iteration == options.max_iterations)
      throw Error(ErrorCode::Infeasible, "alg3.2: (3.16) stayed infeasible for " + std::to_string(iteration) +
                                             " updates of G_fixed (raise order or steps, or move the scaling point)");
    ++iteration;
    fixed = directionsFromExpansion(problem, fixed, scaling_point, options, book);  // lines 4-6
    if (fixed.numGenerators() == 0)
      throw Error(ErrorCode::Infeasible, "alg3.2: the reachable set of (3.17) is a point (no disturbance); "
                                         "no generator directions for (3.16)");
    found = solveScaled(problem, fixed.generators(), scaling_point, options, options.tolerances.constraint_backoff,
                        book);  // lines 7-8
    reportProgress(options.progress, "alg3.2: iteration " + std::to_string(iteration) + ": (3.16) " +
                                         (found.feasible ? "feasible, s_X = " + std::to_string(found.s_x) +
                                                               ", smallest generator " +
                                                               std::to_string(found.set.generators().colwise().norm().minCoeff())
                                                         : std::string(toString(found.info.status))));
  }

  result.values["iterations"] = iteration;
  result.values["order"] = static_cast<double>(options.order);
  result.notes["reduction"] = toString(options.reduction);
  const auto adopt = [&](const ScaledAttempt& a) {
    result.safe_set = a.set;
    result.controller = a.controller;
    result.controller.after = AfterSequence::Restart;
    result.disturbance_set = a.disturbance_set;
    result.return_step = options.steps;
    result.cost = a.s_x;
    result.solver.last = a.info;
    result.values["s_X"] = a.s_x;
    result.values["generators"] = static_cast<double>(a.set.numGenerators());
  };
  adopt(found);

  // The return (3.16d) is certified by (2.15) on G_fixed diag(s) with small s; the LP's
  // equality residuals, amplified by diag(s)^{-1}, can eat the backoff of the rows. If the
  // certificate fails, (3.16) is re-solved with a 10x and then 100x larger backoff.
  detail::certifyWithBackoffRetries(
      problem, result, nullptr, options.certify, options.tolerances.constraint_backoff, options.progress, "alg3.2",
      [](double backoff) { return "re-solving (3.16) with backoff " + std::to_string(backoff); },
      [&](double backoff) {
        const ScaledAttempt again = solveScaled(problem, fixed.generators(), scaling_point, options, backoff, book);
        if (again.feasible) adopt(again);
        return again.feasible;
      });
  detail::resolveAtVertexIfFlat(problem, result, options.lp, options.certify, options.progress, "alg3.2",
                                [&](const LpOptions& lp) {
                                  SmallDisturbanceFeedbackOptions vertex = options;
                                  vertex.lp = lp;
                                  const ScaledAttempt again = solveScaled(problem, fixed.generators(), scaling_point,
                                                                          vertex, result.values["backoff"], book);
                                  if (again.feasible) adopt(again);
                                  return again.feasible;
                                });
  result.timing.total_seconds = start.seconds();
  if (!result.certificate.holds)
    throw Error(ErrorCode::NotCertified, "alg3.2: the safe set failed its certificate: " + result.certificate.summary);
  return result;
}

}  // namespace safeset
