#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "source_dir.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {
namespace {

// A valid CT double-integrator spec, one section per entry; cases replace or drop sections.
const std::vector<std::pair<std::string, std::string>> kBase = {
    {"system", "system: {time: continuous, A: [[0, 1], [0, 0]], B: [[0], [1]], dt: 0.1}"},
    {"constraints", "constraints: {state: {lower: [-1, -1], upper: [1, 1]}, input: {lower: [-1], upper: [1]}}"},
    {"disturbance", "disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}"},
    {"feedback", "feedback: {lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}"},
    {"initial_set", "initial_set: {lower: [-0.2, -0.2], upper: [0.2, 0.2]}"},
};

/// The base spec with `section` replaced by `text` (dropped if text is empty; appended if the
/// section is not in the base).
std::string specWith(const std::string& section, const std::string& text) {
  std::string out;
  bool replaced = false;
  for (const auto& [name, line] : kBase) {
    if (name == section) {
      replaced = true;
      if (!text.empty()) out += text + "\n";
    } else {
      out += line + "\n";
    }
  }
  if (!replaced) out += text + "\n";
  return out;
}

std::string sourceDir() { return test::sourceDir(); }

TEST(Spec, ParsesBoxFormYaml) {
  const ProblemSpec spec = parseSpec(specWith("", ""), "spec.yaml");
  EXPECT_EQ(spec.source, "spec.yaml");
  EXPECT_EQ(spec.system.time, TimeDomain::Continuous);
  EXPECT_EQ(spec.system.nx(), 2);
  EXPECT_EQ(spec.system.nu(), 1);
  EXPECT_TRUE(spec.system.E.isApprox(Matrix::Identity(2, 2)));  // default E = I
  EXPECT_DOUBLE_EQ(spec.system.dt, 0.1);
  ASSERT_TRUE(spec.state_constraints && spec.input_constraints);
  EXPECT_EQ(spec.state_constraints->numHalfspaces(), 4);
  EXPECT_TRUE(spec.state_constraints->contains(Vector::Constant(2, 1.0)));
  EXPECT_FALSE(spec.state_constraints->contains(Vector::Constant(2, 1.01)));
  EXPECT_TRUE(spec.input_constraints->contains(Vector::Constant(1, -1.0)));
  EXPECT_EQ(spec.disturbance.dim(), 2);
  EXPECT_TRUE(spec.disturbance.intervalHull().upper().isApprox(Vector::Constant(2, 0.1)));
  ASSERT_TRUE(spec.feedback.lqr.has_value());
  EXPECT_FALSE(spec.feedback.K.has_value());
  EXPECT_TRUE(spec.feedback.lqr->R.isApprox(Matrix::Ones(1, 1)));
  ASSERT_TRUE(spec.initial_set.has_value());
  EXPECT_TRUE(spec.initial_set->intervalHull().lower().isApprox(Vector::Constant(2, -0.2)));
  EXPECT_FALSE(spec.state_names.has_value());
  EXPECT_TRUE(spec.sections.empty());
}

TEST(Spec, JsonMatchesYaml) {
  const ProblemSpec yaml = parseSpec(specWith("", ""), "spec.yaml");
  // Pretty JSON with tabs and compact JSON: both are YAML flow syntax.
  const std::string pretty =
      "{\n\t\"system\": {\n\t\t\"time\": \"continuous\",\n\t\t\"A\": [[0, 1], [0, 0]],\n\t\t\"B\": [[0], [1]],\n"
      "\t\t\"dt\": 0.1\n\t},\n\t\"constraints\": {\"state\": {\"lower\": [-1, -1], \"upper\": [1, 1]},\n"
      "\t\t\"input\": {\"lower\": [-1], \"upper\": [1]}},\n"
      "\t\"disturbance\": {\"lower\": [-0.1, -0.1], \"upper\": [0.1, 0.1]},\n"
      "\t\"feedback\": {\"lqr\": {\"Q\": [[1, 0], [0, 1]], \"R\": [[1]]}},\n"
      "\t\"initial_set\": {\"lower\": [-0.2, -0.2], \"upper\": [0.2, 0.2]}\n}\n";
  const std::string compact =
      "{\"system\":{\"time\":\"continuous\",\"A\":[[0,1],[0,0]],\"B\":[[0],[1]],\"dt\":1e-1},"
      "\"constraints\":{\"state\":{\"lower\":[-1,-1],\"upper\":[1,1]},\"input\":{\"lower\":[-1],\"upper\":[1]}},"
      "\"disturbance\":{\"lower\":[-0.1,-0.1],\"upper\":[0.1,0.1]},"
      "\"feedback\":{\"lqr\":{\"Q\":[[1,0],[0,1]],\"R\":[[1]]}},"
      "\"initial_set\":{\"lower\":[-0.2,-0.2],\"upper\":[0.2,0.2]}}";
  for (const std::string& text : {pretty, compact}) {
    const ProblemSpec json = parseSpec(text, "spec.json");
    EXPECT_EQ(json.system.A, yaml.system.A);
    EXPECT_EQ(json.system.B, yaml.system.B);
    EXPECT_EQ(json.system.dt, yaml.system.dt);
    EXPECT_EQ(json.state_constraints->H(), yaml.state_constraints->H());
    EXPECT_EQ(json.state_constraints->h(), yaml.state_constraints->h());
    EXPECT_EQ(json.disturbance.generators(), yaml.disturbance.generators());
    EXPECT_EQ(json.feedback.lqr->Q, yaml.feedback.lqr->Q);
    EXPECT_EQ(json.initial_set->center(), yaml.initial_set->center());
  }
}

TEST(Spec, JsonRejectsQuotedNumbers) {
  const std::string text =
      "{\"system\": {\"time\": \"discrete\", \"A\": [[\"1\"]], \"B\": [[1]]}, \"disturbance\": {\"lower\": [0], "
      "\"upper\": [0]}, \"feedback\": {\"K\": [[-0.5]]}}";
  try {
    (void)parseSpec(text, "spec.json");
    FAIL() << "expected InvalidInput";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("spec.json: system.A: entry (1, 1) expected a number, got the string"),
              std::string::npos)
        << e.what();
  }
}

