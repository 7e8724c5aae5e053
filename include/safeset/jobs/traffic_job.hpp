#pragma once
/// The `safeset traffic` job (Chapter 6): reads a CommonRoad scenario, takes the ego trajectory
/// from a CSV file or plans it along lanelet centre lines, and verifies it against the other
/// participants with Alg. 6.1 (traditional), Alg. 6.2 (anytime) or both, for time steps
/// k = 0..steps-1. Writes the JSON result and an SVG figure of one step.
/// The result file: formats/traffic_result.hpp; its figure: plot/traffic_figure.hpp.
#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "safeset/formats/traffic_result.hpp"

namespace safeset {

/// "M1,M2,M3" -> models (order kept); InvalidInput "<option>: ..." on unknown or repeated names
/// or an empty list.
[[nodiscard]] std::vector<traffic::OccupancyModelKind> parseModelList(const std::string& list,
                                                                      const std::string& option = "models");

/// "P,H,V" (m, rad, m/s, each finite and >= 0, H <= pi) -> measurement-error bounds;
/// InvalidInput "<option>: ..." otherwise.
[[nodiscard]] traffic::MeasurementError parseMeasurementError(const std::string& text, const std::string& option);

/// "ID:P,H,V" -> (participant id, bounds); InvalidInput "<option>: ..." otherwise.
[[nodiscard]] std::pair<int, traffic::MeasurementError> parseParticipantError(const std::string& text,
                                                                              const std::string& option);

/// Runs the job. InvalidInput (naming the option) for out-of-range options, a missing planning
/// problem, or a trajectory that does not cover the verified time span; errors of the reader,
/// the CSV parser and the planner as they come.
[[nodiscard]] TrafficJobResult runTrafficJob(const TrafficJobOptions& options);

}  // namespace safeset
