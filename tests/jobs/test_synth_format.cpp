// The `synthesis:` section parser, the synth result file (write, read back, field-path errors)
// and the simulate job on hand-built results (no synthesis method involved).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <unistd.h>

#include "double_integrator_spec.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/jobs/simulate_job.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/jobs/synth_job.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

const char* const kDoubleIntegrator = test::kDoubleIntegratorSpec;

ProblemSpec specWithSynthesis(const std::string& synthesis, const char* base = kDoubleIntegrator) {
  return parseSpec(std::string(base) + "synthesis: " + synthesis + "\n", "dir/spec.yaml");
}

/// The InvalidInput message of parsing `synthesis` (fails the test if it parses).
std::string parseError(const std::string& synthesis) {
  try {
    (void)parseSynthesisSection(specWithSynthesis(synthesis));
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "parsed: " << synthesis;
  return {};
}

TEST(SynthesisSection, MethodIdsAndDescriptiveNames) {
  const std::pair<const char*, const char*> names[] = {
      {"alg3.1", "small_state_feedback"},  {"cop3.15", "small_rci"},        {"alg3.2", "small_disturbance_feedback"},
      {"alg3.3", "scaled_state_feedback"}, {"cop3.20", "large_zero_terminal"}, {"cop3.22", "large_terminal"},
      {"cop3.23", "large_self_returning"}, {"alg2.1", "rpi_outer"},          {"alg2.2", "rci_inner"}};
  for (const auto& [id, name] : names) {
    EXPECT_EQ(canonicalMethodId(id), id);
    EXPECT_EQ(canonicalMethodId(name), id);
    EXPECT_EQ(methodDescriptiveName(id), name);
  }
  EXPECT_FALSE(canonicalMethodId("alg3.4"));
  EXPECT_EQ(parseSynthesisSection(specWithSynthesis("{method: small_state_feedback}")).method, "alg3.1");
}

TEST(SynthesisSection, OptionsOfTheMethods) {
  const SynthesisSpec a = parseSynthesisSection(
      specWithSynthesis("{method: alg3.1, epsilon: 0.02, reduction: [girard, pca], max_disturbance_generators: 40}"));
  EXPECT_EQ(a.path, "synthesis");
  const SmallStateFeedbackOptions& ao = a.as<SmallStateFeedbackSpec>().options;
  EXPECT_DOUBLE_EQ(ao.epsilon, 0.02);
  ASSERT_EQ(ao.reduction_methods.size(), 2u);
  EXPECT_EQ(ao.reduction_methods[0], ReductionMethod::Girard);
  EXPECT_EQ(ao.max_disturbance_generators, 40);

  const SynthesisSpec c = parseSynthesisSection(specWithSynthesis(
      "{method: cop3.20, steps: auto, cost: logdet, generators: {rule: half_circle, count: 10}, "
      "constraints_at: sampling, small: {method: alg3.3, small: {method: alg3.1, epsilon: 0.05}}}"));
  const LargeZeroTerminalSpec& cm = c.as<LargeZeroTerminalSpec>();
  EXPECT_TRUE(cm.options.auto_steps);
  EXPECT_EQ(cm.options.cost, VolumeCost::LogDet);
  EXPECT_TRUE(cm.options.sampling_times_only);
  EXPECT_EQ(cm.generators.kind, GeneratorSpec::Kind::HalfCircle);
  EXPECT_EQ(cm.generators.count, 10);
  ASSERT_TRUE(cm.small.section);
  EXPECT_EQ(cm.small.section->method, "alg3.3");
  EXPECT_EQ(cm.small.section->path, "synthesis.small");
  const ScaledStateFeedbackSpec& scaled = cm.small.section->as<ScaledStateFeedbackSpec>();
  ASSERT_TRUE(scaled.small.section);
  EXPECT_DOUBLE_EQ(scaled.small.section->as<SmallStateFeedbackSpec>().options.epsilon, 0.05);

  const SynthesisSpec t = parseSynthesisSection(specWithSynthesis(
      "{method: cop3.22, steps: 7, controller: disturbance_feedback, generators: {from: terminal, order: 2}, "
      "terminal: {file: s.json}}"));
  const LargeTerminalSpec& tm = t.as<LargeTerminalSpec>();
  EXPECT_EQ(tm.options.steps, 7);
  EXPECT_EQ(tm.options.controller, ControllerKind::DisturbanceFeedback);
  EXPECT_EQ(tm.generators.kind, GeneratorSpec::Kind::FromNested);
  EXPECT_DOUBLE_EQ(*tm.generators.order, 2.0);
  ASSERT_TRUE(tm.terminal.file);
  EXPECT_EQ(*tm.terminal.file, (std::filesystem::path("dir") / "s.json").string());  // relative to the spec

  const SynthesisSpec e = parseSynthesisSection(specWithSynthesis("{method: cop3.23, generators: [[1, 0], [1, 1]]}"));
  EXPECT_EQ(e.as<LargeSelfReturningSpec>().generators.kind, GeneratorSpec::Kind::Explicit);
  EXPECT_EQ(e.as<LargeSelfReturningSpec>().generators.explicit_generators, (Matrix{{1.0, 1.0}, {0.0, 1.0}}));

  const SynthesisSpec r = parseSynthesisSection(specWithSynthesis("{method: cop3.15, generators: 12, scaling_point: [0, 0]}"));
  EXPECT_EQ(r.as<SmallRciSpec>().options.generators, 12);
  EXPECT_TRUE(r.as<SmallRciSpec>().options.scaling_point->isZero());

  const SynthesisSpec d = parseSynthesisSection(specWithSynthesis("{method: alg3.2, order: 2, steps: 5, reduction: girard}"));
  const SmallDisturbanceFeedbackOptions& dm = d.as<SmallDisturbanceFeedbackSpec>().options;
  EXPECT_EQ(dm.order, 2);
  EXPECT_EQ(dm.steps, 5);
  EXPECT_EQ(dm.reduction, ReductionMethod::Girard);
}

TEST(SynthesisSection, ErrorsNameTheFieldPath) {
  EXPECT_NE(parseError("{method: alg3.1, epsilonn: 0.1}").find("dir/spec.yaml: synthesis: unknown key 'epsilonn'"),
            std::string::npos);
  // A key of another method is not accepted either.
  EXPECT_NE(parseError("{method: cop3.15, epsilon: 0.1}").find("unknown key 'epsilon'"), std::string::npos);
  EXPECT_NE(parseError("{method: alg3.9}").find("synthesis.method: unknown method 'alg3.9'"), std::string::npos);
  EXPECT_NE(parseError("{epsilon: 0.1}").find("missing required field 'method'"), std::string::npos);
  EXPECT_NE(parseError("{method: alg3.1, epsilon: -1}").find("synthesis.epsilon: must be positive"), std::string::npos);
  EXPECT_NE(parseError("{method: cop3.20, steps: often, generators: {rule: identity}}").find("synthesis.steps"),
            std::string::npos);
  EXPECT_NE(parseError("{method: cop3.20, steps: 3}").find("missing required field 'generators'"), std::string::npos);
  EXPECT_NE(parseError("{method: cop3.22, generators: {rule: identity}}").find("missing required field 'terminal'"),
            std::string::npos);
  EXPECT_NE(parseError("{method: cop3.23, generators: {from: small}}").find("synthesis.generators.from"),
            std::string::npos);
  EXPECT_NE(parseError("{method: cop3.23, generators: [[1, 0, 0]]}").find("synthesis.generators: generator 1 has 3 entries"),
            std::string::npos);
  EXPECT_NE(parseError("{method: cop3.23, generators: [[0, 0]]}").find("generator 1 is zero"), std::string::npos);
  EXPECT_NE(parseError("{method: cop3.23, generators: {rule: half_circle, count: 4, seed: 2}}")
                .find("synthesis.generators: unknown key 'seed'"),
            std::string::npos);
  EXPECT_NE(parseError("{method: cop3.20, controller: disturbance_feedback, generators: {rule: identity}}")
                .find("synthesis.controller"),
            std::string::npos);
  EXPECT_NE(parseError("{method: alg3.3, small: {method: alg3.1, typo: 1}}").find("synthesis.small: unknown key 'typo'"),
            std::string::npos);
  EXPECT_NE(parseError("{method: alg3.1, reduction: [pca, fancy]}").find("synthesis.reduction[1]"), std::string::npos);
  EXPECT_NE(parseError("{method: alg3.2, steps: auto}").find("synthesis.steps"), std::string::npos);
  EXPECT_NE(parseError("{method: cop3.15, scaling_point: [0, 0, 0]}").find("synthesis.scaling_point: expected 2 numbers"),
            std::string::npos);
  // No section at all.
  try {
    (void)parseSynthesisSection(parseSpec(kDoubleIntegrator, "s.yaml"));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("synthesis: missing required section"), std::string::npos) << e.what();
  }
}

