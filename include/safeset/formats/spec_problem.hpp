#pragma once
/// What a spec describes, beyond its fields: the feedback gain K and the safe-set problem
/// (sampled model, X, U, K) that synth, simulate, plot, the benchmarks and the table report
/// all derive the same way.
#include <string>

#include "safeset/formats/spec.hpp"
#include "safeset/formats/synth_result.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

/// "<spec.source>: <message>", or the message alone for a spec without a source name.
[[nodiscard]] std::string sourcePrefixed(const ProblemSpec& spec, const std::string& message);

/// K = feedback.K, or dlqr(A_D, B_D, Q, R) of the sampled pair. InvalidInput (naming
/// feedback.lqr) if (A_D, B_D) is not stabilizable or the weights are rejected.
[[nodiscard]] Matrix resolveFeedback(const ProblemSpec& spec, const SampledModel& model);

/// The SafeSetProblem of a spec: the sampled model (discretize), X and U (required:
/// InvalidInput naming constraints.state / constraints.input otherwise) and K from the feedback
/// section if it has one (resolveFeedback; empty otherwise). Used by synth, benchmarks and the
/// table report, so all of them solve the same problem.
[[nodiscard]] SafeSetProblem makeSafeSetProblem(const ProblemSpec& spec,
                                                const DiscretizationOptions& discretization = {});
/// The same with a model already computed (e.g. sampledModelOfResult).
[[nodiscard]] SafeSetProblem makeSafeSetProblem(const ProblemSpec& spec, SampledModel model);

/// The sampled model of `spec` that `result` was computed for: discretised with the result's
/// Taylor order (options.taylor_order = 0 takes it; another value must equal it, InvalidInput
/// naming --taylor-order otherwise; files without a recorded order use options as given),
/// then checked by requireResultOfModel. `what` names the result file in messages.
[[nodiscard]] SampledModel sampledModelOfResult(const ProblemSpec& spec, const SynthResultFile& result,
                                                const DiscretizationOptions& options, const std::string& what);

}  // namespace safeset
