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
/// (docs/numerics.md §6.2: a back-end may report success at an infeasible point).
struct SolveInfo {
  SolveStatus status = SolveStatus::NumericalFailure;
  std::string solver;               ///< e.g. "clp-barrier", "maxdet-ipm"
  std::string message;              ///< back-end message, one line
  int iterations = 0;
  double objective = 0.0;           ///< in the sense the caller posed (min or max)
  double max_primal_residual = 0.0; ///< max violation of rows and bounds at x
  /// Max violation of dual feasibility (multiplier of the wrong sign on an infinite bound),
  /// recomputed like the primal residual; 0 if the back-end gives no multipliers.
  double max_dual_residual = 0.0;
  /// |primal - dual objective| / (1 + |primal objective|); 0 if not available.
  double relative_gap = 0.0;
  double build_seconds = 0.0;       ///< time to assemble the back-end's data
  double solve_seconds = 0.0;       ///< time inside the back-end
  Index num_variables = 0;
  Index num_constraints = 0;
  Index num_nonzeros = 0;
  [[nodiscard]] bool optimal() const { return status == SolveStatus::Optimal; }
};

}  // namespace safeset
