#pragma once
/// The result file of `safeset filter` (docs/results.md#filter): the identified model, the
/// filter design, and the closed loop of the true plant: interventions, model updates (step,
/// duration, new bounds), backup periods, constraint violations and the per-step filter time.
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "safeset/filter/identification.hpp"
#include "safeset/filter/updating_safety_filter.hpp"
#include "safeset/formats/filter_spec.hpp"
#include "safeset/formats/mpc_result.hpp"

namespace safeset {

/// Steps [first, last] with u(t_k) from a backup, and whether an update caused them.
struct BackupPeriod {
  int first = 0;
  int last = 0;
  bool updating = false;
};

/// What `safeset filter` computed (filled by jobs/filter_job.hpp).
struct FilterJobResult {
  /// The true plant: "discrete-time", "continuous-time (sampled exactly)" or the kind of the
  /// nonlinear plant, e.g. "quadrotor_longitudinal_6d (dopri5)".
  std::string plant;
  std::string training_source;   ///< "uniform" or the --data file
  Index training_samples = 0;
  IdentifiedModel model;
  FilterModel initial;           ///< the identified problem and its design
  double identify_seconds = 0.0, design_seconds = 0.0;
  int steps = 0;
  std::uint64_t seed = 0;
  UpdateOptions update;
  UpdatingFilterCounts counts;
  std::vector<UpdateRecord> updates;
  std::vector<BackupPeriod> backup_periods;
  int state_violations = 0, input_violations = 0;
  std::vector<int> violation_steps;  ///< k with x(t_{k+1}) ∉ X or u(t_k) ∉ U (first 100)
  TimeStats filter_step;         ///< wall clock of UpdatingSafetyFilter::step, without the simulated clock's wait
  TimeStats update_seconds;      ///< measured durations of the updates
  std::vector<Vector> states, desired, applied;  ///< x(t_k), ũ(t_k), u(t_k)
  double total_seconds = 0.0;
  [[nodiscard]] int totalViolations() const { return state_violations + input_violations; }
};

[[nodiscard]] nlohmann::json filterResultToJson(const ProblemSpec& spec, const FilterJobResult& result);

}  // namespace safeset
