#include "safeset/formats/mpc_spec.hpp"

#include <string>

#include "safeset/core/error.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/sets/containment.hpp"

namespace safeset {
namespace {

double positive(const SpecNode& node) {
  const double v = node.number();
  if (!(v > 0.0)) node.fail("must be > 0, got " + node.yaml().Scalar());
  return v;
}

double nonNegative(const SpecNode& node) {
  const double v = node.number();
  if (!(v >= 0.0)) node.fail("must be >= 0, got " + node.yaml().Scalar());
  return v;
}

void requireOrigin(const SpecNode& node, const Zonotope& z, const std::string& what) {
  if (!containsPoint(z, Vector::Zero(z.dim()))) node.fail(what + " must contain the origin (Sec. 4.2)");
}

}  // namespace

MpcSpec parseMpcSpec(const ProblemSpec& spec) {
  const auto section = spec.sections.find("mpc");
  if (section == spec.sections.end())
    throw Error(ErrorCode::InvalidInput, sourcePrefixed(spec, "missing section 'mpc' (docs/spec.md#mpc)"));
  const SpecNode& node = section->second;
  node.requireMapWithKeys({"output", "initial_error", "initial_state", "initial_estimate", "horizon", "observer",
                           "alpha", "cost", "terminal", "error_sets", "max_generators", "deadline_ms"});
  if (!spec.feedback.K && !spec.feedback.lqr)
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec, "mpc: the spec needs a 'feedback' section (K of u = K x^ + c_u, (4.5))"));
  const SafeSetProblem base = makeSafeSetProblem(spec);
  const Index nx = spec.system.nx();

  MpcSpec out;
  MpcProblem& p = out.problem;
  p.model = base.model;
  p.state_constraints = base.state_constraints;
  p.input_constraints = base.input_constraints;
  p.K = base.K;

  const SpecNode output = node.at("output");
  output.requireMapWithKeys({"C", "noise"});
  p.output.C_D = output.at("C").matrix(-1, nx);
  const SpecNode noise = output.at("noise");
  p.output.V_D = parseSpecZonotope(noise, p.output.C_D.rows());
  requireOrigin(noise, p.output.V_D, "V_D");
  const SpecNode error = node.at("initial_error");
  p.initial_error = parseSpecZonotope(error, nx);
  requireOrigin(error, p.initial_error, "E(t_0)");
  const SpecNode x0 = node.at("initial_state");
  out.initial_state = x0.vector(nx);
  if (!p.state_constraints.contains(out.initial_state)) x0.fail("x(t_0) must lie in X");
  if (auto xhat0 = node.find("initial_estimate")) {
    out.initial_estimate = xhat0->vector(nx);
    if (!containsPoint(p.initial_error, out.initial_state - out.initial_estimate))
      xhat0->fail("x(t_0) - x^(t_0) must lie in E(t_0) (initial_error)");
  }
  if (auto h = node.find("horizon")) p.horizon = static_cast<int>(h->integer(2, 10000));

  if (auto observer = node.find("observer")) {
    observer->requireMapWithKeys({"L", "Q", "R"});
    if (observer->has("L")) {
      if (observer->has("Q") || observer->has("R")) observer->fail("give either 'L' or the weights 'Q', 'R'");
      p.L = observer->at("L").matrix(nx, p.output.C_D.rows());
    } else {
      if (auto q = observer->find("Q")) p.weights.Q = q->matrix(nx, nx);
      if (auto r = observer->find("R")) p.weights.R = r->matrix(p.output.C_D.rows(), p.output.C_D.rows());
    }
  }
  if (auto a = node.find("alpha")) out.controller.alpha = positive(*a);
  if (auto cost = node.find("cost")) {
    cost->requireMapWithKeys({"state", "input", "terminal"});
    if (auto v = cost->find("state")) out.controller.state_weight = positive(*v);
    if (auto v = cost->find("input")) out.controller.input_weight = positive(*v);
    if (auto v = cost->find("terminal")) out.controller.terminal_weight = nonNegative(*v);
  }
  if (auto terminal = node.find("terminal")) {
    terminal->requireMapWithKeys(
        {"method", "small_epsilon", "scaled_epsilon", "error_order", "steps", "cost", "generator_order"});
    OutputFeedbackTerminalOptions& t = out.design.terminal;
    if (auto v = terminal->find("small_epsilon")) t.small.epsilon = positive(*v);
    if (auto v = terminal->find("scaled_epsilon")) t.scaled.epsilon = positive(*v);
    if (auto v = terminal->find("error_order")) t.error_order = nonNegative(*v);
    // Sec. 4.5.1: (3.22) into the Alg. 3.3 set, k_x0 = 35, geometric mean, reduce(S*, 2).
    const bool large = terminal->has("method") && terminal->at("method").choice({"scaled", "large"}) == "large";
    if (large) t.method = TerminalSetMethod::Large;  // defaults: largeTerminalDefaults()
    for (const char* key : {"steps", "cost", "generator_order"})
      if (!large && terminal->has(key)) terminal->at(key).fail(std::string("'") + key + "' needs method: large");
    if (auto v = terminal->find("steps")) t.large.steps = static_cast<int>(v->integer(1, 100000));
    if (auto v = terminal->find("cost")) t.large.cost = parseVolumeCost(v->choice({"sum", "geomean", "logdet", "box"}));
    if (auto v = terminal->find("generator_order")) {
      t.generator_order = v->number();
      if (!(t.generator_order >= 1.0)) v->fail("must be >= 1, got " + v->yaml().Scalar());
    }
  }
  if (auto errors = node.find("error_sets")) {
    errors->requireMapWithKeys({"epsilon", "box_enlargement"});
    if (auto v = errors->find("epsilon")) out.design.errors.rpi.epsilon = positive(*v);
    if (auto v = errors->find("box_enlargement")) out.design.errors.box_enlargement = positive(*v);
  }
  if (auto g = node.find("max_generators")) out.design.reach.max_generators = static_cast<Index>(g->integer(0, 100000));
  out.controller.deadline_seconds = spec.system.dt;
  if (auto d = node.find("deadline_ms")) out.controller.deadline_seconds = positive(*d) * 1e-3;
  return out;
}

}  // namespace safeset
