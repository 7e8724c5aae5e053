#pragma once
/// The DT spec `safeset identify` writes for an identified model (Sec. 5.3):
///
///   # comment lines: method, samples, conformance margin, time
///   system: {time: discrete, A: Â_D, B: B̂_D, E: I, dt: ..}
///   disturbance: {center: c, generators: [..]}      # Ŵ_D
///   <every top-level section of the template, unchanged>
///
/// The template (optional) is a YAML map with the sections identification cannot know:
/// name, description, constraints, feedback, initial_set, names and the reserved sections
/// (synthesis, ...); `system` and `disturbance` are written by identify and are errors there.
/// The text is parsed back by parseSpec before it is returned, so every file written is a
/// valid spec; with constraints, feedback and a synthesis section in the template it is
/// accepted by `safeset synth` as it is. Numbers are written as the shortest decimals that
/// read back as the same doubles (the model read back is bit for bit the identified one).
#include <optional>
#include <string>
#include <string_view>

#include "safeset/filter/identification.hpp"
#include "safeset/formats/spec.hpp"

namespace safeset {

struct IdentifiedSpec {
  std::string text;  ///< the YAML file
  ProblemSpec spec;  ///< `text` parsed back
};

/// `template_text` empty: no template. `dt` > 0 is the sampling period of the model (the step
/// length of a DT spec). InvalidInput "<template_source>: ..." on a bad template; Internal if
/// the written text does not parse back (a bug).
[[nodiscard]] IdentifiedSpec identifiedSpec(const IdentifiedModel& model, double dt, const std::string& template_text,
                                            std::string_view template_source);

}  // namespace safeset
