#include "safeset/io/simulate_job.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "safeset/control/safe_set_controller.hpp"
#include "safeset/core/error.hpp"
#include "safeset/io/json_format.hpp"
#include "safeset/io/version.hpp"
#include "safeset/reach/simulation.hpp"

namespace safeset {

namespace {

using Clock = std::chrono::steady_clock;

std::string prefixed(const ProblemSpec& spec, const std::string& message) {
  return spec.source.empty() ? message : spec.source + ": " + message;
}

/// min_i (h_i - H_i x) and whether some row is violated beyond the tolerance.
struct RowTest {
  double margin = kInf;
  bool violated = false;
};

RowTest testRows(const HPolytope& p, const Vector& x) {
  RowTest t;
  const Vector slack = p.h() - p.H() * x;
  for (Index i = 0; i < slack.size(); ++i) {
    t.margin = std::min(t.margin, slack(i));
    if (slack(i) < -kSimulationConstraintTolerance * (1.0 + std::abs(p.h()(i)))) t.violated = true;
  }
  return t;
}

bool matricesDiffer(const Matrix& a, const Matrix& b) {
  return a.rows() != b.rows() || a.cols() != b.cols() ||
         (a - b).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + b.cwiseAbs().maxCoeff());
}

}  // namespace

SimulateJobReport runSimulateJob(const ProblemSpec& spec, const SynthResultFile& file,
                                 const SimulateJobOptions& options) {
  const auto start = Clock::now();
  require(options.runs >= 1 && options.runs <= 10000000, "runs: must be between 1 and 10000000");
  require(options.steps >= 1 && options.steps <= 10000000, "steps: must be between 1 and 10000000");
  require(options.substeps >= 1 && options.substeps <= 100000, "substeps: must be between 1 and 100000");
  require(options.keep_trajectories >= 0, "keep trajectories: must be >= 0");
  require(options.parameter_tolerance >= 0.0 && options.parameter_tolerance < 1e-2,
          "parameter tolerance: must be in [0, 1e-2)");
  if (!spec.state_constraints) {
    throw Error(ErrorCode::InvalidInput, prefixed(spec, "constraints.state: missing required field (needed by simulate)"));
  }
  if (!spec.input_constraints) {
    throw Error(ErrorCode::InvalidInput, prefixed(spec, "constraints.input: missing required field (needed by simulate)"));
  }
  const HPolytope& X = *spec.state_constraints;
  const HPolytope& U = *spec.input_constraints;

  SampledModel model;
  try {
    model = discretize(spec.system, spec.disturbance, options.discretization);
  } catch (const Error& e) {
    throw Error(e.code(), prefixed(spec, e.what()));
  }
  const bool continuous = spec.system.time == TimeDomain::Continuous;
  if ((file.time == TimeDomain::Continuous) != continuous || std::abs(file.dt - spec.system.dt) > 1e-12 * spec.system.dt ||
      matricesDiffer(file.A_D, model.A_D) || matricesDiffer(file.B_D, model.B_D)) {
    throw Error(ErrorCode::InvalidInput,
                prefixed(spec, "the result was computed for another system (its system {time, dt, A_D, B_D} differs "
                               "from this spec's sampled model)"));
  }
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

  auto next_progress = start + std::chrono::seconds(1);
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
    if (options.progress && Clock::now() >= next_progress && r + 1 < options.runs) {
      next_progress = Clock::now() + std::chrono::seconds(1);
      reportProgress(options.progress, "runs " + std::to_string(r + 1) + "/" + std::to_string(options.runs) +
                                           " done, " + std::to_string(report.totalViolations()) + " violations");
    }
  }
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

nlohmann::json simulateReportToJson(const ProblemSpec& spec, const std::string& result_source,
                                    const SynthResultFile& file, const SimulateJobReport& report) {
  const auto finiteOrNull = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["safeset_version"] = safesetVersion();
  j["command"] = "simulate";
  j["spec"] = spec.source;
  j["result"] = result_source;
  j["method"] = file.result.method;
  j["runs"] = report.runs;
  j["steps"] = report.steps;
  j["substeps"] = report.substeps;
  j["seed"] = report.seed;
  j["violations"] = {{"state", report.state_violations},
                     {"input", report.input_violations},
                     {"controller", report.controller_violations},
                     {"total", report.totalViolations()}};
  j["runs_with_violation"] = report.runs_with_violation;
  j["worst_state_margin"] = finiteOrNull(report.worst_state_margin);
  j["worst_input_margin"] = finiteOrNull(report.worst_input_margin);
  j["tolerance"] = kSimulationConstraintTolerance;
  j["constraints_at"] = file.sampling_times_only ? "sampling" : "continuous";
  nlohmann::json first = nlohmann::json::array();
  for (const RunViolation& v : report.first_violations) {
    first.push_back({{"run", v.run},
                     {"step", v.step},
                     {"substep", v.substep},
                     {"kind", v.kind},
                     {"margin", finiteOrNull(v.margin)},
                     {"message", v.message}});
  }
  j["first_violations"] = std::move(first);
  if (!report.trajectories.empty()) {
    // Every stride-th vector and the last one.
    const auto vectors = [](const std::vector<Vector>& vs, std::size_t stride) {
      nlohmann::json list = nlohmann::json::array();
      for (std::size_t i = 0; i < vs.size(); i += stride) list.push_back(vectorToJson(vs[i]));
      if (!vs.empty() && (vs.size() - 1) % stride != 0) list.push_back(vectorToJson(vs.back()));
      return list;
    };
    nlohmann::json trajectories = nlohmann::json::array();
    for (std::size_t r = 0; r < report.trajectories.size(); ++r) {
      const Trajectory& t = report.trajectories[r];
      const std::size_t n = t.substates.size();
      const std::size_t stride =
          n > kMaxReportedSubstates ? (n - 1 + kMaxReportedSubstates - 2) / (kMaxReportedSubstates - 1) : 1;
      trajectories.push_back({{"run", r},
                              {"states", vectors(t.states, 1)},
                              {"inputs", vectors(t.inputs, 1)},
                              {"substates", vectors(t.substates, stride)},
                              {"substate_stride", stride}});
    }
    j["trajectories"] = std::move(trajectories);
  }
  j["seconds"] = report.seconds;
  return j;
}

}  // namespace safeset
