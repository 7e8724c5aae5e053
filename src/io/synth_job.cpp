// The `safeset synth` job: model, problem, dispatch to the synthesis methods (nested specs
// first), certificate gate.
#include "safeset/io/synth_job.hpp"

#include <chrono>
#include <cmath>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/io/reach_job.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/disturbance_feedback_safe_set.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "safeset/synthesis/invariant_baselines.hpp"
#include "safeset/synthesis/large_safe_set.hpp"
#include "safeset/synthesis/safe_set_scaling.hpp"
#include "safeset/synthesis/small_rci_set.hpp"
#include "safeset/synthesis/small_safe_set.hpp"

namespace safeset {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string prefixed(const ProblemSpec& spec, const std::string& message) {
  return spec.source.empty() ? message : spec.source + ": " + message;
}

struct Context {
  const ProblemSpec& spec;
  const SafeSetProblem& problem;
  const ProgressSink& progress;
};

bool usesStateFeedback(const SynthesisSpec& s) {
  if (s.method == "alg3.1" || s.method == "alg3.3" || s.method == "cop3.20" || s.method == "alg2.1") return true;
  return (s.method == "cop3.22" || s.method == "cop3.23") && s.controller == ControllerKind::StateFeedback;
}

/// The methods prefix their lines with their id; nested ones also get their field path.
ProgressSink prefixedSink(const Context& ctx, const SynthesisSpec& s) {
  if (!ctx.progress || s.path == "synthesis") return ctx.progress;
  const std::string prefix = s.path + ": ";
  const ProgressSink& sink = ctx.progress;
  return [sink, prefix](const std::string& line) { sink(prefix + line); };
}

/// A result read from a file, checked against the problem it is used in.
SafeSetResult resultFromFile(const Context& ctx, const std::string& file, const std::string& field) {
  SynthResultFile read = readSynthResultFile(file);
  const SampledModel& model = ctx.problem.model;
  const auto differs = [](const Matrix& a, const Matrix& b) {
    return a.rows() != b.rows() || a.cols() != b.cols() ||
           (a - b).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + b.cwiseAbs().maxCoeff());
  };
  if (differs(read.A_D, model.A_D) || differs(read.B_D, model.B_D)) {
    throw Error(ErrorCode::InvalidInput, prefixed(ctx.spec, field + ": " + file +
                                                                 " was computed for another system (its A_D, B_D differ "
                                                                 "from this spec's sampled model)"));
  }
  return std::move(read.result);
}

void requireCertified(const SafeSetResult& result, const SynthesisSpec& s) {
  if (!result.certificate.holds) {
    throw Error(ErrorCode::NotCertified, s.path + " (" + s.method + "): the certificate of the computed set fails: " +
                                             result.certificate.summary);
  }
}

SafeSetResult runMethod(const SynthesisSpec& s, const Context& ctx, std::shared_ptr<const SafeSetResult>* recurrent);

/// `small:` of alg3.3 / cop3.20: nested section, file, or the default Alg. 3.1 with ε = 0.01.
SafeSetResult resolveSmall(const SynthesisSpec& s, const Context& ctx) {
  if (s.small_file) return resultFromFile(ctx, *s.small_file, s.path + ".small.file");
  if (s.small) return runMethod(*s.small, ctx, nullptr);
  SynthesisSpec fallback;
  fallback.method = "alg3.1";
  fallback.path = s.path + ".small";
  fallback.epsilon = 0.01;
  return runMethod(fallback, ctx, nullptr);
}

SafeSetResult resolveTerminal(const SynthesisSpec& s, const Context& ctx) {
  if (s.terminal_file) return resultFromFile(ctx, *s.terminal_file, s.path + ".terminal.file");
  return runMethod(*s.terminal, ctx, nullptr);
}

Matrix reducedGenerators(const Zonotope& set, const std::optional<double>& order) {
  const Zonotope z = order ? reduce(set, *order, ReductionMethod::Pca) : set;
  return z.withoutZeroGenerators().generators();
}

