#pragma once
/// The `safeset synth` job: parses the `synthesis:` section through the method registry
/// (jobs/synthesis_methods.hpp; keys of every method in docs/methods.md), builds the problem
/// of the spec (formats/spec_problem.hpp), runs nested sections first, then the method, and
/// hands back only certified results. The result file: formats/synth_result.hpp.
///
/// Section format (docs/spec.md "synthesis"):
///   method: <id> | <descriptive name>     (the registry's rows; `safeset synth --list-methods`)
///   steps: k | auto          cost: sum | geomean | logdet | box
///   controller: state_feedback | disturbance_feedback
///   generators: [[..], ..] | {rule: half_circle, count: n} | {rule: half_sphere, count: n, seed: s}
///             | {rule: identity} | {from: small | terminal, order: o} | {file: result.json, order: o}
///   constraints_at: continuous | sampling
///   small: {<a nested section>} | {file: result.json}    terminal: (the same)
/// Relative file names are resolved against the directory of the spec file.
#include "safeset/core/progress.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/formats/synth_result.hpp"
#include "safeset/jobs/synthesis_methods.hpp"
#include "safeset/reach/sampled_model.hpp"

namespace safeset {

struct SynthJobOptions {
  DiscretizationOptions discretization;
  ProgressSink progress;  ///< one line per event, prefixed by the method id
};

/// Runs the job: discretizes the model, resolves K (feedback section; required by the
/// state-feedback methods), X and U (required), runs nested specs first, then the method.
/// Throws NotCertified if the certificate of the returned set does not hold (never returns an
/// uncertified set), Infeasible / SolverFailure / InvalidInput as the methods do.
[[nodiscard]] SynthJobResult computeSynthJob(const ProblemSpec& spec, const SynthJobOptions& options);

}  // namespace safeset
