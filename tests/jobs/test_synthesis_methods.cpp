// The method registry: one row per method, names that line up, messages and docs from the
// table, every bundled example spec parsed through it.
#include "safeset/jobs/synthesis_methods.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "double_integrator_spec.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/spec.hpp"
#include "source_dir.hpp"

namespace safeset {
namespace {

const char* const kDoubleIntegrator = test::kDoubleIntegratorSpec;

std::string parseMessage(const std::string& synthesis) {
  try {
    (void)parseSynthesisSection(parseSpec(std::string(kDoubleIntegrator) + "synthesis: " + synthesis + "\n", "s.yaml"));
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(SynthesisMethods, RowsAreCompleteAndUnique) {
  std::set<std::string_view> ids, names;
  for (const SynthesisMethod& m : synthesisMethods()) {
    EXPECT_TRUE(ids.insert(m.id).second) << m.id;
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_NE(m.parse, nullptr) << m.id;
    EXPECT_NE(m.run, nullptr) << m.id;
    EXPECT_FALSE(m.reference.empty()) << m.id;
    EXPECT_FALSE(m.summary.empty()) << m.id;
    std::set<std::string_view> keys;
    for (const MethodKey& k : m.keys) {
      EXPECT_TRUE(keys.insert(k.name).second) << m.id << " lists " << k.name << " twice";
      EXPECT_FALSE(k.doc.empty()) << m.id << "." << k.name;
    }
    EXPECT_EQ(findSynthesisMethod(m.id), &m);
    EXPECT_EQ(findSynthesisMethod(m.name), &m);
  }
  EXPECT_EQ(findSynthesisMethod("alg9.9"), nullptr);
}

TEST(SynthesisMethods, HeaderOfEveryMethodIsNamedAfterIt) {
  // Single-method headers carry the registry name; the two families share a header.
  const std::set<std::string> families{"large_zero_terminal", "large_terminal", "large_self_returning", "rpi_outer",
                                       "rci_inner"};
  for (const SynthesisMethod& m : synthesisMethods()) {
    const std::string name(m.name);
    const std::string header = families.count(name) == 0 ? name
                               : name.rfind("large_", 0) == 0 ? std::string("large_safe_set")
                                                              : std::string("invariant_baselines");
    EXPECT_TRUE(std::filesystem::exists(test::sourceDir() + "/include/safeset/synthesis/" + header + ".hpp")) << name;
  }
}

TEST(SynthesisMethods, UnknownKeyNamesTheMethodAndItsKeys) {
  const std::string m = parseMessage("{method: alg3.3, steps: 3}");
  EXPECT_NE(m.find("synthesis: unknown key 'steps' for method alg3.3 (accepted: epsilon, "
                   "max_disturbance_generators, small)"),
            std::string::npos)
      << m;
  EXPECT_NE(parseMessage("{method: nope}").find("methods: alg3.1 (small_state_feedback), cop3.15 (small_rci)"),
            std::string::npos);
}

TEST(SynthesisMethods, FeedbackNeedFollowsTheController) {
  const ProblemSpec spec = parseSpec(std::string(kDoubleIntegrator) +
                                         "synthesis: {method: cop3.23, controller: disturbance_feedback, "
                                         "generators: {rule: identity}}\n",
                                     "s.yaml");
  const SynthesisSpec section = parseSynthesisSection(spec);
  EXPECT_FALSE(findSynthesisMethod("cop3.23")->needsFeedback(section));
  EXPECT_TRUE(findSynthesisMethod("alg3.1")->needsFeedback(section));
  EXPECT_FALSE(findSynthesisMethod("cop3.15")->needsFeedback(section));
}

/// `s` in backquotes (appended piecewise: GCC 12's -Wrestrict misfires on chained operator+).
std::string code(std::string_view s) {
  std::string out = "`";
  out += s;
  out += '`';
  return out;
}

TEST(SynthesisMethods, MarkdownListsEveryKey) {
  const std::string md = synthesisMethodsMarkdown();
  for (const SynthesisMethod& m : synthesisMethods()) {
    std::string row = "| ";
    row += code(m.id);
    row += " | ";
    row += code(m.name);
    EXPECT_NE(md.find(row), std::string::npos) << row;
    for (const MethodKey& k : m.keys) EXPECT_NE(md.find(code(k.name)), std::string::npos);
  }
}

TEST(SynthesisMethods, EveryExampleSpecParses) {
  int parsed = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(test::sourceDir() + "/examples")) {
    if (entry.path().extension() != ".yaml") continue;
    // Templates of `safeset identify` are specs only with the identified model
    // (IdentifyJob.ExampleTemplatesGiveSynthSpecs).
    if (entry.path().filename().string().ends_with("_template.yaml")) continue;
    // examples/batch/ holds manifests of `safeset batch`, not specs.
    if (entry.path().parent_path().filename() == "batch") continue;
    const ProblemSpec spec = loadSpec(entry.path().string());
    if (spec.sections.count("synthesis") == 0) continue;
    const SynthesisSpec section = parseSynthesisSection(spec);
    EXPECT_NE(findSynthesisMethod(section.method), nullptr) << entry.path();
    ++parsed;
  }
  EXPECT_GT(parsed, 30);
}

}  // namespace
}  // namespace safeset
