// The `safeset synth` code path with real methods (spec -> job -> JSON -> read back ->
// simulate): alg3.1, alg3.3 and cop3.20 on the CT double integrator of Section 3.6.1.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "double_integrator_spec.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/jobs/simulate_job.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/jobs/synth_job.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

const char* const kDoubleIntegrator = test::kDoubleIntegratorSpec;

ProblemSpec spec(const std::string& synthesis) {
  return parseSpec(std::string(kDoubleIntegrator) + "synthesis: " + synthesis + "\n", "di.yaml");
}

/// Job -> JSON -> read back; the simulation of the read-back controller has no violations.
SynthResultFile roundTripAndSimulate(const ProblemSpec& s, const SynthJobResult& job) {
  const nlohmann::json j = synthResultToJson(s, job);
  EXPECT_TRUE(j["certificate"]["holds"].get<bool>());
  const SynthResultFile file = synthResultFromJson(j, "result.json");
  SimulateJobOptions options;
  options.runs = 12;
  options.steps = 80;
  options.substeps = 4;
  const SimulateJobReport report = runSimulateJob(s, file, options);
  EXPECT_EQ(report.totalViolations(), 0) << (report.first_violations.empty() ? "" : report.first_violations[0].message);
  EXPECT_GE(report.worst_state_margin, 0.0);
  EXPECT_GE(report.worst_input_margin, 0.0);
  return file;
}

TEST(SynthJob, SmallSafeSetStateFeedback) {
  const ProblemSpec s = spec("{method: alg3.1, epsilon: 0.01}");
  std::vector<std::string> progress;
  SynthJobOptions options;
  options.progress = [&](const std::string& line) { progress.push_back(line); };
  const SynthJobResult job = computeSynthJob(s, options);
  ASSERT_TRUE(job.result);
  EXPECT_EQ(job.result->method, "alg3.1");
  EXPECT_TRUE(job.result->certificate.holds);
  EXPECT_TRUE(job.K_from_lqr);
  EXPECT_FALSE(progress.empty());
  EXPECT_EQ(progress.front(), "alg3.1: started");
  const SynthResultFile file = roundTripAndSimulate(s, job);
  EXPECT_EQ(file.result.return_step, job.result->return_step);
  EXPECT_EQ(file.result.controller.after, AfterSequence::StateFeedback);
  EXPECT_TRUE(file.result.controller.K.isApprox(job.problem.K));
}

TEST(SynthJob, ScaledSafeSetWithNestedSmall) {
  const ProblemSpec s = spec("{method: scaled_state_feedback, epsilon: 0.01, small: {method: alg3.1, epsilon: 0.01}}");
  std::vector<std::string> progress;
  SynthJobOptions options;
  options.progress = [&](const std::string& line) { progress.push_back(line); };
  const SynthJobResult job = computeSynthJob(s, options);
  ASSERT_TRUE(job.result);
  EXPECT_EQ(job.result->method, "alg3.3");
  ASSERT_TRUE(job.result->scaling);
  EXPECT_GT(*job.result->scaling, 1.0);
  // The nested run reports with its field path.
  bool nested = false;
  for (const std::string& line : progress) nested |= line.rfind("synthesis.small: alg3.1", 0) == 0;
  EXPECT_TRUE(nested);
  roundTripAndSimulate(s, job);
}

TEST(SynthJob, LargeZeroTerminalWithRecurrentSet) {
  const ProblemSpec s =
      spec("{method: cop3.20, steps: 5, cost: sum, generators: {rule: half_circle, count: 6}, small: {method: alg3.1}}");
  const SynthJobResult job = computeSynthJob(s, {});
  ASSERT_TRUE(job.result);
  ASSERT_TRUE(job.recurrent);
  EXPECT_EQ(job.recurrent->method, "alg3.1");
  EXPECT_EQ(job.result->controller.correction.size(), 5u);
  EXPECT_EQ(job.result->safe_set.numGenerators(), 6);
  const nlohmann::json j = synthResultToJson(s, job);
  EXPECT_EQ(j["recurrent"]["method"], "alg3.1");
  EXPECT_EQ(j["controller"]["correction"].size(), 5u);
  roundTripAndSimulate(s, job);
}

