#pragma once
/// The reach result file (docs/results.md "reach"): the reachable sets of `safeset reach`,
/// written as JSON and read back by `plot`.
/// Result file (all zonotopes {"center", "generators": [g1, ..]} in the state space, Π_x):
///   safeset_version, command ("reach"), spec (source name), steps (N),
///   system {time, dt, A_D, B_D}, taylor_order, remainder_norm,
///   disturbance_set_dt  W_D = Π_x W~ (2.28), the per-step disturbance set of the DT model,
///   K (n_u × n_x), feedback ("lqr" | "given"), closed_loop_spectral_radius ρ(A_D + B_D K),
///   initial_set Z_x(t_0),
///   time_point    [Π_x R~(t_0) .. Π_x R~(t_N)]                  (N + 1 sets, (3.5))
///   time_interval [Π_x R~([t_0,t_1]) .. Π_x R~([t_{N-1},t_N])]  (N sets, (3.8); DT: = time_point[k])
///   input         [Π_u R~(t_0) .. Π_u R~(t_{N-1})]              (N sets, input held on [t_k, t_{k+1}))
///   constraints   {state: check, input: check} for the spec's X, U (absent if not given), each
///                 check {satisfied, min_margin, worst_set}: exact (2.14) on every reported set,
///                 margins in the units of the spec's rows (h_i - H_i c - |H_i G| 1)
///   names         {states, inputs} if the spec has them
///   timing        {discretize_s, feedback_s, reach_s, total_s} (wall clock)
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

#include "safeset/formats/spec.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/reach/sampled_model.hpp"

namespace safeset {

/// Everything a reach job computed (jobs/reach_job.hpp computeReachJob).
struct ReachJobResult {
  SampledModel model;
  Matrix K;                              ///< n_u × n_x
  bool K_from_lqr = false;
  double closed_loop_spectral_radius = 0.0;
  Zonotope initial_set;                  ///< Z_x(t_0)
  ReachSequence sets;                    ///< augmented, as returned by reachClosedLoop
  double discretize_seconds = 0.0, feedback_seconds = 0.0, reach_seconds = 0.0, total_seconds = 0.0;
};

/// The result file of docs/results.md "reach".
[[nodiscard]] nlohmann::json reachResultToJson(const ProblemSpec& spec, const ReachJobResult& result);

/// The sets of a result file read back (state space), checked for consistent dimensions.
struct ReachResultSets {
  TimeDomain time = TimeDomain::Continuous;
  double dt = 0.0;
  Matrix K;
  Zonotope initial_set;
  std::vector<Zonotope> time_point;     ///< N + 1
  std::vector<Zonotope> time_interval;  ///< N
};

/// Reads the sets of a reach result. `source` prefixes messages (e.g. the file name);
/// InvalidInput naming the field on any missing or malformed entry.
[[nodiscard]] ReachResultSets reachResultFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace safeset
