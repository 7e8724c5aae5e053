// The method registry: one row per method with its keys, parser and run function. The
// parsers share the readers of the common keys below; each fills its method's options struct.
#include "safeset/jobs/synthesis_methods.hpp"

#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/formats/synth_result.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/generator_rules.hpp"

namespace safeset {

namespace {

// ---- readers of the keys several methods share ----

std::string resolvePath(const ProblemSpec& spec, const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path p(file);
  if (p.is_absolute() || spec.source.empty()) return file;
  const fs::path dir = fs::path(spec.source).parent_path();
  return dir.empty() ? file : (dir / p).string();
}

ReductionMethod parseReduction(const SpecNode& node) {
  const std::string name = node.string();
  try {
    return parseReductionMethod(name);
  } catch (const Error& e) {
    node.fail(e.what());
  }
}

/// `reduction:` as a non-empty list of methods tried in order.
std::vector<ReductionMethod> reductionList(const SpecNode& v) {
  if (!v.isSequence() || v.size() == 0) {
    v.fail("expected a non-empty list of reduction methods (girard, pca, combastel, box)");
  }
  std::vector<ReductionMethod> out;
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(parseReduction(v.element(i)));
  return out;
}

double positiveNumber(const SpecNode& node) {
  const double v = node.number();
  if (v <= 0.0) node.fail("must be positive, got " + node.yaml().Scalar());
  return v;
}

int count(const SpecNode& node) { return static_cast<int>(node.integer(1, 1000000)); }

Index maxDisturbanceGenerators(const SpecNode& v, Index nx) {
  const auto m = static_cast<Index>(v.integer(0, 1000000));
  if (m != 0 && m < nx) v.fail("must be 0 (exact) or at least n_x = " + std::to_string(nx));
  return m;
}

Index disturbanceOrder(const SpecNode& v) { return static_cast<Index>(v.integer(0, 1000)); }

/// G_fixed; `nested` names the nested result {from: ..} may take it from ("" = none).
GeneratorSpec parseGenerators(const SpecNode& node, const ProblemSpec& spec, const std::string& method,
                              std::string_view nested) {
  const Index nx = spec.system.nx();
  GeneratorSpec g;
  if (node.isSequence()) {
    g.kind = GeneratorSpec::Kind::Explicit;
    if (node.size() == 0) node.fail("expected at least one generator vector");
    g.explicit_generators = node.columnList(nx, "generator");
    for (Index j = 0; j < g.explicit_generators.cols(); ++j) {
      if (g.explicit_generators.col(j).cwiseAbs().maxCoeff() == 0.0) {
        node.fail("generator " + std::to_string(j + 1) + " is zero (every generator must be a direction)");
      }
    }
    return g;
  }
  if (!node.isMap()) {
    node.fail("expected a list of generator vectors or a map {rule: ..}, {from: ..} or {file: ..}");
  }
  const bool rule = node.has("rule"), from = node.has("from"), file = node.has("file");
  if (static_cast<int>(rule) + static_cast<int>(from) + static_cast<int>(file) != 1) {
    node.fail("give exactly one of 'rule', 'from' and 'file'");
  }
  if (rule) {
    const std::string name = node.at("rule").choice({"half_circle", "half_sphere", "identity"});
    if (name == "identity") {
      node.requireMapWithKeys({"rule"});
      g.kind = GeneratorSpec::Kind::Identity;
      return g;
    }
    if (name == "half_circle") {
      node.requireMapWithKeys({"rule", "count"});
      if (nx != 2) {
        node.at("rule").fail("half_circle needs n_x = 2, the system has n_x = " + std::to_string(nx) +
                             " (use half_sphere)");
      }
      g.kind = GeneratorSpec::Kind::HalfCircle;
      g.count = node.at("count").integer(1, 100000);
      return g;
    }
    node.requireMapWithKeys({"rule", "count", "seed"});
    g.kind = GeneratorSpec::Kind::HalfSphere;
    g.count = node.at("count").integer(nx, 100000);
    if (auto seed = node.find("seed")) g.seed = static_cast<std::uint64_t>(seed->integer(0, 1LL << 53));
    return g;
  }
  if (from) {
    node.requireMapWithKeys({"from", "order"});
    g.kind = GeneratorSpec::Kind::FromNested;
    const SpecNode which = node.at("from");
    g.nested = which.choice({"small", "terminal"});
    if (g.nested != nested) {
      which.fail("method " + method + " has no nested '" + g.nested +
                 "' result (small: cop3.20, terminal: cop3.22)");
    }
  } else {
    node.requireMapWithKeys({"file", "order"});
    g.kind = GeneratorSpec::Kind::FromFile;
    g.file = resolvePath(spec, node.at("file").string());
  }
  if (auto order = node.find("order")) {
    g.order = order->number();
    if (*g.order < 1.0) order->fail("must be >= 1, got " + order->yaml().Scalar());
  }
  return g;
}

SynthesisSpec parseSection(const SpecNode& node, const ProblemSpec& spec);

/// `small:` / `terminal:`: a nested section or {file: result.json}.
NestedResultSpec parseNested(const SpecNode& node, const ProblemSpec& spec) {
  node.requireMap();
  NestedResultSpec nested;
  if (node.has("file")) {
    node.requireMapWithKeys({"file"});
    nested.file = resolvePath(spec, node.at("file").string());
    return nested;
  }
  nested.section = std::make_shared<const SynthesisSpec>(parseSection(node, spec));
  return nested;
}

/// The keys of the large safe sets (3.20)/(3.22)/(3.23) in LargeSafeSetOptions.
LargeSafeSetOptions parseLargeOptions(const SpecNode& node, const ProblemSpec& spec, const std::string& method) {
  LargeSafeSetOptions o;
  if (auto v = node.find("steps")) {
    if (v->yaml().IsScalar() && v->yaml().Scalar() == "auto") {
      o.auto_steps = true;
    } else {
      o.steps = static_cast<int>(v->integer(1, 100000));
    }
  }
  if (auto v = node.find("max_steps")) o.max_steps = count(*v);
  if (auto v = node.find("cost_tolerance")) o.cost_tolerance = positiveNumber(*v);
  if (auto v = node.find("cost")) o.cost = parseVolumeCost(v->choice({"sum", "geomean", "logdet", "box"}));
  if (auto v = node.find("controller")) {
    const std::string c = v->choice({"state_feedback", "disturbance_feedback"});
    o.controller = c == "state_feedback" ? ControllerKind::StateFeedback : ControllerKind::DisturbanceFeedback;
    if (method == "cop3.20" && o.controller != ControllerKind::StateFeedback) {
      v->fail("cop3.20 uses the state feedback (3.4) only (its terminal set is the recurrent set of u = K x)");
    }
  }
  if (auto v = node.find("disturbance_order")) o.disturbance_order = disturbanceOrder(*v);
  if (auto v = node.find("max_disturbance_generators")) {
    o.max_disturbance_generators = maxDisturbanceGenerators(*v, spec.system.nx());
    o.certify.max_disturbance_generators = o.max_disturbance_generators;
  }
  if (auto v = node.find("constraints_at")) o.sampling_times_only = v->choice({"continuous", "sampling"}) == "sampling";
  return o;
}

GeneratorSpec requiredGenerators(const SpecNode& node, const ProblemSpec& spec, const std::string& method,
                                 std::string_view nested) {
  if (!node.has("generators")) {
    node.fail("missing required field 'generators' (G_fixed of " + method +
              ": a list of vectors, {rule: half_circle|half_sphere|identity, ..}, {from: ..} or {file: ..})");
  }
  return parseGenerators(node.at("generators"), spec, method, nested);
}

// ---- parsers, one per method ----

MethodOptions parseSmallStateFeedback(const SpecNode& node, const ProblemSpec& spec) {
  SmallStateFeedbackSpec m;
  SmallStateFeedbackOptions& o = m.options;
  if (auto v = node.find("epsilon")) o.epsilon = positiveNumber(*v);
  if (auto v = node.find("max_steps")) o.max_steps = count(*v);
  if (auto v = node.find("reduction")) o.reduction_methods = reductionList(*v);
  if (auto v = node.find("max_disturbance_generators")) {
    o.max_disturbance_generators = maxDisturbanceGenerators(*v, spec.system.nx());
    o.certify.max_disturbance_generators = o.max_disturbance_generators;
  }
  return m;
}

MethodOptions parseSmallRci(const SpecNode& node, const ProblemSpec& spec) {
  SmallRciSpec m;
  SmallRciOptions& o = m.options;
  if (auto v = node.find("generators")) o.generators = static_cast<Index>(v->integer(1, 100000));
  if (auto v = node.find("max_generators")) o.max_generators = static_cast<Index>(v->integer(1, 100000));
  if (auto v = node.find("scaling_point")) o.scaling_point = v->vector(spec.system.nx());
  if (auto v = node.find("disturbance_order")) o.disturbance_order = disturbanceOrder(*v);
  return m;
}

MethodOptions parseSmallDisturbanceFeedback(const SpecNode& node, const ProblemSpec& spec) {
  SmallDisturbanceFeedbackSpec m;
  SmallDisturbanceFeedbackOptions& o = m.options;
  if (auto v = node.find("order")) o.order = static_cast<Index>(v->integer(1, 1000));
  if (auto v = node.find("steps")) {
    if (v->yaml().IsScalar() && v->yaml().Scalar() == "auto") {
      v->fail("alg3.2 needs a fixed number of steps k_x0 (an integer)");
    }
    o.steps = static_cast<int>(v->integer(1, 100000));
  }
  if (auto v = node.find("scaling_point")) o.scaling_point = v->vector(spec.system.nx());
  if (auto v = node.find("reduction")) {
    // Alg. 3.2 reduces with one method (3.18): a name or a list of one.
    if (v->isSequence()) {
      if (v->size() != 1) v->fail("alg3.2 takes one reduction method");
      o.reduction = parseReduction(v->element(0));
    } else {
      o.reduction = parseReduction(*v);
    }
  }
  if (auto v = node.find("max_iterations")) o.max_iterations = count(*v);
  if (auto v = node.find("disturbance_order")) o.disturbance_order = disturbanceOrder(*v);
  return m;
}

MethodOptions parseScaledStateFeedback(const SpecNode& node, const ProblemSpec& spec) {
  ScaledStateFeedbackSpec m;
  ScaledStateFeedbackOptions& o = m.options;
  if (auto v = node.find("epsilon")) o.epsilon = positiveNumber(*v);
  if (auto v = node.find("max_disturbance_generators")) {
    o.max_disturbance_generators = maxDisturbanceGenerators(*v, spec.system.nx());
    o.certify.max_disturbance_generators = o.max_disturbance_generators;
  }
  if (auto v = node.find("small")) m.small = parseNested(*v, spec);
  return m;
}

MethodOptions parseLargeZeroTerminal(const SpecNode& node, const ProblemSpec& spec) {
  LargeZeroTerminalSpec m;
  m.options = parseLargeOptions(node, spec, "cop3.20");
  if (auto v = node.find("small")) m.small = parseNested(*v, spec);
  m.generators = requiredGenerators(node, spec, "cop3.20", "small");
  return m;
}

MethodOptions parseLargeTerminal(const SpecNode& node, const ProblemSpec& spec) {
  LargeTerminalSpec m;
  m.options = parseLargeOptions(node, spec, "cop3.22");
  if (auto v = node.find("terminal")) m.terminal = parseNested(*v, spec);
  m.generators = requiredGenerators(node, spec, "cop3.22", "terminal");
  if (!m.terminal.given()) {
    node.fail("missing required field 'terminal' (the safe terminal set of (3.22): a nested section or {file: ..})");
  }
  return m;
}

MethodOptions parseLargeSelfReturning(const SpecNode& node, const ProblemSpec& spec) {
  LargeSelfReturningSpec m;
  m.options = parseLargeOptions(node, spec, "cop3.23");
  m.generators = requiredGenerators(node, spec, "cop3.23", "");
  return m;
}

MethodOptions parseRpiOuter(const SpecNode& node, const ProblemSpec& /*spec*/) {
  RpiOuterSpec m;
  if (auto v = node.find("epsilon")) m.options.epsilon = positiveNumber(*v);
  if (auto v = node.find("max_iterations")) m.options.max_iterations = count(*v);
  return m;
}

MethodOptions parseRciInner(const SpecNode& node, const ProblemSpec& spec) {
  RciInnerSpec m;
  if (spec.system.nx() + spec.system.nu() > 3) {
    node.at("method").fail("alg2.2 (polytope operations) supports n_x + n_u <= 3, the system has " +
                           std::to_string(spec.system.nx() + spec.system.nu()));
  }
  if (auto v = node.find("epsilon")) m.options.epsilon = positiveNumber(*v);
  if (auto v = node.find("max_iterations")) m.options.max_iterations = count(*v);
  return m;
}

// ---- run functions, one per method ----

Matrix reducedGenerators(const Zonotope& set, const std::optional<double>& order) {
  const Zonotope z = order ? reduce(set, *order, ReductionMethod::Pca) : set;
  return z.withoutZeroGenerators().generators();
}

/// G_fixed of a section; `nested` is the nested result {from: ..} refers to (may be null).
Matrix resolveGenerators(const GeneratorSpec& g, const MethodContext& ctx, const SafeSetResult* nested,
                         const std::string& path) {
  const Index nx = ctx.problem().model.nx();
  Matrix G;
  switch (g.kind) {
    case GeneratorSpec::Kind::Explicit:
      G = g.explicit_generators;
      break;
    case GeneratorSpec::Kind::HalfCircle:
      G = halfCircleGenerators(g.count);
      break;
    case GeneratorSpec::Kind::HalfSphere:
      G = halfSphereGenerators(nx, g.count, g.seed);
      break;
    case GeneratorSpec::Kind::Identity:
      G = Matrix::Identity(nx, nx);
      break;
    case GeneratorSpec::Kind::FromNested:
      if (nested == nullptr) throw Error(ErrorCode::Internal, path + ": nested result missing");
      G = reducedGenerators(nested->safe_set, g.order);
      break;
    case GeneratorSpec::Kind::FromFile:
      G = reducedGenerators(ctx.resultFromFile(g.file, path + ".file").safe_set, g.order);
      break;
  }
  if (G.cols() == 0) {
    throw Error(ErrorCode::InvalidInput, sourcePrefixed(ctx.spec(), path + ": the generator matrix is empty"));
  }
  return G;
}

/// The options of a large safe set with G_fixed resolved and progress attached.
LargeSafeSetOptions largeOptions(const LargeSafeSetOptions& parsed, const GeneratorSpec& generators,
                                 const SynthesisSpec& s, const MethodContext& ctx, const SafeSetResult* nested) {
  LargeSafeSetOptions o = parsed;
  o.fixed_generators = resolveGenerators(generators, ctx, nested, s.path + ".generators");
  o.progress = ctx.progressFor(s);
  return o;
}

/// Runs a method whose options struct is the whole of its spec: fills the progress sink.
template <class Spec, class Run>
MethodOutcome runPlain(const SynthesisSpec& s, const MethodContext& ctx, Run run) {
  auto o = s.as<Spec>().options;
  o.progress = ctx.progressFor(s);
  MethodOutcome out;
  out.result = run(ctx.problem(), o);
  return out;
}

MethodOutcome runSmallStateFeedback(const SynthesisSpec& s, const MethodContext& ctx) {
  return runPlain<SmallStateFeedbackSpec>(s, ctx, [](const SafeSetProblem& p, const auto& o) {
    return smallStateFeedback(p, o);
  });
}

MethodOutcome runSmallRci(const SynthesisSpec& s, const MethodContext& ctx) {
  return runPlain<SmallRciSpec>(s, ctx, [](const SafeSetProblem& p, const auto& o) { return smallRci(p, o); });
}

MethodOutcome runSmallDisturbanceFeedback(const SynthesisSpec& s, const MethodContext& ctx) {
  return runPlain<SmallDisturbanceFeedbackSpec>(s, ctx, [](const SafeSetProblem& p, const auto& o) {
    return smallDisturbanceFeedback(p, o);
  });
}

MethodOutcome runScaledStateFeedback(const SynthesisSpec& s, const MethodContext& ctx) {
  const auto& m = s.as<ScaledStateFeedbackSpec>();
  const SafeSetResult small = ctx.resolveNested(m.small, s.path + ".small");
  ScaledStateFeedbackOptions o = m.options;
  o.progress = ctx.progressFor(s);
  MethodOutcome out;
  out.result = scaledStateFeedback(ctx.problem(), small, o);
  return out;
}

MethodOutcome runLargeZeroTerminal(const SynthesisSpec& s, const MethodContext& ctx) {
  const auto& m = s.as<LargeZeroTerminalSpec>();
  auto small = std::make_shared<const SafeSetResult>(ctx.resolveNested(m.small, s.path + ".small"));
  MethodOutcome out;
  out.result = largeZeroTerminal(ctx.problem(), *small, largeOptions(m.options, m.generators, s, ctx, small.get()));
  out.recurrent = small;
  return out;
}

MethodOutcome runLargeTerminal(const SynthesisSpec& s, const MethodContext& ctx) {
  const auto& m = s.as<LargeTerminalSpec>();
  const SafeSetResult terminal = ctx.resolveNested(m.terminal, s.path + ".terminal");
  MethodOutcome out;
  out.result = largeTerminal(ctx.problem(), terminal, largeOptions(m.options, m.generators, s, ctx, &terminal));
  return out;
}

MethodOutcome runLargeSelfReturning(const SynthesisSpec& s, const MethodContext& ctx) {
  const auto& m = s.as<LargeSelfReturningSpec>();
  MethodOutcome out;
  out.result = largeSelfReturning(ctx.problem(), largeOptions(m.options, m.generators, s, ctx, nullptr));
  return out;
}

MethodOutcome runRpiOuter(const SynthesisSpec& s, const MethodContext& ctx) {
  return runPlain<RpiOuterSpec>(s, ctx, [](const SafeSetProblem& p, const auto& o) { return rpiOuter(p, o); });
}

MethodOutcome runRciInner(const SynthesisSpec& s, const MethodContext& ctx) {
  RciInnerOptions o = s.as<RciInnerSpec>().options;
  o.progress = ctx.progressFor(s);
  MethodOutcome out;
  out.rci = rciInner(ctx.problem(), o);
  return out;
}

// ---- the table ----

constexpr MethodKey kEpsilonKey{"epsilon", "convergence tolerance ε (default 0.01)"};
constexpr MethodKey kMaxDisturbanceKey{"max_disturbance_generators",
                                       "cap on the generators of the disturbance part (0 = exact, default)"};
constexpr MethodKey kDisturbanceOrderKey{"disturbance_order", "order to which Π_x W~ is reduced (default 1)"};
constexpr MethodKey kScalingPointKey{"scaling_point", "x̂ of the scaling (default: Chebyshev centre of X)"};

/// The keys of (3.20)/(3.22)/(3.23); `controller` and `disturbance_order` where they apply.
std::vector<MethodKey> largeKeys(bool with_controller_choice, std::vector<MethodKey> extra) {
  std::vector<MethodKey> keys{
      {"steps", "k_x0, an integer or auto (the smallest k with an unchanged cost; default 1)"},
      {"max_steps", "limit of steps: auto (default 200)"},
      {"cost_tolerance", "relative cost change that stops steps: auto (default 1e-5)"},
      {"cost", "volume cost: sum | geomean | logdet | box (default sum)"},
      {"generators", "G_fixed (required): list of vectors | {rule: ..} | {from: ..} | {file: ..}"},
      {"controller", with_controller_choice ? "state_feedback | disturbance_feedback (default state_feedback)"
                                            : "state_feedback (the only choice)"},
  };
  if (with_controller_choice) keys.push_back(kDisturbanceOrderKey);
  keys.push_back(kMaxDisturbanceKey);
  keys.push_back({"constraints_at", "continuous | sampling: where X and U are guaranteed (default continuous)"});
  for (const MethodKey& k : extra) keys.push_back(k);
  return keys;
}

const std::vector<SynthesisMethod>& table() {
  static const std::vector<SynthesisMethod> methods{
      {"alg3.1", "small_state_feedback", "Alg. 3.1", "small safe set of the state feedback u = K x (reduced reachable set)",
       {kEpsilonKey,
        {"max_steps", "give up if not converged by then (default 5000)"},
        {"reduction", "reduction methods tried in order (default [pca, girard, combastel])"},
        kMaxDisturbanceKey},
       FeedbackNeed::Always, true, parseSmallStateFeedback, runSmallStateFeedback},
      {"cop3.15", "small_rci", "(3.15)", "small RCI zonotope with a disturbance feedback (LP)",
       {{"generators", "number of generators m (default: the smallest feasible one)"},
        {"max_generators", "limit of that search (default 400)"},
        kScalingPointKey,
        kDisturbanceOrderKey},
       FeedbackNeed::None, true, parseSmallRci, runSmallRci},
      {"alg3.2", "small_disturbance_feedback", "Alg. 3.2", "small safe set with a disturbance feedback (iterated LP)",
       {{"order", "o_x0: generators of Z_x(t_0) = n_x · order (default 1)"},
        {"steps", "k_x0 of (3.16), an integer (default 1)"},
        kScalingPointKey,
        {"reduction", "the one reduction method of (3.18) (default pca)"},
        {"max_iterations", "iterations of lines 3-9 (default 20)"},
        kDisturbanceOrderKey},
       FeedbackNeed::None, true, parseSmallDisturbanceFeedback, runSmallDisturbanceFeedback},
      {"alg3.3", "scaled_state_feedback", "Alg. 3.3", "largest scaling of a small safe set for u = K x (bisection)",
       {{"epsilon", "radius of the final scaling interval (default 0.01)"},
        kMaxDisturbanceKey,
        {"small", "the set to scale: a nested section | {file: ..} (default Alg. 3.1, ε = 0.01)"}},
       FeedbackNeed::Always, true, parseScaledStateFeedback, runScaledStateFeedback},
      {"cop3.20", "large_zero_terminal", "(3.20)",
       "large safe set: a correction sequence into the recurrent set of u = K x",
       largeKeys(false, {{"small", "the recurrent set S_Kx: a nested section | {file: ..} (default Alg. 3.1)"}}),
       FeedbackNeed::Always, true, parseLargeZeroTerminal, runLargeZeroTerminal},
      {"cop3.22", "large_terminal", "(3.22)", "large safe set: a correction sequence into a given safe terminal set",
       largeKeys(true, {{"terminal", "the terminal safe set (required): a nested section | {file: ..}"}}),
       FeedbackNeed::WithStateFeedbackController, true, parseLargeTerminal, runLargeTerminal},
      {"cop3.23", "large_self_returning", "(3.23)", "large safe set that returns into itself (scaled)",
       largeKeys(true, {}), FeedbackNeed::WithStateFeedbackController, true, parseLargeSelfReturning,
       runLargeSelfReturning},
      {"alg2.1", "rpi_outer", "Alg. 2.1", "outer approximation of the mRPI set of u = K x (baseline)",
       {{"epsilon", "ε of line 5 (default 0.01)"}, {"max_iterations", "iteration limit (default 2000)"}},
       FeedbackNeed::Always, true, parseRpiOuter, runRpiOuter},
      {"alg2.2", "rci_inner", "Alg. 2.2", "inner approximation of the MRCI set, a polytope (baseline, n_x + n_u <= 3)",
       {{"epsilon", "convergence tolerance (default 1e-10)"}, {"max_iterations", "iteration limit (default 500)"}},
       FeedbackNeed::None, false, parseRciInner, runRciInner},
  };
  return methods;
}

std::string methodList() {
  std::string out;
  for (const SynthesisMethod& m : table()) {
    if (!out.empty()) out += ", ";
    out += std::string(m.id) + " (" + std::string(m.name) + ")";
  }
  return out;
}

SynthesisSpec parseSection(const SpecNode& node, const ProblemSpec& spec) {
  node.requireMap();
  const SpecNode method_node = node.at("method");
  const std::string name = method_node.string();
  const SynthesisMethod* row = findSynthesisMethod(name);
  if (row == nullptr) method_node.fail("unknown method '" + name + "' (methods: " + methodList() + ")");
  std::vector<std::string_view> allowed{"method"};
  for (const MethodKey& k : row->keys) allowed.push_back(k.name);
  for (const std::string& key : node.keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string accepted;
      for (std::size_t i = 1; i < allowed.size(); ++i) accepted += (i > 1 ? ", " : "") + std::string(allowed[i]);
      node.fail("unknown key '" + key + "' for method " + std::string(row->id) + " (accepted: " + accepted + ")");
    }
  }
  node.requireMapWithKeys(std::span<const std::string_view>(allowed.data(), allowed.size()));
  SynthesisSpec s;
  s.method = std::string(row->id);
  s.path = node.path();
  s.options = row->parse(node, spec);
  return s;
}

}  // namespace