Matrix resolveGenerators(const GeneratorSpec& g, const Context& ctx, const SafeSetResult* nested,
                         const std::string& path) {
  const Index nx = ctx.problem.model.nx();
  Matrix G;
  switch (g.kind) {
    case GeneratorSpec::Kind::Explicit:
      G = g.explicit_generators;
      break;
    case GeneratorSpec::Kind::HalfCircle:
      G = halfCircleGenerators(g.count);
      break;
    case GeneratorSpec::Kind::HalfSphere:
      G = halfSphereGenerators(nx, g.count, g.seed);
      break;
    case GeneratorSpec::Kind::Identity:
      G = Matrix::Identity(nx, nx);
      break;
    case GeneratorSpec::Kind::FromNested:
      if (nested == nullptr) throw Error(ErrorCode::Internal, path + ": nested result missing");
      G = reducedGenerators(nested->safe_set, g.order);
      break;
    case GeneratorSpec::Kind::FromFile:
      G = reducedGenerators(resultFromFile(ctx, g.file, path + ".file").safe_set, g.order);
      break;
  }
  if (G.cols() == 0) {
    throw Error(ErrorCode::InvalidInput, prefixed(ctx.spec, path + ": the generator matrix is empty"));
  }
  return G;
}

LargeSafeSetOptions largeOptions(const SynthesisSpec& s, const Context& ctx, const SafeSetResult* nested) {
  LargeSafeSetOptions o;
  o.controller = s.controller;
  o.steps = s.steps;
  o.auto_steps = s.auto_steps;
  if (s.cost_tolerance) o.cost_tolerance = *s.cost_tolerance;
  if (s.max_steps) o.max_steps = *s.max_steps;
  o.cost = s.cost;
  o.fixed_generators = resolveGenerators(*s.generators, ctx, nested, s.path + ".generators");
  o.disturbance_order = s.disturbance_order;
  o.max_disturbance_generators = s.max_disturbance_generators;
  o.certify.max_disturbance_generators = s.max_disturbance_generators;
  o.sampling_times_only = s.sampling_times_only;
  o.progress = prefixedSink(ctx, s);
  return o;
}

SafeSetResult runMethod(const SynthesisSpec& s, const Context& ctx, std::shared_ptr<const SafeSetResult>* recurrent) {
  const SafeSetProblem& problem = ctx.problem;
  if (usesStateFeedback(s) && problem.K.size() == 0) {
    throw Error(ErrorCode::InvalidInput,
                prefixed(ctx.spec, "feedback: missing required section (" + s.path + ": method " + s.method +
                                       " needs the gain K of u = K x; add feedback: {lqr: {Q, R}} or {K: ..})"));
  }
  const ProgressSink progress = prefixedSink(ctx, s);
  reportProgress(progress, s.method + ": started");
  SafeSetResult result;
  if (s.method == "alg3.1") {
    SmallSafeSetOptions o;
    if (s.epsilon) o.epsilon = *s.epsilon;
    if (s.max_steps) o.max_steps = *s.max_steps;
    if (!s.reduction.empty()) o.reduction_methods = s.reduction;
    o.max_disturbance_generators = s.max_disturbance_generators;
    o.certify.max_disturbance_generators = s.max_disturbance_generators;
    o.progress = progress;
    result = smallSafeSetStateFeedback(problem, o);
  } else if (s.method == "cop3.15") {
    SmallRciOptions o;
    o.generators = s.generator_count;
    if (s.max_generators) o.max_generators = *s.max_generators;
    o.scaling_point = s.scaling_point;
    o.disturbance_order = s.disturbance_order;
    o.progress = progress;
    result = smallRciSet(problem, o);
  } else if (s.method == "alg3.2") {
    DisturbanceFeedbackSafeSetOptions o;
    o.order = s.order;
    o.steps = s.steps;
    o.scaling_point = s.scaling_point;
    if (!s.reduction.empty()) o.reduction = s.reduction.front();
    if (s.max_iterations) o.max_iterations = *s.max_iterations;
    o.disturbance_order = s.disturbance_order;
    o.progress = progress;
    result = smallSafeSetDisturbanceFeedback(problem, o);
  } else if (s.method == "alg3.3") {
    const SafeSetResult small = resolveSmall(s, ctx);
    SafeSetScalingOptions o;
    if (s.epsilon) o.epsilon = *s.epsilon;
    o.max_disturbance_generators = s.max_disturbance_generators;
    o.certify.max_disturbance_generators = s.max_disturbance_generators;
    o.progress = progress;
    result = scaleSafeSet(problem, small, o);
  } else if (s.method == "cop3.20") {
    auto small = std::make_shared<const SafeSetResult>(resolveSmall(s, ctx));
    result = largeSafeSetZeroTerminal(problem, *small, largeOptions(s, ctx, small.get()));
    if (recurrent != nullptr) *recurrent = small;
  } else if (s.method == "cop3.22") {
    const SafeSetResult terminal = resolveTerminal(s, ctx);
    result = largeSafeSetIntoTerminal(problem, terminal, largeOptions(s, ctx, &terminal));
  } else if (s.method == "cop3.23") {
    result = largeSafeSetSelfReturning(problem, largeOptions(s, ctx, nullptr));
  } else if (s.method == "alg2.1") {
    RpiOuterOptions o;
    if (s.epsilon) o.epsilon = *s.epsilon;
    if (s.max_iterations) o.max_iterations = *s.max_iterations;
    o.progress = progress;
    result = rpiOuterApproximation(problem, o);
  } else if (s.method == "alg2.2") {
    throw Error(ErrorCode::InvalidInput,
                prefixed(ctx.spec, s.path + ": alg2.2 gives a polytope without an explicit controller; it cannot be "
                                            "nested in another method"));
  } else {
    throw Error(ErrorCode::Internal, s.path + ": no dispatch for method " + s.method);
  }
  requireCertified(result, s);
  reportProgress(progress, s.method + ": certificate: " + result.certificate.summary);
  return result;
}

}  // namespace

