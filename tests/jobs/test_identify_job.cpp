// The `safeset identify` code path: CSV -> identification -> spec, and the written spec accepted
// by the synth job as it is.
#include "safeset/jobs/identify_job.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "source_dir.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/spec_node.hpp"
#include "safeset/formats/transition_csv.hpp"
#include "safeset/jobs/synth_job.hpp"
#include "safeset/jobs/synthesis_methods.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {
namespace {

std::string examplePath(const std::string& name) { return test::sourceDir() + "/examples/identification/" + name; }

// Sec. 5.5.2: 100 samples of the unstable 3-D system; the box LP finds Ŵ_D strictly inside
// W_D = [-0.04, 0.04]^3 and (Â, B̂) close to the true pair, as (5.12) does.
TEST(IdentifyJob, UnstableThreeDimensionalExample) {
  const TransitionData data = loadTransitionCsv(examplePath("unstable_3d.csv"));
  IdentifyJobOptions options;
  options.dt = 0.1;
  options.template_text = readTextFile(examplePath("unstable_3d_template.yaml"));
  options.template_source = "unstable_3d_template.yaml";
  const IdentifyJobResult r = computeIdentifyJob(data, options);
  const Matrix A{{-0.5, 1.4, 0.4}, {-0.9, 0.3, -1.5}, {1.1, 1.0, -0.4}};
  EXPECT_LT((r.model.A_D - A).lpNorm<Eigen::Infinity>(), 0.01);
  const Interval hull = r.model.W.intervalHull();
  EXPECT_LT(hull.upper().maxCoeff(), 0.04);
  EXPECT_GT(hull.lower().minCoeff(), -0.04);
  EXPECT_GT(hull.upper().minCoeff(), 0.03);
  EXPECT_TRUE(r.model.conformance.holds());
  EXPECT_EQ(r.spec.spec.system.A, r.model.A_D);
  EXPECT_EQ(r.spec.spec.system.dt, 0.1);
  EXPECT_TRUE(r.spec.spec.sections.contains("synthesis"));
}

TEST(IdentifyJob, ZonotopeReportsStateScalingFromTheTemplate) {
  const TransitionData data = loadTransitionCsv(examplePath("unstable_3d.csv"));
  IdentifyJobOptions options;
  options.method = IdentificationMethod::Zonotope;
  options.generators = "half_sphere:10:3";
  options.template_text = readTextFile(examplePath("unstable_3d_template.yaml"));
  const IdentifyJobResult r = computeIdentifyJob(data, options);
  ASSERT_TRUE(r.model.state_scaling.has_value());
  EXPECT_GT(*r.model.state_scaling, 0.03);
  EXPECT_LT(*r.model.state_scaling, 0.2);
}

// The written spec goes to synth unchanged: Alg. 3.1 on the identified noise-free 2-D model.
TEST(IdentifyJob, WrittenSpecIsAcceptedBySynth) {
  const TransitionData data = loadTransitionCsv(examplePath("msd_2d.csv"));
  IdentifyJobOptions options;
  options.template_text =
      "constraints: {state: {lower: [-1, -0.4], upper: [1, 1]}, input: {lower: [-2.5], upper: [2.5]}}\n"
      "feedback: {K: [[-4.12, -5.32]]}\n"
      "synthesis: {method: alg3.1, epsilon: 0.01}\n";
  options.template_source = "t.yaml";
  const IdentifyJobResult r = computeIdentifyJob(data, options);
  EXPECT_LT(r.model.W.intervalHull().radius().maxCoeff(), 1e-8);  // the LP fits A, B to ~1e-10
  const SynthJobResult synth = computeSynthJob(parseSpec(r.spec.text, "identified.yaml"), {});
  ASSERT_TRUE(synth.result.has_value());
  EXPECT_TRUE(synth.result->certificate.holds);
}

// Every example template with its data set gives a spec whose synthesis section parses.
TEST(IdentifyJob, ExampleTemplatesGiveSynthSpecs) {
  for (const auto& [csv, tmpl] : {std::pair{"msd_2d_noisy.csv", "msd_2d_template.yaml"},
                                  std::pair{"unstable_3d.csv", "unstable_3d_template.yaml"}}) {
    IdentifyJobOptions options;
    options.template_text = readTextFile(examplePath(tmpl));
    options.template_source = tmpl;
    const IdentifyJobResult r = computeIdentifyJob(loadTransitionCsv(examplePath(csv)), options);
    const SynthesisSpec section = parseSynthesisSection(r.spec.spec);
    EXPECT_EQ(section.method, "cop3.20") << tmpl;
  }
}

TEST(IdentifyJob, GeneratorRules) {
  EXPECT_EQ(generatorsFromRule("identity", 3), Matrix::Identity(3, 3));
  EXPECT_EQ(generatorsFromRule("half_circle:20", 2).cols(), 20);
  EXPECT_EQ(generatorsFromRule("half_sphere:70", 3).cols(), 70);
  EXPECT_EQ(generatorsFromRule("half_sphere:70:1", 3), generatorsFromRule("half_sphere:70", 3));
  // The quadrotor rules of examples/filter: 48 (6-D) and 44 (12-D) directions.
  EXPECT_EQ(generatorsFromRule("pairs:16:1-3,2-4,5-6", 6).cols(), 48);
  EXPECT_EQ(generatorsFromRule("pairs:6:1-4,2-5,3-6,4-8,5-7,7-10,8-11,9-12", 12).cols(), 44);
  for (const char* bad : {"circle:3", "half_circle", "half_circle:0", "half_circle:x", "half_sphere:2", "half_sphere:5:-1",
                          "pairs:4", "pairs:4:1-4", "pairs:4:1-1", "pairs:1:1-2", "pairs:4:12"}) {
    EXPECT_THROW((void)generatorsFromRule(bad, 3), Error) << bad;
  }
  TransitionData data = loadTransitionCsv(examplePath("msd_2d_noisy.csv"));
  IdentifyJobOptions options;
  options.method = IdentificationMethod::Zonotope;
  EXPECT_THROW((void)computeIdentifyJob(data, options), Error);  // no generators
  options.method = IdentificationMethod::Box;
  options.generators = "identity";
  EXPECT_THROW((void)computeIdentifyJob(data, options), Error);  // generators for box
}

}  // namespace
}  // namespace safeset
