#include "safeset/mpc/terminal_set.hpp"

namespace safeset {

OutputFeedbackTerminal outputFeedbackTerminalSet(const SampledModel& model, const HPolytope& X, const HPolytope& U,
                                                 const Matrix& K, const ErrorSets& errors,
                                                 const OutputFeedbackTerminalOptions& options) {
  OutputFeedbackTerminal out;
  out.problem.model = model;
  out.problem.state_constraints = X;
  out.problem.input_constraints = U;
  out.problem.K = K;
  out.problem.estimation_error = errors.bound;  // E(t_k) ⊆ (1 + β*) E_∞ for every k >= N
  out.small = smallStateFeedback(out.problem, options.small);
  out.scaled = scaledStateFeedback(out.problem, out.small, options.scaled);
  return out;
}

}  // namespace safeset
