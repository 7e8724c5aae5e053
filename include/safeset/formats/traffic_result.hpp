#pragma once
/// The traffic result file (docs/results.md "traffic"): the verdicts of `safeset traffic`
/// (Chapter 6) with the options they were computed with.
///
/// Result file:
///   safeset_version, command ("traffic"),
///   scenario {path, benchmark_id, version, dt}, planning_problem (id),
///   options {steps, horizon, algorithm, deadline_ms (null: none), refine, parallel, broad_phase,
///            measurement_error {position, heading, speed, source ("option" | "recorded-data
///            default" | "exact"), participants {"<id>": {position, heading, speed}},
///            unsafe_from_start (the bounds alone make k = 0 unsafe)},
///            figure_data ("all" | "none"), models {anytime, traditional},
///            ego {length, width, tracking_margin}},
///   trajectory {source ("planner" | the CSV path | "array"), samples, start_t, end_t,
///               route [lanelet ids] and lane_changes [bool] (planner only)},
///   participants [dynamic obstacle ids], static_obstacles [ids],
///   traditional / anytime (each if run) {
///     steps [{k, time_step, t, verdict ("safe" | "unsafe"), first_colliding_interval (j, null
///             if safe), colliding_participant (id, null if safe), verdict_us, total_us, ego_us,
///             discarded_participants (by the broad phase), broad_phase_us, static_collisions [ids],
///             participants [{id, verdict, first_colliding_interval, deadline_reached, discarded,
///                            parameters_changed, models_used [m^(j), j = 1..N],
///                            models_refined [..], collision_checks, verdict_us, total_us,
///                            occupancy (figure data; empty if discarded)}],
///             ego_occupancy, obstacle_bodies, ego_body (figure data)}],
///     totals {safe_steps, unsafe_steps, discarded_participant_steps, verdict_us, total_us, mean_verdict_us_per_step,
///             mean_total_us_per_step, participants {"<id>": {verdict_us, total_us}}}},
///   comparison (algorithm "both") {verdicts_agree (over the steps where Alg. 6.2 finished
///             without reaching its deadline), compared_steps, disagreeing_steps [k],
///             speedup_steps [first k, last k] (k >= 1 when steps > 1: k = 0 has nothing to
///             reuse; Section 6.5 measures from t_1), speedup {overall, participants {"<id>"}}
///             (sum of Alg. 6.1 time / sum of Alg. 6.2 time until the verdict; null without
///             Alg. 6.2 time, e.g. a participant discarded in every compared step),
///             speedup_with_refinement {overall, participants}},
///   timing {read_s, plan_s, total_s}
/// Times are wall-clock microseconds of one run (benchmarks: bench/bench_traffic.cpp).
///
/// Figure data (options.figure_data "all", `safeset traffic --figure-data all`; absent with the
/// default "none"): what `safeset plot` needs to draw a step (plot/traffic_figure.hpp), in
/// every step of traditional and anytime. A polygon is a list of vertices [[x, y], ..] in m
/// (CommonRoad's global frame, first vertex not repeated), exact as computed.
///   ego_occupancy  [polygon, j = 1..N]: T_k^(j), the ego occupancy of interval j;
///   ego_body       polygon: the ego body (length x width, no margin) at t_k on the trajectory
///                  (null without a trajectory);
///   obstacle_bodies [{id, position [x, y], parts [polygon]}]: the body of every obstacle
///                  (static or dynamic) with a recorded state at time_step, circles as
///                  circumscribed octagons, in the scenario's order;
///   participants[i].occupancy [{whole_plane (bool), parts [polygon]}, j = 1..N]: O_k^(j) of
///                  the participant as the algorithm returned it (Alg. 6.2: what the next step
///                  reuses), the whole plane or the union of the parts (none: empty).
/// The lanelets are not stored: `safeset plot` reads them from scenario.path (as written, else
/// relative to the result file's directory). The figure data makes a file 50-200 times larger
/// (measured with the default Alg. 6.2 and models, --steps 3 / 10: DEU_Muc-3_1_T-1 7 KB -> 0.40 MB / 19 KB -> 1.6 MB,
/// DEU_A9-2_1_T-1 5 KB -> 0.26 MB / 14 KB -> 0.83 MB, USA_US101-3_3_T-1 21 KB -> 3.7 MB /
/// 63 KB -> 12 MB; --algorithm both about twice that; the occupancies O_k^(j) are over 90 %
/// of it), hence the default "none".
#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

