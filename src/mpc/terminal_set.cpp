#include "safeset/mpc/terminal_set.hpp"

#include <cmath>

#include "safeset/core/error.hpp"
#include "safeset/sets/reduce.hpp"

namespace safeset {

OutputFeedbackTerminal outputFeedbackTerminalSet(const SampledModel& model, const HPolytope& X, const HPolytope& U,
                                                 const Matrix& K, const ErrorSets& errors,
                                                 const OutputFeedbackTerminalOptions& options) {
  OutputFeedbackTerminal out;
  out.problem.model = model;
  out.problem.state_constraints = X;
  out.problem.input_constraints = U;
  out.problem.K = K;
  require(std::isfinite(options.error_order) && options.error_order >= 0.0,
          "output-feedback terminal set: error_order must be finite and >= 0");
  out.problem.estimation_error = errors.bound;  // E(t_k) ⊆ (1 + β*) E_∞ for every k >= N
  const Zonotope& E = errors.bound;
  if (options.error_order > 0.0 &&
      static_cast<double>(E.numGenerators()) > options.error_order * static_cast<double>(E.dim()))
    out.problem.estimation_error = reduce(E, options.error_order, options.error_reduction);
  out.small = smallStateFeedback(out.problem, options.small);
  out.scaled = scaledStateFeedback(out.problem, out.small, options.scaled);
  return out;
}

}  // namespace safeset