// ---- result file ----------------------------------------------------------------------------

/// DT scalar plant x+ = 0.5 x + u + w, |w| <= 0.1, X = [-1, 1], U = [-0.5, 0.5].
const char* kScalarPlant =
    "system: {time: discrete, A: [[0.5]], B: [[1]], E: [[1]]}\n"
    "constraints: {state: {lower: [-1], upper: [1]}, input: {lower: [-0.5], upper: [0.5]}}\n"
    "disturbance: {lower: [-0.1], upper: [0.1]}\n"
    "feedback: {K: [[-0.25]]}\n"
    "synthesis: {method: alg3.1}\n";

/// S = [-1, 1] with u = -0.25 x: x+ = 0.25 x + w ∈ [-0.35, 0.35] ⊆ S, |u| <= 0.25 (by hand).
SafeSetResult scalarRecurrent(double K = -0.25) {
  SafeSetResult r;
  r.method = "alg3.1";
  r.safe_set = Zonotope(Vector::Zero(1), Matrix{{1.0}});
  r.controller.K = Matrix{{K}};
  r.return_step = 1;
  r.certificate.holds = true;
  r.certificate.min_margin = 0.65;
  r.certificate.summary = "by hand";
  r.certificate.checks.push_back({"(3.14a) return at k=1", "2.15", 0.65, true, true});
  r.values["k_Kx"] = 1;
  r.notes["reduction"] = "pca";
  return r;
}

