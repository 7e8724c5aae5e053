// The online safety filter (Alg. 5.1) in closed loop with the 2-D mass-spring-damper of
// Sec. 5.5.1, here with the disturbance W_D = [-0.01, 0.01]^2 and the true model as the
// identified one (conformant by construction), under adversarial desired inputs.
#include "safeset/filter/safety_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include "safeset/core/error.hpp"
#include "safeset/filter/identification.hpp"
#include "safeset/opt/dense_qp.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

constexpr double kW = 0.01;  // true W_D = [-kW, kW]^2

const Matrix& plantA() {
  static const Matrix A{{1.0, 0.1}, {-0.3, 0.8}};
  return A;
}
const Matrix& plantB() {
  static const Matrix B{{0.0}, {0.1}};
  return B;
}

struct Example {
  SafeSetProblem problem;
  FilterDesign design;
};

// One design for all tests (the design is the slow part, test_filter_design tests it).
const Example& example() {
  static const std::unique_ptr<Example> e = [] {
    const Interval X(Vector{{-1.0, -0.4}}, Vector{{1.0, 1.0}});
    const Interval U(Vector{{-2.5}}, Vector{{2.5}});
    LinearSystem system{TimeDomain::Discrete, plantA(), plantB(), Matrix::Identity(2, 2), 0.1};
    auto out = std::make_unique<Example>();
    out->problem = SafeSetProblem{discretize(system, Interval::symmetric(Vector::Constant(2, kW)).toZonotope()),
                                  X.toPolytope(), U.toPolytope(), Matrix{{-4.12, -5.32}}, Zonotope()};
    FilterDesignOptions options;
    options.fixed_generators = halfCircleGenerators(20);
    options.max_steps = 15;
    out->design = designSafetyFilter(out->problem, options);
    return out;
  }();
  return *e;
}

struct RunTotals {
  int state_violations = 0;
  int input_violations = 0;
  SafetyFilterCounts counts;
};

// Closed loop on the true plant, w uniform in the true W_D; `desired(k, rng)` gives ũ(t_k).
template <class Desired>
RunTotals closedLoop(int runs, int steps, unsigned seed, Desired desired) {
  const Example& e = example();
  const HPolytope& X = e.problem.state_constraints;
  const HPolytope& U = e.problem.input_constraints;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RunTotals totals;
  for (int run = 0; run < runs; ++run) {
    SafetyFilter filter(e.problem, e.design);
    filter.reset(Vector::Zero(1));
    Vector x = Vector::Zero(2);
    for (int k = 0; k < steps; ++k) {
      const Vector u = filter.filter(x, desired(k + 1, rng));
      if (!U.contains(u, 1e-9)) ++totals.input_violations;
      const Vector w{{kW * unit(rng), kW * unit(rng)}};
      x = plantA() * x + plantB() * u + w;
      if (!X.contains(x, 1e-9)) ++totals.state_violations;
    }
    const SafetyFilterCounts& c = filter.counts();
    totals.counts.steps += c.steps;
    totals.counts.interventions += c.interventions;
    totals.counts.backup_steps += c.backup_steps;
    totals.counts.backup_starts += c.backup_starts;
    totals.counts.backup_fits += c.backup_fits;
    totals.counts.infeasible += c.infeasible;
    totals.counts.conformance_violations += c.conformance_violations;
  }
  return totals;
}

TEST(SafetyFilter, BangBangDesiredInputNeverLeavesX) {
  // ũ at the bounds of U with random signs: unsafe near the boundary of X.
  const RunTotals t = closedLoop(20, 150, 7, [](int, std::mt19937_64& rng) {
    return Vector::Constant(1, std::bernoulli_distribution(0.5)(rng) ? 2.5 : -2.5);
  });
  EXPECT_EQ(t.state_violations, 0);
  EXPECT_EQ(t.input_violations, 0);
  EXPECT_EQ(t.counts.conformance_violations, 0);
  EXPECT_EQ(t.counts.steps, 20 * 150);
  EXPECT_GT(t.counts.interventions, 0);
  EXPECT_EQ(t.counts.backup_fits, 0);  // every backup started from (5.10)
}

