#pragma once
/// Status and diagnostics every solver back-end returns with its answer.
#include <string>

#include "safeset/core/linalg.hpp"

namespace safeset {

enum class SolveStatus {
  Optimal,
  Infeasible,
  Unbounded,
  IterationLimit,
  TimeLimit,
  NumericalFailure,
};

[[nodiscard]] const char* toString(SolveStatus status);

/// Diagnostics of one solve. Residuals are recomputed by safeset on the unscaled data
/// (NOTES §6: a back-end may report success at an infeasible point).
struct SolveInfo {
  SolveStatus status = SolveStatus::NumericalFailure;
  std::string solver;               ///< e.g. "clp-barrier", "maxdet-ipm"
  std::string message;              ///< back-end message, one line
  int iterations = 0;
  double objective = 0.0;           ///< in the sense the caller posed (min or max)
  double max_primal_residual = 0.0; ///< max violation of rows and bounds at x
  double build_seconds = 0.0;       ///< time to assemble the back-end's data
  double solve_seconds = 0.0;       ///< time inside the back-end
  Index num_variables = 0;
  Index num_constraints = 0;
  Index num_nonzeros = 0;
  [[nodiscard]] bool optimal() const { return status == SolveStatus::Optimal; }
};

}  // namespace safeset
