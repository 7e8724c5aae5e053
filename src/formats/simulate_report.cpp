// The simulate report file.
#include "safeset/formats/simulate_report.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "safeset/formats/json_format.hpp"
#include "safeset/formats/version.hpp"

namespace safeset {

nlohmann::json simulateReportToJson(const ProblemSpec& spec, const std::string& result_source,
                                    const SynthResultFile& file, const SimulateJobReport& report) {
  const auto finiteOrNull = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["safeset_version"] = safesetVersion();
  j["command"] = "simulate";
  j["spec"] = spec.source;
  j["result"] = result_source;
  j["method"] = file.result.method;
  j["runs"] = report.runs;
  j["steps"] = report.steps;
  j["substeps"] = report.substeps;
  j["seed"] = report.seed;
  j["violations"] = {{"state", report.state_violations},
                     {"input", report.input_violations},
                     {"controller", report.controller_violations},
                     {"total", report.totalViolations()}};
  j["runs_with_violation"] = report.runs_with_violation;
  j["worst_state_margin"] = finiteOrNull(report.worst_state_margin);
  j["worst_input_margin"] = finiteOrNull(report.worst_input_margin);
  j["tolerance"] = kSimulationConstraintTolerance;
  j["constraints_at"] = file.sampling_times_only ? "sampling" : "continuous";
  nlohmann::json first = nlohmann::json::array();
  for (const RunViolation& v : report.first_violations) {
    first.push_back({{"run", v.run},
                     {"step", v.step},
                     {"substep", v.substep},
                     {"kind", v.kind},
                     {"margin", finiteOrNull(v.margin)},
                     {"message", v.message}});
  }
  j["first_violations"] = std::move(first);
  if (!report.trajectories.empty()) {
    // Every stride-th vector and the last one.
    const auto vectors = [](const std::vector<Vector>& vs, std::size_t stride) {
      nlohmann::json list = nlohmann::json::array();
      for (std::size_t i = 0; i < vs.size(); i += stride) list.push_back(vectorToJson(vs[i]));
      if (!vs.empty() && (vs.size() - 1) % stride != 0) list.push_back(vectorToJson(vs.back()));
      return list;
    };
    nlohmann::json trajectories = nlohmann::json::array();
    for (std::size_t r = 0; r < report.trajectories.size(); ++r) {
      const Trajectory& t = report.trajectories[r];
      const std::size_t n = t.substates.size();
      const std::size_t stride =
          n > kMaxReportedSubstates ? (n - 1 + kMaxReportedSubstates - 2) / (kMaxReportedSubstates - 1) : 1;
      trajectories.push_back({{"run", r},
                              {"states", vectors(t.states, 1)},
                              {"inputs", vectors(t.inputs, 1)},
                              {"substates", vectors(t.substates, stride)},
                              {"substate_stride", stride}});
    }
    j["trajectories"] = std::move(trajectories);
  }
  j["seconds"] = report.seconds;
  return j;
}

}  // namespace safeset
