#include "safeset/formats/filter_spec.hpp"

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/reach/simulation.hpp"

namespace safeset {
namespace {

double nonNegative(const SpecNode& node) {
  const double v = node.number();
  if (!(v >= 0.0)) node.fail("must be >= 0, got " + node.yaml().Scalar());
  return v;
}

Interval requireBox(const ProblemSpec& spec, const std::optional<HPolytope>& p, const char* field) {
  if (!p) throw Error(ErrorCode::InvalidInput, sourcePrefixed(spec, std::string("filter: the spec needs ") + field));
  std::optional<Interval> box = boxOfPolytope(*p);
  if (!box)
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec, std::string("filter: ") + field +
                                         " must be a box {lower, upper} (training data are sampled uniformly from it)"));
  return *box;
}

// Relative tolerance of the check that system: is the linearisation of filter.plant.
constexpr double kLinearizationTolerance = 1e-9;

bool closeTo(const Matrix& given, const Matrix& expected) {
  return given.rows() == expected.rows() && given.cols() == expected.cols() &&
         ((given - expected).array().abs() <= kLinearizationTolerance * (1.0 + expected.array().abs())).all();
}

// filter.plant: {kind: .., <parameters of the kind>.., tolerance: ..}; system: must be its
// linearisation at (0, 0) (continuous time, same n_x, n_u).
NonlinearPlant parseNonlinearPlant(const ProblemSpec& spec, const SpecNode& node) {
  const std::string kind = node.at("kind").choice({"quadrotor_longitudinal_6d"});
  const NonlinearPlant defaults(kind);
  std::vector<std::string> names = {"kind", "tolerance"};
  for (const auto& [name, value] : defaults.parameters()) names.push_back(name);
  node.requireMapWithKeys(std::vector<std::string_view>(names.begin(), names.end()));
  std::map<std::string, double> parameters;
  for (const auto& [name, value] : defaults.parameters()) {
    if (auto v = node.find(name)) parameters[name] = v->number();
  }
  double tolerance = 1e-10;
  if (auto v = node.find("tolerance")) {
    tolerance = v->number();
    if (!(tolerance > 0.0 && tolerance <= 1e-3)) v->fail("must be in (0, 1e-3]");
  }
  NonlinearPlant plant(kind, parameters, tolerance);
  if (spec.system.time != TimeDomain::Continuous)
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec, "filter.plant: system must be continuous-time (the linearisation of " + kind + ")"));
  if (!closeTo(spec.system.A, plant.linearA()) || !closeTo(spec.system.B, plant.linearB()))
    throw Error(ErrorCode::InvalidInput,
                sourcePrefixed(spec, "filter.plant: system.A and system.B must be the linearisation of " + kind +
                                         " at (x, u) = (0, 0) (n_x = " + std::to_string(plant.nx()) +
                                         ", n_u = " + std::to_string(plant.nu()) + "; docs/spec.md#filter)"));
  return plant;
}

}  // namespace

Vector FilterSpec::nextState(const Vector& x, const Vector& u, const Vector& w) const {
  if (nonlinear_plant) return nonlinear_plant->advance(x, u, plant.E * w, plant.dt);
  return plant.A * x + plant.B * u + plant.E * w;
}

Vector FilterSpec::desiredAt(int k) const {
  Vector u = Vector::Zero(input_box.dim());
  for (const DesiredSine& s : sines) u += s.amplitude * std::sin(M_PI * s.frequency * static_cast<double>(k));
  return u;
}

std::optional<Interval> boxOfPolytope(const HPolytope& p) {
  const Index n = p.dim();
  if (p.numHalfspaces() != 2 * n) return std::nullopt;
  const Matrix expected = (Matrix(2 * n, n) << Matrix::Identity(n, n), -Matrix::Identity(n, n)).finished();
  if (p.H() != expected) return std::nullopt;
  const Vector lower = -p.h().tail(n), upper = p.h().head(n);
  if ((lower.array() > upper.array()).any()) return std::nullopt;
  return Interval(lower, upper);
}

