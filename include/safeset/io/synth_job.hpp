#pragma once
/// The `safeset synth` job: the `synthesis:` section of a spec, the dispatch to the safe-set
/// methods of Chapter 3 (synthesis/), and the JSON result file (read back by `simulate`, by
/// `generators: {file: ..}` and by `terminal: {file: ..}`).
///
/// Section format (README "synthesis section"; every key below is checked against the
/// method's list, unknown or inapplicable keys are errors naming their path):
///   method: alg3.1 | small_state_feedback          Alg. 3.1   (epsilon, max_steps, reduction,
///                                                              max_disturbance_generators)
///           cop3.15 | small_rci                     (3.15)     (generators: count, max_generators,
///                                                              scaling_point, disturbance_order)
///           alg3.2 | small_disturbance_feedback     Alg. 3.2   (order, steps, scaling_point,
///                                                              reduction: one name, max_iterations,
///                                                              disturbance_order)
///           alg3.3 | scaled_state_feedback          Alg. 3.3   (epsilon, max_disturbance_generators,
///                                                              small)
///           cop3.20 | large_zero_terminal           (3.20)     (steps, cost, generators, small, ...)
///           cop3.22 | large_terminal                (3.22)     (steps, cost, generators, terminal,
///                                                              controller, ...)
///           cop3.23 | large_self_returning          (3.23)     (steps, cost, generators, controller, ...)
///           alg2.1 | rpi_outer                      Alg. 2.1   (epsilon, max_iterations)
///           alg2.2 | rci_inner                      Alg. 2.2   (epsilon, max_iterations)
///   steps: k | auto          cost: sum | geomean | logdet | box
///   controller: state_feedback | disturbance_feedback
///   generators: [[..], ..] | {rule: half_circle, count: n} | {rule: half_sphere, count: n, seed: s}
///             | {rule: identity} | {from: small | terminal, order: o} | {file: result.json, order: o}
///   constraints_at: continuous | sampling
///   small: {<a nested section>} | {file: result.json}    terminal: (the same)
/// Relative file names are resolved against the directory of the spec file.
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "safeset/core/progress.hpp"
#include "safeset/io/spec.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/invariant_baselines.hpp"
#include "safeset/synthesis/safe_set_result.hpp"
#include "safeset/synthesis/volume_cost.hpp"

