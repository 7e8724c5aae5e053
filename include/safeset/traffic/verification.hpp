#pragma once
/// Set-based safety verification of the ego vehicle's planned trajectory against the other
/// traffic participants (Sections 6.3-6.4): the traditional Alg. 6.1 and the anytime Alg. 6.2
/// per participant, and a scenario-level driver over time steps k = 0..steps-1.
///
/// Soundness: a participant verdict "no collision" holds only if, for every interval j, the
/// ego occupancy T_k^(j) does not meet an over-approximation O_k^(j) of the participant's
/// occupancy (6.3). Alg. 6.2 reuses O_{k-1}^(j+1) for O_k^(j) when the model parameters did
/// not change (Prop. 6.4: the exact occupancy from the new state is part of the one from the
/// old state, so the reused set still over-approximates it). When its deadline passes, every
/// interval not yet verified counts as colliding, so the verdict is "unsafe" (execute the
/// backup) and never an unverified "safe".
#include <chrono>
#include <map>
#include <optional>
#include <vector>

#include "safeset/traffic/ego_trajectory.hpp"
#include "safeset/traffic/geometry.hpp"
#include "safeset/traffic/occupancy.hpp"
#include "safeset/traffic/scenario.hpp"

namespace safeset::traffic {

using VerificationClock = std::chrono::steady_clock;

/// O_k = [O_k^(1), .., O_k^(N)] of one participant.
using OccupancyVector = std::vector<OccupancySet>;

/// Result of Alg. 6.1 or 6.2 for one participant at one time step.
struct ParticipantVerdict {
  int participant_id = 0;
  bool collision = false;            ///< a_c: a collision is possible or not verified in time (-> backup)
  int first_colliding_interval = 0;  ///< smallest j with c^(j) = true; 0 if none
  bool deadline_reached = false;     ///< Alg. 6.2 stopped early (unverified intervals count as colliding)
  bool parameters_changed = false;   ///< updateModelParameters() returned true (no reuse)
  /// The broad phase (broad_phase.hpp) proved that no model can meet T_k: no model was built,
  /// `occupancy` is empty, models_used and models_refined are 0 (verifyScenario only).
  bool discarded = false;
  /// m^(j), j = 1..N: models intersected before interval j's verdict was known (Alg. 6.1: all
  /// models; Alg. 6.2: 0 if the reused set sufficed or the interval lies after the first one
  /// colliding with all models (not examined), n_M if a collision remains).
  std::vector<int> models_used;
  /// Models intersected into O_k^(j) when the algorithm returned (Alg. 6.2: m^(j) plus the
  /// refinement of lines 19-23 that finished before the deadline).
  std::vector<int> models_refined;
  int collision_checks = 0;          ///< number of O ∩ T tests
  double verdict_seconds = 0.0;      ///< until a_c was known (Alg. 6.2 line 18)
  double total_seconds = 0.0;        ///< including the refinement
  /// O_k, the input O_{k-1} of the next Alg. 6.2 call. Alg. 6.2: an interval refined with all
  /// models holds the intersection of this step's models alone (= Alg. 6.1's set; intersecting
  /// it with the reused set too would pile up vertices over N steps), any other interval the
  /// reused set intersected with the models computed so far. Both over-approximate (6.3).
  OccupancyVector occupancy;
};

/// Alg. 6.1: updateModelParameters(), then O_k^(j) = ∩ of all `models` (in the given order)
/// for every j, then one collision check per interval. `ego` is T_k (N polygons, N = the
/// predictor's horizon). InvalidInput if `models` is empty or the sizes do not match.
[[nodiscard]] ParticipantVerdict traditionalVerification(ParticipantPredictor& predictor, const ObstacleState& observed,
                                                         const std::vector<Polygon>& ego,
                                                         const std::vector<OccupancyModelKind>& models);

struct AnytimeOptions {
  /// Stop when this time is reached: the remaining unverified intervals count as colliding and
  /// the refinement stops (the returned O_k stays a valid over-approximation). nullopt: no limit.
  std::optional<VerificationClock::time_point> deadline;
  /// Lines 19-23 (refine every O_k^(j) with the remaining models while time is left). Off:
  /// return as soon as the verdict is known, as measured in Section 6.5.
  bool refine = true;
  /// For each j < N: T_k^(j) equals the previous call's T_{k-1}^(j+1) (same plan, same absolute
  /// interval), so a reused O_{k-1}^(j+1) that was collision-free needs no check (Section 6.4.3).
  bool ego_unchanged = false;
};

/// What Alg. 6.2 carries from one time step to the next for one participant.
struct AnytimeMemory {
  OccupancyVector occupancy;       ///< O_{k-1}; empty before the first step
  std::vector<bool> collision_free;///< c^(j) = false of the previous step (for ego_unchanged)
  std::vector<bool> collided;      ///< c^(j) = true with all models at the previous step
};

/// Alg. 6.2 with `models` sorted by cost (cheapest first; the caller's order is kept).
/// `memory` holds O_{k-1} on entry (empty: first step) and O_k on return. The verdict of an
/// interval uses the reused set intersected with this step's models; an interval verified at
/// k - 1 needs no check at k when options.ego_unchanged (its exact occupancy from the new state
/// is part of the one proven collision-free). Unsafe plans (beyond the dissertation): the
/// verification stops at the first interval that collides with all models (the verdict and
/// the first colliding interval are known; later intervals stay unverified, models_used 0,
/// and are refined as usual), and an interval that collided with all models at k - 1 gets all
/// models at once before its first check (the cheap-first checks would each fail). Neither
/// changes a verdict. InvalidInput if `models` or `ego` is empty.
[[nodiscard]] ParticipantVerdict anytimeVerification(ParticipantPredictor& predictor, const ObstacleState& observed,
                                                     const std::vector<Polygon>& ego,
                                                     const std::vector<OccupancyModelKind>& models,
                                                     AnytimeMemory& memory, const AnytimeOptions& options = {});

/// lazyUpdate(O_{k-1}) = [O_{k-1}^(2), .., O_{k-1}^(N), O_{k-1}^(1)] (Section 6.4.2).
[[nodiscard]] OccupancyVector lazyUpdate(OccupancyVector previous);

enum class VerificationAlgorithm { Traditional /*Alg. 6.1*/, Anytime /*Alg. 6.2*/ };

/// Default model vectors of Section 6.5: Alg. 6.1 as SPOT (M2, M3), Alg. 6.2 M1, M2, M3.
[[nodiscard]] std::vector<OccupancyModelKind> defaultModels(VerificationAlgorithm algorithm);

struct ScenarioVerificationOptions {
  VerificationAlgorithm algorithm = VerificationAlgorithm::Anytime;
  int first_time_step = 0;  ///< scenario time step of k = 0 (usually the planning problem's)
  int steps = 1;            ///< verify k = 0..steps-1
  int horizon = 17;         ///< N
  std::vector<OccupancyModelKind> models;  ///< empty: defaultModels(algorithm)
  ParticipantConstraints constraints;
  /// Measurement-error bounds of the observed states (occupancy.hpp): `measurement_error` for
  /// every participant unless `participant_measurement_errors` has its id.
  MeasurementError measurement_error;
  std::map<int, MeasurementError> participant_measurement_errors;
  EgoBody ego;
  /// Alg. 6.2: deadline = start of the step + budget (nullopt: none). Ignored by Alg. 6.1.
  std::optional<std::chrono::nanoseconds> budget;
  bool refine = true;     ///< AnytimeOptions::refine
  bool parallel = false;  ///< one thread per participant and step (pays only for slow participants)
  /// Discard participants that cannot interact with the ego within the horizon before building
  /// any model (broad_phase.hpp). Verdicts are the same either way (without a budget; with one,
  /// fewer deadlines are reached); only what is computed for the discarded differs.
  bool broad_phase = true;
};

/// One time step: the verdicts of all participants present at t_k.
struct StepVerification {
  int k = 0;
  int time_step = 0;   ///< first_time_step + k
  double t = 0.0;      ///< s
  bool safe = true;    ///< no participant verdict has a possible collision
  int first_colliding_interval = 0;  ///< smallest colliding j over all participants; 0 if safe
  int colliding_participant = -1;    ///< its participant (or static obstacle) id; -1 if safe
  std::vector<ParticipantVerdict> participants;  ///< dynamic obstacles observed at t_k, by id
  std::vector<int> static_collisions;            ///< static obstacle ids whose body meets some T_k^(j)
  std::vector<Polygon> ego;                      ///< T_k
  int discarded_participants = 0;  ///< participants the broad phase discarded
  double broad_phase_seconds = 0.0;  ///< the broad phase (part of verdict_seconds)
  double ego_seconds = 0.0;     ///< computing T_k
  double verdict_seconds = 0.0; ///< wall time until every participant's verdict (parallel: max)
  double total_seconds = 0.0;   ///< wall time of the step, including refinement
};

struct ScenarioVerification {
  std::vector<StepVerification> steps;
  std::vector<int> participant_ids;     ///< dynamic obstacles
  std::vector<int> static_obstacle_ids; ///< fixed polygons, checked against every T_k^(j)
};

/// Runs the algorithm for k = 0..steps-1: participants are the dynamic obstacles with a
/// recorded state at time step first_time_step + k (an obstacle that was absent is predicted
/// afresh, without reuse); static obstacles are fixed polygons of their body at the initial
/// state (circles by circumscribed octagons), which need no occupancy model. With
/// options.broad_phase, a participant that mayInteract() rules out for T_k is only observed
/// (ParticipantPredictor::observeDeferred) and gets a collision-free verdict with `discarded`
/// set; for Alg. 6.2 its memory then marks every interval as verified (collision-free), which
/// is what the full computation would have found, so later steps reuse exactly as without the
/// broad phase. InvalidInput if
/// the trajectory does not cover [t_0, t_{steps-1} + N dt], or for invalid options.
[[nodiscard]] ScenarioVerification verifyScenario(const Scenario& scenario, const EgoTrajectory& trajectory,
                                                  const ScenarioVerificationOptions& options);

/// The body polygons of an obstacle in state `state` (rectangles and polygons of its shape,
/// circles as circumscribed octagons), all convex.
[[nodiscard]] std::vector<Polygon> obstacleBody(const Obstacle& obstacle, const ObstacleState& state);

}  // namespace safeset::traffic
