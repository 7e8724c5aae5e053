#pragma once
/// Problem specification files (YAML; JSON is accepted as YAML flow syntax). Format, with
/// n_x states, n_u inputs and n_w disturbances (n_w = columns of E):
///
///   name: "..."                      # optional, free text
///   description: "..."               # optional, free text
///   system:
///     time: continuous | discrete    # required
///     A: [[..], ..]                  # n_x × n_x, list of rows
///     B: [[..], ..]                  # n_x × n_u
///     E: [[..], ..]                  # optional, n_x × n_w, default I (n_w = n_x)
///     dt: 0.1                        # sampling period [s] > 0; required for continuous,
///                                    # optional for discrete (default 1, the step length)
///   constraints:                     # optional section; each entry optional
///     state: {lower: [..], upper: [..]} | {H: [[..]], h: [..]}    # X ⊂ R^{n_x}
///     input: {lower: [..], upper: [..]} | {H: [[..]], h: [..]}    # U ⊂ R^{n_u}
///   disturbance: {lower: [..], upper: [..]} | {center: [..], generators: [[..], ..]}  # W ⊂ R^{n_w}
///   feedback: {lqr: {Q: [[..]], R: [[..]]}} | {K: [[..]]}   # optional; u = K x(t_k); K is n_u × n_x
///                                    # (needed by reach and the state-feedback methods)
///   initial_set: {lower: [..], upper: [..]} | {center: [..], generators: [[..], ..]}  # ⊂ R^{n_x}
///   names: {states: [..], inputs: [..], disturbances: [..]}  # optional, each optional
///   synthesis: ...                   # sections reserved for later commands, kept unparsed
///
/// Zonotope generators are a list of vectors (each one generator of the set's dimension; an
/// empty list is a single point). Every number must be a finite plain number (no quoted
/// strings, no .nan/.inf). Unknown keys are errors. lqr: K = dlqr(A_D, B_D, Q, R) of the
/// sampled pair (docs/numerics.md §4.2), Q symmetric PSD (n_x × n_x), R symmetric PD (n_u × n_u).
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "safeset/formats/spec_node.hpp"
#include "safeset/reach/linear_system.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

struct LqrWeights {
  Matrix Q;  ///< n_x × n_x, symmetric PSD
  Matrix R;  ///< n_u × n_u, symmetric PD
};

/// The feedback u = K x(t_k): at most one of `K` (given gain) and `lqr` (weights) is set
/// (neither if the spec has no feedback section).
struct FeedbackSpec {
  std::optional<Matrix> K;          ///< n_u × n_x
  std::optional<LqrWeights> lqr;
};

/// Sections the parser keeps unparsed for later commands (everything else unknown is an error).
inline constexpr std::string_view kReservedSpecSections[] = {"synthesis", "simulation", "control", "filter",
                                                             "plot", "mpc"};

struct ProblemSpec {
  std::string source;                            ///< file name used in messages
  LinearSystem system;                           ///< validated; E = I if omitted
  std::optional<HPolytope> state_constraints;    ///< X (box form converted by (2.6))
  std::optional<HPolytope> input_constraints;    ///< U
  Zonotope disturbance;                          ///< W ⊂ R^{n_w}
  FeedbackSpec feedback;
  std::optional<Zonotope> initial_set;           ///< ⊂ R^{n_x}
  std::optional<std::string> name;
  std::optional<std::string> description;
  std::optional<std::vector<std::string>> state_names;        ///< n_x entries
  std::optional<std::vector<std::string>> input_names;        ///< n_u entries
  std::optional<std::vector<std::string>> disturbance_names;  ///< n_w entries
  /// Reserved sections (kReservedSpecSections) present in the file, unparsed, with their
  /// field paths, so the command that owns a section parses it with the same error messages.
  std::map<std::string, SpecNode> sections;
};

/// {lower, upper} (box, (2.6)) or {H, h} (half-spaces) in R^n, for the constraint fields and the
/// sections parsed later; empty polytopes are rejected (InvalidInput naming the node).
[[nodiscard]] HPolytope parseSpecPolytope(const SpecNode& node, Index n);
/// {lower, upper} (box, generators diag(radius) (2.5)) or {center, generators} in R^n.
[[nodiscard]] Zonotope parseSpecZonotope(const SpecNode& node, Index n);

/// Parses a spec from text. `source_name` prefixes every message (e.g. the file name).
/// Throws Error(InvalidInput) with a one-line message naming the field path on any problem:
/// syntax errors (with line and column), missing/unknown/duplicate keys, non-numeric, NaN or
/// infinite entries, wrong shapes, dt missing or <= 0 for CT, lower > upper, empty constraint
/// polytopes, non-symmetric or indefinite LQR weights.
[[nodiscard]] ProblemSpec parseSpec(const std::string& text, std::string_view source_name);

/// Reads and parses the file at `path` (ErrorCode::IoError if it cannot be read).
[[nodiscard]] ProblemSpec loadSpec(const std::string& path);

}  // namespace safeset
