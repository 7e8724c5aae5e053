// Output-feedback reachable sets (4.6)/(4.7) separated by Prop. 4.2: the uncontrollable tube
// per start index, the controllable affine maps, the time-interval enclosure of the
// controllable point, and Monte-Carlo runs of the true plant with the observer in the loop
// staying in the superposed sets at sampling times and on sub-steps between them.
#include <gtest/gtest.h>

#include <random>

#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/mpc/output_feedback_reach.hpp"
#include "safeset/reach/simulation.hpp"
#include "safeset/sets/containment.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

/// E(t_0..t_N) by (4.3b) without E_∞: the tests use only start + steps <= N, where the bound
/// (1 + β*) E_∞ is never reached (it is set to E(t_N) as a placeholder).
ErrorSets transientErrorSets(const LuenbergerObserver& observer, const Zonotope& initial_error, int horizon) {
  ErrorSets sets;
  sets.transient = errorSequence(observer, initial_error, horizon);
  sets.invariant = sets.transient.back();
  sets.bound = sets.transient.back();
  return sets;
}

TEST(ControllableMaps, EqualTheUndisturbedPrediction) {
  const test::OutputFeedbackPlant p = test::platoon();
  const int N = 4;
  const ControllableMaps maps = controllableMaps(p.model, p.K, N);
  ASSERT_EQ(maps.time_point.size(), 4u);
  ASSERT_EQ(maps.numParameters(), 9 + 4 * 3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Vector parameters(maps.numParameters());
  for (Index j = 0; j < parameters.size(); ++j) parameters(j) = uniform(rng);
  Vector x = parameters.head(9);
  for (int i = 0; i < N; ++i) {
    const Vector u = p.K * x + parameters.segment(9 + 3 * i, 3);
    Vector expected(12);
    expected << x, u;
    EXPECT_LE((maps.time_point[static_cast<size_t>(i)] * parameters - expected).norm(), 1e-12) << i;
    x = p.model.A_D * x + p.model.B_D * u;
  }
  EXPECT_LE((maps.terminal_state * parameters - x).norm(), 1e-12);
  EXPECT_EQ(codeOf([&] { (void)controllableMaps(p.model, p.K, 0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)controllableMaps(p.model, Matrix::Zero(3, 8), 2); }), ErrorCode::InvalidInput);
}

TEST(ControllableMaps, IntervalEnclosureMatchesTheReachOperator) {
  const test::OutputFeedbackPlant p = test::platoon();
  const ControllableMaps maps = controllableMaps(p.model, p.K, 2);
  EXPECT_TRUE((maps.interval_box_weights.array() >= 0.0).all());
  const Vector a = Vector::LinSpaced(12, -2.0, 3.0);
  // With bound = |a| the enclosure is (2.22b) of the point a, reach/reachable_set.hpp.
  const Zonotope mine = controllableTimeInterval(maps, a, a.cwiseAbs());
  const Zonotope reference = reachTimeIntervalHomogeneous(p.model, Zonotope::point(a));
  EXPECT_LE((mine.center() - reference.center()).norm(), 1e-12);
  const Vector mine_radius = mine.generators().cwiseAbs().rowwise().sum();
  const Vector reference_radius = reference.generators().cwiseAbs().rowwise().sum();
  EXPECT_LE((mine_radius - reference_radius).norm(), 1e-12);
  // A larger bound only enlarges the box.
  const Zonotope larger = controllableTimeInterval(maps, a, a.cwiseAbs() + Vector::Ones(12));
  ContainmentOptions options;
  options.minimize_scaling = false;
  EXPECT_TRUE(containedIn(mine, larger, options).contained);
}

TEST(ControllableMaps, DiscreteTimeIntervalIsThePoint) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(2);
  const ControllableMaps maps = controllableMaps(p.model, p.K, 3);
  EXPECT_TRUE(maps.interval_center.isIdentity(0.0));
  EXPECT_TRUE(maps.interval_segment.isZero(0.0));
  EXPECT_TRUE(maps.interval_box_weights.isZero(0.0));
}