TEST(Spec, ParsesHalfspaceAndGeneratorFormsAndGain) {
  const std::string text =
      "system: {time: continuous, A: [[0, 1], [0, 0]], B: [[0], [1]], E: [[1], [0.5]], dt: 0.05}\n"
      "constraints:\n"
      "  state: {H: [[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1]], h: [1, 1, 2, 2, 1.5]}\n"
      "  input: {H: [[1], [-1]], h: [3, 3]}\n"
      "disturbance: {center: [0], generators: [[0.1], [0.05]]}\n"
      "feedback: {K: [[-1, -2]]}\n"
      "initial_set: {center: [0.1, 0], generators: [[0.1, 0], [0.05, 0.05], [0, 0.1]]}\n"
      "names: {states: [p, v], inputs: [a], disturbances: [w]}\n"
      "synthesis: {method: small, epsilon: 0.01}\n";
  const ProblemSpec spec = parseSpec(text, "h.yaml");
  EXPECT_EQ(spec.system.nw(), 1);
  EXPECT_EQ(spec.state_constraints->numHalfspaces(), 5);
  EXPECT_FALSE(spec.state_constraints->contains(Vector::Constant(2, 0.8)));
  EXPECT_EQ(spec.disturbance.numGenerators(), 2);
  ASSERT_TRUE(spec.feedback.K.has_value());
  EXPECT_FALSE(spec.feedback.lqr.has_value());
  EXPECT_TRUE(spec.feedback.K->isApprox((Matrix(1, 2) << -1, -2).finished()));
  EXPECT_EQ(spec.initial_set->numGenerators(), 3);
  // Generators are vectors: the second one is (0.05, 0.05).
  EXPECT_TRUE(spec.initial_set->generators().col(1).isApprox(Vector::Constant(2, 0.05)));
  ASSERT_TRUE(spec.state_names && spec.input_names && spec.disturbance_names);
  EXPECT_EQ((*spec.state_names)[1], "v");
  ASSERT_EQ(spec.sections.count("synthesis"), 1U);
  const SpecNode& synthesis = spec.sections.at("synthesis");
  EXPECT_EQ(synthesis.path(), "synthesis");
  EXPECT_DOUBLE_EQ(synthesis.at("epsilon").number(), 0.01);
  try {
    (void)synthesis.at("order").number();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("h.yaml: synthesis: missing required field 'order'"), std::string::npos);
  }
}

TEST(Spec, DiscreteTimeDefaultsDtAndAcceptsOffsetDisturbance) {
  // A DT disturbance need not contain the origin; dt defaults to 1.
  const std::string text =
      "system: {time: discrete, A: [[1, 1], [0, 1]], B: [[0], [1]], E: [[1], [1]]}\n"
      "disturbance: {lower: [0.1], upper: [0.2]}\n"
      "feedback: {lqr: {Q: [[1, 0], [0, 0]], R: [[2]]}}\n";
  const ProblemSpec spec = parseSpec(text, "");
  EXPECT_EQ(spec.system.time, TimeDomain::Discrete);
  EXPECT_DOUBLE_EQ(spec.system.dt, 1.0);
  EXPECT_FALSE(spec.initial_set.has_value());
  EXPECT_FALSE(spec.state_constraints.has_value());
}

