#pragma once
/// The `safeset simulate` job: Monte-Carlo runs of the true plant (reach/simulation.hpp; CT:
/// exact sub-steps with piecewise-constant disturbances) under the controller of a synth result
/// (control/safe_set_controller.hpp), counting every violation of the guarantee.
///
/// Runs r = 0..R-1: the initial state is x(t_0) = c + G λ in the safe set with λ a random vertex
/// of [-1, 1]^m (r even) or uniform in [-1, 1]^m (r odd); the disturbance profile is
/// RandomUniform for r mod 4 in {0, 1} and BangBang otherwise, so every pairing occurs. Each run
/// has its own random streams derived from (seed, r): results do not depend on the order the
/// runs are executed in, and runs share no state.
///
/// Violations (counted separately; total = their sum):
///   state       a sub-step state x(t_k + j h) (and x(t_N)) outside X: some row with
///               h_i - H_i x < -1e-9 (1 + |h_i|)  (exact half-space test; DT models and results
///               with constraints_at: sampling: the states x(t_k) only, where the guarantee holds)
///   input       an input u(t_k) outside U, same test
///   controller  a run whose controller found no parameter vector where the guarantee says one
///               exists (NotCertified from SafeSetControllerRuntime: the state left the safe set
///               at a restart or hand-over, or a measured disturbance is outside W~); the run is
///               not checked beyond that step
/// Margins are min_i (h_i - H_i x) in the units of the spec's rows (negative = outside).
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "safeset/core/progress.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/formats/simulate_report.hpp"
#include "safeset/formats/synth_result.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/reach/simulation.hpp"

namespace safeset {

struct SimulateJobOptions {
  int runs = 100;       ///< R >= 1
  int steps = 100;      ///< T >= 1 sampling steps per run
  int substeps = 10;    ///< sub-steps per sampling period (CT), >= 1
  std::uint64_t seed = 1;
  double switch_probability = 0.2;  ///< BangBang profile
  /// Accepted |λ| excess of the controller's parameter vectors: initial states on the boundary
  /// (vertices) are found by an LP whose answer is accurate to about 1e-9 relative.
  double parameter_tolerance = 1e-7;
  DiscretizationOptions discretization;  ///< must reproduce the result's A_D, B_D
  std::size_t max_reported_runs = 20;    ///< per-run first violations listed in the report
  /// Keep the trajectories of runs 0..keep_trajectories-1 in the report (for plots).
  int keep_trajectories = 0;
  /// "runs r/R done, V violations" at most once per second (first after one second).
  ProgressSink progress;
};

/// Runs the Monte-Carlo job for the plant of `spec` (X, U required) and the result read back
/// from a file. InvalidInput if the result does not belong to the spec's sampled model (A_D,
/// B_D differ by more than 1e-9 relative), has no executable controller, or options are out
/// of range.
[[nodiscard]] SimulateJobReport runSimulateJob(const ProblemSpec& spec, const SynthResultFile& result,
                                               const SimulateJobOptions& options);

}  // namespace safeset
