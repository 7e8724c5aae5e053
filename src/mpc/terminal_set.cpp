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
  require(std::isfinite(options.generator_order) && options.generator_order >= 1.0,
          "output-feedback terminal set: generator_order must be finite and >= 1");
  out.problem.estimation_error = errors.bound;  // E(t_k) ⊆ (1 + β*) E_∞ for every k >= N
  const Zonotope& E = errors.bound;
  if (options.error_order > 0.0 &&
      static_cast<double>(E.numGenerators()) > options.error_order * static_cast<double>(E.dim()))
    out.problem.estimation_error = reduce(E, options.error_order, options.error_reduction);
  out.small = smallStateFeedback(out.problem, options.small);
  out.scaled = scaledStateFeedback(out.problem, out.small, options.scaled);
  if (options.method == TerminalSetMethod::Large) {
    // (3.22) with S_safe = S*_Kx̂(t_N) (Sec. 4.5.1), output feedback (Sec. 4.3.3).
    LargeSafeSetOptions large = options.large;
    large.controller = ControllerKind::StateFeedback;
    if (large.fixed_generators.size() == 0)
      large.fixed_generators =
          reduce(out.scaled.safe_set, options.generator_order, ReductionMethod::Pca).withoutZeroGenerators().generators();
    // Sec. 4.3.3 point 2: Z*_x̂ = Z_x ⊕ (−box(E)) with the box's columns at scale 1, so that the
    // terminal constraint (4.16) covers the −E of the estimate by matched columns (box(E) ⊇ E by
    // (2.15) with row sums 1) and the scaled columns G_fixed diag(s) hold the state's tube.
    if (large.unit_generators.size() == 0)
      large.unit_generators =
          -reduce(out.problem.estimation_error, 1.0, ReductionMethod::Box).withoutZeroGenerators().generators();
    out.large = largeTerminal(out.problem, out.scaled, large);
  }
  return out;
}

}  // namespace safeset
