#pragma once
/// Reader of CommonRoad XML scenario files, formats 2018b and 2020a (the XSDs are in
/// data/commonroad/xsd/). Malformed or unknown content throws
/// Error(InvalidInput, "<source>:<line>: <element>: <what>"); a missing file Error(IoError).
/// Never crashes on any byte sequence (fuzz-tested: tests/traffic, bench/fuzz_commonroad.cpp).
///
/// Read: lanelets (borders, predecessor/successor/adjacency with driving direction, types,
/// speed limits: 2018b <speedLimit>, 2020a MAX_SPEED traffic signs 274/274.1/R2-1 referenced
/// by <trafficSignRef>, the largest if several; a sign applies to the lanelets that reference
/// it), obstacles (2018b <obstacle>, 2020a static/dynamic/environment obstacles) with shapes
/// and exact trajectories, planning problems with goal intervals. Skipped as valid but
/// irrelevant: location, scenarioTags, traffic lights, intersections, stop lines, line
/// markings, signal states, user types. Rejected: interval or shape values where an exact
/// state is required (obstacle states, initial states), occupancySet and phantomObstacle
/// (set-valued predictions the data model cannot hold), unknown elements and versions.
/// Lanelets are sorted by id; every reference must resolve.
#include <string>
#include <string_view>

#include "safeset/traffic/scenario.hpp"

namespace safeset::traffic {

/// Parses the XML text; `source_name` is used in error messages (usually the path).
[[nodiscard]] Scenario parseCommonRoad(std::string_view xml_text, std::string_view source_name);

/// Reads and parses a file.
[[nodiscard]] Scenario readCommonRoad(const std::string& path);

}  // namespace safeset::traffic
