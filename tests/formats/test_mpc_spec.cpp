// The `mpc:` section of a spec (formats/mpc_spec.hpp): the bundled example, and one error per
// kind of bad input, each naming the field.
#include <gtest/gtest.h>

#include <string>

#include "safeset/formats/mpc_spec.hpp"
#include "safeset/formats/spec_node.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::invalidInputMessage;

std::string exampleText() { return readTextFile(test::sourceDir() + "/examples/mpc/double_integrator_dt.yaml"); }

/// The example with `from` replaced by `to` (must occur).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = exampleText();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string errorOf(const std::string& text) {
  return invalidInputMessage([&] { (void)parseMpcSpec(parseSpec(text, "di.yaml")); });
}

TEST(MpcSpec, ParsesTheExample) {
  const MpcSpec s = parseMpcSpec(parseSpec(exampleText(), "di.yaml"));
  EXPECT_EQ(s.problem.horizon, 6);
  EXPECT_EQ(s.problem.output.C_D.rows(), 1);
  EXPECT_EQ(s.problem.K.rows(), 1);
  EXPECT_EQ(s.initial_state.size(), 2);
  EXPECT_DOUBLE_EQ(s.controller.alpha, 1e-3);
  EXPECT_DOUBLE_EQ(s.controller.input_weight, 10.0);
  EXPECT_DOUBLE_EQ(s.controller.deadline_seconds, 1.0);  // dt of a DT spec
  EXPECT_TRUE(s.problem.L.size() == 0);
  EXPECT_EQ(s.initial_estimate.size(), 0);  // drawn per run
}

TEST(MpcSpec, InitialEstimate) {
  const MpcSpec s = parseMpcSpec(
      parseSpec(edited("initial_state: [-3, 1]", "initial_state: [-3, 1]\n  initial_estimate: [-3.01, 1.02]"), "di.yaml"));
  ASSERT_EQ(s.initial_estimate.size(), 2);
  EXPECT_DOUBLE_EQ(s.initial_estimate(1), 1.02);
  // x(t_0) − x̂(t_0) outside E(t_0).
  EXPECT_NE(errorOf(edited("initial_state: [-3, 1]", "initial_state: [-3, 1]\n  initial_estimate: [-2, 1]"))
                .find("must lie in E(t_0)"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("initial_state: [-3, 1]", "initial_state: [-3, 1]\n  initial_estimate: [-3]"))
                .find("initial_estimate"),
            std::string::npos);
}

// terminal.method: scaled (default) or large ((3.22), Sec. 4.5.1 defaults k_x0 = 35, geomean).
TEST(MpcSpec, TerminalMethod) {
  const MpcSpec plain = parseMpcSpec(parseSpec(exampleText(), "di.yaml"));
  EXPECT_EQ(plain.design.terminal.method, TerminalSetMethod::Scaled);
  const MpcSpec large = parseMpcSpec(
      parseSpec(edited("  horizon: 6", "  horizon: 6\n  terminal: {method: large}"), "di.yaml"));
  EXPECT_EQ(large.design.terminal.method, TerminalSetMethod::Large);
  EXPECT_EQ(large.design.terminal.large.steps, 35);
  EXPECT_EQ(large.design.terminal.large.cost, VolumeCost::GeometricMean);
  const MpcSpec set = parseMpcSpec(parseSpec(
      edited("  horizon: 6", "  horizon: 6\n  terminal: {method: large, steps: 7, cost: sum, generator_order: 3}"),
      "di.yaml"));
  EXPECT_EQ(set.design.terminal.large.steps, 7);
  EXPECT_EQ(set.design.terminal.large.cost, VolumeCost::Sum);
  EXPECT_DOUBLE_EQ(set.design.terminal.generator_order, 3.0);
  EXPECT_NE(errorOf(edited("  horizon: 6", "  horizon: 6\n  terminal: {steps: 7}")).find("needs method: large"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("  horizon: 6", "  horizon: 6\n  terminal: {method: big}")).find("terminal.method"),
            std::string::npos);
}

TEST(MpcSpec, BadInputNamesTheField) {
  EXPECT_NE(errorOf(edited("  horizon: 6", "  horizon: 1")).find("mpc.horizon"), std::string::npos);
  EXPECT_NE(errorOf(edited("    noise: {lower: [-0.01], upper: [0.01]}", "    noise: {lower: [0.01], upper: [0.02]}"))
                .find("V_D must contain the origin"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("initial_error: {lower: [-0.05, -0.05]", "initial_error: {lower: [0.01, 0.01]"))
                .find("E(t_0) must contain the origin"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("  horizon: 6", "  horizon: 6\n  deadline_ms: 0")).find("mpc.deadline_ms"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("  horizon: 6", "  horizon: 6\n  alpha: -1")).find("mpc.alpha"), std::string::npos);
  EXPECT_NE(errorOf(edited("  horizon: 6", "  horizon: 6\n  typo: 1")).find("typo"), std::string::npos);
  EXPECT_NE(errorOf(edited("initial_state: [-3, 1]", "initial_state: [-30, 1]")).find("must lie in X"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("    C: [[1, 0]]", "    C: [[1, 0, 0]]")).find("mpc.output.C"), std::string::npos);
  EXPECT_NE(errorOf(edited("  horizon: 6", "  horizon: 6\n  observer: {L: [[1], [1]], Q: [[1, 0], [0, 1]]}"))
                .find("either 'L'"),
            std::string::npos);
  EXPECT_NE(errorOf(edited("feedback:\n  lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}\n", "")).find("feedback"),
            std::string::npos);
  std::string no_section = exampleText();
  no_section.erase(no_section.find("mpc:"), no_section.find("names:") - no_section.find("mpc:"));
  EXPECT_NE(errorOf(no_section).find("missing section 'mpc'"), std::string::npos);
}

}  // namespace
}  // namespace safeset
