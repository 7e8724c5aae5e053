#pragma once
/// Reader of CommonRoad XML scenario files, formats 2018b and 2020a (the XSDs are in
/// ../shared/data/commonroad/xsd/). Malformed or unknown content throws
/// Error(InvalidInput, "<source>:<line>: <element>: <what>"); a missing file Error(IoError).
/// Never crashes on any byte sequence (fuzz-tested).
#include <string>
#include <string_view>

#include "safeset/traffic/scenario.hpp"

namespace safeset::traffic {

/// Parses the XML text; `source_name` is used in error messages (usually the path).
[[nodiscard]] Scenario parseCommonRoad(std::string_view xml_text, std::string_view source_name);

/// Reads and parses a file.
[[nodiscard]] Scenario readCommonRoad(const std::string& path);

}  // namespace safeset::traffic
