#include "safeset/jobs/mpc_job.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/mpc_spec.hpp"

namespace safeset {

MpcJobResult runMpcJob(const ProblemSpec& spec, const MpcJobOptions& options) {
  require(options.runs >= 0, "mpc: --runs must be >= 0");
  require(options.steps >= 0, "mpc: --steps must be >= 1");
  require(options.substeps >= 1, "mpc: --substeps must be >= 1");
  require(options.keep_runs >= 0, "mpc: the number of recorded runs must be >= 0");
  if (options.deadline_seconds)
    require(*options.deadline_seconds > 0.0 && !std::isnan(*options.deadline_seconds),
            "mpc: --deadline-ms must be > 0");
  const Stopwatch total;
  const MpcSpec mpc = parseMpcSpec(spec);
  MpcJobResult result;
  result.controller = mpc.controller;
  const Stopwatch design_clock;
  if (!options.controller_path.empty()) {
    result.design = mpcControllerFromJson(readJsonFile(options.controller_path), options.controller_path, mpc,
                                          result.controller);
    result.design_loaded = true;
    result.controller_source = options.controller_path;
    if (options.progress) options.progress("controller loaded from " + options.controller_path);
  } else {
    result.design = designMpc(mpc.problem, mpc.design);
  }
  result.design_seconds = design_clock.seconds();
  if (options.deadline_seconds) result.controller.deadline_seconds = *options.deadline_seconds;
  if (options.progress)
    options.progress("design: N = " + std::to_string(result.design.horizon) + ", beta* = " +
                     std::to_string(result.design.errors.beta) + ", terminal set with " +
                     std::to_string(result.design.terminal.set().safe_set.numGenerators()) + " generators (" +
                     std::to_string(result.design_seconds) + " s)");

  MpcController controller(result.design, result.controller);
  result.qp_size = controller.qpSize();
  const double dt = spec.system.dt;
  result.steps = options.steps > 0 ? options.steps : static_cast<int>(std::ceil(20.0 / dt - 1e-9));
  result.substeps = options.substeps;
  result.seed = options.seed;
  result.overrun_steps = options.overrun_steps;
  std::vector<double> all_step, all_observer, all_qp, all_bookkeeping;
  for (int r = 0; r < options.runs; ++r) {
    MpcRunOptions run;
    run.steps = result.steps;
    run.substeps = options.substeps;
    run.seed = options.seed + static_cast<std::uint64_t>(r);
    run.profile = r % 2 == 0 ? DisturbanceProfile::RandomUniform : DisturbanceProfile::BangBang;
    run.overrun_steps = options.overrun_steps;
    run.initial_estimate = mpc.initial_estimate;
    run.record = r < options.keep_runs;
    MpcRunResult out = simulateMpcRun(controller, mpc.initial_state, run);
    MpcRunSummary s;
    s.run = r;
    s.seed = run.seed;
    s.profile = run.profile;
    s.switch_step = out.switch_step;
    s.state_violations = out.state_violations;
    s.input_violations = out.input_violations;
    s.error_violations = out.error_violations;
    s.sources = out.sources;
    std::vector<double> step, observer, qp, bookkeeping;
    for (const MpcStepInfo& info : out.steps) {
      s.qp_iterations_max = std::max(s.qp_iterations_max, info.qp_iterations);
      step.push_back(info.observer_seconds + info.qp_seconds + info.bookkeeping_seconds);
      observer.push_back(info.observer_seconds);
      qp.push_back(info.qp_seconds);
      bookkeeping.push_back(info.bookkeeping_seconds);
    }
    all_step.insert(all_step.end(), step.begin(), step.end());
    all_observer.insert(all_observer.end(), observer.begin(), observer.end());
    all_qp.insert(all_qp.end(), qp.begin(), qp.end());
    all_bookkeeping.insert(all_bookkeeping.end(), bookkeeping.begin(), bookkeeping.end());
    s.step = timeStats(std::move(step));
    s.observer = timeStats(std::move(observer));
    s.qp = timeStats(std::move(qp));
    s.bookkeeping = timeStats(std::move(bookkeeping));
    if (options.progress && (r + 1) % 100 == 0)
      options.progress(std::to_string(r + 1) + " of " + std::to_string(options.runs) + " runs");
    result.runs.push_back(std::move(s));
    if (run.record) result.recorded.push_back(std::move(out));
  }
  result.step = timeStats(std::move(all_step));
  result.observer = timeStats(std::move(all_observer));
  result.qp = timeStats(std::move(all_qp));
  result.bookkeeping = timeStats(std::move(all_bookkeeping));
  result.total_seconds = total.seconds();
  return result;
}

}  // namespace safeset
