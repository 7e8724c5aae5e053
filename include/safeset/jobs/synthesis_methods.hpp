#pragma once
/// The method registry: one row per safe-set method that `safeset synth` runs. A row holds the
/// method's canonical id (the dissertation's numbering, "alg3.1", "cop3.20", ...), its
/// descriptive name (also accepted in specs), the keys its `synthesis:` section accepts, what it
/// requires, the parser that fills its own options struct, and the function that runs it.
/// Everything that lists methods reads this table: the spec parser and its messages ("unknown
/// key X for method Y, accepted: ..."), `safeset synth --help` and `--list-methods`, the method
/// table of docs/methods.md (checked against `--list-methods` by tests/apps/methods_doc.sh).
///
/// Naming: the descriptive name is the method's header in synthesis/ and, in camelCase, its
/// function and options struct (small_state_feedback -> synthesis/small_state_feedback.hpp,
/// smallStateFeedback, SmallStateFeedbackOptions). Two families share a header: the large safe
/// sets large_zero_terminal/large_terminal/large_self_returning (synthesis/large_safe_set.hpp,
/// LargeSafeSetOptions) and the Section 2.4 baselines rpi_outer/rci_inner
/// (synthesis/invariant_baselines.hpp).
///
/// Adding a method: its files in synthesis/ (header, source, test), its options struct below
/// and in MethodOptions, one row in synthesis_methods.cpp (keys, parser, run), and the spec in
/// examples/. docs/contributing.md walks through it.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "safeset/core/progress.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/formats/spec_node.hpp"
#include "safeset/synthesis/invariant_baselines.hpp"
#include "safeset/synthesis/large_safe_set.hpp"
#include "safeset/synthesis/safe_set_result.hpp"
#include "safeset/synthesis/scaled_state_feedback.hpp"
#include "safeset/synthesis/small_disturbance_feedback.hpp"
#include "safeset/synthesis/small_rci.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"

namespace safeset {

struct SynthesisSpec;

/// G_fixed of the generator-scaling methods, as written in the spec.
struct GeneratorSpec {
  enum class Kind { Explicit, HalfCircle, HalfSphere, Identity, FromNested, FromFile };
  Kind kind = Kind::Identity;
  Matrix explicit_generators;   ///< Explicit: n_x × m
  Index count = 0;              ///< HalfCircle, HalfSphere
  std::uint64_t seed = 1;       ///< HalfSphere
  std::string nested;           ///< FromNested: "small" or "terminal"
  std::string file;             ///< FromFile: resolved path
  /// FromNested/FromFile: reduce(safe set, order, pca) first; nothing = its generators as they are.
  std::optional<double> order;
};

/// `small:` / `terminal:`: a nested section, a result file, or neither (the method's default).
struct NestedResultSpec {
  std::shared_ptr<const SynthesisSpec> section;
  std::optional<std::string> file;  ///< resolved path of {file: result.json}
  [[nodiscard]] bool given() const { return section != nullptr || file.has_value(); }
};

/// The options of each method as its section sets them: the library's options struct (fields
/// the section does not set keep the library defaults) plus what the spec adds (G_fixed as a
/// rule or file, nested sections).
struct SmallStateFeedbackSpec { SmallStateFeedbackOptions options; };            // alg3.1
struct SmallRciSpec { SmallRciOptions options; };                                 // cop3.15
struct SmallDisturbanceFeedbackSpec { SmallDisturbanceFeedbackOptions options; }; // alg3.2
struct ScaledStateFeedbackSpec {                                                  // alg3.3
  ScaledStateFeedbackOptions options;
  NestedResultSpec small;  ///< default: Alg. 3.1 with ε = 0.01
};
struct LargeZeroTerminalSpec {                                                    // cop3.20
  LargeSafeSetOptions options;
  GeneratorSpec generators;
  NestedResultSpec small;  ///< the recurrent set S_Kx; default: Alg. 3.1 with ε = 0.01
};
struct LargeTerminalSpec {                                                        // cop3.22
  LargeSafeSetOptions options;
  GeneratorSpec generators;
  NestedResultSpec terminal;  ///< required
};
struct LargeSelfReturningSpec {                                                   // cop3.23
  LargeSafeSetOptions options;
  GeneratorSpec generators;
};
struct RpiOuterSpec { RpiOuterOptions options; };                                 // alg2.1
struct RciInnerSpec { RciInnerOptions options; };                                 // alg2.2

using MethodOptions =
    std::variant<SmallStateFeedbackSpec, SmallRciSpec, SmallDisturbanceFeedbackSpec, ScaledStateFeedbackSpec,
                 LargeZeroTerminalSpec, LargeTerminalSpec, LargeSelfReturningSpec, RpiOuterSpec, RciInnerSpec>;

/// The LargeSafeSetOptions of a (3.20)/(3.22)/(3.23) section's options; nullptr for the others.
[[nodiscard]] const LargeSafeSetOptions* largeSafeSetOptions(const MethodOptions& options);

/// One parsed `synthesis:` section (or nested `small:`/`terminal:`).
struct SynthesisSpec {
  std::string method;  ///< canonical id
  std::string path;    ///< field path ("synthesis", "synthesis.small", ...)
  MethodOptions options;