FilterSpec parseFilterSpec(const ProblemSpec& spec) {
  const auto section = spec.sections.find("filter");
  if (section == spec.sections.end())
    throw Error(ErrorCode::InvalidInput, sourcePrefixed(spec, "missing section 'filter' (docs/spec.md#filter)"));
  const SpecNode& node = section->second;
  node.requireMapWithKeys({"plant", "training", "generators", "generator_scaling", "max_steps", "erase_below", "initial_state", "initial_input",
                           "desired", "steps", "update"});
  if (!spec.feedback.K && !spec.feedback.lqr)
    throw Error(ErrorCode::InvalidInput, sourcePrefixed(spec, "filter: the spec needs a 'feedback' section (K of (3.4))"));
  FilterSpec out;
  out.plant = spec.system;
  if (auto plant = node.find("plant")) {
    out.nonlinear_plant = parseNonlinearPlant(spec, *plant);
  } else if (spec.system.time == TimeDomain::Continuous) {
    out.plant = heldInputSampling(spec.system, spec.system.dt);  // exact, u and w held
  }
  out.disturbance = spec.disturbance;
  out.state_box = requireBox(spec, spec.state_constraints, "constraints.state");
  out.input_box = requireBox(spec, spec.input_constraints, "constraints.input");
  const Index nx = spec.system.nx(), nu = spec.system.nu();

  const long long min_samples = nx + nu + 2;
  if (auto training = node.find("training")) {
    training->requireMapWithKeys({"samples"});
    if (auto n = training->find("samples")) out.training_samples = static_cast<int>(n->integer(min_samples, 10000000));
  }
  out.generators = node.at("generators").string();
  if (auto v = node.find("generator_scaling"))
    out.generators_in_state_units = v->choice({"unit", "state_box"}) == "state_box";
  if (auto v = node.find("max_steps")) out.design.max_steps = static_cast<int>(v->integer(1, 10000));
  if (auto v = node.find("erase_below")) out.design.erase_below = nonNegative(*v);
  const SpecNode x0 = node.at("initial_state");
  out.initial_state = x0.vector(nx);
  if (!out.state_box.toPolytope().contains(out.initial_state)) x0.fail("x(t_0) must lie in X");
  const SpecNode u0 = node.at("initial_input");
  out.initial_input = u0.vector(nu);
  if (!out.input_box.toPolytope().contains(out.initial_input)) u0.fail("u(t_0) must lie in U");
  if (auto v = node.find("steps")) out.steps = static_cast<int>(v->integer(1, 100000000));

  const SpecNode desired = node.at("desired");
  if (desired.isMap()) {
    desired.requireMapWithKeys({"sines"});
    const SpecNode sines = desired.at("sines");
    if (!sines.isSequence() || sines.size() == 0) sines.fail("expected a non-empty list of {amplitude, frequency}");
    out.uniform_desired = false;
    for (std::size_t i = 0; i < sines.size(); ++i) {
      const SpecNode term = sines.element(i);
      term.requireMapWithKeys({"amplitude", "frequency"});
      out.sines.push_back(DesiredSine{term.at("amplitude").vector(nu), term.at("frequency").number()});
    }
    const HPolytope U = out.input_box.toPolytope();
    for (int k = 0; k <= out.steps; ++k) {
      if (!U.contains(out.desiredAt(k)))
        desired.fail("the desired input leaves U at k = " + std::to_string(k) + " (the filter's inputs must be in U)");
    }
  } else if (desired.choice({"uniform"}) == "uniform") {
    out.uniform_desired = true;
  }

  if (auto update = node.find("update")) {
    update->requireMapWithKeys({"rule", "clock", "periods"});
    if (auto rule = update->find("rule"))
      out.update.rule = rule->choice({"box", "scaled"}) == "scaled" ? UpdateRule::Scaled : UpdateRule::Box;
    if (auto clock = update->find("clock"))
      out.update.clock = clock->choice({"fixed", "measured"}) == "measured" ? UpdateClock::Measured : UpdateClock::Fixed;
    if (auto periods = update->find("periods")) {
      if (out.update.clock == UpdateClock::Measured) periods->fail("periods is used only by clock: fixed");
      out.update.periods = static_cast<int>(periods->integer(1, 1000000));
    }
  }
  return out;
}

}  // namespace safeset
