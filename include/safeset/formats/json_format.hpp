#pragma once
/// JSON form of sets and matrices, shared by every command that writes or reads results:
///   vector   [v1, v2, ..]
///   matrix   [[row 1], [row 2], ..]                       (list of rows)
///   zonotope {"center": [..], "generators": [g1, g2, ..]} (each g one generator vector of the
///                                                          set's dimension; [] = a point)
///   interval {"lower": [..], "upper": [..]}
///   polytope {"H": [[..], ..], "h": [..]}                 ({x : H x <= h})
/// Readers throw Error(InvalidInput) with one line "<path>: <problem>", where `path` is the
/// caller's name of the value (e.g. "reach.json: time_point[3]").
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>

#include "safeset/core/linalg.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

[[nodiscard]] nlohmann::json vectorToJson(const Vector& v);
[[nodiscard]] nlohmann::json matrixToJson(const Matrix& m);
[[nodiscard]] nlohmann::json zonotopeToJson(const Zonotope& z);
[[nodiscard]] nlohmann::json intervalToJson(const Interval& box);
[[nodiscard]] nlohmann::json polytopeToJson(const HPolytope& p);

/// expected_size / expected dimensions < 0 accept any non-zero size.
[[nodiscard]] Vector vectorFromJson(const nlohmann::json& j, const std::string& path, Index expected_size = -1);
[[nodiscard]] Matrix matrixFromJson(const nlohmann::json& j, const std::string& path, Index expected_rows = -1,
                                    Index expected_cols = -1);
[[nodiscard]] Zonotope zonotopeFromJson(const nlohmann::json& j, const std::string& path, Index expected_dim = -1);
[[nodiscard]] Interval intervalFromJson(const nlohmann::json& j, const std::string& path, Index expected_dim = -1);
[[nodiscard]] HPolytope polytopeFromJson(const nlohmann::json& j, const std::string& path, Index expected_dim = -1);

/// Parses JSON text; syntax errors are InvalidInput "<source>: JSON syntax error ...".
[[nodiscard]] nlohmann::json parseJson(const std::string& text, std::string_view source);
/// Reads and parses a JSON file (IoError if it cannot be read).
[[nodiscard]] nlohmann::json readJsonFile(const std::string& path);
/// Writes `j` (indented by `indent` spaces with every array of numbers on one line, or compact
/// if indent < 0) followed by a newline to `path`,
/// or to stdout if `path` is "-". Missing parent directories are created. The file is written
/// to a temporary name and renamed, so a failed run never leaves a truncated result.
/// IoError on failure.
void writeJsonFile(const nlohmann::json& j, const std::string& path, int indent = 2);

}  // namespace safeset