namespace safeset {

/// Canonical id ("alg3.1", ...) of a method id or descriptive name; nothing if unknown.
[[nodiscard]] std::optional<std::string> canonicalMethodId(std::string_view name);
/// The descriptive name of a canonical id ("alg3.1" -> "small_state_feedback").
[[nodiscard]] std::string methodDescriptiveName(std::string_view id);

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

/// One parsed `synthesis:` section (or nested `small:`/`terminal:`). Fields a method does not
/// use keep their defaults (the parser rejects keys the method does not accept).
struct SynthesisSpec {
  std::string method;                  ///< canonical id
  std::string path;                    ///< field path ("synthesis", "synthesis.small", ...)
  std::optional<double> epsilon;
  std::optional<int> max_steps;        ///< alg3.1: give-up step; cop3.2x: auto-steps limit
  std::optional<int> max_iterations;   ///< alg3.2, alg2.1, alg2.2
  int steps = 1;
  bool auto_steps = false;
  std::optional<double> cost_tolerance;
  Index order = 1;                     ///< alg3.2: o_{x,0}
  std::optional<Vector> scaling_point;
  VolumeCost cost = VolumeCost::Sum;
  ControllerKind controller = ControllerKind::StateFeedback;
  std::optional<GeneratorSpec> generators;
  Index generator_count = 0;           ///< cop3.15 (0 = search the smallest feasible count)
  std::optional<Index> max_generators; ///< cop3.15 search limit
  std::vector<ReductionMethod> reduction;  ///< empty = the method's default
  Index max_disturbance_generators = 0;
  Index disturbance_order = 1;
  bool sampling_times_only = false;    ///< constraints_at: sampling
  std::shared_ptr<const SynthesisSpec> small, terminal;
  std::optional<std::string> small_file, terminal_file;  ///< {file: ..} instead of a nested section
};

/// Parses spec.sections["synthesis"] (InvalidInput "synthesis: missing ..." if absent); vector
/// sizes are checked against the spec's system, file names resolved against spec.source.
[[nodiscard]] SynthesisSpec parseSynthesisSection(const ProblemSpec& spec);

/// The SafeSetProblem of a spec: the sampled model (discretize), X and U (required:
/// InvalidInput naming constraints.state / constraints.input otherwise) and K from the feedback
/// section if it has one (resolveFeedback; empty otherwise). Used by synth, benchmarks and the
/// table report, so all of them solve the same problem.
[[nodiscard]] SafeSetProblem makeSafeSetProblem(const ProblemSpec& spec,
                                                const DiscretizationOptions& discretization = {});

struct SynthJobOptions {
  DiscretizationOptions discretization;
  ProgressSink progress;  ///< one line per event, prefixed by the method id
};

struct SynthJobResult {
  SynthesisSpec synthesis;
  SafeSetProblem problem;
  bool K_from_lqr = false;
  /// Every method but alg2.2.
  std::optional<SafeSetResult> result;
  /// cop3.20: the recurrent safe set S_Kx the correction sequence hands over to (Prop. 3.12).
  std::shared_ptr<const SafeSetResult> recurrent;
  /// alg2.2 (a polytope; it has no explicit controller, so `simulate` cannot run it).
  std::optional<PolytopicRciResult> rci;
  double discretize_seconds = 0.0, total_seconds = 0.0;
};

/// Runs the job: discretizes the model, resolves K (feedback section; required by the
/// state-feedback methods), X and U (required), runs nested specs first, then the method.
/// Throws NotCertified if the certificate of the returned set does not hold (never returns an
/// uncertified set), Infeasible / SolverFailure / InvalidInput as the methods do.
[[nodiscard]] SynthJobResult computeSynthJob(const ProblemSpec& spec, const SynthJobOptions& options);

/// The result file (README "Result format (synth)"):
///   safeset_version, command "synth", spec, name, method, method_name, system {time, dt, A_D, B_D},
///   names, feedback ("lqr" | "given" | "none"), constraints_at ("continuous" | "sampling": where
///   the guarantee holds),
///   safe_set, controller {type, K, correction, after, terminal}, disturbance_set_dt (W~,
///   augmented), return_step, scaling, cost, certificate {holds, min_margin, summary, checks},
///   timing {discretize_s, model_s, solve_s, certify_s, total_s}, solver {...},
///   details {values, series, notes}, recurrent (cop3.20).
/// alg2.2 instead: safe_set_polytope {H, h}, volume, iterations, certified, timing.
[[nodiscard]] nlohmann::json synthResultToJson(const ProblemSpec& spec, const SynthJobResult& result);

/// The method-level part of a result (everything from safe_set to details) — also the form of
/// controller.terminal.
[[nodiscard]] nlohmann::json safeSetResultToJson(const SafeSetResult& result);

/// Reads a result (top level or a terminal) back. `nx`, `nu` < 0 take the dimensions from the
/// file. InvalidInput "<path>: <field>: <problem>" on any missing or malformed entry.
[[nodiscard]] SafeSetResult safeSetResultFromJson(const nlohmann::json& j, const std::string& path,
                                                  Index nx = -1, Index nu = -1);

/// A synth result file with the system it was computed for.
struct SynthResultFile {
  SafeSetResult result;
  TimeDomain time = TimeDomain::Continuous;
  double dt = 0.0;
  Matrix A_D, B_D;
  /// "constraints_at": "sampling" — X and U are guaranteed at sampling times only (Fig. 3.8).
  bool sampling_times_only = false;
};
[[nodiscard]] SynthResultFile synthResultFromJson(const nlohmann::json& j, const std::string& source);
[[nodiscard]] SynthResultFile readSynthResultFile(const std::string& path);

}  // namespace safeset