TEST(SafetyFilter, SlowMaximalInputIsModifiedBeforeX2LeavesX) {
  // ũ = 2.5 for 20 steps, then -2.5: drives x toward the corners of X.
  const RunTotals t = closedLoop(10, 200, 11, [](int k, std::mt19937_64&) {
    return Vector::Constant(1, (k / 20) % 2 == 0 ? 2.5 : -2.5);
  });
  EXPECT_EQ(t.state_violations, 0);
  EXPECT_EQ(t.input_violations, 0);
  EXPECT_GT(t.counts.interventions, 0);
}

TEST(SafetyFilter, SafeDesiredInputPassesUnchanged) {
  const Example& e = example();
  SafetyFilter filter(e.problem, e.design);
  filter.reset(Vector::Zero(1));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vector x = Vector::Zero(2);
  for (int k = 0; k < 100; ++k) {
    const Vector desired = Vector::Constant(1, 0.3 * std::sin(0.1 * (k + 1)));
    const SafetyFilterStep s = filter.step(x, desired);
    EXPECT_FALSE(s.intervened);
    EXPECT_FALSE(s.backup);
    EXPECT_TRUE(s.solved);
    EXPECT_TRUE(s.conformant);
    if (k > 0) {
      EXPECT_EQ(s.input(0), 0.3 * std::sin(0.1 * k));  // ũ(t_k), bit for bit
    }
    const Vector w{{kW * unit(rng), kW * unit(rng)}};
    x = plantA() * x + plantB() * s.input + w;
  }
  EXPECT_EQ(filter.counts().interventions, 0);
}

// The full (5.9) as the earlier versions posed it, an independent oracle: a DenseQp in
// v = [ū; vec Γ; γ; vec T; t] with (5.9e), (5.9f) as equality rows, |Γ| <= T, |γ| <= t, (5.9g)
// T 1 + t <= 1 − β, (5.9b) H_U ū <= h_U − β (1 + |h_U|), cost 0.5 ||ū − ũ||² + 0.5 ρ ||(Γ, γ, T, t)||².
// Returns ū*, or an empty vector if the QP is infeasible.
Vector fullProgramInput(const Example& e, const Vector& x, const Vector& u, const Vector& desired) {
  constexpr double rho = 1e-6, beta = 1e-9;
  const SampledModel& m = e.problem.model;
  const Zonotope& z = e.design.safe_set.safe_set;
  const Index nx = m.nx(), nu = m.nu(), p = z.numGenerators(), g = e.design.G_P.cols();
  const Index o_Gamma = nu, o_gamma = nu + p * g, o_T = o_gamma + p, o_t = o_T + p * g, nv = o_t + p;
  DenseQp qp;
  Vector diag = Vector::Constant(nv, rho);
  diag.head(nu).setOnes();
  qp.hessian = diag.asDiagonal();
  qp.gradient = Vector::Zero(nv);
  qp.gradient.head(nu) = -desired;
  qp.eq_matrix = Matrix::Zero(nx * g + nx, nv);
  qp.eq_rhs = Vector::Zero(nx * g + nx);
  for (Index j = 0; j < g; ++j) {
    qp.eq_matrix.block(j * nx, o_Gamma + j * p, nx, p) = z.generators();
    qp.eq_rhs.segment(j * nx, nx) = e.design.G_P.col(j);
  }
  qp.eq_matrix.block(nx * g, o_gamma, nx, p) = z.generators();
  qp.eq_matrix.block(nx * g, 0, nx, nu) = m.B_D;
  qp.eq_rhs.tail(nx) = z.center() - (m.A_D * m.A_D * x + m.A_D * m.B_D * u + e.design.c_P_offset);
  const HPolytope& U = e.problem.input_constraints;
  const Index n_abs = p * g + p, rows = 2 * n_abs + p + U.numHalfspaces();
  qp.ineq_matrix = Matrix::Zero(rows, nv);
  qp.ineq_lower = Vector::Constant(rows, -kInf);
  qp.ineq_upper = Vector::Constant(rows, kInf);
  for (Index a = 0; a < n_abs; ++a) {
    qp.ineq_matrix(2 * a, o_T + a) = 1.0;
    qp.ineq_matrix(2 * a, o_Gamma + a) = -1.0;
    qp.ineq_matrix(2 * a + 1, o_T + a) = 1.0;
    qp.ineq_matrix(2 * a + 1, o_Gamma + a) = 1.0;
    qp.ineq_lower[2 * a] = 0.0;
    qp.ineq_lower[2 * a + 1] = 0.0;
  }
  for (Index i = 0; i < p; ++i) {
    for (Index j = 0; j < g; ++j) qp.ineq_matrix(2 * n_abs + i, o_T + j * p + i) = 1.0;
    qp.ineq_matrix(2 * n_abs + i, o_t + i) = 1.0;
    qp.ineq_upper[2 * n_abs + i] = 1.0 - beta;
  }
  qp.ineq_matrix.bottomLeftCorner(U.numHalfspaces(), nu) = U.H();
  qp.ineq_upper.tail(U.numHalfspaces()) = U.h().array() - beta * (1.0 + U.h().array().abs());
  const DenseQpSolution solution = solveDenseQp(qp);
  if (solution.info.status != SolveStatus::Optimal) return Vector();
  return solution.x.head(nu);
}

