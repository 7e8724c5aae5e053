#pragma once
/// The `safeset identify` job: a conformant DT model from training data (filter/identification.hpp)
/// and the spec file that holds it (formats/identified_spec.hpp).
#include <string>
#include <string_view>

#include "safeset/filter/identification.hpp"
#include "safeset/formats/identified_spec.hpp"

namespace safeset {

struct IdentifyJobOptions {
  IdentificationMethod method = IdentificationMethod::Box;
  /// G_fixed of the zonotope method (5.7) as a rule (generatorsFromRule); required by it,
  /// rejected by the others.
  std::string generators;
  double dt = 1.0;             ///< sampling period written into the spec
  std::string template_text;   ///< template of the other spec sections ("" = none)
  std::string template_source; ///< its name in messages
};

struct IdentifyJobResult {
  IdentifiedModel model;
  IdentifiedSpec spec;
};

/// G_fixed from a rule: "identity" (I), "half_circle:P" (n_x = 2, P unit vectors at angles
/// π i / P), "half_sphere:P" or "half_sphere:P:SEED" (synthesis/generator_rules.hpp; seed 1),
/// "pairs:M:A-B,C-D,.." (coupledPairGenerators: I and the off-axis directions of half_circle:M
/// in each plane of the coupled states A, B, numbered from 1). InvalidInput naming the accepted forms otherwise.
[[nodiscard]] Matrix generatorsFromRule(std::string_view rule, Index nx);

/// Identifies the model and writes its spec text. With the zonotope method and a template
/// that has constraints.state, the model's state_scaling is s_X* of (5.7d). Throws what
/// identifyModel and identifiedSpec throw.
[[nodiscard]] IdentifyJobResult computeIdentifyJob(const TransitionData& data, const IdentifyJobOptions& options);

}  // namespace safeset
