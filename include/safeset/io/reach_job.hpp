#pragma once
/// The `safeset reach` job: closed-loop reachable sets of u = K x(t_k) from a ProblemSpec, and
/// their JSON result file (written by the CLI, read back by later commands and tests).
///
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

#include <optional>
#include <string>
#include <vector>

#include "safeset/io/spec.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/reach/sampled_model.hpp"

namespace safeset {

/// Largest accepted N.
inline constexpr int kMaxReachSteps = 100000;
/// Budget for the numbers held by the reachable sets of one job (about 8 bytes each in memory
/// and 20 in the result file). Exact sets grow by about gen(W~) generators per step for time
/// points and 3 gen(W~) for time intervals, so the total grows with N^2; a job whose a-priori
/// estimate (estimateReachSetNumbers) exceeds this is rejected with InvalidInput before it
/// starts, asking for fewer steps or a generator limit, instead of exhausting memory.
inline constexpr double kMaxReachSetNumbers = 1e7;

struct ReachJobOptions {
  int steps = 10;                        ///< N, in [1, kMaxReachSteps]
  DiscretizationOptions discretization;  ///< Taylor order η (0 = adaptive) etc.
  /// 0: exact disturbance part; otherwise reduce it to this many generators (sound, Girard),
  /// see DisturbanceReachOptions.
  Index max_generators = 0;
};

struct ReachJobResult {
  SampledModel model;
  Matrix K;                              ///< n_u × n_x
  bool K_from_lqr = false;
  double closed_loop_spectral_radius = 0.0;
  Zonotope initial_set;                  ///< Z_x(t_0)
  ReachSequence sets;                    ///< augmented, as returned by reachClosedLoop
  double discretize_seconds = 0.0, feedback_seconds = 0.0, reach_seconds = 0.0, total_seconds = 0.0;
};

/// K = feedback.K, or dlqr(A_D, B_D, Q, R) of the sampled pair. InvalidInput (naming
/// feedback.lqr) if (A_D, B_D) is not stabilizable or the weights are rejected.
[[nodiscard]] Matrix resolveFeedback(const ProblemSpec& spec, const SampledModel& model);

/// A-priori estimate of the numbers stored by the N + 1 time-point and N time-interval sets
/// (augmented dimension `n_aug`) from an initial set with `initial_generators` generators and a
/// W~ with `disturbance_generators` generators; max_generators as in ReachJobOptions.
[[nodiscard]] double estimateReachSetNumbers(int steps, Index n_aug, Index initial_generators,
                                             Index disturbance_generators, Index max_generators);

/// Runs the job. InvalidInput if the spec has no initial_set, the options are out of range or
/// the sets would exceed kMaxReachSetNumbers.
[[nodiscard]] ReachJobResult computeReachJob(const ProblemSpec& spec, const ReachJobOptions& options);

/// The result file of the format above.
[[nodiscard]] nlohmann::json reachResultToJson(const ProblemSpec& spec, const ReachJobResult& result);

/// computeReachJob followed by reachResultToJson.
[[nodiscard]] nlohmann::json runReachJob(const ProblemSpec& spec, const ReachJobOptions& options);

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
