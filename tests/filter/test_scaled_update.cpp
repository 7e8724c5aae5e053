// The scaled-zonotope update of Sec. 5.4.4 / Fig. 5.8 (scaled_update.hpp) on the 2-D
// mass-spring-damper of Sec. 5.5.1 with Ŵ = [-0.01, 0.01]^2: the scaled set for an enlarged box
// is certified, keeps the centres of the initial design, scales generator j of Z_x and column j
// of every G_u by the same σ_j ∈ [0, 1], and its model is conformant to the enlarged Ŵ_D.
#include "safeset/filter/scaled_update.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <memory>

#include "safeset/core/error.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "msd_filter_model.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

// σ_j of generator j (0 for a zero column of the initial set).
double scalingOf(const Matrix& updated, const Matrix& initial, Index j) {
  return initial.col(j).norm() > 0.0 ? updated.col(j).norm() / initial.col(j).norm() : 0.0;
}

void expectScaledVersionOfInitial(const FilterModel& updated, const DisturbanceBox& box) {
  const FilterDesign& before = test::msdInitialModel().design;
  const FilterDesign& after = updated.design;
  EXPECT_TRUE(after.safe_set.certificate.holds) << after.safe_set.certificate.summary;
  EXPECT_TRUE(after.recurrent.certificate.holds);
  EXPECT_EQ(after.steps, before.steps);
  EXPECT_EQ(after.safe_set.safe_set.center(), before.safe_set.safe_set.center());
  const Matrix& G0 = before.safe_set.safe_set.generators();
  const Matrix& G1 = after.safe_set.safe_set.generators();
  ASSERT_EQ(G1.cols(), G0.cols());
  ASSERT_EQ(after.safe_set.controller.correction.size(), before.safe_set.controller.correction.size());
  for (Index j = 0; j < G0.cols(); ++j) {
    const double sigma = scalingOf(G1, G0, j);
    EXPECT_GE(sigma, 0.0);
    EXPECT_LE(sigma, 1.0 + 1e-12);
    EXPECT_LE((G1.col(j) - sigma * G0.col(j)).norm(), 1e-12 * (1.0 + G0.col(j).norm()));
    for (size_t k = 0; k < before.safe_set.controller.correction.size(); ++k) {  // the same σ_j in G_u(t_k)
      const Zonotope& u0 = before.safe_set.controller.correction[k];
      const Zonotope& u1 = after.safe_set.controller.correction[k];
      EXPECT_EQ(u1.center(), u0.center());
      EXPECT_LE((u1.generators().col(j) - sigma * u0.generators().col(j)).norm(),
                1e-12 * (1.0 + u0.generators().col(j).norm()));
    }
  }
  // Conformant to the enlarged Ŵ_D: the model's disturbance covers the box (so every sample
  // that enlarged it).
  EXPECT_TRUE(containedIn(boxZonotope(box), updated.problem.model.disturbance, ContainmentOptions{}).contained);
}

TEST(ScaledUpdate, ScaledSetIsCertifiedAndConformantToTheEnlargedBox) {
  const DisturbanceBox box{Vector{{-0.01, -0.012}}, Vector{{0.015, 0.01}}};
  const FilterModel per_generator = scaledFilterModel(test::msdInitialModel(), box, test::msdDesignOptions());
  expectScaledVersionOfInitial(per_generator, box);
  const FilterModel uniform =
      scaledFilterModel(test::msdInitialModel(), box, test::msdDesignOptions(), ScaledUpdateVariant::Uniform);
  expectScaledVersionOfInitial(uniform, box);
  // The LP over σ ∈ [0, 1]^p is at least as good as its feasible point σ = uniform.
  EXPECT_GE(per_generator.design.safe_set.cost, uniform.design.safe_set.cost - 1e-9);
  EXPECT_LT(per_generator.design.safe_set.cost, test::msdInitialModel().design.safe_set.cost + 1e-12);
  // G_P grows with Ŵ (the updated (5.9d)).
  EXPECT_GT(std::abs(per_generator.design.G_P.determinant()),
            std::abs(test::msdInitialModel().design.G_P.determinant()));
}

TEST(ScaledUpdate, NoScaledSetIsAnError) {
  // The disturbance part alone leaves X: never a set that is not certified.
  const DisturbanceBox huge{Vector{{-0.5, -0.5}}, Vector{{0.5, 0.5}}};
  const ErrorCode code =
      codeOf([&] { (void)scaledFilterModel(test::msdInitialModel(), huge, test::msdDesignOptions()); });
  EXPECT_TRUE(code == ErrorCode::NotCertified || code == ErrorCode::Infeasible) << static_cast<int>(code);
  const DisturbanceBox wrong_size{Vector::Zero(3), Vector::Zero(3)};
  EXPECT_EQ(codeOf([&] { (void)scaledFilterModel(test::msdInitialModel(), wrong_size, test::msdDesignOptions()); }),
            ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