SafeSetProblem makeSafeSetProblem(const ProblemSpec& spec, const DiscretizationOptions& discretization) {
  if (!spec.state_constraints) {
    throw Error(ErrorCode::InvalidInput, prefixed(spec, "constraints.state: missing required field (needed by synth)"));
  }
  if (!spec.input_constraints) {
    throw Error(ErrorCode::InvalidInput, prefixed(spec, "constraints.input: missing required field (needed by synth)"));
  }
  SafeSetProblem problem;
  problem.state_constraints = *spec.state_constraints;
  problem.input_constraints = *spec.input_constraints;
  try {
    problem.model = discretize(spec.system, spec.disturbance, discretization);
  } catch (const Error& e) {
    throw Error(e.code(), prefixed(spec, e.what()));
  }
  if (spec.feedback.K || spec.feedback.lqr) problem.K = resolveFeedback(spec, problem.model);
  return problem;
}

SynthJobResult computeSynthJob(const ProblemSpec& spec, const SynthJobOptions& options) {
  const auto start = Clock::now();
  SynthJobResult job;
  job.synthesis = parseSynthesisSection(spec);
  auto t = Clock::now();
  job.problem = makeSafeSetProblem(spec, options.discretization);
  SafeSetProblem& problem = job.problem;
  job.K_from_lqr = spec.feedback.lqr.has_value() && !spec.feedback.K.has_value();
  job.discretize_seconds = secondsSince(t);

  const Context ctx{spec, problem, options.progress};
  const SynthesisSpec& s = job.synthesis;
  if (s.method == "alg2.2") {
    RciInnerOptions o;
    if (s.epsilon) o.epsilon = *s.epsilon;
    if (s.max_iterations) o.max_iterations = *s.max_iterations;
    o.progress = prefixedSink(ctx, s);
    reportProgress(o.progress, "alg2.2: started");
    job.rci = rciInnerApproximation(problem, o);
    if (!job.rci->certified) {
      throw Error(ErrorCode::NotCertified,
                  "synthesis (alg2.2): the RCI condition fails at a vertex of the computed polytope");
    }
  } else {
    job.result = runMethod(s, ctx, &job.recurrent);
  }
  job.total_seconds = secondsSince(start);
  return job;
}

}  // namespace safeset