// The filter's (5.9) (null-space form, (5.9g) as sign rows; and with the epigraph variables)
// against the full program above on random states of Z_x*(t_0), inputs u(t_k) ∈ U and desired
// inputs inside and outside U: the same feasibility and, where ũ is modified, the same
// ū*(t_{k+1}) to 1e-7 (where ũ passes unchanged, the oracle's projection is within its O(ρ) of ũ).
TEST(SafetyFilter, FilterProgramGivesTheInputOfTheFullProgram) {
  const Example& e = example();
  const SampledModel& m = e.problem.model;
  const Zonotope& z = e.design.safe_set.safe_set;
  SafetyFilterOptions epigraph;
  epigraph.max_sign_rows_per_generator = 0;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int feasible = 0, modified = 0;
  double max_difference = 0.0, max_epigraph_difference = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    Vector lambda(z.numGenerators());
    for (Index i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);
    const Vector x = z.center() + z.generators() * lambda;
    const Vector u{{2.5 * unit(rng)}};
    const Vector desired{{3.5 * unit(rng)}};
    SafetyFilter signs(e.problem, e.design), with_epigraph(e.problem, e.design, epigraph);
    const bool a = signs.adopt(1, x, u, desired);
    ASSERT_EQ(a, with_epigraph.adopt(1, x, u, desired)) << "trial " << trial;
    const Vector oracle = fullProgramInput(e, x, u, desired);
    ASSERT_EQ(a, oracle.size() > 0) << "trial " << trial;
    if (!a) continue;
    ++feasible;
    const Vector next = m.A_D * x + m.B_D * u;  // the input ū*(t_2) is applied at the next step
    const Vector ua = signs.step(next, desired).input;
    const Vector ub = with_epigraph.step(next, desired).input;
    max_epigraph_difference = std::max(max_epigraph_difference, (ua - ub).cwiseAbs().maxCoeff());
    if ((ua - desired).norm() > 1e-9) {
      ++modified;
      max_difference = std::max(max_difference, (ua - oracle).cwiseAbs().maxCoeff());
    } else {
      EXPECT_LE((oracle - desired).norm(), 1e-2) << "trial " << trial;
    }
  }
  EXPECT_LE(max_difference, 1e-7);
  EXPECT_LE(max_epigraph_difference, 1e-7);
  EXPECT_GE(feasible, 100);
  EXPECT_GE(modified, 50);  // the projection is exercised, not only ū = ũ
  std::ostringstream differences;
  differences << std::scientific << max_difference << " " << max_epigraph_difference << " (" << modified << " modified)";
  RecordProperty("max_differences", differences.str());
}

