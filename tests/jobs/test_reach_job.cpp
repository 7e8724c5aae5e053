// The `safeset reach` code path (spec -> job -> JSON file -> read back) and the soundness of
// its sets against exact simulations of the true plant.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

#include "source_dir.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/jobs/reach_job.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/reach/simulation.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {
namespace {

std::string examplePath(const std::string& name) {
  return test::sourceDir() + "/examples/" + name;
}

/// Exact membership by the parameter LP (2.1).
bool inZonotope(const Zonotope& z, const Vector& x) { return containsPoint(z, x); }

std::string expectInvalid(const ProblemSpec& spec, const ReachJobOptions& options) {
  try {
    (void)computeReachJob(spec, options);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

class ReachJobExample : public ::testing::TestWithParam<const char*> {};

TEST_P(ReachJobExample, ResultStructureAndSimulatedTrajectoriesStayInside) {
  constexpr int kSteps = 10;
  const ProblemSpec spec = loadSpec(examplePath(GetParam()));
  ReachJobOptions options;
  options.steps = kSteps;
  const nlohmann::json j = runReachJob(spec, options);

  // Same path as the CLI: write the file, read it back.
  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() /
                        ("safeset_reach_" + std::to_string(::getpid()) + "_" + std::string(GetParam()) + ".json");
  writeJsonFile(j, file.string());
  const nlohmann::json read = readJsonFile(file.string());
  fs::remove(file);
  const ReachResultSets sets = reachResultFromJson(read, file.string());

  const Index nx = spec.system.nx();
  ASSERT_EQ(sets.time_point.size(), static_cast<std::size_t>(kSteps + 1));
  ASSERT_EQ(sets.time_interval.size(), static_cast<std::size_t>(kSteps));
  EXPECT_EQ(read["input"].size(), static_cast<std::size_t>(kSteps));
  EXPECT_EQ(sets.K.rows(), spec.system.nu());
  EXPECT_EQ(sets.K.cols(), nx);
  EXPECT_LT(read["closed_loop_spectral_radius"].get<double>(), 1.0);
  EXPECT_EQ(read["feedback"], "lqr");
  EXPECT_EQ(zonotopeFromJson(read["disturbance_set_dt"], "W_D").dim(), nx);
  EXPECT_EQ(read["steps"], kSteps);
  // The bundled examples are chosen so that the reachable sets respect X and U.
  EXPECT_TRUE(read["constraints"]["state"]["satisfied"].get<bool>());
  EXPECT_TRUE(read["constraints"]["input"]["satisfied"].get<bool>());
  // Z_0 is the initial set itself.
  EXPECT_TRUE(sets.time_point[0].center().isApprox(spec.initial_set->center()));

  // Negative control: the membership test does reject points outside the sets.
  for (const Zonotope& z : {sets.time_point.back(), sets.time_interval.back()}) {
    const Interval hull = z.intervalHull();
    EXPECT_FALSE(inZonotope(z, hull.upper() + 0.01 * (hull.upper() - hull.lower())));
  }

  const bool continuous = spec.system.time == TimeDomain::Continuous;
  const Matrix K = sets.K;
  const Controller feedback = [&K](Index, const Vector& x) -> Vector { return K * x; };
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Zonotope& x0_set = *spec.initial_set;
  const DisturbanceProfile profiles[] = {DisturbanceProfile::RandomUniform, DisturbanceProfile::BangBang,
                                         DisturbanceProfile::Constant};
  for (int trial = 0; trial < 6; ++trial) {
    Vector lambda(x0_set.numGenerators());
    for (Index i = 0; i < lambda.size(); ++i) {
      // Half the trials start at vertices of Z_0, where the sets are tightest.
      lambda(i) = trial % 2 == 0 ? (uniform(rng) < 0 ? -1.0 : 1.0) : uniform(rng);
    }
    const Vector x0 = x0_set.pointAt(lambda);
    SimulationOptions sim;
    sim.steps = kSteps;
    sim.substeps = 5;
    sim.disturbance = profiles[trial % 3];
    sim.seed = 100 + static_cast<std::uint64_t>(trial);
    const Trajectory traj = simulate(spec.system, spec.disturbance, x0, feedback, sim);
    ASSERT_EQ(traj.states.size(), static_cast<std::size_t>(kSteps + 1));
    for (int k = 0; k <= kSteps; ++k) {
      EXPECT_TRUE(inZonotope(sets.time_point[static_cast<std::size_t>(k)], traj.states[static_cast<std::size_t>(k)]))
          << GetParam() << ": trial " << trial << ", x(t_" << k << ") outside time_point[" << k << "]";
    }
    if (!continuous) continue;
    const auto s = static_cast<std::size_t>(traj.substeps);
    ASSERT_EQ(traj.substates.size(), static_cast<std::size_t>(kSteps) * s + 1);
    for (std::size_t k = 0; k < static_cast<std::size_t>(kSteps); ++k) {
      for (std::size_t i = 0; i <= s; ++i) {  // both ends: the interval sets are closed
        EXPECT_TRUE(inZonotope(sets.time_interval[k], traj.substates[k * s + i]))
            << GetParam() << ": trial " << trial << ", sub-step " << i << " of step " << k
            << " outside time_interval[" << k << "]";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, ReachJobExample,
                         ::testing::Values("double_integrator_ct.yaml", "double_integrator_dt.yaml", "msd_chain_2.yaml"),
                         [](const ::testing::TestParamInfo<const char*>& param_info) {
                           std::string name = param_info.param;
                           return name.substr(0, name.find('.'));
                         });

TEST(ReachJob, GivenGainIsUsedAsIs) {
  ProblemSpec spec = loadSpec(examplePath("double_integrator_ct.yaml"));
  spec.feedback.lqr.reset();
  spec.feedback.K = (Matrix(1, 2) << -1.0, -1.5).finished();
  ReachJobOptions options;
  options.steps = 3;
  const nlohmann::json j = runReachJob(spec, options);
  EXPECT_EQ(j["feedback"], "given");
  EXPECT_EQ(matrixFromJson(j["K"], "K"), *spec.feedback.K);
  EXPECT_EQ(j["time_point"].size(), 4U);
  EXPECT_EQ(j["time_interval"].size(), 3U);
}

TEST(ReachJob, RejectsBadOptionsAndMissingInitialSet) {
  ProblemSpec spec = loadSpec(examplePath("double_integrator_ct.yaml"));
  ReachJobOptions options;
  for (int steps : {0, -5, kMaxReachSteps + 1, 2000000000}) {
    options.steps = steps;
    EXPECT_NE(expectInvalid(spec, options).find("steps: must be between 1 and"), std::string::npos) << steps;
  }
  options.steps = 5000;  // exact: ~N^2 growth
  EXPECT_NE(expectInvalid(spec, options).find("steps: 5000 steps would store about"), std::string::npos);
  options.max_generators = 20;  // with a limit the growth is linear
  EXPECT_LT(estimateReachSetNumbers(options.steps, 3, 2, 3, options.max_generators), kMaxReachSetNumbers);
  options.steps = 5;
  options.max_generators = 1;
  EXPECT_NE(expectInvalid(spec, options).find("max-generators: must be 0 or at least n_x"), std::string::npos);
  options.max_generators = 0;
  ProblemSpec no_feedback = spec;
  no_feedback.feedback = {};
  EXPECT_NE(expectInvalid(no_feedback, options).find("feedback: missing required section"), std::string::npos);
  spec.initial_set.reset();
  EXPECT_NE(expectInvalid(spec, options).find("initial_set: missing required field"), std::string::npos);
}

TEST(ReachJob, LqrOfNonStabilizablePairIsInvalidInput) {
  // The unstable mode 2 is not reachable from u.
  const std::string text =
      "system: {time: discrete, A: [[0.5, 0], [0, 2]], B: [[1], [0]]}\n"
      "disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}\n"
      "feedback: {lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}\n"
      "initial_set: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}\n";
  const ProblemSpec spec = parseSpec(text, "ns.yaml");
  const std::string message = expectInvalid(spec, ReachJobOptions{});
  EXPECT_NE(message.find("ns.yaml: feedback.lqr: the sampled pair (A_D, B_D) is not stabilizable"), std::string::npos)
      << message;
}

TEST(ReachJob, MalformedResultFilesAreInvalidInput) {
  const ProblemSpec spec = loadSpec(examplePath("double_integrator_dt.yaml"));
  ReachJobOptions options;
  options.steps = 2;
  const nlohmann::json good = runReachJob(spec, options);
  EXPECT_NO_THROW((void)reachResultFromJson(good, "r.json"));
  auto expectBad = [](const nlohmann::json& j, const std::string& expected) {
    try {
      (void)reachResultFromJson(j, "r.json");
      ADD_FAILURE() << "no error for " << expected;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  nlohmann::json j = good;
  j.erase("time_point");
  expectBad(j, "r.json: time_point: missing field");
  j = good;
  j["time_interval"].erase(0);
  expectBad(j, "r.json: time_interval: expected one set fewer than time_point");
  j = good;
  j["time_point"][1]["center"] = {0.0, 0.0, 0.0};
  expectBad(j, "r.json: time_point[1].center: expected 2 numbers, got 3");
  j = good;
  j["system"]["dt"] = -1;
  expectBad(j, "r.json: system.dt");
  expectBad(nlohmann::json::array(), "expected a JSON object");
}

}  // namespace
}  // namespace safeset
