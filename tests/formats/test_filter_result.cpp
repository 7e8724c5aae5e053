// The result file of `safeset filter` (formats/filter_result.hpp): every documented key, the
// updates and backup periods as recorded, no trajectory unless recorded.
#include "safeset/formats/filter_result.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace safeset {
namespace {

FilterJobResult smallResult() {
  FilterJobResult r;
  r.training_source = "uniform";
  r.training_samples = 10;
  r.model.A_D = Matrix{{0.5}};
  r.model.B_D = Matrix{{1.0}};
  r.model.W = Zonotope(Vector{{0.0}}, Matrix{{0.1}});
  r.initial.problem.K = Matrix{{-0.25}};
  r.initial.design.safe_set.safe_set = Zonotope(Vector{{0.0}}, Matrix{{1.0}});
  r.initial.design.steps = 3;
  r.initial.design.fixed_generators = Matrix{{1.0}};
  r.steps = 5;
  r.seed = 7;
  r.counts.steps = 5;
  r.counts.updates = 1;
  UpdateRecord u;
  u.start_step = 2;
  u.installed_step = 3;
  u.periods = 1;
  u.seconds = 0.01;
  u.succeeded = true;
  u.box = DisturbanceBox{Vector{{-0.1}}, Vector{{0.2}}};
  u.violations = 1;
  r.updates.push_back(u);
  r.backup_periods.push_back(BackupPeriod{2, 3, true});
  r.filter_step = TimeStats{1e-5, 2e-5, 3e-5};
  return r;
}

TEST(FilterResult, DocumentedKeys) {
  const ProblemSpec spec =
      parseSpec("system: {time: discrete, A: [[0.5]], B: [[1]]}\ndisturbance: {lower: [-0.1], upper: [0.1]}\n", "s.yaml");
  const nlohmann::json j = filterResultToJson(spec, smallResult());
  for (const char* key : {"safeset_version", "command", "spec", "training", "identification", "design", "steps", "seed",
                          "update_clock", "counts", "updates", "update_time_s", "backup_periods", "violations",
                          "filter_step_s", "total_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["command"], "filter");
  EXPECT_FALSE(j.contains("trajectory"));
  EXPECT_EQ(j["design"]["k_x0"], 3);
  EXPECT_EQ(j["updates"][0]["installed_step"], 3);
  EXPECT_TRUE(j["updates"][0]["adopted_step"].is_null());
  EXPECT_DOUBLE_EQ(j["updates"][0]["W_D"]["upper"][0].get<double>(), 0.2);
  EXPECT_EQ(j["backup_periods"][0]["last"], 3);
  EXPECT_EQ(j["update_clock"]["clock"], "fixed");
  EXPECT_DOUBLE_EQ(j["identification"]["W_D"]["lower"][0].get<double>(), -0.1);
  FilterJobResult recorded = smallResult();
  recorded.states = {Vector{{0.0}}};
  recorded.desired = {Vector{{1.0}}};
  recorded.applied = {Vector{{0.5}}};
  EXPECT_EQ(filterResultToJson(spec, recorded)["trajectory"]["applied"][0][0], 0.5);
}

}  // namespace
}  // namespace safeset