TEST(Spec, ParsesBundledExamples) {
  for (const char* name : {"double_integrator_ct.yaml", "double_integrator_dt.yaml", "msd_chain_2.yaml"}) {
    SCOPED_TRACE(name);
    const ProblemSpec spec = loadSpec(sourceDir() + "/examples/" + name);
    EXPECT_TRUE(spec.initial_set.has_value());
    EXPECT_TRUE(spec.state_constraints.has_value());
    EXPECT_TRUE(spec.input_constraints.has_value());
    ASSERT_TRUE(spec.state_names.has_value());
    EXPECT_EQ(static_cast<Index>(spec.state_names->size()), spec.system.nx());
  }
}

TEST(Spec, UnreadableFileIsIoError) {
  try {
    (void)loadSpec("/nonexistent/dir/spec.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/spec.yaml"), std::string::npos);
  }
  try {
    (void)loadSpec(std::filesystem::temp_directory_path().string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError);
  }
}

struct MalformedCase {
  const char* label;
  std::string section;  ///< base section replaced ("" + full text: the whole document)
  std::string text;
  std::string expected;  ///< substring of the message (the field path and the problem)
};

std::vector<MalformedCase> malformedCases() {
  const std::string sys = "system: {time: continuous, ";
  return {
      {"row length", "system", sys + "A: [[0, 1], [0, 0, 1]], B: [[0], [1]], dt: 0.1}",
       "spec.yaml: system.A: row 2 has 3 entries, expected 2"},
      {"not square", "system", sys + "A: [[0, 1, 2], [0, 0, 1]], B: [[0], [1]], dt: 0.1}",
       "system.A: must be square, got 2x3"},
      {"empty A", "system", sys + "A: [], B: [[0], [1]], dt: 0.1}", "system.A: expected a non-empty matrix"},
      {"flat A", "system", sys + "A: [0, 1, 0, 0], B: [[0], [1]], dt: 0.1}", "system.A: row 1 must be a list"},
      {"B rows", "system", sys + "A: [[0, 1], [0, 0]], B: [[0]], dt: 0.1}", "system.B: expected 2 rows, got 1"},
      {"B scalar", "system", sys + "A: [[0, 1], [0, 0]], B: 1, dt: 0.1}", "system.B: expected a matrix"},
      {"E rows", "system", sys + "A: [[0, 1], [0, 0]], B: [[0], [1]], E: [[1, 0]], dt: 0.1}",
       "system.E: expected 2 rows, got 1"},
      {"non-numeric", "system", sys + "A: [[0, x], [0, 0]], B: [[0], [1]], dt: 0.1}",
       "system.A: entry (1, 2) is not a number: 'x'"},
      {"quoted number", "system", sys + "A: [[0, '1'], [0, 0]], B: [[0], [1]], dt: 0.1}",
       "system.A: entry (1, 2) expected a number, got the string '1'"},
      {"nan", "system", sys + "A: [[.nan, 1], [0, 0]], B: [[0], [1]], dt: 0.1}",
       "system.A: entry (1, 1) is not finite (.nan)"},
      {"inf", "system", sys + "A: [[0, 1], [0, 0]], B: [[0], [-.inf]], dt: 0.1}",
       "system.B: entry (2, 1) is not finite (-.inf)"},
      {"overflow", "system", sys + "A: [[0, 1], [0, 1e400]], B: [[0], [1]], dt: 0.1}",
       "system.A: entry (2, 2) is out of the range of double"},
      {"dt missing", "system", sys + "A: [[0, 1], [0, 0]], B: [[0], [1]]}",
       "system: missing required field 'dt' (the sampling period of a continuous-time system)"},
      {"dt zero", "system", sys + "A: [[0, 1], [0, 0]], B: [[0], [1]], dt: 0}", "system.dt: must be positive"},
      {"dt negative", "system", sys + "A: [[0, 1], [0, 0]], B: [[0], [1]], dt: -0.1}",
       "system.dt: must be positive"},
      {"dt inf", "system", sys + "A: [[0, 1], [0, 0]], B: [[0], [1]], dt: .inf}", "system.dt: is not finite"},
      {"dt string", "system", sys + "A: [[0, 1], [0, 0]], B: [[0], [1]], dt: fast}",
       "system.dt: is not a number: 'fast'"},
      {"time invalid", "system", "system: {time: hybrid, A: [[0, 1], [0, 0]], B: [[0], [1]], dt: 0.1}",
       "system.time: must be one of continuous, discrete, got 'hybrid'"},
      {"time missing", "system", "system: {A: [[0, 1], [0, 0]], B: [[0], [1]], dt: 0.1}",
       "system: missing required field 'time'"},
      {"system key typo", "system", sys + "A: [[0, 1], [0, 0]], B: [[0], [1]], dT: 0.1}",
       "system: unknown key 'dT'"},
      {"duplicate key", "system", sys + "A: [[0, 1], [0, 0]], B: [[0], [1]], dt: 0.1, dt: 0.2}",
       "system: duplicate key 'dt'"},
      {"system not a map", "system", "system: 3", "system: expected a map, got the scalar '3'"},
      {"system missing", "system", "", "(document): missing required field 'system'"},
      {"top-level typo", "feedbak", "feedbak: {K: [[1, 1]]}", "(document): unknown key 'feedbak'"},
      {"syntax error", "initial_set", "initial_set: {lower: [-0.2, -0.2], upper: [0.2, 0.2]",
       "spec.yaml: YAML syntax error at line 6"},
      {"disturbance length", "disturbance", "disturbance: {lower: [-0.1, -0.1, -0.1], upper: [0.1, 0.1]}",
       "disturbance.lower: expected 2 numbers, got 3"},
      {"disturbance lower > upper", "disturbance", "disturbance: {lower: [-0.1, 0.2], upper: [0.1, 0.1]}",
       "disturbance: lower[2] = 0.200000 exceeds upper[2] = 0.100000"},
      {"disturbance without origin", "disturbance", "disturbance: {lower: [0.1, 0.1], upper: [0.2, 0.2]}",
       "disturbance: must contain the origin for a continuous-time system"},
      {"generator without origin", "disturbance", "disturbance: {center: [1, 0], generators: [[0.1, 0]]}",
       "disturbance: must contain the origin"},
      {"generator length", "disturbance", "disturbance: {center: [0, 0], generators: [[0.1, 0, 0]]}",
       "disturbance.generators: generator 1 has 3 entries, expected 2"},
      {"generators flat", "disturbance", "disturbance: {center: [0, 0], generators: [0.1, 0.1]}",
       "disturbance.generators: generator 1 must be a list of 2 numbers"},
      {"generator nan", "disturbance", "disturbance: {center: [0, 0], generators: [[0.1, 0], [0, .NaN]]}",
       "disturbance.generators: generator 2 entry 2 is not finite"},
      {"generators missing", "disturbance", "disturbance: {center: [0, 0]}",
       "disturbance: missing required field 'generators'"},
      {"mixed forms", "disturbance", "disturbance: {lower: [-1, -1], upper: [1, 1], center: [0, 0]}",
       "disturbance: give either {lower, upper} or {center, generators}, not both"},
      {"disturbance missing", "disturbance", "", "(document): missing required field 'disturbance'"},
      {"upper missing", "disturbance", "disturbance: {lower: [-1, -1]}",
       "disturbance: missing required field 'upper'"},
      {"empty polytope", "constraints", "constraints: {state: {H: [[1, 0], [-1, 0]], h: [-1, -1]}}",
       "constraints.state: the polytope {x : H x <= h} is empty"},
      {"h length", "constraints", "constraints: {state: {H: [[1, 0], [-1, 0]], h: [1, 1, 1]}}",
       "constraints.state.h: expected 2 numbers, got 3"},
      {"H columns", "constraints", "constraints: {input: {H: [[1, 0]], h: [1]}}",
       "constraints.input.H: row 1 has 2 entries, expected 1"},
      {"input lower > upper", "constraints", "constraints: {input: {lower: [1], upper: [-1]}}",
       "constraints.input: lower[1] = 1.000000 exceeds upper[1]"},
      {"constraints typo", "constraints", "constraints: {inputs: {lower: [-1], upper: [1]}}",
       "constraints: unknown key 'inputs' (allowed: state, input)"},
      {"constraint set form", "constraints", "constraints: {state: {radius: [1, 1]}}",
       "constraints.state: unknown key 'radius'"},
      {"K and lqr", "feedback", "feedback: {K: [[1, 1]], lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}",
       "feedback: give exactly one of 'K'"},
      {"no feedback form", "feedback", "feedback: {}", "feedback: give exactly one of 'K'"},
      {"K shape", "feedback", "feedback: {K: [[1, 2, 3]]}", "feedback.K: row 1 has 3 entries, expected 2"},
      {"Q not symmetric", "feedback", "feedback: {lqr: {Q: [[1, 1], [0, 1]], R: [[1]]}}",
       "feedback.lqr.Q: must be symmetric"},
      {"Q indefinite", "feedback", "feedback: {lqr: {Q: [[1, 0], [0, -1]], R: [[1]]}}",
       "feedback.lqr.Q: must be positive semidefinite"},
      {"R singular", "feedback", "feedback: {lqr: {Q: [[1, 0], [0, 1]], R: [[0]]}}",
       "feedback.lqr.R: must be positive definite"},
      {"R missing", "feedback", "feedback: {lqr: {Q: [[1, 0], [0, 1]]}}",
       "feedback.lqr: missing required field 'R'"},
      {"initial set dimension", "initial_set", "initial_set: {center: [0, 0, 0], generators: []}",
       "initial_set.center: expected 2 numbers, got 3"},
      {"names count", "names", "names: {states: [p, v, a]}", "names.states: expected 2 names, got 3"},
      {"names typo", "names", "names: {state: [p, v]}", "names: unknown key 'state'"},
      {"name not a string", "name", "name: [a, b]", "name: expected a string, got a list"},
  };
}