const LargeSafeSetOptions* largeSafeSetOptions(const MethodOptions& options) {
  return std::visit(
      [](const auto& m) -> const LargeSafeSetOptions* {
        if constexpr (std::is_same_v<std::decay_t<decltype(m.options)>, LargeSafeSetOptions>) {
          return &m.options;
        } else {
          return nullptr;
        }
      },
      options);
}

bool SynthesisMethod::needsFeedback(const SynthesisSpec& section) const {
  switch (feedback) {
    case FeedbackNeed::None: return false;
    case FeedbackNeed::Always: return true;
    case FeedbackNeed::WithStateFeedbackController: {
      const LargeSafeSetOptions* large = largeSafeSetOptions(section.options);
      return large == nullptr || large->controller == ControllerKind::StateFeedback;
    }
  }
  return true;
}

const std::vector<SynthesisMethod>& synthesisMethods() { return table(); }

const SynthesisMethod* findSynthesisMethod(std::string_view id_or_name) {
  for (const SynthesisMethod& m : table()) {
    if (id_or_name == m.id || id_or_name == m.name) return &m;
  }
  return nullptr;
}

std::optional<std::string> canonicalMethodId(std::string_view name) {
  const SynthesisMethod* m = findSynthesisMethod(name);
  return m != nullptr ? std::optional<std::string>(m->id) : std::nullopt;
}