  /// The options of method T (precondition: the section is of that method).
  template <class T>
  [[nodiscard]] const T& as() const { return std::get<T>(options); }
};

/// When a method needs the gain K of u = K x(t_k) (the spec's feedback section).
enum class FeedbackNeed { None, Always, WithStateFeedbackController };

/// One accepted key of a method's section, with the one line the docs show for it.
struct MethodKey {
  std::string_view name;
  std::string_view doc;
};

/// What a method run produced (the job takes it over).
struct MethodOutcome {
  std::optional<SafeSetResult> result;              ///< every method but alg2.2
  std::shared_ptr<const SafeSetResult> recurrent;   ///< cop3.20: S_Kx
  std::optional<PolytopicRciResult> rci;            ///< alg2.2
};

class MethodContext;

/// One row of the registry.
struct SynthesisMethod {
  std::string_view id;         ///< canonical id, "alg3.1"
  std::string_view name;       ///< descriptive name, "small_state_feedback"
  std::string_view reference;  ///< where the dissertation defines it, "Alg. 3.1"
  std::string_view summary;    ///< one line: what it computes
  std::vector<MethodKey> keys; ///< accepted keys besides `method`
  FeedbackNeed feedback = FeedbackNeed::None;
  /// False for methods without an explicit controller (alg2.2): they cannot be nested.
  bool nestable = true;
  /// Parses the section's keys (already checked against `keys`) into the method's options.
  MethodOptions (*parse)(const SpecNode& section, const ProblemSpec& spec) = nullptr;
  /// Runs the method; the certificate gate is the caller's (runSynthesisSection).
  MethodOutcome (*run)(const SynthesisSpec& section, const MethodContext& context) = nullptr;

  [[nodiscard]] bool needsFeedback(const SynthesisSpec& section) const;
};

/// The registry, in the dissertation's order.
[[nodiscard]] const std::vector<SynthesisMethod>& synthesisMethods();
/// The row of a canonical id or descriptive name; nullptr if unknown.
[[nodiscard]] const SynthesisMethod* findSynthesisMethod(std::string_view id_or_name);
/// Canonical id ("alg3.1", ...) of a method id or descriptive name; nothing if unknown.
[[nodiscard]] std::optional<std::string> canonicalMethodId(std::string_view name);
/// The descriptive name of a canonical id ("alg3.1" -> "small_state_feedback").
[[nodiscard]] std::string methodDescriptiveName(std::string_view id);
/// The registry as a markdown table (id, name, reference, needs K, keys), for --list-methods
/// and docs/methods.md.
[[nodiscard]] std::string synthesisMethodsMarkdown();

/// Parses spec.sections["synthesis"] (InvalidInput "synthesis: missing ..." if absent); vector
/// sizes are checked against the spec's system, file names resolved against spec.source.
/// Messages name the field path; an unknown key names the method and its accepted keys.
[[nodiscard]] SynthesisSpec parseSynthesisSection(const ProblemSpec& spec);

/// What a run needs besides its section: the spec (messages, files), the problem and where
/// progress lines go. Also runs nested sections and reads nested result files.
class MethodContext {
 public:
  MethodContext(const ProblemSpec& spec, const SafeSetProblem& problem, ProgressSink progress)
      : spec_(spec), problem_(problem), progress_(std::move(progress)) {}

  [[nodiscard]] const ProblemSpec& spec() const { return spec_; }
  [[nodiscard]] const SafeSetProblem& problem() const { return problem_; }
  /// The sink for `section`: lines of nested sections are prefixed by their field path.
  [[nodiscard]] ProgressSink progressFor(const SynthesisSpec& section) const;
  /// Runs a nested section (a method with a controller) and returns its certified result.
  [[nodiscard]] SafeSetResult runNested(const SynthesisSpec& section) const;
  /// A result read from a file, checked to belong to this problem's sampled model.
  [[nodiscard]] SafeSetResult resultFromFile(const std::string& file, const std::string& field) const;
  /// The nested result of `nested` (section or file), or Alg. 3.1 with ε = 0.01 if neither is
  /// given; `field` is its path ("synthesis.small").
  [[nodiscard]] SafeSetResult resolveNested(const NestedResultSpec& nested, const std::string& field) const;

 private:
  const ProblemSpec& spec_;
  const SafeSetProblem& problem_;
  ProgressSink progress_;
};

/// Runs one section through its row: checks the feedback requirement, reports
/// "<id>: started", runs, and throws NotCertified unless the certificate of the result holds
/// (a method never hands back an uncertified set).
[[nodiscard]] MethodOutcome runSynthesisSection(const SynthesisSpec& section, const MethodContext& context);

}  // namespace safeset
