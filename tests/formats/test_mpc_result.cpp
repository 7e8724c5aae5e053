// The controller file of `safeset mpc` (save, load, mismatch with the spec) and the result
// file's statistics (formats/mpc_result.hpp).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "safeset/formats/json_format.hpp"
#include "safeset/formats/mpc_result.hpp"
#include "safeset/formats/spec_node.hpp"
#include "source_dir.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::invalidInputMessage;

std::string exampleText() { return readTextFile(test::sourceDir() + "/examples/mpc/double_integrator_dt.yaml"); }

TEST(MpcResult, ControllerFileRoundTripGivesTheSameInputs) {
  const MpcSpec spec = parseMpcSpec(parseSpec(exampleText(), "di.yaml"));
  const MpcDesign design = designMpc(spec.problem, spec.design);
  const nlohmann::json file = parseJson(mpcControllerToJson(design, spec.controller).dump(), "ctrl.json");
  MpcControllerOptions loaded_options;
  const MpcDesign loaded = mpcControllerFromJson(file, "ctrl.json", spec, loaded_options);
  EXPECT_EQ(loaded.horizon, design.horizon);
  EXPECT_DOUBLE_EQ(loaded_options.input_weight, spec.controller.input_weight);
  MpcController a(design, spec.controller), b(loaded, loaded_options);
  a.reset(spec.initial_state);
  b.reset(spec.initial_state);
  for (int k = 0; k < 12; ++k) {
    const Vector y = design.output.C_D * a.estimate();
    const Vector ua = a.step(y), ub = b.step(y);
    EXPECT_LE((ua - ub).cwiseAbs().maxCoeff(), 1e-12) << "k " << k;
    EXPECT_EQ(a.lastStep().source, b.lastStep().source) << "k " << k;
  }

  // A file made for another spec is rejected, naming what differs.
  std::string text = exampleText();
  text.replace(text.find("  A: [[1, 1],"), 13, "  A: [[1, 1.1],");
  const MpcSpec other = parseMpcSpec(parseSpec(text, "other.yaml"));
  MpcControllerOptions ignored;
  EXPECT_NE(invalidInputMessage([&] { (void)mpcControllerFromJson(file, "ctrl.json", other, ignored); })
                .find("does not match the spec: A_D differs"),
            std::string::npos);
  nlohmann::json wrong = file;
  wrong["format"] = "something else";
  EXPECT_NE(invalidInputMessage([&] { (void)mpcControllerFromJson(wrong, "ctrl.json", spec, ignored); })
                .find("ctrl.json: format"),
            std::string::npos);
  wrong = file;
  wrong["radii"].erase(0);
  EXPECT_NE(invalidInputMessage([&] { (void)mpcControllerFromJson(wrong, "ctrl.json", spec, ignored); })
                .find("radii"),
            std::string::npos);
}

TEST(MpcResult, TimeStats) {
  std::vector<double> s;
  for (int i = 1; i <= 200; ++i) s.push_back(static_cast<double>(i));
  const TimeStats t = timeStats(s);
  EXPECT_DOUBLE_EQ(t.median, 100.5);
  EXPECT_DOUBLE_EQ(t.p99, 198.0);
  EXPECT_DOUBLE_EQ(t.max, 200.0);
  EXPECT_DOUBLE_EQ(timeStats({}).max, 0.0);
}

}  // namespace
}  // namespace safeset
