// The `filter:` section of a spec (formats/filter_spec.hpp): the bundled examples, and one
// error per kind of bad input, each naming the field.
#include "safeset/formats/filter_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "safeset/formats/spec_node.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::invalidInputMessage;

std::string exampleText() { return readTextFile(test::sourceDir() + "/examples/filter/msd_2d.yaml"); }

/// The example with `from` replaced by `to` (must occur).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = exampleText();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string errorOf(const std::string& text) {
  return invalidInputMessage([&] { (void)parseFilterSpec(parseSpec(text, "msd.yaml")); });
}

TEST(FilterSpec, ParsesTheExamples) {
  const FilterSpec s = parseFilterSpec(parseSpec(exampleText(), "msd.yaml"));
  EXPECT_EQ(s.training_samples, 600);
  EXPECT_EQ(s.generators, "half_circle:20");
  EXPECT_EQ(s.design.max_steps, 50);
  EXPECT_EQ(s.steps, 201);
  EXPECT_FALSE(s.uniform_desired);
  ASSERT_EQ(s.sines.size(), 2U);
  EXPECT_DOUBLE_EQ(s.desiredAt(50)(0), 2.0 * std::sin(M_PI * 0.5) + 0.5 * std::sin(M_PI * 6.0));
  EXPECT_EQ(s.update.clock, UpdateClock::Fixed);
  EXPECT_EQ(s.update.periods, 1);
  EXPECT_EQ(s.state_box.lower(), (Vector{{-1.0, -0.4}}));
  const FilterSpec u = parseFilterSpec(loadSpec(test::sourceDir() + "/examples/filter/unstable_3d.yaml"));
  EXPECT_TRUE(u.uniform_desired);
  EXPECT_EQ(u.training_samples, 100);
  EXPECT_EQ(u.disturbance.numGenerators(), 3);
}

// Sec. 5.5.3 / 5.5.4: the nonlinear plant by name and the CT LTI plant sampled exactly, both
// with the scaled update.
TEST(FilterSpec, ParsesTheQuadrotorExamples) {
  const ProblemSpec spec6 = loadSpec(test::sourceDir() + "/examples/filter/quadrotor_6d.yaml");
  const FilterSpec q6 = parseFilterSpec(spec6);
  ASSERT_TRUE(q6.nonlinear_plant.has_value());
  EXPECT_EQ(q6.nonlinear_plant->kind(), "quadrotor_longitudinal_6d");
  EXPECT_DOUBLE_EQ(q6.nonlinear_plant->parameters().at("d1"), 17.0);
  EXPECT_EQ(q6.update.rule, UpdateRule::Scaled);
  EXPECT_TRUE(q6.generators_in_state_units);
  EXPECT_EQ(q6.training_samples, 100);
  EXPECT_LE(q6.nextState(Vector::Zero(6), Vector::Zero(2), Vector::Zero(6)).cwiseAbs().maxCoeff(), 1e-14);  // hover
  const FilterSpec q12 = parseFilterSpec(loadSpec(test::sourceDir() + "/examples/filter/quadrotor_12d.yaml"));
  EXPECT_FALSE(q12.nonlinear_plant.has_value());
  EXPECT_EQ(q12.plant.time, TimeDomain::Discrete);  // sampled exactly with u, w held
  EXPECT_EQ(q12.plant.E.cols(), 3);
  EXPECT_NEAR(q12.plant.E(3, 0), 0.1, 1e-15);  // wind on v_x for dt = 0.1 s
  EXPECT_NEAR(q12.plant.E(0, 0), 0.005, 1e-15);
  EXPECT_EQ(q12.training_samples, 1000);
  // The default update rule stays box.
  EXPECT_EQ(parseFilterSpec(parseSpec(exampleText(), "msd.yaml")).update.rule, UpdateRule::Box);
  // filter.plant needs its linearisation in system: and knows its parameters.
  std::string text = readTextFile(test::sourceDir() + "/examples/filter/quadrotor_6d.yaml");
  const std::string rate = "[0, 0, 0, 0, -70, -17]";
  std::string wrong = text;
  wrong.replace(wrong.find(rate), rate.size(), "[0, 0, 0, 0, -60, -17]");
  EXPECT_NE(test::invalidInputMessage([&] { (void)parseFilterSpec(parseSpec(wrong, "q6.yaml")); }).find("linearisation"),
            std::string::npos);
  std::string unknown = text;
  unknown.replace(unknown.find("n0: 55"), 6, "mass: 1");
  EXPECT_NE(test::invalidInputMessage([&] { (void)parseFilterSpec(parseSpec(unknown, "q6.yaml")); }).find("mass"),
            std::string::npos);
  std::string rule = text;
  rule.replace(rule.find("rule: scaled"), 12, "rule: exact");
  EXPECT_NE(test::invalidInputMessage([&] { (void)parseFilterSpec(parseSpec(rule, "q6.yaml")); }).find("rule"),
            std::string::npos);
}

TEST(FilterSpec, MeasuredClock) {
  const FilterSpec s = parseFilterSpec(parseSpec(edited("  steps: 201", "  steps: 201\n  update: {clock: measured}"),
                                                 "msd.yaml"));
  EXPECT_EQ(s.update.clock, UpdateClock::Measured);
}

TEST(FilterSpec, BadInputNamesTheField) {
  EXPECT_NE(errorOf(edited("amplitude: [2.0]", "amplitude: [3.0]")).find("leaves U"), std::string::npos);
  EXPECT_NE(errorOf(edited("initial_state: [-0.7, 0.99999]", "initial_state: [-0.7, 1.5]")).find("x(t_0) must lie in X"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("initial_input: [-0.2]", "initial_input: [2.6]")).find("u(t_0) must lie in U"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("  max_steps: 50", "  max_steps: 50\n  colour: red")).find("colour"), std::string::npos);
  // A named plant is continuous-time, and system: must be its linearisation.
  EXPECT_NE(errorOf(edited("  max_steps: 50", "  max_steps: 50\n  plant: {kind: quadrotor_longitudinal_6d}"))
                .find("continuous-time"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("feedback: {K: [[-4.12, -5.32]]}\n", "")).find("feedback"), std::string::npos);
  EXPECT_NE(errorOf(edited("  steps: 201", "  steps: 201\n  update: {clock: measured, periods: 2}")).find("periods"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("training: {samples: 600}", "training: {samples: 3}")).find("training.samples"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("state: {lower: [-1, -0.4], upper: [1, 1]}", "state: {H: [[1, 1]], h: [1]}")).find("box"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("sines: [{amplitude: [2.0], frequency: 0.01}, {amplitude: [0.5], frequency: 0.12}]",
                           "sines: []")).find("desired.sines"), std::string::npos);
  EXPECT_NE(errorOf(edited("    sines: [{amplitude: [2.0], frequency: 0.01}, {amplitude: [0.5], frequency: 0.12}]\n", "")
                        .replace(exampleText().find("desired:"), 8, "desired: sawtooth")).find("desired"),
            std::string::npos);
}

TEST(FilterSpec, BoxOfPolytope) {
  const Interval box(Vector{{-1.0, 0.0}}, Vector{{2.0, 3.0}});
  const std::optional<Interval> back = boxOfPolytope(box.toPolytope());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->lower(), box.lower());
  EXPECT_EQ(back->upper(), box.upper());
  EXPECT_FALSE(boxOfPolytope(HPolytope(Matrix{{1.0, 1.0}}, Vector{{1.0}})).has_value());
}

}  // namespace
}  // namespace safeset
