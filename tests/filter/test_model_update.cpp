// The box update of Sec. 5.4.4 (model_update.hpp): enlarging the bounds, the rounded box
// zonotope, and the re-design for an enlarged Ŵ_D.
#include "safeset/filter/model_update.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>

#include "safeset/core/error.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

TEST(ModelUpdate, ViolatedBoundsMoveOntoTheResidual) {
  DisturbanceBox box{Vector{{-0.1, -0.2}}, Vector{{0.1, 0.2}}};
  EXPECT_FALSE(enlargeBox(box, Vector{{0.05, -0.2}}));
  EXPECT_TRUE(enlargeBox(box, Vector{{0.3, -0.25}}));
  EXPECT_EQ(box.lower, (Vector{{-0.1, -0.25}}));
  EXPECT_EQ(box.upper, (Vector{{0.3, 0.2}}));
  EXPECT_TRUE(boxContains(box, Vector{{0.3, -0.25}}, 0.0));
  EXPECT_FALSE(boxContains(box, Vector{{0.31, 0.0}}, 1e-9));
  EXPECT_EQ(codeOf([&] { enlargeBox(box, Vector{{std::nan(""), 0.0}}); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { enlargeBox(box, Vector::Zero(3)); }), ErrorCode::InvalidInput);
}

TEST(ModelUpdate, BoxZonotopeCoversItsBoundsInFloatingPoint) {
  const DisturbanceBox box{Vector{{-0.1, 0.3, -1e-17}}, Vector{{0.7, 0.3 + 1e-16, 0.0}}};
  const Zonotope z = boxZonotope(box);
  for (Index i = 0; i < 3; ++i) {
    EXPECT_LE(z.center()[i] - z.generators()(i, i), box.lower[i]);
    EXPECT_GE(z.center()[i] + z.generators()(i, i), box.upper[i]);
  }
  const DisturbanceBox back = disturbanceBoxOf(z);
  EXPECT_TRUE(boxContains(box, back.lower, 1e-12));
  EXPECT_TRUE(boxContains(box, back.upper, 1e-12));
  EXPECT_EQ(codeOf([] { (void)boxZonotope(DisturbanceBox{Vector{{1.0}}, Vector{{0.0}}}); }), ErrorCode::InvalidInput);
}

// The 2-D mass-spring-damper of Sec. 5.5.1 with Ŵ = [-0.01, 0.01]^2, enlarged to
// [-0.01, 0.015] x [-0.012, 0.01]: the updated safe set is certified, has the offline k_x0
// and directions, and G_P grows with Ŵ.
TEST(ModelUpdate, RedesignForAnEnlargedBoxKeepsKx0AndDirections) {
  const Interval X(Vector{{-1.0, -0.4}}, Vector{{1.0, 1.0}});
  const Interval U(Vector{{-2.5}}, Vector{{2.5}});
  const LinearSystem system{TimeDomain::Discrete, Matrix{{1.0, 0.1}, {-0.3, 0.8}}, Matrix{{0.0}, {0.1}},
                            Matrix::Identity(2, 2), 0.1};
  FilterModel model;
  model.problem = SafeSetProblem{discretize(system, Interval::symmetric(Vector::Constant(2, 0.01)).toZonotope()),
                                 X.toPolytope(), U.toPolytope(), Matrix{{-4.12, -5.32}}, Zonotope()};
  FilterDesignOptions options;
  options.fixed_generators = halfCircleGenerators(20);
  options.max_steps = 15;
  model.design = designSafetyFilter(model.problem, options);
  const DisturbanceBox box{Vector{{-0.01, -0.012}}, Vector{{0.015, 0.01}}};
  const FilterModel updated = updateFilterModel(model, box, options);
  EXPECT_TRUE(updated.design.safe_set.certificate.holds);
  EXPECT_EQ(updated.design.steps, model.design.steps);
  EXPECT_EQ(updated.design.fixed_generators, model.design.fixed_generators);
  EXPECT_TRUE(containedIn(boxZonotope(box), updated.problem.model.disturbance, ContainmentOptions{}).contained);
  EXPECT_GT(std::abs(updated.design.G_P.determinant()), std::abs(model.design.G_P.determinant()));  // vol P grows
  EXPECT_TRUE(updated.design.G_P_inverse.has_value());
  // A box too large for X: no safe set, an Error (never a set that is not certified).
  const DisturbanceBox huge{Vector{{-0.5, -0.5}}, Vector{{0.5, 0.5}}};
  const ErrorCode code = codeOf([&] { (void)updateFilterModel(model, huge, options); });
  EXPECT_TRUE(code == ErrorCode::NotCertified || code == ErrorCode::Infeasible) << static_cast<int>(code);
}

}  // namespace
}  // namespace safeset