#include "safeset/traffic/ego_trajectory.hpp"
#include <map>

#include "safeset/traffic/scenario.hpp"
#include "safeset/traffic/verification.hpp"

namespace safeset {

enum class TrafficAlgorithm { Anytime, Traditional, Both };

/// What a result file records for figures (`--figure-data`): All: the figure fields of every
/// step (see above); None: none of them (the file then cannot be plotted).
enum class TrafficFigureData { All, None };

/// "all", "none"; parse: InvalidInput naming --figure-data otherwise.
[[nodiscard]] std::string trafficFigureDataName(TrafficFigureData data);
[[nodiscard]] TrafficFigureData parseTrafficFigureData(const std::string& name);

/// "anytime", "traditional", "both"; parse: InvalidInput naming the value otherwise.
[[nodiscard]] std::string trafficAlgorithmName(TrafficAlgorithm algorithm);
[[nodiscard]] TrafficAlgorithm parseTrafficAlgorithm(const std::string& name);

inline constexpr int kMaxTrafficSteps = 100000;
inline constexpr int kMaxTrafficHorizon = 1000;

struct TrafficJobOptions {
  std::string scenario_path;
  std::string trajectory_path;  ///< empty (and no trajectory): the centre-line planner
  /// Given samples (the Python binding's array), used instead of trajectory_path; recorded as
  /// trajectory.source "array".
  std::optional<traffic::EgoTrajectory> trajectory;
  int planning_problem_id = -1; ///< -1: the first planning problem
  int steps = 10;               ///< k = 0..steps-1
  int horizon = 17;             ///< N
  TrafficAlgorithm algorithm = TrafficAlgorithm::Anytime;
  std::optional<double> deadline_ms;  ///< Alg. 6.2 time budget per step (nullopt: none)
  bool refine = true;                 ///< Alg. 6.2 lines 19-23
  bool parallel = false;              ///< one thread per participant and step
  bool broad_phase = true;            ///< ScenarioVerificationOptions::broad_phase
  std::vector<traffic::OccupancyModelKind> anytime_models;      ///< empty: M1, M2, M3
  std::vector<traffic::OccupancyModelKind> traditional_models;  ///< empty: M2, M3 (SPOT)
  traffic::ParticipantConstraints constraints;
  /// Measurement-error bounds of the observed states; nullopt: automatic (the recorded-data
  /// default traffic::kRecordedMeasurementError if traffic::isRecordedData, else exact).
  std::optional<traffic::MeasurementError> measurement_error;
  std::map<int, traffic::MeasurementError> participant_measurement_errors;  ///< by participant id
  traffic::EgoBody ego;
  traffic::CenterLinePlannerOptions planner;
  TrafficFigureData figure_data = TrafficFigureData::None;  ///< what the result file records for figures (--figure-data)
};

struct TrafficJobResult {
  traffic::Scenario scenario;
  const traffic::PlanningProblem* problem = nullptr;  ///< into scenario
  std::optional<traffic::EgoTrajectory> trajectory;
  std::optional<traffic::LaneletRoute> route;         ///< planner only
  traffic::EgoBody ego;                               ///< as in the options (for the figure)
  std::optional<traffic::ScenarioVerification> traditional, anytime;
  traffic::MeasurementError measurement_error;   ///< the bounds used (for all but the listed participants)
  std::string measurement_error_source;          ///< "option", "recorded-data default" or "exact"
  /// k = 0 is unsafe with the measurement errors but safe with exact states: the bounds alone
  /// make the plan unsafe from the start.
  bool unsafe_from_start_by_measurement_error = false;
  double read_seconds = 0.0, plan_seconds = 0.0, total_seconds = 0.0;
};

/// The models a verification uses: `models`, or the algorithm's default if empty.
[[nodiscard]] std::vector<traffic::OccupancyModelKind> trafficModels(const std::vector<traffic::OccupancyModelKind>& models,
                                                                   traffic::VerificationAlgorithm algorithm);

/// The result file of the format above; `options` are the job's.
[[nodiscard]] nlohmann::json trafficResultToJson(const TrafficJobOptions& options, const TrafficJobResult& result);

}  // namespace safeset
