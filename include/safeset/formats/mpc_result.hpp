#pragma once
/// The files of `safeset mpc` (docs/results.md#mpc):
///  - the controller file (--controller-out / --controller): the offline design of Chapter 4
///    and the controller options, everything the online controller needs, so that a later run
///    skips the design. Loading it re-derives the parts that follow from the spec (the sampled
///    model, the controllable maps, the coefficient rows) and checks that the file was made for
///    this spec (A_D, B_D, C_D, V_D, K, X, U, N);
///  - the result file: the design summary and, per closed-loop run, the mode-2 switch step,
///    the violations and the online step times.
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

#include "safeset/formats/mpc_spec.hpp"
#include "safeset/mpc/mpc_simulation.hpp"

namespace safeset {

/// The controller file: {"format": "safeset-mpc-controller", "version": 1, ...}.
[[nodiscard]] nlohmann::json mpcControllerToJson(const MpcDesign& design, const MpcControllerOptions& options);
/// Reads a controller file for `spec` (its plant and mpc section): InvalidInput "<source>: <field>:
/// ..." on a malformed file or one that does not match the spec (naming what differs). The
/// controller options of the file are returned in `options` (the deadline is the spec's).
[[nodiscard]] MpcDesign mpcControllerFromJson(const nlohmann::json& j, const std::string& source, const MpcSpec& spec,
                                              MpcControllerOptions& options);

/// Median, 99th percentile (nearest rank) and maximum of a list of seconds (0 for none).
struct TimeStats {
  double median = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};
[[nodiscard]] TimeStats timeStats(std::vector<double> seconds);

/// One closed-loop run as reported.
struct MpcRunSummary {
  int run = 0;
  std::uint64_t seed = 0;
  DisturbanceProfile profile = DisturbanceProfile::RandomUniform;
  int switch_step = -1;
  int state_violations = 0, input_violations = 0, error_violations = 0;
  std::vector<int> sources;  ///< steps per MpcPlanSource
  int qp_iterations_max = 0;
  TimeStats step, observer, qp, bookkeeping;  ///< per-step online times of this run
};

/// What `safeset mpc` computed (filled by jobs/mpc_job.hpp).
struct MpcJobResult {
  MpcDesign design;
  MpcControllerOptions controller;
  MpcQpSize qp_size;
  bool design_loaded = false;       ///< from --controller
  std::string controller_source;    ///< its file name
  double design_seconds = 0.0;      ///< designMpc (or the load)
  int steps = 0, substeps = 0;
  std::uint64_t seed = 0;
  std::vector<int> overrun_steps;
  std::vector<MpcRunSummary> runs;
  TimeStats step, observer, qp, bookkeeping;  ///< over all steps of all runs
  std::vector<MpcRunResult> recorded;  ///< the runs kept for figures (record = true)
  double total_seconds = 0.0;
  [[nodiscard]] int totalViolations() const;
  [[nodiscard]] int runsWithViolation() const;
};

[[nodiscard]] nlohmann::json mpcResultToJson(const ProblemSpec& spec, const MpcJobResult& result);

}  // namespace safeset