TEST(UncontrollableReach, StructureOfTheTube) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(4);
  const LuenbergerObserver observer(p.model, p.output);
  const ErrorSets errors = transientErrorSets(observer, p.initial_error, 6);
  const UncontrollableTube tube = uncontrollableReach(p.model, p.K, observer, errors, 2, 3);
  ASSERT_EQ(tube.time_point.size(), 4u);
  ASSERT_EQ(tube.time_interval.size(), 3u);
  ASSERT_EQ(tube.estimate.size(), 4u);
  EXPECT_EQ(tube.start, 2);
  // (4.6a): [E(t_2); {0}], x̂ = 0.
  const Zonotope& first = tube.time_point.front();
  EXPECT_TRUE(first.project(0, 3).generators() == errors.at(2).generators());
  EXPECT_TRUE(first.project(3, 1).generators().isZero(1e-14));
  EXPECT_TRUE(tube.estimate.front().generators().isZero(1e-14));
  for (size_t i = 0; i < tube.time_point.size(); ++i) {
    const Zonotope& z = tube.time_point[i];
    const Zonotope& xhat = tube.estimate[i];
    ASSERT_EQ(xhat.numGenerators(), z.numGenerators()) << i;
    // u = K x̂ on the shared generators, and x − x̂ is E(t_{k+i}) of (4.3b) (no reduction).
    EXPECT_TRUE((z.generators().bottomRows(1) - p.K * xhat.generators()).isZero(1e-13)) << i;
    const Matrix error = z.generators().topRows(3) - xhat.generators();
    const Vector radius = error.cwiseAbs().rowwise().sum();
    const Vector expected = errors.at(2 + static_cast<int>(i)).generators().cwiseAbs().rowwise().sum();
    EXPECT_LE((radius - expected).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + expected.maxCoeff())) << i;
  }
  EXPECT_EQ(codeOf([&] { (void)uncontrollableReach(p.model, p.K, observer, errors, -1, 3); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)uncontrollableReach(p.model, p.K, observer, errors, 0, -1); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)uncontrollableReach(p.model, Matrix::Zero(1, 2), observer, errors, 0, 2); }),
            ErrorCode::InvalidInput);
  const test::OutputFeedbackPlant other = test::randomDetectablePlant(5);
  const LuenbergerObserver foreign(other.model, other.output);
  EXPECT_EQ(codeOf([&] { (void)uncontrollableReach(p.model, p.K, foreign, errors, 0, 2); }), ErrorCode::InvalidInput);
}

TEST(UncontrollableReach, InsideTheSetsOfTheThesis) {
  // Each time-point set lies in the one of (4.6c), which adds −K E(t_{k+i}) to the input rows
  // as an independent term: [X_i; K X_i] ⊕ [{0}; −K E(t_{k+i})], X_i = [A_D B_D] R~(t_{i−1}) ⊕ W_D.
  // (2.15) cannot show it (a generator of ours is the sum of two of (4.6c)), so points of ours
  // (random and extreme generator weights) are tested for membership.
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(6);
  const LuenbergerObserver observer(p.model, p.output);
  const ErrorSets errors = transientErrorSets(observer, p.initial_error, 5);
  const int start = 1;
  const UncontrollableTube tube = uncontrollableReach(p.model, p.K, observer, errors, start, 4);
  const Index nx = p.model.nx();
  Zonotope thesis = errors.at(start).cartesianProduct(Zonotope::origin(p.model.nu()));
  std::mt19937 rng(3);
  for (size_t i = 1; i < tube.time_point.size(); ++i) {
    const Zonotope state = p.model.exp_A_aug.topRows(nx) * thesis + p.model.W_D();
    thesis = state.stack(p.K * state) +
             Zonotope::origin(nx).cartesianProduct(Matrix(-p.K) * errors.at(start + static_cast<int>(i)));
    for (int sample = 0; sample < 40; ++sample)
      EXPECT_TRUE(containsPoint(thesis, test::randomPoint(tube.time_point[i], rng, sample % 2 == 1))) << i;
  }
  // And strictly smaller in the input rows of t_1 (the error of x̂ is only L C_D ξ + L v there).
  const Vector ours = tube.time_point[1].generators().bottomRows(1).cwiseAbs().rowwise().sum();
  const Zonotope state = p.model.exp_A_aug.topRows(nx) * tube.time_point[0] + p.model.W_D();
  const Zonotope first = state.stack(p.K * state) +
                         Zonotope::origin(nx).cartesianProduct(Matrix(-p.K) * errors.at(start + 1));
  EXPECT_LT(ours(0), first.generators().bottomRows(1).cwiseAbs().sum());
}

