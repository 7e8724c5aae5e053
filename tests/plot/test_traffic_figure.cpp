// The figure of a traffic result (plot/traffic_figure.hpp) on a bundled scenario.
#include "safeset/plot/traffic_figure.hpp"

#include <gtest/gtest.h>

#include <string>

#include "safeset/core/error.hpp"
#include "safeset/jobs/traffic_job.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

TEST(TrafficFigure, DrawsAVerifiedStepAndRejectsOthers) {
  TrafficJobOptions options;
  options.scenario_path = test::sourceDir() + "/data/commonroad/2018b/DEU_Muc-3_1_T-1.xml";
  options.steps = 3;
  options.algorithm = TrafficAlgorithm::Both;
  const TrafficJobResult result = runTrafficJob(options);
  const std::string svg = trafficResultToSvg(result, 1);
  EXPECT_EQ(svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0, true);
  EXPECT_NE(svg.find("DEU_Muc-3_1_T-1, k = 1"), std::string::npos);
  EXPECT_NE(svg.find("<polygon"), std::string::npos);
  EXPECT_EQ(test::codeOf([&] { (void)trafficResultToSvg(result, 3); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