std::string methodDescriptiveName(std::string_view id) {
  const SynthesisMethod* m = findSynthesisMethod(id);
  return m != nullptr ? std::string(m->name) : std::string(id);
}

std::string synthesisMethodsMarkdown() {
  std::string out =
      "| id | name | dissertation | computes | needs K | keys (besides `method`) |\n"
      "|---|---|---|---|---|---|\n";
  for (const SynthesisMethod& m : table()) {
    const char* k = m.feedback == FeedbackNeed::Always                        ? "yes"
                    : m.feedback == FeedbackNeed::WithStateFeedbackController ? "with state_feedback"
                                                                              : "no";
    std::string keys;
    for (const MethodKey& key : m.keys) keys += (keys.empty() ? "`" : ", `") + std::string(key.name) + "`";
    out += "| `" + std::string(m.id) + "` | `" + std::string(m.name) + "` | " + std::string(m.reference) + " | " +
           std::string(m.summary) + " | " + k + " | " + keys + " |\n";
  }
  out += "\nKeys per method:\n";
  for (const SynthesisMethod& m : table()) {
    out += "\n`" + std::string(m.id) + "` (`" + std::string(m.name) + "`):\n";
    for (const MethodKey& key : m.keys) out += "- `" + std::string(key.name) + "`: " + std::string(key.doc) + "\n";
  }
  return out;
}

