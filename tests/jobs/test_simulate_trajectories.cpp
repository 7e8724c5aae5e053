// SimulateJobOptions::keep_trajectories: the report keeps the first runs' trajectories (for
// plots and the Python module) without changing what is counted.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "safeset/core/error.hpp"
#include "safeset/jobs/simulate_job.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/jobs/synth_job.hpp"
#include "source_dir.hpp"

namespace safeset {
namespace {

TEST(SimulateTrajectories, FirstRunsAreKeptAndCountsUnchanged) {
  const ProblemSpec spec = loadSpec(test::sourceDir() + "/examples/double_integrator_ct/alg3.3.yaml");
  const SynthResultFile file =
      synthResultFromJson(synthResultToJson(spec, computeSynthJob(spec, {})), "r.json");
  SimulateJobOptions options;
  options.runs = 6;
  options.steps = 20;
  options.substeps = 4;
  const SimulateJobReport plain = runSimulateJob(spec, file, options);
  EXPECT_TRUE(plain.trajectories.empty());
  EXPECT_FALSE(simulateReportToJson(spec, "r.json", file, plain).contains("trajectories"));

  options.keep_trajectories = 3;
  const SimulateJobReport kept = runSimulateJob(spec, file, options);
  EXPECT_EQ(kept.totalViolations(), 0);
  EXPECT_EQ(kept.worst_state_margin, plain.worst_state_margin);  // same runs
  ASSERT_EQ(kept.trajectories.size(), 3u);
  const Trajectory& t = kept.trajectories[1];
  ASSERT_EQ(t.states.size(), 21u);
  ASSERT_EQ(t.substates.size(), 20u * 4u + 1u);
  EXPECT_EQ(t.substates[4], t.states[1]);
  const nlohmann::json j = simulateReportToJson(spec, "r.json", file, kept);
  ASSERT_EQ(j["trajectories"].size(), 3u);
  EXPECT_EQ(j["trajectories"][2]["run"], 2);
  EXPECT_EQ(j["trajectories"][0]["states"].size(), 21u);
  EXPECT_EQ(j["trajectories"][0]["inputs"].size(), 20u);

  options.keep_trajectories = 10;  // more than runs: all of them
  EXPECT_EQ(runSimulateJob(spec, file, options).trajectories.size(), 6u);
  options.keep_trajectories = -1;
  EXPECT_THROW((void)runSimulateJob(spec, file, options), Error);
}

}  // namespace
}  // namespace safeset
