#pragma once
/// The filter design (filter/filter_design.hpp) as JSON, to save it and load it again:
///   {"format": "safeset-filter-design", "version": 1,
///    "steps": k_x0, "erased_generators": e,
///    "fixed_generators": [g1, ..],            (G_fixed after erasing, list of vectors)
///    "G_P": [[..]], "G_P_inverse": [[..]] | null, "c_P_offset": [..],
///    "recurrent": <safe-set result>, "safe_set": <safe-set result>}   (formats/synth_result.hpp)
/// The reader checks every field (InvalidInput "<source>: <field>: <problem>").
#include <nlohmann/json_fwd.hpp>

#include <string>

#include "safeset/filter/filter_design.hpp"
#include "safeset/filter/model_update.hpp"

namespace safeset {

[[nodiscard]] nlohmann::json filterDesignToJson(const FilterDesign& design);

[[nodiscard]] FilterDesign filterDesignFromJson(const nlohmann::json& j, const std::string& source);

/// The filter file (Python's SafetyFilter.save/load): an identified model with its design,
///   {"format": "safeset-filter", "version": 1,
///    "model": {"dt", "A_D", "B_D", "W_D"}, "state_constraints", "input_constraints", "K",
///    "design": <filter design as above>}
/// (E = I, as identified). The reader checks every field and that the design's certificate holds.
[[nodiscard]] nlohmann::json filterModelToJson(const FilterModel& model);
[[nodiscard]] FilterModel filterModelFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace safeset
