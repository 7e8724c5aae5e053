#include "safeset/jobs/filter_job.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/jobs/identify_job.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/reach/simulation.hpp"

namespace safeset {
namespace {

Vector uniformIn(const Interval& box, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Vector v(box.dim());
  for (Index i = 0; i < v.size(); ++i) v[i] = box.lower()[i] + (box.upper()[i] - box.lower()[i]) * unit(rng);
  return v;
}

// A point of W = <c, G> with parameters uniform in [-1, 1]^p (uniform in W for boxes).
Vector uniformIn(const Zonotope& w, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vector lambda(w.numGenerators());
  for (Index i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);
  return w.center() + w.generators() * lambda;
}

// Sec. 5.5: N samples with x uniform in X, u uniform in U, w uniform in W of the true plant
// (for the ODE plant of Sec. 5.5.3 x(t_{k+1}) is integrated, as the dissertation's ode45).
TransitionData trainingData(const FilterSpec& f, int samples, std::mt19937_64& rng) {
  const Index nx = f.plant.nx(), nu = f.plant.nu();
  TransitionData data{Matrix(nx, samples), Matrix(nu, samples), Matrix(nx, samples)};
  for (int k = 0; k < samples; ++k) {
    data.x.col(k) = uniformIn(f.state_box, rng);
    data.u.col(k) = uniformIn(f.input_box, rng);
    data.x_next.col(k) = f.nextState(data.x.col(k), data.u.col(k), uniformIn(f.disturbance, rng));
  }
  return data;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

// Training data, identification and design, drawing from `rng` (the run goes on with it).
FilterJobResult designWithStream(const ProblemSpec& spec, const FilterJobOptions& options, std::mt19937_64& rng) {
  require(options.steps >= 0, "filter: --steps must be >= 1");
  const FilterSpec f = parseFilterSpec(spec);
  const Index nx = f.plant.nx(), nu = f.plant.nu();
  FilterJobResult r;
  r.steps = options.steps > 0 ? options.steps : f.steps;
  r.seed = options.seed;
  r.update = f.update;
  r.plant = f.nonlinear_plant ? f.nonlinear_plant->kind() + " (dopri5)"
            : spec.system.time == TimeDomain::Continuous ? "continuous-time (sampled exactly)"
                                                         : "discrete-time";

  TransitionData data;
  if (options.data) {
    data = *options.data;
    require(data.nx() == nx && data.nu() == nu, "filter: the training data have n_x = " + std::to_string(data.nx()) +
                                                    ", n_u = " + std::to_string(data.nu()) + ", the plant has " +
                                                    std::to_string(nx) + ", " + std::to_string(nu));
    r.training_source = options.data_source.empty() ? "data" : options.data_source;
  } else {
    require(f.training_samples > 0, sourcePrefixed(spec, "filter: give training.samples or --data"));
    data = trainingData(f, f.training_samples, rng);
    r.training_source = "uniform";
  }
  r.training_samples = data.numSamples();

  const Stopwatch identify_clock;
  IdentificationOptions identification;
  identification.method = IdentificationMethod::Box;  // (5.6): Sec. 5.4.4 updates a box
  r.model = identifyModel(data, identification);
  r.identify_seconds = identify_clock.seconds();

  const LinearSystem identified{TimeDomain::Discrete, r.model.A_D, r.model.B_D, Matrix::Identity(nx, nx), f.plant.dt};
  SafeSetProblem& problem = r.initial.problem;
  problem.model = discretize(identified, r.model.W);
  problem.state_constraints = f.state_box.toPolytope();
  problem.input_constraints = f.input_box.toPolytope();
  problem.K = spec.feedback.K ? *spec.feedback.K : resolveFeedback(spec, problem.model);
  require(problem.K.rows() == nu && problem.K.cols() == nx, "filter: K must be n_u x n_x");
  const double rho = spectralRadius(problem.model.A_D + problem.model.B_D * problem.K);
  require(rho < 1.0, "filter: K does not stabilise the identified model (spectral radius of A^ + B^ K = " +
                         number(rho) + " >= 1; Sec. 5.3 needs a stabilisable (A^_D, B^_D): more data or another K)");
  if (options.progress)
    options.progress("identified (5.6) from " + std::to_string(r.training_samples) + " samples (" +
                     number(r.identify_seconds * 1e3) + " ms)");

  const Stopwatch design_clock;
  FilterDesignOptions design = f.design;
  design.fixed_generators = generatorsFromRule(f.generators, nx);
  if (f.generators_in_state_units)  // 1ᵀs in units of X: a rate of ±π/2 and a roll of ±π/12 weigh alike
    design.fixed_generators = (0.5 * (f.state_box.upper() - f.state_box.lower())).asDiagonal() * design.fixed_generators;
  design.progress = options.progress;
  // The box updates re-solve the design's final (3.20) for other boxes: keep it (filter_design.hpp).
  if (r.update.rule == UpdateRule::Box) design.warm_start = std::make_shared<ZeroTerminalProgramCache>();
  r.initial.design = designSafetyFilter(problem, design);
  r.design_seconds = design_clock.seconds();
  if (options.progress)
    options.progress("design: k_x0 = " + std::to_string(r.initial.design.steps) + ", " +
                     std::to_string(r.initial.design.fixed_generators.cols()) + " of " +
                     std::to_string(design.fixed_generators.cols()) + " directions kept (" +
                     number(r.design_seconds) + " s)");
  r.update.design = design;
  r.update.design.progress = nullptr;
  return r;
}

}  // namespace

FilterJobResult designFilterJob(const ProblemSpec& spec, const FilterJobOptions& options) {
  std::mt19937_64 rng(options.seed);
  return designWithStream(spec, options, rng);
}

FilterJobResult runFilterJob(const ProblemSpec& spec, const FilterJobOptions& options) {
  const Stopwatch total;
  std::mt19937_64 rng(options.seed);
  FilterJobResult r = designWithStream(spec, options, rng);
  const FilterSpec f = parseFilterSpec(spec);
  if (!f.uniform_desired) {  // the spec checked k <= filter.steps; --steps may go further
    for (int k = 0; k <= r.steps; ++k)
      require(f.input_box.toPolytope().contains(f.desiredAt(k)),
              sourcePrefixed(spec, "filter.desired: the desired input leaves U at k = " + std::to_string(k)));
  }
  UpdatingSafetyFilter filter(r.initial, r.update);
  filter.reset(f.initial_input);
  const HPolytope& X = r.initial.problem.state_constraints;
  const HPolytope& U = r.initial.problem.input_constraints;
  auto desiredAt = [&](int k) { return f.uniform_desired ? uniformIn(f.input_box, rng) : f.desiredAt(k); };
  Vector x = f.initial_state;
  Vector desired_now = desiredAt(0);
  std::vector<double> step_seconds;
  step_seconds.reserve(static_cast<size_t>(r.steps));
  for (int k = 0; k < r.steps; ++k) {
    const Vector desired_next = desiredAt(k + 1);
    const Stopwatch step_clock;
    const UpdatingFilterStep s = filter.step(x, desired_next);
    step_seconds.push_back(step_clock.seconds() - s.waited_seconds);  // the simulated clock's wait is not filter time
    if (s.backup) {
      if (r.backup_periods.empty() || r.backup_periods.back().last != k - 1 ||
          r.backup_periods.back().updating != s.updating)
        r.backup_periods.push_back(BackupPeriod{k, k, s.updating});
      else
        r.backup_periods.back().last = k;
    }
    if (options.record) {
      r.states.push_back(x);
      r.desired.push_back(desired_now);
      r.applied.push_back(s.input);
    }
    const bool input_violated = testRows(U, s.input).violated;
    x = f.nextState(x, s.input, uniformIn(f.disturbance, rng));
    const bool state_violated = testRows(X, x).violated;
    r.input_violations += input_violated ? 1 : 0;
    r.state_violations += state_violated ? 1 : 0;
    if ((input_violated || state_violated) && r.violation_steps.size() < 100) r.violation_steps.push_back(k);
    desired_now = desired_next;
    if (options.progress && (k + 1) % 10000 == 0)
      options.progress(std::to_string(k + 1) + " of " + std::to_string(r.steps) + " steps, " +
                       std::to_string(filter.counts().updates) + " updates");
  }
  r.counts = filter.counts();
  r.updates = filter.updates();
  std::vector<double> update_seconds;
  for (const UpdateRecord& u : r.updates) update_seconds.push_back(u.seconds);
  r.update_seconds = timeStats(std::move(update_seconds));
  r.filter_step = timeStats(std::move(step_seconds));
  r.total_seconds = total.seconds();
  return r;
}

}  // namespace safeset
