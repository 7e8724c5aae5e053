// The feedback gain and the safe-set problem of a spec.
#include "safeset/formats/spec_problem.hpp"

#include "safeset/core/error.hpp"
#include "safeset/reach/lqr.hpp"

namespace safeset {

std::string sourcePrefixed(const ProblemSpec& spec, const std::string& message) {
  return spec.source.empty() ? message : spec.source + ": " + message;
}

Matrix resolveFeedback(const ProblemSpec& spec, const SampledModel& model) {
  if (spec.feedback.K) return *spec.feedback.K;
  if (!spec.feedback.lqr) {
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec, "feedback: missing required section (the gain K of u = K x: add feedback: "
                                     "{lqr: {Q, R}} or {K: ..})"));
  }
  if (!isStabilizable(model.A_D, model.B_D)) {
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec, "feedback.lqr: the sampled pair (A_D, B_D) is not stabilizable, so no LQR gain "
                               "exists; give a gain feedback.K instead"));
  }
  try {
    return dlqr(model.A_D, model.B_D, spec.feedback.lqr->Q, spec.feedback.lqr->R);
  } catch (const Error& e) {
    throw Error(e.code(), sourcePrefixed(spec, std::string("feedback.lqr: ") + e.what()));
  }
}

SafeSetProblem makeSafeSetProblem(const ProblemSpec& spec, const DiscretizationOptions& discretization) {
  SampledModel model;
  try {
    model = discretize(spec.system, spec.disturbance, discretization);
  } catch (const Error& e) {
    throw Error(e.code(), sourcePrefixed(spec, e.what()));
  }
  return makeSafeSetProblem(spec, std::move(model));
}

SafeSetProblem makeSafeSetProblem(const ProblemSpec& spec, SampledModel model) {
  if (!spec.state_constraints) {
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec, "constraints.state: missing required field (needed by synth)"));
  }
  if (!spec.input_constraints) {
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec, "constraints.input: missing required field (needed by synth)"));
  }
  SafeSetProblem problem;
  problem.state_constraints = *spec.state_constraints;
  problem.input_constraints = *spec.input_constraints;
  problem.model = std::move(model);
  if (spec.feedback.K || spec.feedback.lqr) problem.K = resolveFeedback(spec, problem.model);
  return problem;
}

SampledModel sampledModelOfResult(const ProblemSpec& spec, const SynthResultFile& result,
                                  const DiscretizationOptions& options, const std::string& what) {
  DiscretizationOptions used = options;
  if (result.taylor_order) {
    if (result.time == TimeDomain::Continuous && options.taylor_order != 0 &&
        options.taylor_order != *result.taylor_order) {
      throw Error(ErrorCode::InvalidInput, "--taylor-order: " + what + " was computed with Taylor order " +
                                               std::to_string(*result.taylor_order) + ", not " +
                                               std::to_string(options.taylor_order) + " (omit the option)");
    }
    used.taylor_order = *result.taylor_order;
  }
  SampledModel model;
  try {
    model = discretize(spec.system, spec.disturbance, used);
  } catch (const Error& e) {
    throw Error(e.code(), sourcePrefixed(spec, e.what()));
  }
  requireResultOfModel(result, model, sourcePrefixed(spec, what));
  return model;
}

}  // namespace safeset
