// Parsing of the `synthesis:` section (format in io/synth_job.hpp and README).
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/io/synth_job.hpp"

namespace safeset {

namespace {

struct MethodName {
  std::string_view id;
  std::string_view name;
};

constexpr std::array<MethodName, 9> kMethods{{
    {"alg3.1", "small_state_feedback"},
    {"cop3.15", "small_rci"},
    {"alg3.2", "small_disturbance_feedback"},
    {"alg3.3", "scaled_state_feedback"},
    {"cop3.20", "large_zero_terminal"},
    {"cop3.22", "large_terminal"},
    {"cop3.23", "large_self_returning"},
    {"alg2.1", "rpi_outer"},
    {"alg2.2", "rci_inner"},
}};

std::string methodList() {
  std::string out;
  for (const auto& m : kMethods) {
    if (!out.empty()) out += ", ";
    out += std::string(m.id) + " (" + std::string(m.name) + ")";
  }
  return out;
}

/// The keys each method accepts (besides `method`).
const std::vector<std::string_view>& allowedKeys(const std::string& id) {
  static const std::map<std::string, std::vector<std::string_view>> keys{
      {"alg3.1", {"method", "epsilon", "max_steps", "reduction", "max_disturbance_generators"}},
      {"cop3.15", {"method", "generators", "max_generators", "scaling_point", "disturbance_order"}},
      {"alg3.2",
       {"method", "order", "steps", "scaling_point", "reduction", "max_iterations", "disturbance_order"}},
      {"alg3.3", {"method", "epsilon", "max_disturbance_generators", "small"}},
      {"cop3.20",
       {"method", "steps", "max_steps", "cost_tolerance", "cost", "generators", "controller",
        "max_disturbance_generators", "constraints_at", "small"}},
      {"cop3.22",
       {"method", "steps", "max_steps", "cost_tolerance", "cost", "generators", "controller", "disturbance_order",
        "max_disturbance_generators", "constraints_at", "terminal"}},
      {"cop3.23",
       {"method", "steps", "max_steps", "cost_tolerance", "cost", "generators", "controller", "disturbance_order",
        "max_disturbance_generators", "constraints_at"}},
      {"alg2.1", {"method", "epsilon", "max_iterations"}},
      {"alg2.2", {"method", "epsilon", "max_iterations"}},
  };
  return keys.at(id);
}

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

double positiveNumber(const SpecNode& node) {
  const double v = node.number();
  if (v <= 0.0) node.fail("must be positive, got " + node.yaml().Scalar());
  return v;
}

GeneratorSpec parseGenerators(const SpecNode& node, const ProblemSpec& spec, const SynthesisSpec& parent) {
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
      if (nx != 2) node.at("rule").fail("half_circle needs n_x = 2, the system has n_x = " + std::to_string(nx) + " (use half_sphere)");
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
    const bool available = g.nested == "small" ? parent.method == "cop3.20" : parent.method == "cop3.22";
    if (!available) {
      which.fail("method " + parent.method + " has no nested '" + g.nested + "' result (small: cop3.20, terminal: cop3.22)");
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
void parseNested(const SpecNode& node, const ProblemSpec& spec, std::shared_ptr<const SynthesisSpec>& nested,
                 std::optional<std::string>& file) {
  node.requireMap();
  if (node.has("file")) {
    node.requireMapWithKeys({"file"});
    file = resolvePath(spec, node.at("file").string());
    return;
  }
  nested = std::make_shared<const SynthesisSpec>(parseSection(node, spec));
}

SynthesisSpec parseSection(const SpecNode& node, const ProblemSpec& spec) {
  node.requireMap();
  const SpecNode method_node = node.at("method");
  const std::string name = method_node.string();
  const auto id = canonicalMethodId(name);
  if (!id) method_node.fail("unknown method '" + name + "' (methods: " + methodList() + ")");
  SynthesisSpec s;
  s.method = *id;
  s.path = node.path();
  const auto& allowed = allowedKeys(s.method);
  node.requireMapWithKeys(std::span<const std::string_view>(allowed.data(), allowed.size()));
  const Index nx = spec.system.nx();

  if (auto v = node.find("epsilon")) s.epsilon = positiveNumber(*v);
  if (auto v = node.find("max_steps")) s.max_steps = static_cast<int>(v->integer(1, 1000000));
  if (auto v = node.find("max_iterations")) s.max_iterations = static_cast<int>(v->integer(1, 1000000));
  if (auto v = node.find("cost_tolerance")) s.cost_tolerance = positiveNumber(*v);
  if (auto v = node.find("steps")) {
    if (v->yaml().IsScalar() && v->yaml().Scalar() == "auto") {
      if (s.method == "alg3.2") v->fail("alg3.2 needs a fixed number of steps k_x0 (an integer)");
      s.auto_steps = true;
    } else {
      s.steps = static_cast<int>(v->integer(1, 100000));
    }
  }
  if (auto v = node.find("order")) s.order = static_cast<Index>(v->integer(1, 1000));
  if (auto v = node.find("scaling_point")) s.scaling_point = v->vector(nx);
  if (auto v = node.find("cost")) {
    const std::string c = v->choice({"sum", "geomean", "logdet", "box"});
    s.cost = parseVolumeCost(c);
  }
  if (auto v = node.find("controller")) {
    const std::string c = v->choice({"state_feedback", "disturbance_feedback"});
    s.controller = c == "state_feedback" ? ControllerKind::StateFeedback : ControllerKind::DisturbanceFeedback;
    if (s.method == "cop3.20" && s.controller != ControllerKind::StateFeedback) {
      v->fail("cop3.20 uses the state feedback (3.4) only (its terminal set is the recurrent set of u = K x)");
    }
  }
  if (auto v = node.find("reduction")) {
    if (s.method == "alg3.2") {
      // Alg. 3.2 reduces with one method (3.18): a name or a list of one.
      if (v->isSequence()) {
        if (v->size() != 1) v->fail("alg3.2 takes one reduction method");
        s.reduction.push_back(parseReduction(v->element(0)));
      } else {
        s.reduction.push_back(parseReduction(*v));
      }
    } else {
      if (!v->isSequence() || v->size() == 0) v->fail("expected a non-empty list of reduction methods (girard, pca, combastel, box)");
      for (std::size_t i = 0; i < v->size(); ++i) s.reduction.push_back(parseReduction(v->element(i)));
    }
  }
  if (auto v = node.find("max_disturbance_generators")) {
    s.max_disturbance_generators = static_cast<Index>(v->integer(0, 1000000));
    if (s.max_disturbance_generators != 0 && s.max_disturbance_generators < nx) {
      v->fail("must be 0 (exact) or at least n_x = " + std::to_string(nx));
    }
  }
  if (auto v = node.find("disturbance_order")) s.disturbance_order = static_cast<Index>(v->integer(0, 1000));
  if (auto v = node.find("constraints_at")) s.sampling_times_only = v->choice({"continuous", "sampling"}) == "sampling";
  if (auto v = node.find("max_generators")) s.max_generators = static_cast<Index>(v->integer(1, 100000));
  if (auto v = node.find("small")) parseNested(*v, spec, s.small, s.small_file);
  if (auto v = node.find("terminal")) parseNested(*v, spec, s.terminal, s.terminal_file);

  if (auto v = node.find("generators")) {
    if (s.method == "cop3.15") {
      s.generator_count = static_cast<Index>(v->integer(1, 100000));
    } else {
      s.generators = parseGenerators(*v, spec, s);
    }
  }
  const bool scaling_method = s.method == "cop3.20" || s.method == "cop3.22" || s.method == "cop3.23";
  if (scaling_method && !s.generators) {
    node.fail("missing required field 'generators' (G_fixed of " + s.method +
              ": a list of vectors, {rule: half_circle|half_sphere|identity, ..}, {from: ..} or {file: ..})");
  }
  if (s.method == "cop3.22" && !s.terminal && !s.terminal_file) {
    node.fail("missing required field 'terminal' (the safe terminal set of (3.22): a nested section or {file: ..})");
  }
  if (s.method == "alg2.2" && spec.system.nx() + spec.system.nu() > 3) {
    method_node.fail("alg2.2 (polytope operations) supports n_x + n_u <= 3, the system has " +
                     std::to_string(spec.system.nx() + spec.system.nu()));
  }
  return s;
}

}  // namespace

std::optional<std::string> canonicalMethodId(std::string_view name) {
  for (const auto& m : kMethods) {
    if (name == m.id || name == m.name) return std::string(m.id);
  }
  return std::nullopt;
}

std::string methodDescriptiveName(std::string_view id) {
  for (const auto& m : kMethods) {
    if (id == m.id) return std::string(m.name);
  }
  return std::string(id);
}

SynthesisSpec parseSynthesisSection(const ProblemSpec& spec) {
  const auto it = spec.sections.find("synthesis");
  if (it == spec.sections.end()) {
    throw Error(ErrorCode::InvalidInput,
                (spec.source.empty() ? std::string() : spec.source + ": ") +
                    "synthesis: missing required section (needed by synth; e.g. synthesis: {method: alg3.1})");
  }
  return parseSection(it->second, spec);
}

}  // namespace safeset
