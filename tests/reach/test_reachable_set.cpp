#include <gtest/gtest.h>

#include <random>

#include "reach/halfspaces.hpp"
#include "safeset/core/error.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/reach/simulation.hpp"
#include "safeset/sets/interval.hpp"
#include "reach/systems.hpp"

namespace safeset {
namespace {

Matrix randomMatrix(Index rows, Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Matrix m(rows, cols);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

std::vector<Vector> randomDirections(Index n, int count, std::mt19937_64& rng) {
  std::vector<Vector> dirs;
  for (int i = 0; i < count; ++i) dirs.push_back(randomMatrix(n, 1, rng).col(0).normalized());
  return dirs;
}

LinearSystem continuousDoubleIntegrator() { return test::doubleIntegratorCT(0.1); }

Zonotope box(const Vector& radius) { return Interval::symmetric(radius).toZonotope(); }

/// Direct recursion (3.5)/(3.8) with the full model at every step (no separation).
ReachSequence directRecursion(const SampledModel& model, const Matrix& K, const Zonotope& x0, int steps) {
  ReachSequence seq;
  Zonotope current = augmentWithFeedback(x0, K);
  for (int k = 0; k <= steps; ++k) {
    seq.time_point.push_back(current);
    if (k == steps) break;
    seq.time_interval.push_back(reachTimeInterval(model, current));
    current = augmentWithFeedback(reachTimePoint(model, current).project(0, model.nx()), K);
  }
  return seq;
}

TEST(ReachableSet, TimePointAndIntervalFormulas) {
  const SampledModel m = discretize(continuousDoubleIntegrator(), box(Vector::Constant(2, 0.1)));
  const Zonotope z0(Vector{{0.2, -0.1, 0.3}}, Matrix{{0.1, 0.02}, {0.0, 0.1}, {0.05, 0.0}});
  const Zonotope tp = reachTimePoint(m, z0);
  EXPECT_TRUE(tp.center().isApprox(m.exp_A_aug * z0.center() + m.W_aug.center(), 1e-15));
  EXPECT_EQ(tp.numGenerators(), z0.numGenerators() + m.W_aug.numGenerators());
  const Zonotope ti = reachTimeInterval(m, z0);
  // The interval set contains both end sets.
  std::mt19937_64 rng(3);
  for (const Vector& d : randomDirections(3, 50, rng)) {
    EXPECT_GE(ti.support(d), tp.support(d) - 1e-14);
    EXPECT_GE(ti.support(d), z0.support(d) - 1e-14);
  }
  EXPECT_THROW((void)reachTimePoint(m, Zonotope::origin(2)), Error);
  EXPECT_THROW((void)reachTimeInterval(m, Zonotope::origin(4)), Error);
  EXPECT_THROW((void)augmentWithFeedback(Zonotope::origin(2), Matrix::Zero(1, 3)), Error);
}

TEST(ReachableSet, SeparationMatchesDirectRecursion) {
  const LinearSystem s = continuousDoubleIntegrator();
  const SampledModel m = discretize(s, box(Vector::Constant(2, 0.1)));
  const Matrix K = dlqr(m.A_D, m.B_D, Matrix::Identity(2, 2), Matrix::Identity(1, 1));
  const Zonotope x0(Vector{{0.3, 0.1}}, Matrix{{0.2, 0.05}, {0.0, 0.1}});
  const int steps = 8;
  const ReachSequence sep = reachClosedLoop(m, K, x0, steps);
  const ReachSequence direct = directRecursion(m, K, x0, steps);
  ASSERT_EQ(sep.time_point.size(), static_cast<size_t>(steps + 1));
  ASSERT_EQ(sep.time_interval.size(), static_cast<size_t>(steps));
  std::mt19937_64 rng(5);
  const std::vector<Vector> dirs = randomDirections(3, 40, rng);
  for (int k = 0; k <= steps; ++k) {
    const size_t kk = static_cast<size_t>(k);
    // Theorem 3.6: equality at time points, enclosure over time intervals.
    for (const Vector& d : dirs) {
      EXPECT_NEAR(sep.time_point[kk].support(d), direct.time_point[kk].support(d), 1e-12);
      if (k < steps) {
        EXPECT_GE(sep.time_interval[kk].support(d), direct.time_interval[kk].support(d) - 1e-12);
      }
    }
  }
  // The disturbance part is the sequence from {0}.
  const ReachSequence dist = disturbanceReach(m, K, steps);
  EXPECT_EQ(dist.time_point[0].numGenerators(), 0);
  for (const Vector& d : dirs)
    EXPECT_NEAR(dist.time_point[3].support(d),
                directRecursion(m, K, Zonotope::origin(2), 3).time_point[3].support(d), 1e-14);
}

TEST(ReachableSet, GeneratorCapIsSound) {
  const SampledModel m = discretize(continuousDoubleIntegrator(), box(Vector::Constant(2, 0.1)));
  const Matrix K = dlqr(m.A_D, m.B_D, Matrix::Identity(2, 2), Matrix::Identity(1, 1));
  DisturbanceReachOptions capped;
  capped.max_generators = 6;
  const ReachSequence exact = disturbanceReach(m, K, 20);
  const ReachSequence reduced = disturbanceReach(m, K, 20, capped);
  std::mt19937_64 rng(9);
  const std::vector<Vector> dirs = randomDirections(3, 40, rng);
  for (size_t k = 0; k < exact.time_point.size(); ++k) {
    EXPECT_LE(reduced.time_point[k].numGenerators(), 6 + m.W_aug.numGenerators());
    for (const Vector& d : dirs) EXPECT_GE(reduced.time_point[k].support(d), exact.time_point[k].support(d) - 1e-14);
  }
  DisturbanceReachOptions bad;
  bad.max_generators = 1;
  EXPECT_THROW((void)disturbanceReach(m, K, 3, bad), Error);
  EXPECT_THROW((void)disturbanceReach(m, Matrix::Zero(2, 2), 3), Error);
  EXPECT_THROW((void)disturbanceReach(m, K, -1), Error);
}

TEST(ReachableSet, SingleStepsReproduceTheSequences) {
  const SampledModel m = discretize(continuousDoubleIntegrator(), box(Vector::Constant(2, 0.1)));
  const Matrix K{{-2.0, -2.5}};
  const Zonotope x0(Vector{{0.1, -0.2}}, Matrix{{0.3, 0.1}, {0.0, 0.2}});
  const int steps = 6;
  const DisturbanceReachOptions capped{4, ReductionMethod::Girard, {}};
  const ReachSequence d = disturbanceReach(m, K, steps, capped);
  const ReachSequence full = reachClosedLoop(m, K, x0, steps);
  Zonotope dist = Zonotope::origin(m.naug());
  Zonotope hom = augmentWithFeedback(x0, K);
  for (int k = 1; k <= steps; ++k) {
    dist = nextClosedLoopTimePoint(m, K, dist, true, capped);
    hom = nextClosedLoopTimePoint(m, K, hom, false);
    const size_t kk = static_cast<size_t>(k);
    EXPECT_EQ(dist.center(), d.time_point[kk].center());
    EXPECT_EQ(dist.generators(), d.time_point[kk].generators());
    EXPECT_LE(dist.numGenerators(), 4 + m.W_D().numGenerators());
    EXPECT_EQ(hom.numGenerators(), x0.numGenerators());
    const Zonotope exact = disturbanceReach(m, K, k).time_point[kk];
    EXPECT_TRUE((hom + exact).generators().isApprox(full.time_point[kk].generators(), 1e-14));
  }
  EXPECT_THROW((void)nextClosedLoopTimePoint(m, K, Zonotope::origin(2), true), Error);
  EXPECT_THROW((void)nextClosedLoopTimePoint(m, Matrix{{1.0}}, dist, true), Error);
  EXPECT_THROW((void)nextClosedLoopTimePoint(m, K, dist, true, {1, ReductionMethod::Girard, {}}), Error);
}

// Output feedback: u = K x̂ = K x − K ξ, ξ ∈ E, adds [{0}; −K E] to the input rows of every
// disturbance time point (t_0 included); without E nothing changes.
TEST(ReachableSet, EstimationErrorEntersTheInputRows) {
  const SampledModel m = discretize(continuousDoubleIntegrator(), box(Vector::Constant(2, 0.1)));
  const Matrix K{{-2.0, -2.5}};
  DisturbanceReachOptions options;
  options.estimation_error = box(Vector::Constant(2, 0.05));
  const ReachSequence with = disturbanceReach(m, K, 3, options);
  const ReachSequence without = disturbanceReach(m, K, 3);
  const Zonotope start = disturbanceStart(m, K, options);
  EXPECT_TRUE(start.generators().topRows(2).isZero(0.0));
  EXPECT_TRUE(start.generators().bottomRows(1) == Matrix(-K * options.estimation_error.generators()));
  EXPECT_EQ(with.time_point[0].generators(), start.generators());
  EXPECT_EQ(disturbanceStart(m, K).numGenerators(), 0);
  Zonotope expected = start;
  for (size_t k = 1; k < with.time_point.size(); ++k) {
    expected = nextClosedLoopTimePoint(m, K, expected, false) + m.W_aug.project(0, 2).stack(Zonotope(
                   Vector::Zero(1), K * m.W_aug.project(0, 2).generators())) +
               start;
    EXPECT_TRUE(with.time_point[k].generators().isApprox(expected.generators(), 1e-14)) << k;
    EXPECT_EQ(with.time_point[k].numGenerators(),
              without.time_point[k].numGenerators() + static_cast<Index>(k + 1) * 2);
  }
  options.estimation_error = box(Vector::Constant(3, 0.05));
  EXPECT_THROW((void)disturbanceReach(m, K, 3, options), Error);
}

// A set of estimates (InitialSetOf::Estimates, (4.6a)): x(t_0) = x̂(t_0) + e, so E enters the
// state rows at t_0 only; from t_1 on the recursion is the one of a set of states.
TEST(ReachableSet, EstimationErrorOfASetOfEstimatesEntersTheStateRowsAtTheStart) {
  const SampledModel m = discretize(continuousDoubleIntegrator(), box(Vector::Constant(2, 0.1)));
  const Matrix K{{-2.0, -2.5}};
  DisturbanceReachOptions options;
  options.estimation_error = box(Vector::Constant(2, 0.05));
  options.initial_set_of = InitialSetOf::Estimates;
  const Zonotope start = disturbanceStart(m, K, options);
  EXPECT_TRUE(start.generators().topRows(2) == options.estimation_error.generators());
  EXPECT_TRUE(start.generators().bottomRows(1).isZero(0.0));
  const ReachSequence seq = disturbanceReach(m, K, 3, options);
  EXPECT_EQ(seq.time_point[0].generators(), start.generators());
  Zonotope expected = start;
  for (size_t k = 1; k < seq.time_point.size(); ++k) {
    expected = nextClosedLoopTimePoint(m, K, expected, true, options);
    EXPECT_TRUE(seq.time_point[k].generators().isApprox(expected.generators(), 1e-14)) << k;
  }
  // t_1: [A_D B_D] [E; 0] ⊕ W_D, re-augmented with K x, plus the new [{0}; −K E].
  DisturbanceReachOptions states = options;
  states.initial_set_of = InitialSetOf::States;
  EXPECT_EQ(seq.time_point[1].numGenerators(), disturbanceReach(m, K, 1, states).time_point[1].numGenerators());
}

TEST(ReachableSet, DiscreteTimeModelIgnoresIntervals) {
  const LinearSystem s = test::doubleIntegratorDT();
  const SampledModel m = discretize(s, box(Vector::Constant(1, 0.1)));
  const Zonotope z0(Vector{{0.1, 0.2, 0.0}}, Matrix{{0.1}, {0.0}, {0.2}});
  const Zonotope ti = reachTimeInterval(m, z0);
  EXPECT_TRUE(ti.center().isApprox(z0.center(), 0.0));
  EXPECT_TRUE(ti.generators().isApprox(z0.generators(), 0.0));
  const Zonotope tp = reachTimePoint(m, z0);
  EXPECT_TRUE(tp.center().isApprox(Vector{{0.3, 0.2, 0.0}}, 1e-15));
}

// ---- soundness: reachable sets enclose exactly simulated trajectories -----------------------

struct SoundnessCase {
  LinearSystem system;
  Zonotope disturbance;
  Zonotope initial_state;
  int steps = 6;
  int trajectories = 12;
  int substeps = 25;
  Index max_generators = 0;
  double min_expected_gauge = 0.5;
  DiscretizationOptions discretization;
};

void expectEnclosesTrajectories(const SoundnessCase& c, std::uint64_t seed) {
  const SampledModel m = discretize(c.system, c.disturbance, c.discretization);
  const Index nx = m.nx();
  const Matrix K = dlqr(m.A_D, m.B_D, Matrix::Identity(nx, nx), Matrix::Identity(m.nu(), m.nu()));
  DisturbanceReachOptions options;
  options.max_generators = c.max_generators;
  const ReachSequence seq = reachClosedLoop(m, K, c.initial_state, c.steps, options);
  std::vector<test::ZonotopeHalfspaces> point_sets, interval_sets;
  for (const Zonotope& z : seq.time_point) point_sets.emplace_back(z.project(0, nx));
  if (m.continuous())
    for (const Zonotope& z : seq.time_interval) interval_sets.emplace_back(z.project(0, nx));

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const DisturbanceProfile profiles[] = {DisturbanceProfile::BangBang, DisturbanceProfile::RandomUniform,
                                         DisturbanceProfile::Constant};
  double max_gauge = 0.0;  // how close the simulated points come to the boundaries
  for (int t = 0; t < c.trajectories; ++t) {
    // Initial states: vertices (worst case) for even t, interior points otherwise.
    Vector lambda(c.initial_state.numGenerators());
    for (Index i = 0; i < lambda.size(); ++i)
      lambda(i) = t % 2 == 0 ? (unit(rng) < 0.0 ? -1.0 : 1.0) : unit(rng);
    SimulationOptions o;
    o.steps = c.steps;
    o.substeps = c.substeps;
    o.disturbance = profiles[t % 3];
    o.switch_probability = 0.1;
    o.seed = seed * 1000 + static_cast<std::uint64_t>(t);
    const Trajectory traj =
        simulateStateFeedback(c.system, c.disturbance, c.initial_state.pointAt(lambda), K, o);
    for (int k = 0; k <= c.steps; ++k) {
      const size_t kk = static_cast<size_t>(k);
      EXPECT_TRUE(point_sets[kk].contains(traj.states[kk])) << "time point k=" << k << " traj " << t;
      if (k > 0) max_gauge = std::max(max_gauge, point_sets[kk].gauge(traj.states[kk]));
      if (k < c.steps && m.continuous()) {
        // Every sub-step state in the closed interval [t_k, t_{k+1}].
        for (int j = 0; j <= traj.substeps; ++j)
          EXPECT_TRUE(interval_sets[kk].contains(traj.substates[kk * static_cast<size_t>(traj.substeps) +
                                                               static_cast<size_t>(j)]))
              << "interval k=" << k << " sub-step " << j << " traj " << t;
      }
    }
  }
  // Non-vacuous: the sets are not so large that every trajectory stays deep inside them.
  EXPECT_GT(max_gauge, c.min_expected_gauge);
}

TEST(ReachSoundness, ContinuousDoubleIntegrator) {
  SoundnessCase c;
  c.system = continuousDoubleIntegrator();
  c.disturbance = box(Vector::Constant(2, 0.1));
  c.initial_state = Zonotope(Vector{{0.5, -0.2}}, Matrix{{0.2, 0.1}, {0.0, 0.15}});
  c.steps = 8;
  expectEnclosesTrajectories(c, 1);
}

TEST(ReachSoundness, ContinuousUnstablePlantWithInputDisturbance) {
  SoundnessCase c;
  c.system.A = Matrix{{0.6, 1.0}, {-0.3, 0.4}};
  c.system.B = Matrix{{0.2}, {1.0}};
  c.system.E = Matrix{{1.0}, {0.5}};
  c.system.dt = 0.2;
  c.disturbance = Zonotope(Vector::Constant(1, 0.05), Matrix::Constant(1, 1, 0.2));  // 0 ∈ W, off-centre
  c.initial_state = box(Vector::Constant(2, 0.3));
  expectEnclosesTrajectories(c, 2);
}

TEST(ReachSoundness, ContinuousRandomSystems) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    const Index n = 3 + trial % 2, nu = 1 + trial % 2;
    SoundnessCase c;
    c.system.A = randomMatrix(n, n, rng) * 0.8;  // stable and unstable draws
    c.system.B = randomMatrix(n, nu, rng);
    c.system.E = Matrix::Identity(n, n);
    c.system.dt = 0.1;
    c.disturbance = Zonotope(Vector::Zero(n), 0.05 * randomMatrix(n, n, rng));
    c.initial_state = Zonotope(0.3 * randomMatrix(n, 1, rng).col(0), 0.2 * Matrix::Identity(n, n));
    c.steps = 4;
    c.trajectories = 6;
    c.substeps = 10;
    // Both keep the exact half-space test cheap and are sound (they only enlarge the sets).
    c.max_generators = n;
    c.discretization.negligible_generator_ratio = 1e-3;
    expectEnclosesTrajectories(c, 100 + static_cast<std::uint64_t>(trial));
  }
}

TEST(ReachSoundness, DiscreteTimeModels) {
  SoundnessCase c;
  c.system.time = TimeDomain::Discrete;
  c.system.A = Matrix{{1.0, 1.0}, {0.0, 1.0}};
  c.system.B = Matrix{{0.0}, {1.0}};
  c.system.E = Matrix{{1.0}, {1.0}};
  c.system.dt = 1.0;
  c.disturbance = box(Vector::Constant(1, 0.1));
  c.initial_state = box(Vector::Constant(2, 0.5));
  c.steps = 10;
  expectEnclosesTrajectories(c, 3);

  std::mt19937_64 rng(13);
  SoundnessCase r;
  r.system.time = TimeDomain::Discrete;
  r.system.A = randomMatrix(3, 3, rng) * 0.7;
  r.system.B = randomMatrix(3, 1, rng);
  r.system.E = randomMatrix(3, 2, rng);
  r.system.dt = 1.0;
  r.disturbance = Zonotope(Vector{{0.05, 0.0}}, 0.1 * Matrix::Identity(2, 2));
  r.initial_state = box(Vector::Constant(3, 0.2));
  r.steps = 5;
  expectEnclosesTrajectories(r, 4);
}

}  // namespace
}  // namespace safeset