TEST(Spec, MalformedInputsNameTheField) {
  const auto cases = malformedCases();
  ASSERT_GE(cases.size(), 25U);
  for (const MalformedCase& c : cases) {
    SCOPED_TRACE(c.label);
    const std::string text = specWith(c.section, c.text);
    try {
      (void)parseSpec(text, "spec.yaml");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << message;
      EXPECT_NE(message.find(c.expected), std::string::npos) << "message: " << message << "\nexpected: " << c.expected;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.rfind("spec.yaml: ", 0), 0U) << message;
    }
  }
}

TEST(Spec, WholeDocumentErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "spec.yaml: (document): the spec is empty"},
      {"# only a comment\n", "the spec is empty"},
      {"- 1\n- 2\n", "(document): expected a map, got a list"},
      {"just text", "(document): expected a map, got the scalar 'just text'"},
      {"a: b: c", "YAML syntax error at line 1, column 5"},
      {"{\"system\": [1, 2}", "YAML syntax error"},
  };
  for (const auto& [text, expected] : cases) {
    SCOPED_TRACE(text);
    try {
      (void)parseSpec(text, "spec.yaml");
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST(Spec, MessagesCarryLineNumbers) {
  const std::string text = specWith("system", "system:\n  time: continuous\n  A: [[0, 1], [0, 0]]\n  B: [[0], [1, 2]]\n  dt: 0.1");
  try {
    (void)parseSpec(text, "spec.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("system.B: row 2 has 2 entries, expected 1 (line 4)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace safeset

namespace safeset {
namespace {

// Random edits of a valid spec must give a spec or a safeset::Error, never another exception
// or a crash (bounded, fixed seed).
TEST(Spec, RandomEditsNeverEscapeAsOtherExceptions) {
  const std::string base = readTextFile(sourceDir() + "/examples/double_integrator_ct.yaml");
  const std::string alphabet = "[]{}:,-#'\"\n .0123456789eEanfi!&*|>?%@`\t";
  std::mt19937_64 rng(2026);
  int parsed = 0, rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Edited as a vector: GCC 12 reports a false -Wrestrict on std::string insert at -O3.
    std::vector<char> chars(base.begin(), base.end());
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e) {
      const auto pos = static_cast<std::ptrdiff_t>(rng() % chars.size());
      const char symbol = alphabet[rng() % alphabet.size()];
      switch (rng() % 3) {
        case 0: chars.erase(chars.begin() + pos); break;
        case 1: chars.insert(chars.begin() + pos, symbol); break;
        default: chars[static_cast<std::size_t>(pos)] = symbol; break;
      }
      if (chars.empty()) chars.push_back('x');
    }
    const std::string text(chars.begin(), chars.end());
    try {
      (void)parseSpec(text, "fuzz.yaml");
      ++parsed;
    } catch (const Error& err) {
      ++rejected;
      const std::string message = err.what();
      EXPECT_EQ(err.code(), ErrorCode::InvalidInput) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.rfind("fuzz.yaml: ", 0), 0U) << message;
    } catch (const std::exception& other) {
      ADD_FAILURE() << "escaped " << other.what() << " for:\n" << text;
    }
  }
  EXPECT_GT(rejected, 50);
  EXPECT_GT(parsed, 10);  // comments and whitespace edits keep the spec valid
}

}  // namespace
}  // namespace safeset
