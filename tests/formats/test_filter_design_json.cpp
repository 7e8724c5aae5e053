// The filter design saved as JSON and loaded again.
#include "safeset/formats/filter_design_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "safeset/core/error.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {
namespace {

// x+ = 0.5 x + u + w, |w| <= 0.1, X = [-1, 1], U = [-0.5, 0.5], K = -0.25.
SafeSetProblem scalarProblem() {
  const LinearSystem system{TimeDomain::Discrete, Matrix{{0.5}}, Matrix{{1.0}}, Matrix{{1.0}}, 1.0};
  const Interval X = Interval::symmetric(Vector::Ones(1));
  const Interval U = Interval::symmetric(Vector::Constant(1, 0.5));
  return SafeSetProblem{discretize(system, Interval::symmetric(Vector::Constant(1, 0.1)).toZonotope()),
                        X.toPolytope(), U.toPolytope(), Matrix{{-0.25}}, Zonotope()};
}

FilterDesign scalarDesign() {
  FilterDesignOptions options;
  options.fixed_generators = Matrix{{1.0, -0.5}};
  return designSafetyFilter(scalarProblem(), options);
}

TEST(FilterDesignJson, FilterFileRoundTrip) {
  const FilterModel model{scalarProblem(), scalarDesign()};
  const FilterModel back = filterModelFromJson(nlohmann::json::parse(filterModelToJson(model).dump()), "f.json");
  EXPECT_EQ(back.problem.model.A_D, model.problem.model.A_D);
  EXPECT_EQ(back.problem.model.B_D, model.problem.model.B_D);
  EXPECT_EQ(back.problem.model.disturbance.generators(), model.problem.model.disturbance.generators());
  EXPECT_EQ(back.problem.K, model.problem.K);
  EXPECT_EQ(back.problem.state_constraints.h(), model.problem.state_constraints.h());
  EXPECT_EQ(back.design.safe_set.safe_set.generators(), model.design.safe_set.safe_set.generators());
  nlohmann::json bad = filterModelToJson(model);
  bad["model"].erase("B_D");
  EXPECT_THROW((void)filterModelFromJson(bad, "f.json"), Error);
}

TEST(FilterDesignJson, RoundTrip) {
  const FilterDesign design = scalarDesign();
  const nlohmann::json j = filterDesignToJson(design);
  const FilterDesign back = filterDesignFromJson(nlohmann::json::parse(j.dump()), "design.json");
  EXPECT_EQ(back.steps, design.steps);
  EXPECT_EQ(back.erased_generators, design.erased_generators);
  EXPECT_EQ(back.fixed_generators, design.fixed_generators);
  EXPECT_EQ(back.G_P, design.G_P);
  ASSERT_EQ(back.G_P_inverse.has_value(), design.G_P_inverse.has_value());
  EXPECT_EQ(back.c_P_offset, design.c_P_offset);
  EXPECT_EQ(back.safe_set.safe_set.generators(), design.safe_set.safe_set.generators());
  EXPECT_EQ(back.recurrent.safe_set.center(), design.recurrent.safe_set.center());
}

TEST(FilterDesignJson, RejectsOtherFiles) {
  nlohmann::json j = filterDesignToJson(scalarDesign());
  j["format"] = "something";
  EXPECT_THROW((void)filterDesignFromJson(j, "d.json"), Error);
  j = filterDesignToJson(scalarDesign());
  j.erase("G_P");
  try {
    (void)filterDesignFromJson(j, "d.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("G_P"), std::string::npos);
  }
}

}  // namespace
}  // namespace safeset
