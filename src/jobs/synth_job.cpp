// The `safeset synth` job: section -> problem -> registry run -> result.
#include "safeset/jobs/synth_job.hpp"

#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/spec_problem.hpp"

namespace safeset {

SynthJobResult computeSynthJob(const ProblemSpec& spec, const SynthJobOptions& options) {
  const Stopwatch total;
  SynthJobResult job;
  const SynthesisSpec section = parseSynthesisSection(spec);
  job.method = section.method;
  job.method_name = methodDescriptiveName(section.method);
  // Where X and U are guaranteed: the large safe sets may be asked for the sampling times only.
  const LargeSafeSetOptions* large = largeSafeSetOptions(section.options);
  job.sampling_times_only = large != nullptr && large->sampling_times_only;
  const Stopwatch discretize;
  job.problem = makeSafeSetProblem(spec, options.discretization);
  job.K_from_lqr = spec.feedback.lqr.has_value() && !spec.feedback.K.has_value();
  job.discretize_seconds = discretize.seconds();

  const MethodContext context(spec, job.problem, options.progress);
  MethodOutcome outcome = runSynthesisSection(section, context);
  job.result = std::move(outcome.result);
  job.recurrent = std::move(outcome.recurrent);
  job.rci = std::move(outcome.rci);
  job.total_seconds = total.seconds();
  return job;
}

}  // namespace safeset