// A flat Z_x*(t_0) (G_x* without full row rank) keeps (5.9e, f) as equality rows: the full
// two-step parallelotope P cannot lie in it, so (5.9) is never accepted (sound, not a crash).
TEST(SafetyFilter, FlatSafeSetUsesTheEqualityFormAndAcceptsNothing) {
  const Example& e = example();
  FilterDesign flat = e.design;
  Matrix generators = flat.safe_set.safe_set.generators();
  generators.row(1).setZero();
  flat.safe_set.safe_set = Zonotope(flat.safe_set.safe_set.center(), generators);
  ASSERT_GT(flat.G_P.cwiseAbs().maxCoeff(), 0.0);
  SafetyFilter filter(e.problem, flat);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vector lambda(generators.cols());
    for (Index i = 0; i < lambda.size(); ++i) lambda[i] = 0.5 * unit(rng);
    const Vector x = flat.safe_set.safe_set.center() + generators * lambda;
    EXPECT_FALSE(filter.adopt(1, x, Vector{{2.5 * unit(rng)}}, Vector{{2.5 * unit(rng)}}));
  }
}

TEST(SafetyFilter, NonConformantSampleIsReported) {
  const Example& e = example();
  SafetyFilter filter(e.problem, e.design);
  filter.reset(Vector::Zero(1));
  Vector x = Vector::Zero(2);
  const Vector u = filter.filter(x, Vector::Zero(1));
  const Vector w{{0.0, 3.0 * kW}};  // outside W_D
  x = plantA() * x + plantB() * u + w;
  const SafetyFilterStep s = filter.step(x, Vector::Zero(1));
  EXPECT_FALSE(s.conformant);
  EXPECT_NEAR(s.conformance_scaling, 3.0, 1e-9);
  ASSERT_EQ(filter.violations().size(), 1U);
  EXPECT_EQ(filter.violations()[0].step, 1);
  EXPECT_LT((filter.violations()[0].residual - w).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(filter.counts().conformance_violations, 1);
}

// Outside the hypotheses of Thm. 5.6: u(t_0) = 2.5 drives x(t_1) out of X.
TEST(SafetyFilter, InitialStateAndInputMustSatisfyTheorem56) {
  const Example& e = example();
  SafetyFilter filter(e.problem, e.design);
  filter.reset(Vector::Constant(1, 2.5));
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector{{0.0, 0.99}}, Vector::Zero(1)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector{{0.99, 0.99}}, Vector::Zero(1)); }), ErrorCode::InvalidInput);
}

// A disturbance far outside W_D puts x(t_1) where x_1 must leave X: (5.9) at k = 1 is
// infeasible, (5.10) at k = 2 is rejected (x(t_2) is not in P(t_2)), and the (2.1) fit finds
// x(t_2) outside Z_x*(t_0): NotCertified, never an input that pretends to be safe.
TEST(SafetyFilter, BackupAfterANonConformantJumpIsNotCertified) {
  const Example& e = example();
  SafetyFilter filter(e.problem, e.design);
  filter.reset(Vector::Zero(1));
  const SafetyFilterStep s0 = filter.step(Vector::Zero(2), Vector::Zero(1));
  EXPECT_TRUE(s0.solved);
  const Vector x1{{0.95, 0.95}};  // jumped there from 0
  const SafetyFilterStep s1 = filter.step(x1, Vector::Zero(1));
  EXPECT_FALSE(s1.conformant);
  EXPECT_FALSE(s1.backup);
  EXPECT_FALSE(s1.solved);
  const Vector x2 = plantA() * x1 + plantB() * s1.input;
  EXPECT_EQ(codeOf([&] { (void)filter.step(x2, Vector::Zero(1)); }), ErrorCode::NotCertified);
  EXPECT_EQ(filter.counts().backup_fits, 1);
}

