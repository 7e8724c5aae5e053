#include "safeset/synthesis/small_rci.hpp"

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

/// The answer of (3.15) for one generator count m.
struct RciAttempt {
  bool feasible = false;
  SolveInfo info;
  double s_x = 0.0;
  Zonotope set;
  SafeSetController controller;
  Zonotope disturbance_set;
  double model_seconds = 0.0;
};

/// Builds and solves (3.15) with m free generators.
RciAttempt solveRci(const SafeSetProblem& problem, Index m, const Vector& scaling_point,
                    const SmallRciOptions& options, double backoff) {
  const Stopwatch start;
  const SampledModel& model = problem.model;
  const Index nx = model.nx();

  LinearProgram lp;
  InitialSetParameterization initial;
  initial.kind = InitialSetParameterization::Kind::FreeGenerators;
  initial.free_generator_count = m;
  ReachProgramOptions reach;
  reach.controller = ControllerKind::DisturbanceFeedback;
  reach.steps = 1;
  reach.disturbance_order = options.disturbance_order;
  ReachProgram program(lp, model, initial, reach);

  RciAttempt attempt;
  attempt.disturbance_set = program.disturbanceSet();
  const VariableMatrix next_center = program.center(1).middleRows(0, nx);
  const VariableMatrix next_generators = program.generators(1).middleRows(0, nx);
  const Index g_w = next_generators.cols - m;
  if (m < g_w) {
    // (3.15e) must match the g_w nonzero disturbance generators of G_x(t_1) with columns of
    // G_x(t_0): impossible with fewer than g_w columns.
    attempt.info.status = SolveStatus::Infeasible;
    attempt.info.message = "fewer generators than Π_x W~ has (" + std::to_string(g_w) + ")";
    attempt.model_seconds = start.seconds();
    return attempt;
  }

  const Index s_x = lp.addVariable(0.0, kInf, 1.0);  // (3.15a,b)
  const AffineZonotope initial_state = program.timePoint(0).project(0, nx);
  addScaledPolytopeContainmentRows(lp, initial_state, problem.state_constraints, scaling_point, s_x,
                                   backoff);  // (3.15c)

  // (3.15e) [c_x(t_1) G_x(t_1)] = [c_x(t_0) 0 G_x(t_0)]. G_x(t_1) = [propagated (m), Π_x W~ (g_w)]
  // (reach_program.hpp); the columns of a zonotope may be permuted freely and those of G_x(t_0)
  // are free variables, so the first g_w propagated columns are the zero block and the others
  // shift G_x(t_0) by g_w columns. The equality makes the return hold with zero margin, which
  // the a-posteriori (2.15) check cannot confirm within LP residuals; the copied columns are
  // therefore contracted by (1 - backoff): Π_x R~(t_1) = <c, (1 - backoff) [0 G_x(t_0)]> ⊆ Z.
  const VariableMatrix& center = program.initialCenter();
  const VariableMatrix& generators = program.initialGenerators();
  for (Index i = 0; i < nx; ++i) lp.addRow({{next_center(i, 0), 1.0}, {center(i, 0), -1.0}}, 0.0, 0.0);
  for (Index j = 0; j < m + g_w; ++j) {
    for (Index i = 0; i < nx; ++i) {
      if (j < g_w)
        lp.addRow({{next_generators(i, j), 1.0}}, 0.0, 0.0);
      else
        lp.addRow({{next_generators(i, j), 1.0}, {generators(i, j - g_w), -(1.0 - backoff)}}, 0.0, 0.0);
    }
  }
  program.constrainIntervals(problem.state_constraints, problem.input_constraints, backoff);  // (3.15f,g)
  attempt.model_seconds = start.seconds();

  const LpSolution sol = detail::solveLpWithFallback(lp, options.lp);
  attempt.info = sol.info;
  if (sol.info.status == SolveStatus::Infeasible) return attempt;
  if (!sol.info.optimal())
    throw Error(ErrorCode::SolverFailure, "cop3.15: LP with " + std::to_string(m) + " generators ended with " +
                                              toString(sol.info.status) + ": " + sol.info.message);
  attempt.feasible = true;
  attempt.s_x = sol.x(s_x);
  attempt.set = program.initialSetAt(sol.x);
  attempt.controller = program.controllerAt(sol.x);
  return attempt;
}

}  // namespace

