// Set-membership identification (5.5), (5.6), (5.7) and the least-squares baseline, on data
// of random known plants with bounded disturbances.
#include "safeset/filter/identification.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "safeset/core/error.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/generator_rules.hpp"

namespace safeset {
namespace {

enum class DisturbanceKind { Uniform, Corners };

struct Plant {
  Matrix A, B;
  Vector w_radius;
};

Plant randomPlant(Index nx, Index nu, double w_radius, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  Plant p{Matrix(nx, nx), Matrix(nx, nu), Vector::Constant(nx, w_radius)};
  for (Index i = 0; i < nx; ++i) {
    for (Index j = 0; j < nx; ++j) p.A(i, j) = entry(rng);
    for (Index j = 0; j < nu; ++j) p.B(i, j) = entry(rng);
  }
  return p;
}

// x, u uniform in [-1, 1]; w uniform in the box or at a random corner of it.
TransitionData sample(const Plant& p, Index N, DisturbanceKind kind, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::bernoulli_distribution sign(0.5);
  const Index nx = p.A.rows(), nu = p.B.cols();
  TransitionData d{Matrix(nx, N), Matrix(nu, N), Matrix(nx, N)};
  for (Index k = 0; k < N; ++k) {
    for (Index i = 0; i < nx; ++i) d.x(i, k) = unit(rng);
    for (Index i = 0; i < nu; ++i) d.u(i, k) = unit(rng);
    Vector w(nx);
    for (Index i = 0; i < nx; ++i) {
      w[i] = p.w_radius[i] * (kind == DisturbanceKind::Uniform ? unit(rng) : (sign(rng) ? 1.0 : -1.0));
    }
    d.x_next.col(k) = p.A * d.x.col(k) + p.B * d.u.col(k) + w;
  }
  return d;
}

TransitionData firstSamples(const TransitionData& d, Index N) {
  return {d.x.leftCols(N), d.u.leftCols(N), d.x_next.leftCols(N)};
}

IdentifiedModel identify(const TransitionData& d, IdentificationMethod method, Matrix generators = Matrix()) {
  IdentificationOptions options;
  options.method = method;
  options.generators = std::move(generators);
  return identifyModel(d, options);
}

double trueVolume(const Plant& p) { return (2.0 * p.w_radius).prod(); }

void expectErrorCode(const std::function<void()>& f, ErrorCode code, const std::string& fragment) {
  try {
    f();
    FAIL() << "no error, expected: " << fragment;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Identification, BoxRecoversCornerDisturbanceAndPlant) {
  std::mt19937_64 rng(1);
  const Plant p = randomPlant(3, 2, 0.04, rng);
  const TransitionData d = sample(p, 300, DisturbanceKind::Corners, rng);
  const IdentifiedModel m = identify(d, IdentificationMethod::Box);
  EXPECT_TRUE(m.conformance.holds());
  EXPECT_GE(m.conformance.margin(), -1e-12);
  EXPECT_LT((m.A_D - p.A).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT((m.B_D - p.B).lpNorm<Eigen::Infinity>(), 1e-6);
  const Interval hull = m.W.intervalHull();
  EXPECT_LT((hull.upper() - p.w_radius).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT((hull.lower() + p.w_radius).lpNorm<Eigen::Infinity>(), 1e-6);
  ASSERT_TRUE(m.volume.has_value());
  EXPECT_NEAR(*m.volume, trueVolume(p), 1e-6 * trueVolume(p) * 10);
}

// Fig. 5.4: both one-step volumes grow with the data towards vol(W) from below, and (5.5) is
// never larger than (5.6); the least-squares baseline is conformant but not minimal.
TEST(Identification, VolumesGrowTowardsTheTrueDisturbanceSet) {
  std::mt19937_64 rng(2);
  Plant p = randomPlant(2, 1, 0.1, rng);
  const TransitionData all = sample(p, 400, DisturbanceKind::Uniform, rng);
  double previous_box = 0.0, previous_par = 0.0;
  for (const Index N : {10, 25, 50, 100, 200, 400}) {
    const TransitionData d = firstSamples(all, N);
    const IdentifiedModel box = identify(d, IdentificationMethod::Box);
    const IdentifiedModel par = identify(d, IdentificationMethod::Parallelotope);
    const IdentifiedModel lls = identify(d, IdentificationMethod::LeastSquares);
    for (const IdentifiedModel* m : {&box, &par, &lls}) {
      EXPECT_TRUE(m->conformance.holds()) << toString(m->method) << " N = " << N;
      EXPECT_GE(m->conformance.margin(), -1e-9) << toString(m->method) << " N = " << N;
    }
    EXPECT_LE(*par.volume, *box.volume * (1 + 1e-6)) << N;
    EXPECT_LE(*box.volume, trueVolume(p) * (1 + 1e-9)) << N;
    EXPECT_GE(*box.volume, previous_box * (1 - 1e-6)) << N;
    EXPECT_GE(*par.volume, previous_par * (1 - 1e-6)) << N;
    previous_box = *box.volume;
    previous_par = *par.volume;
  }
  EXPECT_GT(previous_box, 0.85 * trueVolume(p));
  EXPECT_GT(previous_par, 0.85 * trueVolume(p));
}

// A sheared parallelotope W = T [-0.1, 0.1]^2 with T symmetric positive definite (the class of
// Prop. 5.2; a 45° rotation of a square is not in it), samples at its corners: (5.5) recovers
// it (area det T · 0.04 = 0.03), the box (5.6) needs its interval hull ([-0.15, 0.15]^2, 0.09).
TEST(Identification, ParallelotopeRecoversAShearedDisturbanceSet) {
  std::mt19937_64 rng(8);
  const Plant p = randomPlant(2, 1, 0.1, rng);
  TransitionData d = sample(p, 200, DisturbanceKind::Corners, rng);
  const Matrix T{{1.0, 0.5}, {0.5, 1.0}};
  const Matrix w = d.x_next - p.A * d.x - p.B * d.u;
  d.x_next = p.A * d.x + p.B * d.u + T * w;
  const IdentifiedModel par = identify(d, IdentificationMethod::Parallelotope);
  const IdentifiedModel box = identify(d, IdentificationMethod::Box);
  EXPECT_TRUE(par.conformance.holds());
  EXPECT_NEAR(*par.volume, 0.75 * trueVolume(p), 1e-6);
  EXPECT_NEAR(*box.volume, 2.25 * trueVolume(p), 1e-6);
  EXPECT_LT((par.A_D - p.A).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(Identification, ZonotopeWithIdentityGeneratorsEqualsBox) {
  std::mt19937_64 rng(3);
  const Plant p = randomPlant(3, 2, 0.04, rng);
  const TransitionData d = sample(p, 100, DisturbanceKind::Uniform, rng);
  const IdentifiedModel box = identify(d, IdentificationMethod::Box);
  const IdentifiedModel zono = identify(d, IdentificationMethod::Zonotope, Matrix::Identity(3, 3));
  EXPECT_TRUE(zono.conformance.holds());
  const Interval a = box.W.intervalHull(), b = zono.W.intervalHull();
  EXPECT_NEAR((a.upper() - a.lower()).sum(), (b.upper() - b.lower()).sum(), 1e-6);
}

TEST(Identification, ZonotopeWithSphereGeneratorsIsConformantAndReportsStateScaling) {
  std::mt19937_64 rng(4);
  const Plant p = randomPlant(3, 2, 0.04, rng);
  const TransitionData d = sample(p, 100, DisturbanceKind::Uniform, rng);
  IdentificationOptions options;
  options.method = IdentificationMethod::Zonotope;
  options.generators = halfSphereGenerators(3, 10, 7);
  options.state_constraints = Interval::symmetric(Vector::Ones(3)).toPolytope();
  const IdentifiedModel m = identifyModel(d, options);
  EXPECT_TRUE(m.conformance.holds());
  ASSERT_TRUE(m.state_scaling.has_value());
  EXPECT_GT(*m.state_scaling, 0.0);
  EXPECT_LT(*m.state_scaling, 0.2);  // Ŵ lies in [-0.2, 0.2]^3 at most
  EXPECT_FALSE(m.volume.has_value());
}

TEST(Identification, NoiseFreeDataGiveAPointBoxAndNoParallelotope) {
  std::mt19937_64 rng(5);
  const Plant p = randomPlant(2, 1, 0.0, rng);
  const TransitionData d = sample(p, 50, DisturbanceKind::Uniform, rng);
  const IdentifiedModel box = identify(d, IdentificationMethod::Box);
  EXPECT_TRUE(box.conformance.holds());
  EXPECT_LT((box.A_D - p.A).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT(box.W.intervalHull().radius().maxCoeff(), 1e-9);
  expectErrorCode([&] { (void)identify(d, IdentificationMethod::Parallelotope); }, ErrorCode::Infeasible,
                  "no bounded optimum");
}

TEST(Identification, ConformanceCheckFindsASampleOutside) {
  std::mt19937_64 rng(6);
  const Plant p = randomPlant(2, 1, 0.1, rng);
  const TransitionData d = sample(p, 60, DisturbanceKind::Uniform, rng);
  const IdentifiedModel m = identify(d, IdentificationMethod::Box);
  const ConformanceCheck shrunk = checkConformance(d, m.A_D, m.B_D, 0.9 * m.W);
  EXPECT_FALSE(shrunk.holds());
  EXPECT_GT(shrunk.max_parameter_norm, 1.0);
  EXPECT_LT(shrunk.margin(), 0.0);
}

TEST(Identification, BadDataAreRejected) {
  std::mt19937_64 rng(7);
  const Plant p = randomPlant(2, 1, 0.1, rng);
  const TransitionData d = sample(p, 30, DisturbanceKind::Uniform, rng);
  expectErrorCode([&] { (void)identify(firstSamples(d, 4), IdentificationMethod::Box); }, ErrorCode::InvalidInput,
                  "too few samples");
  TransitionData nan = d;
  nan.x_next(1, 5) = std::numeric_limits<double>::quiet_NaN();
  expectErrorCode([&] { (void)identify(nan, IdentificationMethod::Box); }, ErrorCode::InvalidInput, "x_next");
  TransitionData ragged = d;
  ragged.u = d.u.leftCols(20);
  expectErrorCode([&] { (void)identify(ragged, IdentificationMethod::Box); }, ErrorCode::InvalidInput, "samples");
  TransitionData wrong = d;
  wrong.x_next = Matrix::Zero(3, 30);
  expectErrorCode([&] { (void)identify(wrong, IdentificationMethod::Box); }, ErrorCode::InvalidInput, "x_next is");
  TransitionData constant_input = d;
  constant_input.u.setConstant(0.5);
  expectErrorCode([&] { (void)identify(constant_input, IdentificationMethod::LeastSquares); }, ErrorCode::InvalidInput,
                  "rank-deficient");
  expectErrorCode([&] { (void)identify(d, IdentificationMethod::Zonotope, Matrix::Ones(2, 1)); },
                  ErrorCode::InvalidInput, "p >= n_x");
  expectErrorCode([&] { (void)identify(d, IdentificationMethod::Zonotope, Matrix::Ones(2, 3)); },
                  ErrorCode::InvalidInput, "do not span");
  expectErrorCode([&] { (void)identify(d, IdentificationMethod::Box, Matrix::Identity(2, 2)); },
                  ErrorCode::InvalidInput, "only by the zonotope");
  expectErrorCode([] { (void)identificationMethodFromString("boxx"); }, ErrorCode::InvalidInput, "accepted");
}

}  // namespace
}  // namespace safeset