// Sec. 5.5.1 as in the dissertation: W_D = {0}, the model identified by (5.6) from 600 uniform
// samples, x(t_0) = [-0.7, 1 - 1e-5] (see below), u(t_0) = -0.2, ũ(t_k) = 2 sin(0.01πk) + 0.5 sin(0.12πk), k <= 200.
// Fig. 5.3a: the filter modifies ũ at most in the first two steps. The k_{x,0} search runs to 50
// as in the example (it stops at 29, 3 of the 20 directions kept).
TEST(SafetyFilter, MassSpringDamperOfSection551) {
  const Interval X(Vector{{-1.0, -0.4}}, Vector{{1.0, 1.0}});
  const Interval U(Vector{{-2.5}}, Vector{{2.5}});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  TransitionData data{Matrix(2, 600), Matrix(1, 600), Matrix(2, 600)};
  for (Index k = 0; k < 600; ++k) {
    for (Index i = 0; i < 2; ++i) data.x(i, k) = X.lower()[i] + (X.upper()[i] - X.lower()[i]) * unit(rng);
    data.u(0, k) = -2.5 + 5.0 * unit(rng);
    data.x_next.col(k) = plantA() * data.x.col(k) + plantB() * data.u.col(k);
  }
  IdentificationOptions identification;
  identification.method = IdentificationMethod::Box;
  const IdentifiedModel m = identifyModel(data, identification);
  LinearSystem system{TimeDomain::Discrete, m.A_D, m.B_D, Matrix::Identity(2, 2), 0.1};
  const SafeSetProblem problem{discretize(system, m.W), X.toPolytope(), U.toPolytope(), Matrix{{-4.12, -5.32}},
                               Zonotope()};
  FilterDesignOptions options;
  options.fixed_generators = halfCircleGenerators(20);
  options.max_steps = 50;
  const FilterDesign design = designSafetyFilter(problem, options);
  SafetyFilter filter(problem, design);
  filter.reset(Vector::Constant(1, -0.2));
  // x(t_0) = [-0.7, 1] itself is 3e-6 outside this Z_x*(t_0) (the synthesis backoff at the
  // bound x_2 = 1 of X), which step() refuses (Thm. 5.6); start just below it.
  EXPECT_EQ(codeOf([&] { (void)SafetyFilter(filter).step(Vector{{-0.7, 1.0}}, Vector::Zero(1)); }),
            ErrorCode::InvalidInput);
  Vector x{{-0.7, 1.0 - 1e-5}};
  int last_intervention = -1;
  for (int k = 0; k <= 200; ++k) {
    const double t = k + 1;
    const Vector desired = Vector::Constant(1, 2.0 * std::sin(0.01 * M_PI * t) + 0.5 * std::sin(0.12 * M_PI * t));
    const SafetyFilterStep s = filter.step(x, desired);
    if (s.intervened) last_intervention = k;
    EXPECT_TRUE(U.contains(s.input, 1e-9));
    x = plantA() * x + plantB() * s.input;
    EXPECT_TRUE(X.toPolytope().contains(x, 1e-9)) << "step " << k;
  }
  EXPECT_EQ(filter.counts().conformance_violations, 0);
  EXPECT_EQ(filter.counts().backup_steps, 0);
  // Measured: no intervention at all (ũ(t_1) = 0.25 keeps x_2 <= 1); the dissertation's run
  // modifies the first two inputs.
  EXPECT_LE(filter.counts().interventions, 2);
  EXPECT_LE(last_intervention, 1);
}

TEST(SafetyFilter, BadInputIsInvalidInput) {
  const Example& e = example();
  SafetyFilter filter(e.problem, e.design);
  const double nan = std::nan("");
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector::Zero(2), Vector::Zero(1)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { filter.reset(Vector::Constant(1, 3.0)); }), ErrorCode::InvalidInput);  // not in U
  EXPECT_EQ(codeOf([&] { filter.reset(Vector::Zero(2)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { filter.reset(Vector::Constant(1, nan)); }), ErrorCode::InvalidInput);
  filter.reset(Vector::Zero(1));
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector::Zero(3), Vector::Zero(1)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector::Zero(2), Vector::Zero(2)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector{{nan, 0.0}}, Vector::Zero(1)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)filter.step(Vector::Zero(2), Vector::Constant(1, nan)); }), ErrorCode::InvalidInput);
  SafetyFilterOptions bad;
  bad.backoff = -1.0;
  EXPECT_EQ(codeOf([&] { SafetyFilter f(e.problem, e.design, bad); }), ErrorCode::InvalidInput);
  FilterDesign wrong = e.design;
  wrong.G_P = Matrix::Identity(3, 3);
  EXPECT_EQ(codeOf([&] { SafetyFilter f(e.problem, wrong); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
