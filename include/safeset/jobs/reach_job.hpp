#pragma once
/// The `safeset reach` job: closed-loop reachable sets of u = K x(t_k) from a ProblemSpec, and
/// their JSON result file (written by the CLI, read back by later commands and tests).
/// The result file: formats/reach_result.hpp.
#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

#include "safeset/formats/reach_result.hpp"
#include "safeset/formats/spec.hpp"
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

/// A-priori estimate of the numbers stored by the N + 1 time-point and N time-interval sets
/// (augmented dimension `n_aug`) from an initial set with `initial_generators` generators and a
/// W~ with `disturbance_generators` generators; max_generators as in ReachJobOptions.
[[nodiscard]] double estimateReachSetNumbers(int steps, Index n_aug, Index initial_generators,
                                             Index disturbance_generators, Index max_generators);

/// Runs the job. InvalidInput if the spec has no initial_set, the options are out of range or
/// the sets would exceed kMaxReachSetNumbers.
[[nodiscard]] ReachJobResult computeReachJob(const ProblemSpec& spec, const ReachJobOptions& options);

/// computeReachJob followed by reachResultToJson.
[[nodiscard]] nlohmann::json runReachJob(const ProblemSpec& spec, const ReachJobOptions& options);

}  // namespace safeset