/// Closed loop of the true plant with the observer and u = K x̂(t_i) + c_u(t_i) from start
/// index k: x(t_0) = x̂ + ξ, ξ ∈ E(t_k). Checks [x; u](t_i) ∈ a_i ⊕ R~_unc(t_i) (time points,
/// exact superposition) and x(t) ∈ Π_x(controllable interval ⊕ R~_unc([t_i, t_{i+1}))) on
/// every sub-step (Prop. 4.2).
void expectTrajectoriesInside(const test::OutputFeedbackPlant& p, const LinearSystem& system,
                              const Zonotope& disturbance, int start, int steps, int runs) {
  const LuenbergerObserver observer(p.model, p.output);
  const ErrorSets errors = transientErrorSets(observer, p.initial_error, start + steps);
  const UncontrollableTube tube = uncontrollableReach(p.model, p.K, observer, errors, start, steps);
  const ControllableMaps maps = controllableMaps(p.model, p.K, steps);
  const Index nx = p.model.nx();
  const Index nu = p.model.nu();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int run = 0; run < runs; ++run) {
    const bool extreme = run % 2 == 1;
    Vector parameters(maps.numParameters());
    for (Index j = 0; j < parameters.size(); ++j) parameters(j) = uniform(rng);
    Vector xhat = parameters.head(nx);
    const Vector x0 = xhat + test::randomPoint(errors.at(start), rng, extreme);
    const Controller controller = [&](Index i, const Vector& x) {
      const Vector u = p.K * xhat + parameters.segment(nx + i * nu, nu);
      const Vector y = p.output.C_D * x + test::randomPoint(p.output.V_D, rng, extreme);
      xhat = observer.update(xhat, u, y);
      return u;
    };
    SimulationOptions options;
    options.steps = steps;
    options.substeps = 5;
    options.seed = static_cast<std::uint64_t>(run) + 1;
    options.disturbance = extreme ? DisturbanceProfile::BangBang : DisturbanceProfile::RandomUniform;
    const Trajectory trajectory = simulate(system, disturbance, x0, controller, options);
    for (int i = 0; i < steps; ++i) {
      const size_t ii = static_cast<size_t>(i);
      const Vector a = maps.time_point[ii] * parameters;
      Vector sample(nx + nu);
      sample << trajectory.states[ii], trajectory.inputs[ii];
      ASSERT_TRUE(containsPoint(tube.time_point[ii] + a, sample)) << "run " << run << ", i = " << i;
      const Zonotope interval =
          (controllableTimeInterval(maps, a, a.cwiseAbs()) + tube.time_interval[ii]).project(0, nx);
      // CT: the closed interval [t_i, t_{i+1}]; DT: the "interval" set is the time-point set.
      const int last = p.model.continuous() ? trajectory.substeps : 0;
      for (int j = 0; j <= last; ++j) {
        const Vector& x = trajectory.substates[static_cast<size_t>(i * trajectory.substeps + j)];
        ASSERT_TRUE(containsPoint(interval, x)) << "run " << run << ", i = " << i << ", sub-step " << j;
      }
    }
    ASSERT_TRUE(containsPoint(tube.time_point.back().project(0, nx) + maps.terminal_state * parameters,
                              trajectory.states.back()))
        << "run " << run;
  }
}

TEST(OutputFeedbackReach, PlatoonTrajectoriesStayInTheSuperposedSets) {
  const test::OutputFeedbackPlant p = test::platoon();
  for (int start : {0, 2}) expectTrajectoriesInside(p, p.model.system, p.model.disturbance, start, 4, 10);
}

TEST(OutputFeedbackReach, RandomPlantTrajectoriesStayInTheSuperposedSets) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(6);
  expectTrajectoriesInside(p, p.model.system, p.model.disturbance, 1, 5, 20);
}

}  // namespace
}  // namespace safeset