SynthJobResult handBuiltJob(const ProblemSpec& spec, SafeSetResult result) {
  SynthJobResult job;
  const SynthesisSpec section = parseSynthesisSection(spec);
  job.method = section.method;
  job.method_name = methodDescriptiveName(section.method);
  job.problem.model = discretize(spec.system, spec.disturbance);
  job.problem.state_constraints = *spec.state_constraints;
  job.problem.input_constraints = *spec.input_constraints;
  job.problem.K = *spec.feedback.K;
  job.result = std::move(result);
  return job;
}

TEST(SynthResultFile, WritesAndReadsBackEveryControllerField) {
  const ProblemSpec spec = parseSpec(kScalarPlant, "scalar.yaml");
  const SampledModel model = discretize(spec.system, spec.disturbance);
  // A disturbance-feedback set with two corrections handing over to the recurrent set.
  SafeSetResult r;
  r.method = "cop3.22";
  r.safe_set = Zonotope(Vector::Constant(1, 0.1), Matrix{{2.0, 0.5}});
  r.disturbance_set = model.W_aug;
  r.controller.kind = ControllerKind::DisturbanceFeedback;
  r.controller.correction.push_back(Zonotope(Vector::Constant(1, 0.1), Matrix{{0.2, -0.3}}));
  r.controller.correction.push_back(Zonotope(Vector::Constant(1, -0.1), Matrix{{0.5, 0.25, 2.0}}));
  r.controller.after = AfterSequence::Terminal;
  r.controller.terminal = std::make_shared<const SafeSetResult>(scalarRecurrent());
  r.return_step = 2;
  r.scaling = 1.5;
  r.cost = 3.25;
  r.certificate.holds = true;
  r.certificate.min_margin = 1e-3;
  r.series["cost"] = {1.0, 2.0};
  const nlohmann::json j = synthResultToJson(spec, handBuiltJob(spec, r));
  EXPECT_EQ(j["command"], "synth");
  EXPECT_EQ(j["method"], "alg3.1");  // the job's method (this result is hand-built)
  EXPECT_EQ(j["controller"]["type"], "disturbance_feedback");
  EXPECT_EQ(j["controller"]["after"], "terminal");
  EXPECT_EQ(j["controller"]["terminal"]["controller"]["after"], "state_feedback");
  EXPECT_EQ(j["disturbance_set_dt"]["center"].size(), 2u);  // augmented n_x + n_u
  EXPECT_EQ(j["system"]["time"], "discrete");
  EXPECT_EQ(j["constraints_at"], "sampling");  // DT: X and U hold at the sampling times

  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() / ("safeset_synth_" + std::to_string(::getpid()) + ".json");
  writeJsonFile(j, file.string());
  const SynthResultFile back = readSynthResultFile(file.string());
  fs::remove(file);
  EXPECT_EQ(back.time, TimeDomain::Discrete);
  EXPECT_TRUE(back.sampling_times_only);
  EXPECT_EQ(back.A_D, model.A_D);
  const SafeSetResult& b = back.result;
  EXPECT_EQ(b.safe_set.generators(), r.safe_set.generators());
  EXPECT_EQ(b.controller.kind, ControllerKind::DisturbanceFeedback);
  ASSERT_EQ(b.controller.correction.size(), 2u);
  EXPECT_EQ(b.controller.correction[1].generators(), r.controller.correction[1].generators());
  EXPECT_EQ(b.controller.after, AfterSequence::Terminal);
  ASSERT_TRUE(b.controller.terminal);
  EXPECT_EQ(b.controller.terminal->controller.K, Matrix{{-0.25}});
  EXPECT_EQ(b.controller.terminal->values.at("k_Kx"), 1.0);
  EXPECT_EQ(b.controller.terminal->notes.at("reduction"), "pca");
  ASSERT_EQ(b.controller.terminal->certificate.checks.size(), 1u);
  EXPECT_TRUE(b.controller.terminal->certificate.checks[0].within_tolerance);
  EXPECT_TRUE(b.controller.terminal->certificate.anyWithinTolerance());
  EXPECT_FALSE(b.certificate.anyWithinTolerance());
  EXPECT_EQ(b.return_step, 2);
  EXPECT_EQ(*b.scaling, 1.5);
  EXPECT_EQ(b.cost, 3.25);
  EXPECT_TRUE(b.certificate.holds);
  EXPECT_EQ(b.series.at("cost").size(), 2u);
  EXPECT_EQ(b.disturbance_set.generators(), model.W_aug.generators());
}

