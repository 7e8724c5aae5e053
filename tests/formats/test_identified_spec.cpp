// The spec `safeset identify` writes: valid, exact, with the template's sections.
#include "safeset/formats/identified_spec.hpp"

#include <gtest/gtest.h>

#include <string>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

IdentifiedModel sampleModel() {
  IdentifiedModel m;
  m.method = IdentificationMethod::Box;
  m.A_D = Matrix{{1.0, 0.1}, {-0.3, 0.8 + 1.0 / 3.0 * 1e-9}};
  m.B_D = Matrix{{0.0}, {0.1}};
  m.W = Zonotope(Vector{{1e-3, -2e-3}}, Matrix{{0.1, 0.0}, {0.0, 0.05}});
  m.conformance.samples = 10;
  m.volume = 0.02;
  return m;
}

TEST(IdentifiedSpec, WritesAnExactDtSpecWithoutTemplate) {
  const IdentifiedSpec s = identifiedSpec(sampleModel(), 0.1, "", "");
  EXPECT_EQ(s.spec.system.time, TimeDomain::Discrete);
  EXPECT_EQ(s.spec.system.A, sampleModel().A_D);
  EXPECT_EQ(s.spec.system.B, sampleModel().B_D);
  EXPECT_EQ(s.spec.system.dt, 0.1);
  EXPECT_EQ(s.spec.disturbance.center(), sampleModel().W.center());
  EXPECT_EQ(s.spec.disturbance.generators(), sampleModel().W.generators());
  EXPECT_FALSE(s.spec.state_constraints.has_value());
  EXPECT_NE(s.text.find("# Identified by safeset identify: method box (5.6), 10 samples"), std::string::npos);
}

TEST(IdentifiedSpec, CopiesTheTemplateSections) {
  const std::string tmpl =
      "name: msd\n"
      "constraints: {state: {lower: [-1, -0.4], upper: [1, 1]}, input: {lower: [-2.5], upper: [2.5]}}\n"
      "feedback: {K: [[-4.12, -5.32]]}\n"
      "synthesis: {method: cop3.20, steps: auto, generators: {rule: half_circle, count: 20}}\n";
  const IdentifiedSpec s = identifiedSpec(sampleModel(), 1.0, tmpl, "t.yaml");
  ASSERT_TRUE(s.spec.state_constraints.has_value());
  ASSERT_TRUE(s.spec.feedback.K.has_value());
  EXPECT_EQ((*s.spec.feedback.K)(0, 1), -5.32);
  EXPECT_TRUE(s.spec.sections.contains("synthesis"));
  EXPECT_EQ(s.spec.name.value_or(""), "msd");
}

TEST(IdentifiedSpec, RejectsBadTemplates) {
  const auto expectError = [](const std::string& tmpl, const std::string& fragment) {
    try {
      (void)identifiedSpec(sampleModel(), 1.0, tmpl, "t.yaml");
      FAIL() << tmpl;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expectError("system: {time: discrete}\n", "t.yaml: system: is written by identify");
  expectError("disturbance: {lower: [0], upper: [1]}\n", "disturbance: is written by identify");
  expectError("- 1\n- 2\n", "t.yaml");
  expectError("constraints: {state: {lower: [-1, -1, -1], upper: [1, 1, 1]}}\n", "constraints.state");
  expectError("bogus: 1\n", "bogus");
  expectError("name: [unclosed\n", "t.yaml");
}

}  // namespace
}  // namespace safeset
