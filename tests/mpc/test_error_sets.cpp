// Estimation-error sets of Sec. 4.3.1: the sequence (4.3b), E_∞ by Alg. 2.1 with its RPI
// condition, β* of (4.20), and Monte-Carlo runs of the error recursion (4.3a) staying inside
// E(t_k), on the platoon of Sec. 4.5.1 and a small random plant.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/mpc/error_sets.hpp"
#include "safeset/sets/containment.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;
using test::invalidInputMessage;

/// Certified by (2.15) without tolerance.
bool certifiedIn(const Zonotope& inner, const Zonotope& outer) {
  ContainmentOptions options;
  options.minimize_scaling = false;
  const ZonotopeContainment c = containedIn(inner, outer, options);
  return c.contained && !c.within_tolerance;
}

/// The platoon's error sets for N = 20 (Sec. 4.5), computed once for all tests.
const ErrorSets& platoonErrorSets() {
  static const ErrorSets sets = [] {
    const test::OutputFeedbackPlant p = test::platoon();
    return computeErrorSets(LuenbergerObserver(p.model, p.output), p.initial_error, 20);
  }();
  return sets;
}

TEST(ErrorSequence, EqualsTheRecursion) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(9);
  const LuenbergerObserver observer(p.model, p.output);
  const std::vector<Zonotope> sets = errorSequence(observer, p.initial_error, 4);
  ASSERT_EQ(sets.size(), 5u);
  const Matrix& A = observer.errorDynamics();
  const Zonotope& D = observer.errorDisturbance();
  Vector center = p.initial_error.center();
  Matrix generators = p.initial_error.generators();
  for (size_t k = 0; k < sets.size(); ++k) {
    EXPECT_LE((sets[k].center() - center).norm(), 1e-14) << k;
    ASSERT_EQ(sets[k].numGenerators(), generators.cols()) << k;
    EXPECT_TRUE(sets[k].generators().isApprox(generators, 1e-14)) << k;
    // E(t_{k+1}) = (A_D − L C_D) E(t_k) ⊕ W_D ⊕ (−L V_D), generators appended in this order.
    Matrix next(3, generators.cols() + D.numGenerators());
    next << A * generators, D.generators();
    generators = next;
    center = A * center + D.center();
  }
}

TEST(ErrorSequence, RejectsBadInitialSets) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(9);
  const LuenbergerObserver observer(p.model, p.output);
  const std::string message =
      invalidInputMessage([&] { (void)errorSequence(observer, p.initial_error + Vector::Constant(3, 0.2), 3); });
  EXPECT_NE(message.find("origin"), std::string::npos) << message;
  EXPECT_EQ(codeOf([&] { (void)errorSequence(observer, Interval::symmetric(Vector::Ones(2)).toZonotope(), 3); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)errorSequence(observer, p.initial_error, -1); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)computeErrorSets(observer, p.initial_error, -1); }), ErrorCode::InvalidInput);
}

TEST(ErrorSets, RandomPlantBoundsAreCertified) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const test::OutputFeedbackPlant p = test::randomDetectablePlant(seed);
    const LuenbergerObserver observer(p.model, p.output);
    const ErrorSets sets = computeErrorSets(observer, p.initial_error, 6);
    EXPECT_EQ(sets.horizon(), 6);
    EXPECT_GE(sets.beta, 0.0);
    EXPECT_TRUE(certifiedIn(observer.errorDynamics() * sets.invariant + observer.errorDisturbance(), sets.invariant))
        << seed;
    EXPECT_TRUE(certifiedIn(sets.transient.back(), sets.bound)) << seed;
    EXPECT_TRUE(certifiedIn(observer.errorDynamics() * sets.bound + observer.errorDisturbance(), sets.bound)) << seed;
    EXPECT_EQ(&sets.at(6), &sets.transient[6]);
    EXPECT_EQ(&sets.at(7), &sets.bound);
    EXPECT_EQ(codeOf([&] { (void)sets.at(-1); }), ErrorCode::InvalidInput);
  }
}

TEST(ErrorSets, BetaIsZeroWhenTheInitialErrorIsInsideTheInvariantSet) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(1);
  const LuenbergerObserver observer(p.model, p.output);
  const ErrorSets sets = computeErrorSets(observer, Zonotope::origin(3), 5);
  // E(t_0) = {0}: E(t_k) ⊆ mRPI ⊆ E_∞ for every k.
  EXPECT_EQ(sets.beta, 0.0);
  EXPECT_TRUE(certifiedIn(sets.transient.back(), sets.invariant));
}

