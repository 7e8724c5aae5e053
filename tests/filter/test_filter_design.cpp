// The offline safety-filter design (Sec. 5.4.1/5.4.2, settings of Sec. 5.5) on models identified
// from data of the 2-D and 3-D examples of Sec. 5.5.
#include "safeset/filter/filter_design.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "filter/msd_filter_model.hpp"
#include "safeset/core/error.hpp"
#include "safeset/filter/identification.hpp"
#include "safeset/filter/model_update.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/generator_rules.hpp"

namespace safeset {
namespace {

// x, u uniform in the boxes X, U, w uniform in [-w, w]^n (Sec. 5.5: "sampled uniformly").
TransitionData uniformData(const Matrix& A, const Matrix& B, const Interval& X, const Interval& U, double w,
                           Index N, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Index nx = A.rows(), nu = B.cols();
  TransitionData d{Matrix(nx, N), Matrix(nu, N), Matrix(nx, N)};
  for (Index k = 0; k < N; ++k) {
    for (Index i = 0; i < nx; ++i) d.x(i, k) = X.lower()[i] + (X.upper()[i] - X.lower()[i]) * unit(rng);
    for (Index i = 0; i < nu; ++i) d.u(i, k) = U.lower()[i] + (U.upper()[i] - U.lower()[i]) * unit(rng);
    Vector noise(nx);
    for (Index i = 0; i < nx; ++i) noise[i] = w * (2.0 * unit(rng) - 1.0);
    d.x_next.col(k) = A * d.x.col(k) + B * d.u.col(k) + noise;
  }
  return d;
}

SafeSetProblem identifiedProblem(const TransitionData& data, const Interval& X, const Interval& U, const Matrix& K) {
  IdentificationOptions options;
  options.method = IdentificationMethod::Box;
  const IdentifiedModel m = identifyModel(data, options);
  LinearSystem system{TimeDomain::Discrete, m.A_D, m.B_D, Matrix::Identity(m.A_D.rows(), m.A_D.rows()), 0.1};
  return SafeSetProblem{discretize(system, m.W), X.toPolytope(), U.toPolytope(), K, Zonotope()};
}

// Sec. 5.5.1: W_D = {0}, 600 samples, 20 half-circle generators, K = [-4.12, -5.32].
TEST(FilterDesign, MassSpringDamperWithoutDisturbance) {
  const Interval X(Vector{{-1.0, -0.4}}, Vector{{1.0, 1.0}});
  const Interval U(Vector{{-2.5}}, Vector{{2.5}});
  const TransitionData data =
      uniformData(Matrix{{1.0, 0.1}, {-0.3, 0.8}}, Matrix{{0.0}, {0.1}}, X, U, 0.0, 600, 1);
  const SafeSetProblem problem = identifiedProblem(data, X, U, Matrix{{-4.12, -5.32}});
  FilterDesignOptions options;
  options.fixed_generators = halfCircleGenerators(20);
  options.max_steps = 15;  // keeps the test fast; the example searches up to 50
  const FilterDesign design = designSafetyFilter(problem, options);
  EXPECT_TRUE(design.recurrent.certificate.holds);
  EXPECT_TRUE(design.safe_set.certificate.holds);
  EXPECT_GE(design.steps, 1);
  EXPECT_LE(design.steps, 15);
  EXPECT_EQ(design.fixed_generators.cols() + design.erased_generators, 20);
  EXPECT_EQ(design.safe_set.safe_set.numGenerators(), design.fixed_generators.cols());
  EXPECT_LT(design.G_P.cwiseAbs().maxCoeff(), 1e-8);  // Â Ŵ ⊕ Ŵ is (nearly) a point
  // The certified S_Kx of the enlarged disturbance is recurrent for Ŵ as well.
  EXPECT_TRUE(design.recurrent.certificate.holds);
}

// Without the margin, S_Kx of the noise-free model is a near-point, and the hand-over (3.21)
// into it fails the certificate by the rounding of the zero terminal constraint.
TEST(FilterDesign, NoiseFreeModelNeedsTheRecurrentMargin) {
  const Interval X(Vector{{-1.0, -0.4}}, Vector{{1.0, 1.0}});
  const Interval U(Vector{{-2.5}}, Vector{{2.5}});
  const TransitionData data =
      uniformData(Matrix{{1.0, 0.1}, {-0.3, 0.8}}, Matrix{{0.0}, {0.1}}, X, U, 0.0, 600, 1);
  const SafeSetProblem problem = identifiedProblem(data, X, U, Matrix{{-4.12, -5.32}});
  FilterDesignOptions options;
  options.fixed_generators = halfCircleGenerators(20);
  options.max_steps = 15;
  options.recurrent_margin = 0.0;
  EXPECT_THROW((void)designSafetyFilter(problem, options), Error);
}

// Sec. 5.5.2: the unstable 3-D system with W_D = [-0.04, 0.04]^3, K of (5.11); 20 directions on
// the half sphere instead of 70 (the test stays fast; the 70 are the example's).
TEST(FilterDesign, UnstableThreeDimensionalSystem) {
  const Interval X = Interval::symmetric(Vector::Ones(3));
  const Interval U = Interval::symmetric(Vector::Ones(2));
  const Matrix A{{-0.5, 1.4, 0.4}, {-0.9, 0.3, -1.5}, {1.1, 1.0, -0.4}};
  const Matrix B{{0.1, -0.3}, {-0.1, -0.7}, {0.7, -1.0}};
  const TransitionData data = uniformData(A, B, X, U, 0.04, 100, 2);
  const Matrix K{{-2.45, -1.29, -2.40}, {-0.61, -0.03, -2.18}};
  const SafeSetProblem problem = identifiedProblem(data, X, U, K);
  FilterDesignOptions options;
  options.fixed_generators = halfSphereGenerators(3, 20, 1);
  options.max_steps = 15;
  const FilterDesign design = designSafetyFilter(problem, options);
  EXPECT_TRUE(design.safe_set.certificate.holds);
  const Vector s = design.safe_set.safe_set.generators().colwise().norm().transpose();
  EXPECT_GE(s.minCoeff(), 0.0);
  ASSERT_TRUE(design.G_P_inverse.has_value());
  EXPECT_LT((design.G_P * *design.G_P_inverse - Matrix::Identity(3, 3)).lpNorm<Eigen::Infinity>(), 1e-9);
  // G_P encloses Â Ŵ ⊕ Ŵ: its box is at least the sum of both radii in every coordinate.
  const Vector radius = problem.model.disturbance.intervalHull().radius();
  const Vector p_radius = design.G_P.cwiseAbs().rowwise().sum();
  EXPECT_TRUE((p_radius.array() >= radius.array()).all());
}

TEST(FilterDesign, RedesignFromTheKeptProgramMatchesAFreshRedesign) {
  // The online box updates (Sec. 5.4.4) with FilterDesignOptions::warm_start: the (3.20) program
  // of the previous update re-posed for the new box and warm-started. Same sets as a fresh,
  // cold re-design, to 1e-9, on random boxes (each certified).
  const FilterModel& initial = test::msdInitialModel();
  const FilterDesignOptions fresh_options = test::msdDesignOptions();
  FilterDesignOptions kept_options = fresh_options;
  kept_options.warm_start = std::make_shared<ZeroTerminalProgramCache>();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> grow(0.0, 0.004);
  for (int update = 0; update < 6; ++update) {
    DisturbanceBox box = disturbanceBoxOf(initial.problem.model.disturbance);
    for (Index i = 0; i < box.lower.size(); ++i) {
      box.lower[i] -= grow(rng);
      box.upper[i] += grow(rng);
    }
    const FilterModel fresh = updateFilterModel(initial, box, fresh_options);
    const FilterModel kept = updateFilterModel(initial, box, kept_options);
    const SafeSetResult& a = kept.design.safe_set;
    const SafeSetResult& b = fresh.design.safe_set;
    ASSERT_TRUE(a.certificate.holds) << a.certificate.summary;
    EXPECT_EQ(a.values.at("program_reused"), update == 0 ? 0.0 : 1.0);
    EXPECT_NEAR(a.cost, b.cost, 1e-9);
    EXPECT_LT((a.safe_set.center() - b.safe_set.center()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((a.safe_set.generators() - b.safe_set.generators()).cwiseAbs().maxCoeff(), 1e-9);
    ASSERT_EQ(a.controller.correction.size(), b.controller.correction.size());
    EXPECT_EQ(kept.design.steps, initial.design.steps);
  }
  EXPECT_EQ(kept_options.warm_start->builds(), 1);
  EXPECT_EQ(kept_options.warm_start->reuses(), 5);
}

TEST(FilterDesign, RejectsContinuousModelsAndMissingGain) {
  const Interval X = Interval::symmetric(Vector::Ones(1));
  LinearSystem ct{TimeDomain::Continuous, Matrix{{0.0}}, Matrix{{1.0}}, Matrix{{1.0}}, 0.1};
  SafeSetProblem problem{discretize(ct, Interval::symmetric(Vector::Constant(1, 0.1)).toZonotope()), X.toPolytope(),
                         X.toPolytope(), Matrix{{-1.0}}, Zonotope()};
  FilterDesignOptions options;
  options.fixed_generators = Matrix::Ones(1, 1);
  EXPECT_THROW((void)designSafetyFilter(problem, options), Error);
  LinearSystem dt{TimeDomain::Discrete, Matrix{{0.5}}, Matrix{{1.0}}, Matrix{{1.0}}, 1.0};
  problem.model = discretize(dt, Interval::symmetric(Vector::Constant(1, 0.1)).toZonotope());
  problem.K = Matrix();
  EXPECT_THROW((void)designSafetyFilter(problem, options), Error);
}

}  // namespace
}  // namespace safeset
