// Prop. 4.5's tightened rows and Prop. 4.4's terminal constraint with Γ* of (4.16): a random
// controllable plan that satisfies the online rows really gives containment of the whole
// output-feedback reachable set, re-checked with (2.14) and (2.15) directly.
#include <gtest/gtest.h>

#include <random>

#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/mpc/tightened_constraints.hpp"
#include "safeset/sets/containment.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

/// E(t_0..t_{2N}) by (4.3b): every start index k <= N and step i <= N stays in the transient
/// part, so the bound (1 + β*) E_∞ is never reached (set to E(t_{2N}) as a placeholder).
ErrorSets transientErrorSets(const LuenbergerObserver& observer, const Zonotope& initial_error, int horizon) {
  ErrorSets sets;
  sets.transient = errorSequence(observer, initial_error, 2 * horizon);
  sets.invariant = sets.transient.back();
  sets.bound = sets.transient.back();
  return sets;
}

struct Design {
  test::OutputFeedbackPlant plant;
  ControllableMaps maps;
  std::vector<UncontrollableTube> tubes;
  TightenedConstraints rows;
};

Design design(const test::OutputFeedbackPlant& plant, int N) {
  Design d{plant, controllableMaps(plant.model, plant.K, N), {}, {}};
  const LuenbergerObserver observer(plant.model, plant.output);
  const ErrorSets errors = transientErrorSets(observer, plant.initial_error, N);
  for (int k = 0; k <= N; ++k) d.tubes.push_back(uncontrollableReach(plant.model, plant.K, observer, errors, k, N));
  d.rows = tightenConstraints(d.maps, d.tubes, plant.state_constraints, plant.input_constraints);
  return d;
}

HPolytope stateInput(const test::OutputFeedbackPlant& p) {
  const Index nx = p.state_constraints.dim();
  const Index nu = p.input_constraints.dim();
  Matrix H = Matrix::Zero(p.state_constraints.numHalfspaces() + p.input_constraints.numHalfspaces(), nx + nu);
  H.topLeftCorner(p.state_constraints.numHalfspaces(), nx) = p.state_constraints.H();
  H.bottomRightCorner(p.input_constraints.numHalfspaces(), nu) = p.input_constraints.H();
  Vector h(H.rows());
  h << p.state_constraints.h(), p.input_constraints.h();
  return HPolytope(H, h);
}

/// Random plans scaled into the rows of start k (the rows are linear and hold at p = 0 when
/// the tightened sets contain the origin), then (2.14) on every full interval set.
void expectRowsImplyContainment(const Design& d, int k, int samples) {
  const HPolytope XU = stateInput(d.plant);
  std::mt19937 rng(5 + static_cast<unsigned>(k));
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  ASSERT_LE(d.rows.violation(k, 0, Vector::Zero(d.maps.numParameters())), 0.0);
  int tight = 0;
  for (int s = 0; s < samples; ++s) {
    Vector p(d.maps.numParameters());
    for (Index j = 0; j < p.size(); ++j) p(j) = 10.0 * uniform(rng);
    // Largest t with t p feasible for all steps (rows A p <= b with b >= 0 at p = 0).
    double t = 1.0;
    for (int i = 0; i < d.rows.horizon; ++i) {
      const Vector Ap = d.rows.coefficients[static_cast<size_t>(i)] * p;
      const Vector& b = d.rows.upper[static_cast<size_t>(k)][static_cast<size_t>(i)];
      for (Index r = 0; r < Ap.size(); ++r)
        if (Ap(r) > 0.0) t = std::min(t, b(r) / Ap(r));
    }
    p *= t;
    if (t < 1.0) ++tight;
    for (int i = 0; i < d.rows.horizon; ++i) {
      ASSERT_LE(d.rows.violation(k, i, p), 1e-9 * (1.0 + p.norm()));
      const Vector a = d.maps.time_point[static_cast<size_t>(i)] * p;
      ASSERT_TRUE((a.cwiseAbs().array() <= d.rows.center_bound.array() * (1.0 + 1e-9)).all());
      const Zonotope full =
          controllableTimeInterval(d.maps, a, a.cwiseAbs()) + d.tubes[static_cast<size_t>(k)].time_interval[static_cast<size_t>(i)];
      EXPECT_GE(containmentMargin(XU, full), -1e-9) << "k = " << k << ", i = " << i << ", sample " << s;
    }
  }
  EXPECT_GT(tight, 0);  // some samples were scaled onto the boundary of the rows
}

TEST(TightenedConstraints, PlatoonRowsImplyContainment) {
  const Design d = design(test::platoon(), 4);
  ASSERT_EQ(d.rows.coefficients.size(), 4u);
  ASSERT_EQ(d.rows.upper.size(), 5u);
  EXPECT_EQ(d.rows.coefficients[0].rows(), 2 * (18 + 6) + 2 * 12);
  for (int k : {0, 2, 4}) expectRowsImplyContainment(d, k, 30);
}