SafeSetResult smallRci(const SafeSetProblem& problem, const SmallRciOptions& options) {
  const Stopwatch start;
  requireProblemShape(problem, "cop3.15", false);
  require(options.generators >= 0, "cop3.15: generators must be >= 0");
  require(options.min_generators >= 1 && options.max_generators >= options.min_generators,
          "cop3.15: need 1 <= min_generators <= max_generators");
  require(options.disturbance_order >= 0, "cop3.15: disturbance_order must be >= 0 (0: no reduction)");
  const Vector scaling_point = scalingPointIn(problem.state_constraints, options.scaling_point, "cop3.15");

  SafeSetResult result;
  result.method = "cop3.15";
  const auto attempt_with = [&](Index m, double backoff, const SmallRciOptions& with) {
    RciAttempt a = solveRci(problem, m, scaling_point, with, backoff);
    result.timing.model_seconds += a.model_seconds;
    result.timing.solve_seconds += a.info.solve_seconds + a.info.build_seconds;
    if (a.info.num_variables > 0) {
      ++result.solver.programs;
      result.solver.iterations += a.info.iterations;
    }
    if (a.feasible)
      result.solver.max_primal_residual = std::max(result.solver.max_primal_residual, a.info.max_primal_residual);
    reportProgress(options.progress, "cop3.15: gen = " + std::to_string(m) + ": " +
                                         (a.feasible ? "feasible, s_X = " + std::to_string(a.s_x)
                                                     : std::string(toString(a.info.status))));
    return a;
  };
  const auto attempt = [&](Index m, double backoff) { return attempt_with(m, backoff, options); };

  std::optional<RciAttempt> best;
  Index best_m = 0;
  if (options.generators > 0) {
    RciAttempt a = attempt(options.generators, options.tolerances.constraint_backoff);
    if (!a.feasible)
      throw Error(ErrorCode::Infeasible, "cop3.15: infeasible with " + std::to_string(options.generators) +
                                             " generators (raise generators or move the scaling point)");
    best = std::move(a);
    best_m = options.generators;
  } else {
    // Prop. 3.10: feasibility is monotone in m, so double until feasible, then bisect.
    Index infeasible = options.min_generators - 1;  // largest m known infeasible
    Index m = options.min_generators;
    while (!best) {
      RciAttempt a = attempt(m, options.tolerances.constraint_backoff);
      if (a.feasible) {
        best = std::move(a);
        best_m = m;
      } else {
        infeasible = m;
        if (m == options.max_generators)
          throw Error(ErrorCode::Infeasible, "cop3.15: infeasible for every generator count up to " +
                                                 std::to_string(options.max_generators) +
                                                 " (raise max_generators or move the scaling point)");
        m = std::min(2 * m, options.max_generators);
      }
    }
    while (best_m - infeasible > 1) {
      const Index mid = infeasible + (best_m - infeasible) / 2;
      RciAttempt a = attempt(mid, options.tolerances.constraint_backoff);
      if (a.feasible) {
        best = std::move(a);
        best_m = mid;
      } else {
        infeasible = mid;
      }
    }
  }

  const auto adopt = [&](const RciAttempt& a) {
    result.safe_set = a.set;
    result.controller = a.controller;
    result.controller.after = AfterSequence::Restart;
    result.disturbance_set = a.disturbance_set;
    result.return_step = 1;
    result.cost = a.s_x;
    result.solver.last = a.info;
    result.values["s_X"] = a.s_x;
  };
  adopt(*best);
  result.values["generators"] = static_cast<double>(best_m);

  // A certificate lost to LP residuals (rows met only within the solver's tolerance) is
  // recovered by re-solving with a 10x and then 100x larger backoff; a (2.15) LP of the
  // certificate that the back-end cannot solve accurately (large, degenerate: the return is a
  // column permutation) counts as a failed certificate.
  detail::certifyWithBackoffRetries(
      problem, result, nullptr, options.certify, options.tolerances.constraint_backoff, options.progress, "cop3.15",
      [](double backoff) { return "re-solving with backoff " + std::to_string(backoff); },
      [&](double backoff) {
        const RciAttempt again = attempt(best_m, backoff);
        if (again.feasible) adopt(again);
        return again.feasible;
      });
  detail::resolveAtVertexIfFlat(problem, result, options.lp, options.certify, options.progress, "cop3.15",
                                [&](const LpOptions& lp) {
                                  SmallRciOptions vertex = options;
                                  vertex.lp = lp;
                                  const RciAttempt again = attempt_with(best_m, result.values["backoff"], vertex);
                                  if (again.feasible) adopt(again);
                                  return again.feasible;
                                });
  result.timing.total_seconds = start.seconds();
  if (!result.certificate.holds)
    throw Error(ErrorCode::NotCertified, "cop3.15: the RCI set with " + std::to_string(best_m) +
                                             " generators failed its certificate: " + result.certificate.summary);
  return result;
}

}  // namespace safeset