TEST(ErrorSets, ReducedInvariantSetIsUsedOnlyWhenCertified) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(3);
  const LuenbergerObserver observer(p.model, p.output);
  ErrorSetOptions options;
  options.invariant_order = 2.0;
  const ErrorSets sets = computeErrorSets(observer, p.initial_error, 4, options);
  const ErrorSets full = computeErrorSets(observer, p.initial_error, 4);
  EXPECT_FALSE(full.reduced);
  if (sets.reduced) {
    EXPECT_LE(sets.invariant.numGenerators(), 6);
  } else {
    EXPECT_EQ(sets.invariant.numGenerators(), full.invariant.numGenerators());
  }
  EXPECT_TRUE(certifiedIn(observer.errorDynamics() * sets.invariant + observer.errorDisturbance(), sets.invariant));
  EXPECT_TRUE(certifiedIn(sets.transient.back(), sets.bound));
  options.invariant_inflation = -1.0;
  EXPECT_EQ(codeOf([&] { (void)computeErrorSets(observer, p.initial_error, 4, options); }), ErrorCode::InvalidInput);
}

// About 1 min (E_inf of the platoon has ~500 generators): excluded from the ASan test preset
// (CMakePresets.json), run in the release suite.
TEST(ErrorSets, PlatoonInvariantAndBetaAreCertified) {
  const test::OutputFeedbackPlant p = test::platoon();
  const LuenbergerObserver observer(p.model, p.output);
  const ErrorSets& sets = platoonErrorSets();
  ASSERT_EQ(sets.horizon(), 20);
  EXPECT_GT(sets.rpi.iterations, 0);
  EXPECT_LT(sets.rpi.alpha, 1.0);
  EXPECT_TRUE(sets.invariant.center().isZero(0.0));
  EXPECT_GE(sets.beta, 0.0);
  // computeErrorSets certified both conditions; one is re-checked here independently (each
  // (2.15) LP on the ~500 generators of E_inf takes tens of seconds, so not both).
  EXPECT_TRUE(certifiedIn(observer.errorDynamics() * sets.invariant + observer.errorDisturbance(), sets.invariant));
  RecordProperty("platoon_einf_iterations", sets.rpi.iterations);
  RecordProperty("platoon_beta", std::to_string(sets.beta));
  std::cout << "platoon: E_inf after " << sets.rpi.iterations << " iterations (alpha " << sets.rpi.alpha << ", "
            << sets.invariant.numGenerators() << " generators, reduced " << sets.reduced << "), beta* = " << sets.beta
            << "\n";
}

/// Runs the error recursion (4.3a) with random w_D ∈ W_D, v_D ∈ V_D (uniform or bang-bang
/// parameters) from random ξ(t_0) ∈ E(t_0) and checks ξ(t_k) ∈ E(t_k) by the LP (2.1).
void expectErrorsInside(const test::OutputFeedbackPlant& p, const ErrorSets& sets, int runs, int steps) {
  const LuenbergerObserver observer(p.model, p.output);
  const Zonotope W_D = p.model.W_D();
  std::mt19937 rng(42);
  for (int run = 0; run < runs; ++run) {
    const bool extreme = run % 2 == 1;
    Vector error = test::randomPoint(p.initial_error, rng, extreme);
    for (int k = 0; k <= steps; ++k) {
      ASSERT_TRUE(containsPoint(sets.at(k), error)) << "run " << run << ", k = " << k;
      const Vector w = test::randomPoint(W_D, rng, extreme);
      const Vector v = test::randomPoint(p.output.V_D, rng, extreme);
      error = observer.errorDynamics() * error + w - observer.L() * v;  // (4.3a)
    }
  }
}

TEST(ErrorSets, MonteCarloErrorsStayInsideRandomPlant) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(2);
  const ErrorSets sets = computeErrorSets(LuenbergerObserver(p.model, p.output), p.initial_error, 5);
  expectErrorsInside(p, sets, 20, 15);
}

TEST(ErrorSets, MonteCarloErrorsStayInsidePlatoon) {
  // E(t_0..t_20) only (E_inf of the platoon takes ~1 min, PlatoonInvariantAndBetaAreCertified;
  // the steps beyond N are covered on the random plant).
  const test::OutputFeedbackPlant p = test::platoon();
  ErrorSets transient;
  transient.transient = errorSequence(LuenbergerObserver(p.model, p.output), p.initial_error, 20);
  transient.bound = transient.transient.back();
  expectErrorsInside(p, transient, 10, 20);
}

}  // namespace
}  // namespace safeset