TEST(SynthJob, ResultRecordsItsModelAndSimulateTakesTheTaylorOrderFromIt) {
  // A fixed, low Taylor order (A_D, B_D are exact exponentials; η shapes W~ and F): simulate
  // and plot must rebuild the same model without being told the order.
  const ProblemSpec s = parseSpec(
      "system: {time: continuous, A: [[0, 1], [-1, -1]], B: [[0], [1]], dt: 0.1}\n"
      "constraints: {state: {lower: [-1, -1], upper: [1, 1]}, input: {lower: [-1], upper: [1]}}\n"
      "disturbance: {lower: [-0.05, -0.05], upper: [0.05, 0.05]}\n"
      "feedback: {lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}\n"
      "synthesis: {method: alg3.1, epsilon: 0.01}\n",
      "oscillator.yaml");
  SynthJobOptions options;
  options.discretization.taylor_order = 3;
  const SynthJobResult job = computeSynthJob(s, options);
  const nlohmann::json j = synthResultToJson(s, job);
  EXPECT_EQ(j["system"]["taylor_order"], 3);
  EXPECT_TRUE(j["system"]["remainder_norm"].is_number());
  EXPECT_TRUE(j["controller"]["K"].is_array());
  EXPECT_TRUE(j["disturbance_set_dt"].is_object());
  const SynthResultFile file = synthResultFromJson(j, "r.json");
  ASSERT_TRUE(file.taylor_order);
  EXPECT_EQ(*file.taylor_order, 3);

  SimulateJobOptions simulate;
  simulate.runs = 4;
  simulate.steps = 20;
  EXPECT_EQ(runSimulateJob(s, file, simulate).totalViolations(), 0);  // order 0 = the result's
  simulate.discretization.taylor_order = 3;
  EXPECT_EQ(runSimulateJob(s, file, simulate).totalViolations(), 0);  // the same order, given
  simulate.discretization.taylor_order = 5;
  EXPECT_EQ(test::codeOf([&] { (void)runSimulateJob(s, file, simulate); }), ErrorCode::InvalidInput);

  const SampledModel rebuilt = sampledModelOfResult(s, file, {}, "r.json");
  EXPECT_EQ(rebuilt.taylor_order, 3);
  EXPECT_TRUE(rebuilt.W_aug.generators().isApprox(job.problem.model.W_aug.generators()));
  EXPECT_NE(discretize(s.system, s.disturbance).taylor_order, 3);  // adaptive would differ

  // A file written before the order was recorded: accepted, the option decides as before.
  nlohmann::json old = j;
  old["system"].erase("taylor_order");
  old["system"].erase("remainder_norm");
  const SynthResultFile old_file = synthResultFromJson(old, "old.json");
  EXPECT_FALSE(old_file.taylor_order);
  EXPECT_EQ(runSimulateJob(s, old_file, simulate).totalViolations(), 0);
  EXPECT_EQ(sampledModelOfResult(s, old_file, {}, "old.json").taylor_order,
            discretize(s.system, s.disturbance).taylor_order);
}

TEST(SynthJob, NestedResultFilesAreCheckedAgainstTheModel) {
  // A terminal set computed for another dt is rejected with the file named.
  const ProblemSpec other = parseSpec(
      "system: {time: continuous, A: [[0, 1], [0, 0]], B: [[0], [1]], dt: 0.2}\n"
      "constraints: {state: {lower: [-1, -1], upper: [1, 1]}, input: {lower: [-1], upper: [1]}}\n"
      "disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}\n"
      "feedback: {lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}\n"
      "synthesis: {method: alg3.1}\n",
      "other.yaml");
  const std::string path = testing::TempDir() + "/safeset_other_dt.json";
  writeJsonFile(synthResultToJson(other, computeSynthJob(other, {})), path);
  const ProblemSpec s = spec("{method: cop3.22, steps: 2, generators: {rule: identity}, terminal: {file: " + path + "}}");
  try {
    (void)computeSynthJob(s, {});
    ADD_FAILURE() << "accepted a terminal set of another system";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("synthesis.terminal.file: " + path + " was computed for another system"),
              std::string::npos)
        << e.what();
  }
}

TEST(SynthJob, FeedbackIsNeededOnlyByTheMethodsThatUseK) {
  // The double integrator without a feedback section: (3.15) needs no K, Alg. 3.1 names it.
  const std::string base(test::kDoubleIntegratorSpec);
  const std::string no_feedback = base.substr(0, base.find("feedback:"));
  const ProblemSpec rci = parseSpec(no_feedback + "synthesis: {method: cop3.15}\n", "rci.yaml");
  const SynthJobResult job = computeSynthJob(rci, {});
  ASSERT_TRUE(job.result);
  EXPECT_TRUE(job.result->certificate.holds);
  EXPECT_EQ(synthResultToJson(rci, job)["feedback"], "none");
  const ProblemSpec small = parseSpec(no_feedback + "synthesis: {method: alg3.1}\n", "small.yaml");
  try {
    (void)computeSynthJob(small, {});
    ADD_FAILURE() << "alg3.1 ran without K";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("small.yaml: feedback: missing required section (synthesis: method alg3.1"),
              std::string::npos)
        << e.what();
  }
}

TEST(SynthJob, MissingConstraintsAndFilesAreErrors) {
  const ProblemSpec no_input = parseSpec(
      "system: {time: continuous, A: [[0, 1], [0, 0]], B: [[0], [1]], dt: 0.1}\n"
      "constraints: {state: {lower: [-1, -1], upper: [1, 1]}}\n"
      "disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}\n"
      "feedback: {K: [[-1, -1]]}\n"
      "synthesis: {method: alg3.1}\n",
      "s.yaml");
  EXPECT_EQ(test::codeOf([&] { (void)computeSynthJob(no_input, {}); }), ErrorCode::InvalidInput);
  // A generator file that does not exist: IoError naming it.
  const ProblemSpec missing_file = spec("{method: cop3.23, generators: {file: missing.json}}");
  EXPECT_EQ(test::codeOf([&] { (void)computeSynthJob(missing_file, {}); }), ErrorCode::IoError);
}

}  // namespace
}  // namespace safeset