SynthesisSpec parseSynthesisSection(const ProblemSpec& spec) {
  const auto it = spec.sections.find("synthesis");
  if (it == spec.sections.end()) {
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec, "synthesis: missing required section (needed by synth; e.g. synthesis: "
                                     "{method: alg3.1})"));
  }
  return parseSection(it->second, spec);
}

ProgressSink MethodContext::progressFor(const SynthesisSpec& section) const {
  if (!progress_ || section.path == "synthesis") return progress_;
  const std::string prefix = section.path + ": ";
  const ProgressSink sink = progress_;
  return [sink, prefix](const std::string& line) { sink(prefix + line); };
}

SafeSetResult MethodContext::runNested(const SynthesisSpec& section) const {
  const SynthesisMethod* row = findSynthesisMethod(section.method);
  if (row == nullptr || !row->nestable) {
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec_, section.path + ": " + section.method +
                                          " gives a polytope without an explicit controller; it cannot be nested in "
                                          "another method"));
  }
  MethodOutcome out = runSynthesisSection(section, *this);
  return std::move(*out.result);
}

SafeSetResult MethodContext::resultFromFile(const std::string& file, const std::string& field) const {
  SynthResultFile read = readSynthResultFile(file);
  requireResultOfModel(read, problem_.model, sourcePrefixed(spec_, field + ": " + file));
  return std::move(read.result);
}

