#include "safeset/sets/parameter_fit.hpp"

#include <gtest/gtest.h>

#include <random>

#include "random_sets.hpp"
#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/sets/containment.hpp"

namespace safeset {
namespace {

/// t* is the gauge: the point is on the boundary of <c, t* G>. Checked against the LP of
/// parameterVector (2.1) on the scaled zonotopes just outside and inside.
void expectGauge(const Zonotope& z, const Vector& p, const ParameterFit& fit) {
  ASSERT_TRUE(fit.found);
  EXPECT_LE((z.center() + z.generators() * fit.lambda - p).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + p.norm()));
  EXPECT_NEAR(fit.lambda.cwiseAbs().maxCoeff(), fit.scaling, 1e-12);
  const Zonotope outer(z.center(), z.generators() * (fit.scaling * (1.0 + 1e-7) + 1e-12));
  EXPECT_NO_THROW((void)parameterVector(outer, p));
  if (fit.scaling > 1e-6) {
    const Zonotope inner(z.center(), z.generators() * (fit.scaling * (1.0 - 1e-5)));
    EXPECT_FALSE(containsPoint(inner, p));
  }
}

TEST(ZonotopeParameterFitter, GaugeMatchesTheLpInTwoAndThreeDimensions) {
  std::mt19937 rng(7);
  for (const Index n : {2, 3}) {
    for (const Index m : {n + 1, Index{6}, Index{12}}) {
      const Zonotope z = test::randomZonotope(rng, n, m);
      const ZonotopeParameterFitter fitter(z);
      for (int trial = 0; trial < 20; ++trial) {
        // inside (random λ), on the boundary (a vertex) and outside (scaled up)
        const Vector lambda = trial % 3 == 1 ? test::randomLambda(rng, m).cwiseSign() : test::randomLambda(rng, m);
        const double stretch = trial % 3 == 2 ? 2.5 : 1.0;
        const Vector p = z.center() + stretch * (z.generators() * lambda);
        expectGauge(z, p, fitter.fit(p));
      }
    }
  }
}

TEST(ZonotopeParameterFitter, ParallelGeneratorsAndBoxes) {
  // two parallel generators and the facet they span: λ of the parallel ones is solved for
  Matrix G(2, 4);
  G << 1, 2, 0, 1,
       0, 0, 1, 1;
  const Zonotope z(Vector::Zero(2), G);
  const ZonotopeParameterFitter fitter(z);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const Vector p = test::randomVector(rng, 2, 5.0);
    expectGauge(z, p, fitter.fit(p));
  }
  // a parallelotope uses (2.2); the centre gives λ = 0
  const Zonotope box(Vector::Ones(3), Matrix::Identity(3, 3) * 2.0);
  const ParameterFit at_centre = ZonotopeParameterFitter(box).fit(Vector::Ones(3));
  EXPECT_TRUE(at_centre.found);
  EXPECT_EQ(at_centre.scaling, 0.0);
}

TEST(ZonotopeParameterFitter, HigherDimensionsUseTheLp) {
  std::mt19937 rng(11);
  const Zonotope z = test::randomZonotope(rng, 5, 9);
  const ZonotopeParameterFitter fitter(z);
  const Vector p = z.center() + z.generators() * test::randomLambda(rng, 9);
  expectGauge(z, p, fitter.fit(p));
}

TEST(ZonotopeParameterFitter, FlatZonotopesAreFittedInTheirRangeWithTheMembershipSlack) {
  // A 3-D zonotope with 12 generators embedded in R^6 by an orthonormal Q: rank 3 < n.
  std::mt19937 rng(13);
  const Zonotope low = test::randomZonotope(rng, 3, 12);
  const Matrix q = Eigen::HouseholderQR<Matrix>(Matrix::Random(6, 6)).householderQ() * Matrix::Identity(6, 3);
  const Vector c = Vector::LinSpaced(6, -1.0, 1.0);
  const Zonotope flat(c + q * low.center(), q * low.generators());
  const ZonotopeParameterFitter fitter(flat);
  const Vector lambda = test::randomLambda(rng, 12) * 0.999;
  const Vector p = flat.center() + flat.generators() * lambda;
  expectGauge(flat, p, fitter.fit(p));
  // 1e-13 off the subspace (rounding of a simulated plant): inside, with |λ| <= 1 ...
  const Vector normal = (Matrix::Identity(6, 6) - q * q.transpose()) * Vector::Ones(6);
  const ParameterFit near = fitter.fit(p + 1e-13 * normal.normalized());
  ASSERT_TRUE(near.found);
  EXPECT_LE(near.scaling, 1.0);
  EXPECT_LE((flat.center() + flat.generators() * near.lambda - p).cwiseAbs().maxCoeff(), 1e-9);
  // ... 1e-6 off: outside.
  EXPECT_FALSE(fitter.fit(p + 1e-6 * normal.normalized()).found);
}

TEST(ZonotopeParameterFitter, OutsideTheRangeAndBadInput) {
  const Zonotope segment(Vector::Zero(2), Matrix{{1.0}, {0.0}});
  const ZonotopeParameterFitter fitter(segment);
  EXPECT_FALSE(fitter.fit(Vector{{0.0, 1.0}}).found);
  EXPECT_TRUE(fitter.fit(Vector{{0.5, 0.0}}).found);
  const ZonotopeParameterFitter point(Zonotope(Vector::Zero(2), Matrix(2, 0)));
  EXPECT_FALSE(point.fit(Vector{{0.0, 1.0}}).found);
  try {
    (void)fitter.fit(Vector::Zero(3));
    FAIL() << "dimension mismatch accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
  }
  EXPECT_THROW((void)fitter.fit(Vector{{NAN, 0.0}}), Error);
}

}  // namespace
}  // namespace safeset