TEST(TightenedConstraints, PlatoonInitialStateHasAPlanWithinTheRows) {
  // Table 4.1's x(t_0) = x̂(t_0), c_u(t_0) = 0, N = 20: some c_u(t_1..t_19) satisfies the rows of
  // start index 0. With (4.6c)'s independent −K E(t_i) in the input rows (tightened by 4.7–5.9
  // of 8 at t_1) none did (docs/numerics.md §10.2, §10.7).
  const int N = 20;
  const Design d = design(test::platoon(), N);
  Vector x0(9);
  x0 << -9, 4, 7, 9, -4, 7, 3, 3, 0;
  const Index fixed = 9 + 3;
  const Index free = d.maps.numParameters() - fixed;
  Vector f = Vector::Zero(fixed);
  f.head(9) = x0;
  const Index per_step = d.rows.coefficients[0].rows();
  Matrix A(N * per_step, free);
  Vector b(N * per_step);
  for (int i = 0; i < N; ++i) {
    const Matrix& rows = d.rows.coefficients[static_cast<size_t>(i)];
    A.middleRows(i * per_step, per_step) = rows.rightCols(free);
    b.segment(i * per_step, per_step) = d.rows.upper[0][static_cast<size_t>(i)] - rows.leftCols(fixed) * f;
  }
  // Rows without a free variable (all of i = 0) are checks on the fixed data.
  for (Index r = 0; r < A.rows(); ++r) {
    if (A.row(r).isZero(0.0)) {
      EXPECT_GE(b(r), 0.0) << "fixed row " << r;
    }
  }
  EXPECT_FALSE(HPolytope(A, b).isEmpty());
}

TEST(TightenedConstraints, RandomPlantRowsImplyContainment) {
  const Design d = design(test::randomDetectablePlant(8), 3);
  for (int k = 0; k <= 3; ++k) expectRowsImplyContainment(d, k, 30);
}

TEST(TightenedConstraints, RowsAreTighterForLaterErrorSets) {
  // The platoon's E(t_k) shrinks with k, so the uncontrollable part does and the right-hand
  // sides grow.
  const Design d = design(test::platoon(), 3);
  EXPECT_TRUE((d.rows.upper[3][2].array() >= d.rows.upper[0][2].array() - 1e-12).all());
}

TEST(TightenedConstraints, BadInputIsRejected) {
  const Design d = design(test::randomDetectablePlant(8), 2);
  std::vector<UncontrollableTube> missing = d.tubes;
  missing.pop_back();
  EXPECT_EQ(codeOf([&] { (void)tightenConstraints(d.maps, missing, d.plant.state_constraints,
                                                  d.plant.input_constraints); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)tightenConstraints(d.maps, d.tubes, d.plant.input_constraints,
                                                  d.plant.input_constraints); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)d.rows.violation(0, 0, Vector::Zero(2)); }), ErrorCode::InvalidInput);
}

/// A terminal zonotope around the origin with random generators that contains the
/// uncontrollable parts at t_N comfortably.
Zonotope randomTerminalSet(Index n, Index generators, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Matrix G(n, generators);
  for (Index j = 0; j < generators; ++j)
    for (Index i = 0; i < n; ++i) G(i, j) = scale * uniform(rng);
  G.leftCols(n) += scale * Matrix::Identity(n, n);
  return Zonotope(Vector::Zero(n), G);
}

void expectTerminalBoxesGiveContainment(const Design& d, const Zonotope& terminal) {
  const TerminalConstraint tc = terminalConstraint(d.tubes, terminal);
  ASSERT_EQ(tc.gamma.size(), d.tubes.size());
  const Index nx = terminal.dim();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (size_t k = 0; k < d.tubes.size(); ++k) {
    EXPECT_LE(tc.gamma_norm[k], 1.0);
    EXPECT_TRUE((tc.gamma_bound[k].array() >= 0.0).all());
    const Zonotope uncontrollable = d.tubes[k].time_point.back().project(0, nx);
    for (int s = 0; s < 10; ++s) {
      // γ on the boundary of its box (the worst case), x̄(t_N) from (4.19a).
      Vector gamma(terminal.numGenerators());
      for (Index j = 0; j < gamma.size(); ++j) gamma(j) = (uniform(rng) < 0.0 ? -1.0 : 1.0) * tc.gamma_bound[k](j);
      const Vector nominal = terminal.center() - tc.uncontrollable_center[k] - terminal.generators() * gamma;
      ContainmentOptions options;
      options.minimize_scaling = false;
      const ZonotopeContainment c = containedIn(uncontrollable + nominal, terminal, options);
      EXPECT_TRUE(c.contained && !c.within_tolerance) << "k = " << k << ", sample " << s << ", scaling " << c.scaling;
    }
  }
}

TEST(TerminalConstraint, RandomPlantBoxesGiveContainment) {
  const Design d = design(test::randomDetectablePlant(8), 3);
  expectTerminalBoxesGiveContainment(d, randomTerminalSet(3, 6, 1.0, 1));
}

TEST(TerminalConstraint, PlatoonBoxesGiveContainment) {
  const Design d = design(test::platoon(), 3);
  expectTerminalBoxesGiveContainment(d, randomTerminalSet(9, 18, 3.0, 2));
}

TEST(TerminalConstraint, TooSmallTerminalSetIsInfeasible) {
  const Design d = design(test::randomDetectablePlant(8), 3);
  EXPECT_EQ(codeOf([&] { (void)terminalConstraint(d.tubes, randomTerminalSet(3, 6, 1e-4, 1)); }),
            ErrorCode::Infeasible);
}

}  // namespace
}  // namespace safeset
