#include "safeset/synthesis/small_state_feedback.hpp"

#include <gtest/gtest.h>

#include <random>

#include "safeset/core/error.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/reach/simulation.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "synthesis/msd_chain.hpp"
#include "synthesis/msd_safe_sets.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

const SafeSetProblem& doubleIntegrator() {
  static const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  return problem;
}

const SafeSetResult& doubleIntegratorSafeSet() {
  static const SafeSetResult result = smallStateFeedback(doubleIntegrator());
  return result;
}

TEST(SmallSafeSet, DoubleIntegratorIsCertified) {
  const SafeSetResult& r = doubleIntegratorSafeSet();
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_GE(r.return_step, 1);
  EXPECT_EQ(r.safe_set.dim(), 2);
  EXPECT_GE(r.safe_set.numGenerators(), 2);
  EXPECT_LT(r.values.at("distance"), 0.01);
  EXPECT_EQ(r.controller.after, AfterSequence::StateFeedback);
  EXPECT_TRUE(r.controller.K.isApprox(doubleIntegrator().K));
  EXPECT_GT(r.timing.total_seconds, 0.0);
  // Lemma 3.8: S_Kx contains the mRPI set, in particular the origin.
  EXPECT_TRUE(containsPoint(r.safe_set, Vector::Zero(2)));
}

TEST(SmallSafeSet, ReductionMethodsAreTriedInOrder) {
  SmallStateFeedbackOptions options;
  options.reduction_methods = {ReductionMethod::Girard};
  const SafeSetResult r = smallStateFeedback(doubleIntegrator(), options);
  EXPECT_EQ(r.notes.at("reduction"), "girard");
  EXPECT_TRUE(r.certificate.holds);
  EXPECT_EQ(r.return_step, doubleIntegratorSafeSet().return_step);
  // The generator cap of the disturbance part is sound: same k_Kx or later, still certified.
  options.max_disturbance_generators = 8;
  options.certify.max_disturbance_generators = 8;
  const SafeSetResult capped = smallStateFeedback(doubleIntegrator(), options);
  EXPECT_TRUE(capped.certificate.holds) << capped.certificate.summary;
  EXPECT_GE(capped.return_step, r.return_step);
}

TEST(SmallSafeSet, InvalidInputs) {
  const SafeSetProblem& base = doubleIntegrator();
  SafeSetProblem p = base;
  p.K = Matrix();
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(p); }), ErrorCode::InvalidInput);
  p = base;
  p.K = Matrix::Zero(1, 2);  // the double integrator is not stable
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(p); }), ErrorCode::InvalidInput);
  p = base;
  p.state_constraints = base.state_constraints.translate(Vector{{2.0, 0.0}});  // 0 not in X
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(p); }), ErrorCode::InvalidInput);
  p = base;
  p.input_constraints = base.input_constraints.translate(Vector::Constant(1, 1.5));
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(p); }), ErrorCode::InvalidInput);
  SmallStateFeedbackOptions options;
  options.reduction_methods.clear();
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(base, options); }), ErrorCode::InvalidInput);
  options = {};
  options.epsilon = 0.0;
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(base, options); }), ErrorCode::InvalidInput);
}

TEST(SmallSafeSet, FailuresAreNotCertified) {
  SmallStateFeedbackOptions options;
  options.max_steps = 3;  // line 5 cannot converge that fast
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(doubleIntegrator(), options); }),
            ErrorCode::NotCertified);
  // Tight input bounds: u = K x violates U even for the tightest enclosure of the mRPI set.
  SafeSetProblem p = doubleIntegrator();
  p.input_constraints = Interval::symmetric(Vector::Constant(1, 0.01)).toPolytope();
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(p); }), ErrorCode::NotCertified);
}

/// Exact half-space tests with a rounding slack of 1e-12.
bool inside(const HPolytope& p, const Vector& x) {
  return ((p.H() * x - p.h()).array() <= 1e-12).all();
}

// The true sampled-data plant from vertices and random points of S_Kx under u = K x(t_k): every
// sub-state in X, every input in U, and back in S_Kx at every multiple of k_Kx.
TEST(SmallSafeSet, MonteCarloOfThePlant) {
  const test::PlantWithSets plant = test::doubleIntegratorPlant();
  const SafeSetProblem& problem = doubleIntegrator();
  const SafeSetResult& r = doubleIntegratorSafeSet();
  const Zonotope& S = r.safe_set;
  const int k_Kx = r.return_step;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  int returns = 0;
  for (int run = 0; run < 50; ++run) {
    Vector lambda(S.numGenerators());
    for (Index j = 0; j < lambda.size(); ++j) lambda(j) = run % 2 == 0 ? (coin(rng) ? 1.0 : -1.0) : uniform(rng);
    SimulationOptions sim;
    sim.steps = 300;
    sim.substeps = 10;
    sim.disturbance = run % 4 < 2 ? DisturbanceProfile::BangBang : DisturbanceProfile::RandomUniform;
    sim.seed = 100 + static_cast<std::uint64_t>(run);
    const Trajectory t = simulateStateFeedback(plant.system, plant.disturbance, S.pointAt(lambda), problem.K, sim);
    for (const Vector& x : t.substates) ASSERT_TRUE(inside(problem.state_constraints, x)) << "run " << run;
    for (const Vector& u : t.inputs) ASSERT_TRUE(inside(problem.input_constraints, u)) << "run " << run;
    for (size_t k = 0; k < t.states.size(); k += static_cast<size_t>(k_Kx)) {
      ASSERT_TRUE(containsPoint(S, t.states[k])) << "run " << run << " k " << k;
      ++returns;
    }
  }
  EXPECT_GT(returns, 50);
}

