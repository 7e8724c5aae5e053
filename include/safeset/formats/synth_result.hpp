#pragma once
/// The synth result file (docs/results.md "synth"): what `safeset synth` computed, written as
/// JSON, and read back by `simulate`, `plot`, `generators: {file: ..}` and `terminal: {file: ..}`.
#include <nlohmann/json_fwd.hpp>

#include <memory>
#include <optional>
#include <string>

#include "safeset/formats/spec.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/synthesis/invariant_baselines.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

/// Everything a synth job computed (jobs/synth_job.hpp computeSynthJob).
struct SynthJobResult {
  std::string method;       ///< canonical id ("alg3.1", ...)
  std::string method_name;  ///< its descriptive name ("small_state_feedback", ...)
  /// `constraints_at: sampling`: X and U are guaranteed at the sampling times only.
  bool sampling_times_only = false;
  SafeSetProblem problem;
  bool K_from_lqr = false;
  /// Every method but alg2.2.
  std::optional<SafeSetResult> result;
  /// cop3.20: the recurrent safe set S_Kx the correction sequence hands over to (Prop. 3.12).
  std::shared_ptr<const SafeSetResult> recurrent;
  /// alg2.2 (a polytope; it has no explicit controller, so `simulate` cannot run it).
  std::optional<PolytopicRciResult> rci;
  double discretize_seconds = 0.0, total_seconds = 0.0;
};

/// The result file (docs/results.md "synth"):
///   safeset_version, command "synth", spec, name, method, method_name,
///   system {time, dt, A_D, B_D, taylor_order, remainder_norm},
///   names, feedback ("lqr" | "given" | "none"), constraints_at ("continuous" | "sampling": where
///   the guarantee holds),
///   safe_set, controller {type, K, correction, after, terminal}, disturbance_set_dt (W~,
///   augmented), return_step, scaling, cost, certificate {holds, min_margin, summary, checks},
///   timing {discretize_s, model_s, solve_s, certify_s, total_s}, solver {...},
///   details {values, series, notes}, recurrent (cop3.20).
/// alg2.2 instead: safe_set_polytope {H, h}, volume, iterations, certified, timing.
[[nodiscard]] nlohmann::json synthResultToJson(const ProblemSpec& spec, const SynthJobResult& result);

/// The method-level part of a result (everything from safe_set to details) — also the form of
/// controller.terminal.
[[nodiscard]] nlohmann::json safeSetResultToJson(const SafeSetResult& result);

/// Reads a result (top level or a terminal) back. `nx`, `nu` < 0 take the dimensions from the
/// file. InvalidInput "<path>: <field>: <problem>" on any missing or malformed entry.
[[nodiscard]] SafeSetResult safeSetResultFromJson(const nlohmann::json& j, const std::string& path,
                                                  Index nx = -1, Index nu = -1);

/// A synth result file with the system it was computed for.
struct SynthResultFile {
  SafeSetResult result;
  TimeDomain time = TimeDomain::Continuous;
  double dt = 0.0;
  Matrix A_D, B_D;
  /// The Taylor order η the model was discretised with (system.taylor_order); nothing for
  /// files written before it was recorded.
  std::optional<int> taylor_order;
  /// "constraints_at": "sampling" — X and U are guaranteed at sampling times only (Fig. 3.8).
  bool sampling_times_only = false;
};
[[nodiscard]] SynthResultFile synthResultFromJson(const nlohmann::json& j, const std::string& source);
[[nodiscard]] SynthResultFile readSynthResultFile(const std::string& path);

/// Relative tolerance of the A_D, B_D comparison of requireResultOfModel.
inline constexpr double kResultModelTolerance = 1e-9;

/// The one check that a result belongs to a sampled model: time domain, dt (1e-12 relative),
/// A_D and B_D (kResultModelTolerance relative to their largest entry). Throws InvalidInput
/// "<what> was computed for another system (...)" otherwise. `what` names the file in context
/// (e.g. "spec.yaml: synthesis.terminal.file: t.json").
void requireResultOfModel(const SynthResultFile& file, const SampledModel& model, const std::string& what);

}  // namespace safeset
