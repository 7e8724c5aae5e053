// The `safeset filter` job: the 2-D example of Sec. 5.5.1 (no updates, interventions only at the
// start), a plant whose disturbance exceeds what the training data showed (updates fire, no
// violation), the result file, bad input.
#include "safeset/jobs/filter_job.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <random>
#include <string>

#include "safeset/formats/spec_node.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

std::string exampleText() { return readTextFile(test::sourceDir() + "/examples/filter/msd_2d.yaml"); }

std::string edited(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(FilterJob, MassSpringDamperIntervenesOnlyAtTheStart) {
  const ProblemSpec spec = loadSpec(test::sourceDir() + "/examples/filter/msd_2d.yaml");
  FilterJobOptions options;
  options.record = true;
  const FilterJobResult r = runFilterJob(spec, options);
  EXPECT_EQ(r.steps, 201);
  EXPECT_EQ(r.training_samples, 600);
  EXPECT_EQ(r.totalViolations(), 0);
  EXPECT_EQ(r.counts.updates, 0);
  EXPECT_EQ(r.counts.conformance_violations, 0);
  ASSERT_EQ(r.applied.size(), 201U);
  for (size_t k = 2; k < r.applied.size(); ++k) EXPECT_EQ(r.applied[k], r.desired[k]) << "step " << k;
  EXPECT_GE(r.filter_step.max, r.filter_step.median);
  const nlohmann::json j = filterResultToJson(spec, r);
  EXPECT_EQ(j["command"], "filter");
  EXPECT_EQ(j["violations"]["total"], 0);
  EXPECT_EQ(j["trajectory"]["applied"].size(), 201U);
  EXPECT_EQ(j["identification"]["method"], "box");
}

// Training data from w ∈ [-0.004, 0.004]^2, the true plant has w ∈ [-0.01, 0.01]^2.
TEST(FilterJob, DisturbanceLargerThanTheTrainingDataFiresUpdatesWithoutViolations) {
  std::string text = edited(exampleText(), "disturbance: {center: [0, 0], generators: []}",
                            "disturbance: {lower: [-0.01, -0.01], upper: [0.01, 0.01]}");
  text = edited(text, "max_steps: 50", "max_steps: 15");
  text = edited(text, "initial_state: [-0.7, 0.99999]", "initial_state: [0, 0]");
  text = edited(text, "initial_input: [-0.2]", "initial_input: [0]");
  const ProblemSpec spec = parseSpec(text, "msd_noisy.yaml");
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  TransitionData data{Matrix(2, 300), Matrix(1, 300), Matrix(2, 300)};
  for (Index k = 0; k < 300; ++k) {
    data.x.col(k) = Vector{{unit(rng), 0.3 + 0.7 * unit(rng)}};
    data.u(0, k) = 2.5 * unit(rng);
    data.x_next.col(k) = spec.system.A * data.x.col(k) + spec.system.B * data.u.col(k) +
                         Vector{{0.004 * unit(rng), 0.004 * unit(rng)}};
  }
  FilterJobOptions options;
  options.data = data;
  options.data_source = "small_w.csv";
  options.steps = 150;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    options.seed = seed;
    const FilterJobResult r = runFilterJob(spec, options);
    EXPECT_EQ(r.training_source, "small_w.csv");
    EXPECT_EQ(r.totalViolations(), 0) << "seed " << seed;
    EXPECT_GT(r.counts.updates, 0);
    EXPECT_EQ(r.counts.failed_updates, 0);
    ASSERT_FALSE(r.updates.empty());
    EXPECT_FALSE(r.backup_periods.empty());
    const nlohmann::json j = filterResultToJson(spec, r);
    EXPECT_EQ(j["updates"].size(), r.updates.size());
    EXPECT_TRUE(j["updates"][0]["succeeded"].get<bool>());
    // Near the true bound 0.01 (residuals also carry the model error (A - Â) x + (B - B̂) u).
    EXPECT_LE(j["updates"].back()["W_D"]["upper"][0].get<double>(), 0.0125);
  }
}

TEST(FilterJob, BadInput) {
  const ProblemSpec unstable =
      parseSpec(edited(exampleText(), "feedback: {K: [[-4.12, -5.32]]}", "feedback: {K: [[4.12, 5.32]]}"), "u.yaml");
  EXPECT_EQ(codeOf([&] { (void)runFilterJob(unstable, FilterJobOptions{}); }), ErrorCode::InvalidInput);
  const ProblemSpec spec = parseSpec(exampleText(), "msd.yaml");
  FilterJobOptions wrong;
  wrong.data = TransitionData{Matrix::Zero(3, 20), Matrix::Zero(1, 20), Matrix::Zero(3, 20)};
  EXPECT_EQ(codeOf([&] { (void)runFilterJob(spec, wrong); }), ErrorCode::InvalidInput);
  FilterJobOptions negative;
  negative.steps = -1;
  EXPECT_EQ(codeOf([&] { (void)runFilterJob(spec, negative); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