SafeSetResult MethodContext::resolveNested(const NestedResultSpec& nested, const std::string& field) const {
  if (nested.file) return resultFromFile(*nested.file, field + ".file");
  if (nested.section) return runNested(*nested.section);
  SynthesisSpec fallback;
  fallback.method = "alg3.1";
  fallback.path = field;
  SmallStateFeedbackSpec options;
  options.options.epsilon = 0.01;
  fallback.options = options;
  return runNested(fallback);
}

MethodOutcome runSynthesisSection(const SynthesisSpec& s, const MethodContext& ctx) {
  const SynthesisMethod* row = findSynthesisMethod(s.method);
  if (row == nullptr) throw Error(ErrorCode::Internal, s.path + ": no registry row for method " + s.method);
  if (row->needsFeedback(s) && ctx.problem().K.size() == 0) {
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(ctx.spec(), "feedback: missing required section (" + s.path + ": method " + s.method +
                                               " needs the gain K of u = K x; add feedback: {lqr: {Q, R}} or {K: ..})"));
  }
  const ProgressSink progress = ctx.progressFor(s);
  reportProgress(progress, s.method + ": started");
  MethodOutcome out = row->run(s, ctx);
  if (out.rci) {
    if (!out.rci->certified) {
      throw Error(ErrorCode::NotCertified,
                  s.path + " (" + s.method + "): the RCI condition fails at a vertex of the computed polytope");
    }
    return out;
  }
  if (!out.result) throw Error(ErrorCode::Internal, s.path + ": method " + s.method + " returned no result");
  out.result->method_name = std::string(row->name);
  if (!out.result->certificate.holds) {
    throw Error(ErrorCode::NotCertified, s.path + " (" + s.method + "): the certificate of the computed set fails: " +
                                             out.result->certificate.summary);
  }
  reportProgress(progress, s.method + ": certificate: " + out.result->certificate.summary);
  return out;
}

}  // namespace safeset
