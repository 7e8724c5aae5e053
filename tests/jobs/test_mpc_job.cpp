// The `safeset mpc` job on the small DT example: runs without violations, the statistics, the
// controller file reused, forced overruns, bad options.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "safeset/formats/json_format.hpp"
#include "safeset/jobs/mpc_job.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

ProblemSpec example() { return loadSpec(test::sourceDir() + "/examples/mpc/double_integrator_dt.yaml"); }

TEST(MpcJob, RunsAreSafeAndTheControllerFileIsReused) {
  const ProblemSpec spec = example();
  MpcJobOptions options;
  options.runs = 4;
  options.steps = 25;
  options.keep_runs = 1;
  const MpcJobResult a = runMpcJob(spec, options);
  ASSERT_EQ(a.runs.size(), 4u);
  EXPECT_EQ(a.totalViolations(), 0);
  EXPECT_EQ(a.recorded.size(), 1u);
  EXPECT_GT(a.qp_size.variables, 0);
  EXPECT_GE(a.step.max, a.step.p99);
  EXPECT_GE(a.step.p99, a.step.median);
  for (const MpcRunSummary& r : a.runs) EXPECT_GE(r.switch_step, 6) << "run " << r.run;

  const std::string path = (std::filesystem::temp_directory_path() / "safeset_test_mpc_ctrl.json").string();
  writeJsonFile(mpcControllerToJson(a.design, a.controller), path, -1);
  options.controller_path = path;
  options.overrun_steps = {1, 2};
  options.deadline_seconds = 0.5;
  const MpcJobResult b = runMpcJob(spec, options);
  std::remove(path.c_str());
  EXPECT_TRUE(b.design_loaded);
  EXPECT_EQ(b.totalViolations(), 0);
  EXPECT_DOUBLE_EQ(b.controller.deadline_seconds, 0.5);
  for (const MpcRunSummary& r : b.runs)
    EXPECT_EQ(r.sources[static_cast<size_t>(MpcPlanSource::DeadlineMissed)], 2) << "run " << r.run;
  const nlohmann::json j = mpcResultToJson(spec, b);
  EXPECT_EQ(j["command"], "mpc");
  EXPECT_EQ(j["violations"]["total"], 0);
  EXPECT_EQ(j["runs"].size(), 4u);
}

TEST(MpcJob, BadOptions) {
  const ProblemSpec spec = example();
  MpcJobOptions options;
  options.deadline_seconds = 0.0;
  EXPECT_EQ(codeOf([&] { (void)runMpcJob(spec, options); }), ErrorCode::InvalidInput);
  options.deadline_seconds = -1.0;
  EXPECT_EQ(codeOf([&] { (void)runMpcJob(spec, options); }), ErrorCode::InvalidInput);
  options.deadline_seconds.reset();
  options.controller_path = "/nonexistent/ctrl.json";
  EXPECT_EQ(codeOf([&] { (void)runMpcJob(spec, options); }), ErrorCode::IoError);
}

}  // namespace
}  // namespace safeset