std::string readError(nlohmann::json j) {
  try {
    (void)synthResultFromJson(j, "r.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "read: " << j.dump();
  return {};
}

TEST(SynthResultFile, ReaderErrorsNameTheField) {
  const ProblemSpec spec = parseSpec(kScalarPlant, "scalar.yaml");
  const nlohmann::json good = synthResultToJson(spec, handBuiltJob(spec, scalarRecurrent()));
  EXPECT_NO_THROW((void)synthResultFromJson(good, "r.json"));

  nlohmann::json j = good;
  j.erase("safe_set");
  EXPECT_NE(readError(j).find("r.json: safe_set: missing field"), std::string::npos);
  j = good;
  j["controller"]["type"] = "magic";
  EXPECT_NE(readError(j).find("r.json: controller.type: expected"), std::string::npos);
  j = good;
  j["controller"]["K"] = nlohmann::json::array({nlohmann::json::array({1.0, 2.0})});
  EXPECT_NE(readError(j).find("r.json: controller.K"), std::string::npos);
  j = good;
  j["controller"]["after"] = "terminal";
  EXPECT_NE(readError(j).find("r.json: controller.terminal: missing field"), std::string::npos);
  j = good;
  j["return_step"] = 1.5;
  EXPECT_NE(readError(j).find("r.json: return_step"), std::string::npos);
  j = good;
  j["command"] = "reach";
  EXPECT_NE(readError(j).find("not a synth result"), std::string::npos);
  j = good;
  j["safe_set"]["center"] = nlohmann::json::array({0.0, 0.0});
  EXPECT_NE(readError(j).find("r.json: safe_set.center: expected 1 numbers"), std::string::npos);
}

// ---- simulate -------------------------------------------------------------------------------

TEST(SimulateJob, CertifiedControllerHasNoViolations) {
  const ProblemSpec spec = parseSpec(kScalarPlant, "scalar.yaml");
  const SynthResultFile file =
      synthResultFromJson(synthResultToJson(spec, handBuiltJob(spec, scalarRecurrent())), "r.json");
  SimulateJobOptions options;
  options.runs = 20;
  options.steps = 50;
  const SimulateJobReport report = runSimulateJob(spec, file, options);
  EXPECT_EQ(report.totalViolations(), 0);
  EXPECT_EQ(report.runs_with_violation, 0);
  EXPECT_GE(report.worst_state_margin, 0.0);
  EXPECT_GE(report.worst_input_margin, 0.25 - 1e-12);  // |u| <= 0.25 in U = [-0.5, 0.5]
  EXPECT_EQ(report.substeps, 1);                        // DT
  const nlohmann::json j = simulateReportToJson(spec, "r.json", file, report);
  EXPECT_EQ(j["violations"]["total"], 0);
  EXPECT_EQ(j["runs"], 20);

  // Same seed, same numbers.
  const SimulateJobReport again = runSimulateJob(spec, file, options);
  EXPECT_EQ(again.worst_state_margin, report.worst_state_margin);
}

TEST(SimulateJob, ViolationsOfAWrongControllerAreCounted) {
  const ProblemSpec spec = parseSpec(kScalarPlant, "scalar.yaml");
  // u = 0.7 x: x+ = 1.2 x + w leaves X = [-1, 1] from the vertices, and |u| > 0.5 for |x| > 0.72.
  SafeSetResult wrong = scalarRecurrent(0.7);
  const SynthResultFile file = synthResultFromJson(synthResultToJson(spec, handBuiltJob(spec, wrong)), "r.json");
  SimulateJobOptions options;
  options.runs = 8;
  options.steps = 20;
  const SimulateJobReport report = runSimulateJob(spec, file, options);
  EXPECT_GT(report.state_violations, 0);
  EXPECT_GT(report.input_violations, 0);
  EXPECT_EQ(report.controller_violations, 0);  // u = K x never needs a parameter vector
  EXPECT_GT(report.runs_with_violation, 0);
  ASSERT_FALSE(report.first_violations.empty());
  EXPECT_LT(report.worst_state_margin, 0.0);

  // A restart controller whose state leaves the safe set: controller violations.
  SafeSetResult restart = scalarRecurrent(0.7);
  restart.controller.correction.push_back(Zonotope(Vector::Zero(1), Matrix{{0.0}}));
  restart.controller.after = AfterSequence::Restart;
  const SynthResultFile restart_file =
      synthResultFromJson(synthResultToJson(spec, handBuiltJob(spec, restart)), "r.json");
  const SimulateJobReport restart_report = runSimulateJob(spec, restart_file, options);
  EXPECT_GT(restart_report.controller_violations, 0);
  EXPECT_LE(restart_report.controller_violations, options.runs);  // one per failing run
}

TEST(SimulateJob, ResultOfAnotherSystemIsRejected) {
  const ProblemSpec spec = parseSpec(kScalarPlant, "scalar.yaml");
  SynthResultFile file = synthResultFromJson(synthResultToJson(spec, handBuiltJob(spec, scalarRecurrent())), "r.json");
  file.A_D(0, 0) = 0.6;
  EXPECT_EQ(test::codeOf([&] { (void)runSimulateJob(spec, file, {}); }), ErrorCode::InvalidInput);
  file.A_D(0, 0) = 0.5;
  SimulateJobOptions bad;
  bad.runs = 0;
  EXPECT_EQ(test::codeOf([&] { (void)runSimulateJob(spec, file, bad); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
