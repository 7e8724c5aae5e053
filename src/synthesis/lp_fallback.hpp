#pragma once
/// Internal helper of the synthesis programs: an LP answer that failed safeset's acceptance
/// test (NumericalFailure; Clp's barrier without crossover and large degenerate programs do
/// this occasionally) is retried with the primal, then the dual simplex method (the primal
/// one is the faster of the two on these programs, docs/numerics.md §5.1) before the caller gives up.
#include "safeset/opt/lp_solver.hpp"

namespace safeset::detail {

inline LpSolution solveLpWithFallback(const LinearProgram& lp, const LpOptions& options) {
  LpSolution sol = solveLp(lp, options);
  double seconds = sol.info.solve_seconds + sol.info.build_seconds;
  int iterations = sol.info.iterations;
  for (LpAlgorithm fallback : {LpAlgorithm::PrimalSimplex, LpAlgorithm::DualSimplex}) {
    if (sol.info.status != SolveStatus::NumericalFailure || options.algorithm == fallback) continue;
    LpOptions retry = options;
    retry.algorithm = fallback;
    sol = solveLp(lp, retry);
    seconds += sol.info.solve_seconds + sol.info.build_seconds;
    iterations += sol.info.iterations;
  }
  sol.info.build_seconds = 0.0;
  sol.info.solve_seconds = seconds;  // every attempt counts
  sol.info.iterations = iterations;
  return sol;
}

}  // namespace safeset::detail