// Output feedback (Sec. 4.3.3): u = K x̂ with x − x̂ ∈ E. A zero-dimensional estimation error is
// state feedback bit for bit; a real one enlarges S_Kx, is certified with E, and the true
// plant under u = K (x − ξ), ξ ∈ E arbitrary at every sample, stays safe.
SafeSetProblem withEstimationError(double radius) {
  SafeSetProblem p = doubleIntegrator();
  p.estimation_error = Interval::symmetric(Vector::Constant(2, radius)).toZonotope();
  return p;
}

TEST(SmallSafeSet, OutputFeedbackWithoutErrorIsStateFeedback) {
  SafeSetProblem p = doubleIntegrator();
  p.estimation_error = Zonotope();
  const SafeSetResult r = smallStateFeedback(p);
  const SafeSetResult& reference = doubleIntegratorSafeSet();
  EXPECT_TRUE(r.safe_set.center() == reference.safe_set.center());
  EXPECT_TRUE(r.safe_set.generators() == reference.safe_set.generators());
  EXPECT_EQ(r.return_step, reference.return_step);
}

TEST(SmallSafeSet, OutputFeedbackIsCertifiedAndSafe) {
  const SafeSetProblem problem = withEstimationError(0.02);
  const SafeSetResult r = smallStateFeedback(problem);
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  // The certificate uses E: the state-feedback set is not certified for this problem (its
  // return condition has no room for −K E), the output-feedback set is.
  EXPECT_FALSE(certifySafeSet(problem, doubleIntegratorSafeSet()).holds);
  EXPECT_GE(r.safe_set.generators().cwiseAbs().rowwise().sum().maxCoeff(),
            doubleIntegratorSafeSet().safe_set.generators().cwiseAbs().rowwise().sum().maxCoeff());

  const test::PlantWithSets plant = test::doubleIntegratorPlant();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  for (int run = 0; run < 30; ++run) {
    const bool extreme = run % 2 == 0;
    const auto draw = [&] { return extreme ? (coin(rng) ? 1.0 : -1.0) : uniform(rng); };
    Vector lambda(r.safe_set.numGenerators());
    for (Index j = 0; j < lambda.size(); ++j) lambda(j) = draw();
    const Controller controller = [&](Index, const Vector& x) {
      const Vector xi = problem.estimation_error.pointAt(Vector{{draw(), draw()}});
      return Vector(problem.K * (x - xi));  // u = K x̂, x̂ = x − ξ
    };
    SimulationOptions sim;
    sim.steps = 3 * r.return_step;
    sim.substeps = 10;
    sim.disturbance = extreme ? DisturbanceProfile::BangBang : DisturbanceProfile::RandomUniform;
    sim.seed = 300 + static_cast<std::uint64_t>(run);
    const Trajectory t = simulate(plant.system, plant.disturbance, r.safe_set.pointAt(lambda), controller, sim);
    for (const Vector& x : t.substates) ASSERT_TRUE(inside(problem.state_constraints, x)) << "run " << run;
    for (const Vector& u : t.inputs) ASSERT_TRUE(inside(problem.input_constraints, u)) << "run " << run;
    for (size_t k = 0; k < t.states.size(); k += static_cast<size_t>(r.return_step))
      ASSERT_TRUE(containsPoint(r.safe_set, t.states[k])) << "run " << run << " k " << k;
  }
}

TEST(SmallSafeSet, OutputFeedbackInputsAreChecked) {
  SafeSetProblem p = doubleIntegrator();
  p.estimation_error = Interval::symmetric(Vector::Constant(3, 0.01)).toZonotope();
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(p); }), ErrorCode::InvalidInput);
  p.estimation_error = Zonotope(Vector::Constant(2, 0.5), Matrix::Identity(2, 2) * 0.1);
  EXPECT_EQ(test::codeOf([&] { (void)smallStateFeedback(p); }), ErrorCode::InvalidInput);
}

struct MsdCase {
  int N;
  double epsilon;
  int k_Kx;
};

class SmallSafeSetMsd : public ::testing::TestWithParam<MsdCase> {};

// Table 3.2 (docs/numerics.md §4.5: the discrete LQR reproduces k_Kx exactly; order 1 for N = 2, 3).
TEST_P(SmallSafeSetMsd, ReproducesTable32) {
  const MsdCase c = GetParam();
  const SafeSetResult& r = test::msdSmallSafeSet(c.N, c.epsilon);
  EXPECT_EQ(r.return_step, c.k_Kx);
  EXPECT_EQ(r.values.at("k_Kx"), c.k_Kx);
  EXPECT_EQ(r.values.at("order"), 1.0);
  EXPECT_EQ(r.safe_set.numGenerators(), 2 * c.N);
  EXPECT_LT(r.cost, c.epsilon);
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_GE(r.certificate.min_margin, 0.0);
  EXPECT_EQ(r.method, "alg3.1");
  EXPECT_TRUE(r.controller.correction.empty());
  std::cout << "N=" << c.N << " eps=" << c.epsilon << " k_Kx=" << r.return_step
            << " reduction=" << r.notes.at("reduction") << " total " << r.timing.total_seconds
            << " s (certify " << r.timing.certify_seconds << " s) " << r.certificate.summary << "\n";
}

INSTANTIATE_TEST_SUITE_P(Table32, SmallSafeSetMsd,
                         ::testing::Values(MsdCase{2, 1e-1, 42}, MsdCase{2, 1e-2, 60}, MsdCase{3, 1e-1, 42},
                                           MsdCase{3, 1e-2, 60}));

}  // namespace
}  // namespace safeset
