#pragma once
/// The simulate report file (docs/results.md "simulate"): the violations counted by
/// `safeset simulate` and, if asked for, the recorded trajectories (drawn by `plot`).
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "safeset/formats/spec.hpp"
#include "safeset/formats/synth_result.hpp"
#include "safeset/reach/simulation.hpp"

namespace safeset {

/// Most sub-step states written per kept trajectory (longer runs are thinned evenly).
inline constexpr std::size_t kMaxReportedSubstates = 20000;

struct RunViolation {
  int run = 0;
  int step = 0;         ///< sampling step k
  int substep = 0;      ///< sub-step j within [t_k, t_{k+1}) (state violations)
  std::string kind;     ///< "state", "input", "controller"
  double margin = 0.0;  ///< state/input: the row margin; controller: NaN
  std::string message;  ///< controller: the runtime's message
};

struct SimulateJobReport {
  int runs = 0, steps = 0, substeps = 1;
  std::uint64_t seed = 1;
  long long state_violations = 0;       ///< sub-step states outside X
  long long input_violations = 0;       ///< inputs outside U
  long long controller_violations = 0;  ///< runs whose controller failed
  int runs_with_violation = 0;
  double worst_state_margin = 0.0, worst_input_margin = 0.0;
  std::vector<RunViolation> first_violations;  ///< first violation of each failing run (capped)
  std::vector<Trajectory> trajectories;        ///< runs 0..keep_trajectories-1, in run order
  double seconds = 0.0;
  [[nodiscard]] long long totalViolations() const {
    return state_violations + input_violations + controller_violations;
  }
};

/// The report file: safeset_version, command "simulate", spec, result, method, runs, steps,
/// substeps, seed, violations {state, input, controller, total}, runs_with_violation,
/// worst_state_margin, worst_input_margin, seconds, first_violations [{run, step, substep,
/// kind, margin, message}], tolerance, constraints_at; if trajectories were kept also
/// trajectories [{run, states, inputs, substates, substate_stride}] (lists of vectors,
/// Trajectory's fields; substates thinned to every substate_stride-th one plus the last when a
/// run has more than kMaxReportedSubstates).
[[nodiscard]] nlohmann::json simulateReportToJson(const ProblemSpec& spec, const std::string& result_source,
                                                  const SynthResultFile& result, const SimulateJobReport& report);

}  // namespace safeset
