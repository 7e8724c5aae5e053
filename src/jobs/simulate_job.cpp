#include "safeset/jobs/simulate_job.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "safeset/control/safe_set_controller.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/reach/simulation.hpp"

namespace safeset {

SimulateJobReport runSimulateJob(const ProblemSpec& spec, const SynthResultFile& file,
                                 const SimulateJobOptions& options) {
  const Stopwatch start;
  require(options.runs >= 1 && options.runs <= 10000000, "runs: must be between 1 and 10000000");
  require(options.steps >= 1 && options.steps <= 10000000, "steps: must be between 1 and 10000000");
  require(options.substeps >= 1 && options.substeps <= 100000, "substeps: must be between 1 and 100000");
  require(options.keep_trajectories >= 0, "keep trajectories: must be >= 0");
  require(options.parameter_tolerance >= 0.0 && options.parameter_tolerance < 1e-2,
          "parameter tolerance: must be in [0, 1e-2)");
  if (!spec.state_constraints) {
    throw Error(ErrorCode::InvalidInput, sourcePrefixed(spec, "constraints.state: missing required field (needed by simulate)"));
  }
  if (!spec.input_constraints) {
    throw Error(ErrorCode::InvalidInput, sourcePrefixed(spec, "constraints.input: missing required field (needed by simulate)"));
  }
  const HPolytope& X = *spec.state_constraints;
  const HPolytope& U = *spec.input_constraints;

  const SampledModel model = sampledModelOfResult(spec, file, options.discretization, "the result");
  const bool continuous = spec.system.time == TimeDomain::Continuous;
  const SafeSetResult& result = file.result;
  { const SafeSetControllerRuntime validate(model, result); }  // a malformed controller fails before any run

  SimulateJobReport report;
  report.runs = options.runs;
  report.steps = options.steps;
  report.substeps = continuous ? options.substeps : 1;
  report.seed = options.seed;
  report.worst_state_margin = kInf;
  report.worst_input_margin = kInf;
  const Zonotope& S = result.safe_set;
  const Index m = S.numGenerators();

  double next_progress = 1.0;  // seconds since start
  for (int r = 0; r < options.runs; ++r) {
    // Own random streams per run: (seed, r) -> initial state and disturbance seeds.
    std::seed_seq seq{static_cast<std::uint32_t>(options.seed), static_cast<std::uint32_t>(options.seed >> 32),
                      static_cast<std::uint32_t>(r)};
    std::mt19937_64 rng(seq);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Vector lambda(m);
    for (Index i = 0; i < m; ++i) lambda(i) = r % 2 == 0 ? (unit(rng) < 0.5 ? -1.0 : 1.0) : 2.0 * unit(rng) - 1.0;
    const Vector x0 = S.pointAt(lambda);

    SimulationOptions sim;
    sim.steps = options.steps;
    sim.substeps = options.substeps;
    sim.disturbance = (r / 2) % 2 == 0 ? DisturbanceProfile::RandomUniform : DisturbanceProfile::BangBang;
    sim.switch_probability = options.switch_probability;
    sim.seed = rng();

    SafeSetControllerRuntime runtime(model, result);  // one per run: runs share no state
    runtime.tolerance = options.parameter_tolerance;
    runtime.reset(x0);
    std::optional<RunViolation> controller_failure;
    Vector last_input = Vector::Zero(model.nu());
    const Controller controller = [&](Index k, const Vector& x) -> Vector {
      if (controller_failure) return last_input;  // the run is not evaluated beyond the failure
      try {
        last_input = runtime.input(x);
      } catch (const Error& e) {
        if (e.code() != ErrorCode::NotCertified) throw;
        RunViolation v;
        v.run = r;
        v.step = static_cast<int>(k);
        v.kind = "controller";
        v.margin = std::numeric_limits<double>::quiet_NaN();
        v.message = e.what();
        controller_failure = v;
      }
      return last_input;
    };
    Trajectory traj = simulate(spec.system, spec.disturbance, x0, controller, sim);

    const int checked_steps = controller_failure ? controller_failure->step : options.steps;
    std::optional<RunViolation> first;
    const auto note = [&](const RunViolation& v) {
      if (!first || v.step < first->step) first = v;
    };
    const std::size_t last_substate =
        static_cast<std::size_t>(checked_steps) * static_cast<std::size_t>(traj.substeps);
    // A result guaranteed at sampling times only (constraints_at: sampling) is checked there.
    const std::size_t stride = file.sampling_times_only ? static_cast<std::size_t>(traj.substeps) : 1;
    for (std::size_t i = 0; i <= last_substate && i < traj.substates.size(); i += stride) {
      const RowTest t = testRows(X, traj.substates[i]);
      report.worst_state_margin = std::min(report.worst_state_margin, t.margin);
      if (t.violated) {
        ++report.state_violations;
        RunViolation v;
        v.run = r;
        v.step = static_cast<int>(i / static_cast<std::size_t>(traj.substeps));
        v.substep = static_cast<int>(i % static_cast<std::size_t>(traj.substeps));
        v.kind = "state";
        v.margin = t.margin;
        note(v);
      }
    }
    for (int k = 0; k < checked_steps; ++k) {
      const RowTest t = testRows(U, traj.inputs[static_cast<std::size_t>(k)]);
      report.worst_input_margin = std::min(report.worst_input_margin, t.margin);
      if (t.violated) {
        ++report.input_violations;
        RunViolation v;
        v.run = r;
        v.step = k;
        v.kind = "input";
        v.margin = t.margin;
        note(v);
      }
    }
    if (controller_failure) {
      ++report.controller_violations;
      note(*controller_failure);
    }
    if (first) {
      ++report.runs_with_violation;
      if (report.first_violations.size() < options.max_reported_runs) report.first_violations.push_back(*first);
    }
    if (r < options.keep_trajectories) report.trajectories.push_back(std::move(traj));
    if (options.progress && start.seconds() >= next_progress && r + 1 < options.runs) {
      next_progress = start.seconds() + 1.0;
      reportProgress(options.progress, "runs " + std::to_string(r + 1) + "/" + std::to_string(options.runs) +
                                           " done, " + std::to_string(report.totalViolations()) + " violations");
    }
  }
  report.seconds = start.seconds();
  return report;
}

}  // namespace safeset
