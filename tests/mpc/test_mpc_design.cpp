// designMpc: the collected offline design on a small random plant, and the errors it throws
// for the bad inputs of issue 13 (undetectable pair, noise or error set without 0, unstable L,
// infeasible pieces).
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>

#include "designs.hpp"
#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/mpc/mpc_design.hpp"
#include "safeset/reach/simulation.hpp"
#include "safeset/sets/containment.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;
using test::problemOf;
using test::quadrotorDesign;
using test::invalidInputMessage;

MpcProblem randomProblem() { return problemOf(test::randomDetectablePlant(3), 4); }

TEST(MpcDesign, CollectsTheOfflineDesign) {
  const MpcProblem problem = randomProblem();
  const MpcDesign d = designMpc(problem);
  EXPECT_EQ(d.horizon, 4);
  EXPECT_EQ(d.errors.horizon(), 4);
  EXPECT_TRUE(d.terminal.scaled.certificate.holds);
  EXPECT_EQ(d.maps.numParameters(), 3 + 4 * 1);
  EXPECT_EQ(d.constraints.upper.size(), 5u);
  EXPECT_EQ(d.terminal_constraint.gamma_bound.size(), 5u);
  ASSERT_EQ(d.radii.size(), 5u);
  EXPECT_EQ(d.radii[0].radius.size(), 5u);
  EXPECT_LT(d.observer().spectralRadius(), 1.0);
  // The zero plan from x̂ = 0 satisfies every tightened row (the sets contain the origin).
  for (int k = 0; k <= 4; ++k)
    for (int i = 0; i < 4; ++i) EXPECT_LE(d.constraints.violation(k, i, Vector::Zero(7)), 0.0);
  // A user gain is taken as given.
  MpcProblem with_gain = problem;
  with_gain.L = d.L;
  EXPECT_TRUE(designMpc(with_gain).L == d.L);
}

TEST(MpcDesign, QuadrotorDesign) {
  const MpcDesign& d = quadrotorDesign();
  EXPECT_TRUE(d.terminal.scaled.certificate.holds);
  for (int k = 0; k <= 20; ++k) EXPECT_LE(d.terminal_constraint.gamma_norm[static_cast<size_t>(k)], 1.0);
}

/// (4.19) for start k: ∃ γ, |γ_j| <= box_j, c_Z* − (c_R + x̄(t_N)) = G_Z* γ, i.e. x̄(t_N) lies in
/// <c_Z* − c_R, G_Z* diag(box)>.
bool terminalRowsHold(const MpcDesign& d, int k, const Vector& parameters) {
  const TerminalConstraint& tc = d.terminal_constraint;
  const size_t kk = static_cast<size_t>(k);
  const Zonotope allowed(tc.terminal_set.center() - tc.uncontrollable_center[kk],
                         tc.terminal_set.generators() * tc.gamma_bound[kk].asDiagonal());
  return containsPoint(allowed, d.maps.terminal_state * parameters);
}

/// The largest t in [0, 1] (by bisection for the terminal rows) with t p feasible for start 0.
Vector feasiblePlan(const MpcDesign& d, Vector p) {
  double t = 1.0;
  for (int i = 0; i < d.horizon; ++i) {
    const Vector Ap = d.constraints.coefficients[static_cast<size_t>(i)] * p;
    const Vector& b = d.constraints.upper[0][static_cast<size_t>(i)];
    for (Index r = 0; r < Ap.size(); ++r)
      if (Ap(r) > 0.0) t = std::min(t, b(r) / Ap(r));
  }
  double lower = 0.0;
  double upper = t;
  if (terminalRowsHold(d, 0, upper * p)) return upper * p;
  for (int b = 0; b < 30; ++b) {
    const double mid = 0.5 * (lower + upper);
    (terminalRowsHold(d, 0, mid * p) ? lower : upper) = mid;
  }
  return lower * p;
}

/// The true plant with the observer from x(t_0) = x̂ + ξ, ξ ∈ E(t_0): N steps of a feasible plan
/// u = K x̂ + c_u(t_i) (mode 1), then u = K x̂ (mode 2) for `tail` steps. Every sub-state in X,
/// every input in U, x(t_N) ∈ Z*(t_N), and x − x̂ ∈ E(t_k) at every step.
void expectFeasiblePlansAreSafe(const MpcDesign& d, const test::OutputFeedbackPlant& p, int runs, int tail) {
  const LuenbergerObserver observer = d.observer();
  const Index nx = d.model.nx();
  const Index nu = d.model.nu();
  const int N = d.horizon;
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Vector u_bound = d.constraints.center_bound.tail(nu);
  int on_boundary = 0;
  double scale_sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    const bool extreme = run % 2 == 1;
    Vector random(d.maps.numParameters());
    for (Index j = 0; j < random.size(); ++j) random(j) = uniform(rng);
    // x̂(t_0) a random point of Z*(t_N) (so that the terminal rows leave room), corrections
    // up to 20% of the input bound.
    random.head(nx) = test::randomPoint(d.terminal.scaled.safe_set, rng, extreme);
    for (int i = 0; i < N; ++i)
      random.segment(nx + i * nu, nu) = 0.2 * random.segment(nx + i * nu, nu).cwiseProduct(u_bound);
    const Vector plan = feasiblePlan(d, random);
    if (plan.norm() < random.norm()) ++on_boundary;
    scale_sum += plan.norm() / random.norm();
    Vector xhat = plan.head(nx);
    const Vector x0 = xhat + test::randomPoint(d.errors.at(0), rng, extreme);
    std::vector<Vector> estimates;
    const Controller controller = [&](Index i, const Vector& x) {
      estimates.push_back(xhat);
      Vector u = d.K * xhat;
      if (i < N) u += plan.segment(nx + i * nu, nu);
      const Vector y = d.output.C_D * x + test::randomPoint(d.output.V_D, rng, extreme);
      xhat = observer.update(xhat, u, y);
      return u;
    };
    SimulationOptions options;
    options.steps = N + tail;
    options.substeps = 5;
    options.seed = 1000 + static_cast<std::uint64_t>(run);
    options.disturbance = extreme ? DisturbanceProfile::BangBang : DisturbanceProfile::RandomUniform;
    const Trajectory t = simulate(d.model.system, d.model.disturbance, x0, controller, options);
    for (const Vector& x : t.substates)
      ASSERT_TRUE(p.state_constraints.contains(x, 1e-9)) << "run " << run << ": state outside X";
    for (const Vector& u : t.inputs) ASSERT_TRUE(p.input_constraints.contains(u, 1e-9)) << "run " << run;
    ASSERT_TRUE(containsPoint(d.terminal.scaled.safe_set, t.states[static_cast<size_t>(N)])) << "run " << run;
    for (size_t k = 0; k < estimates.size(); ++k)
      ASSERT_TRUE(containsPoint(d.errors.at(static_cast<int>(k)), t.states[k] - estimates[k])) << "run " << run;
  }
  EXPECT_GT(on_boundary, 0);  // some plans were scaled onto the boundary of the rows
  EXPECT_GT(scale_sum / runs, 0.05) << "the plans were scaled to almost nothing";
  std::cout << "feasible plans: mean scale " << scale_sum / runs << " of the random ones\n";
}

TEST(MpcDesign, FeasiblePlansAreSafeRandomPlant) {
  const MpcDesign d = designMpc(randomProblem());
  expectFeasiblePlansAreSafe(d, test::randomDetectablePlant(3), 20, 30);
}

TEST(MpcDesign, FeasiblePlansAreSafeQuadrotor) {
  expectFeasiblePlansAreSafe(quadrotorDesign(), test::quadrotor(), 10, 20);
}

TEST(MpcDesign, BadInputIsRejected) {
  const MpcProblem base = randomProblem();
  {
    MpcProblem p = base;
    p.output.C_D = Matrix::Zero(1, 3);  // nothing observed, ρ(A) = 1.1
    EXPECT_NE(invalidInputMessage([&] { (void)designMpc(p); }).find("not detectable"), std::string::npos);
  }
  {
    MpcProblem p = base;
    p.output.V_D = p.output.V_D + Vector::Constant(1, 0.02);
    EXPECT_NE(invalidInputMessage([&] { (void)designMpc(p); }).find("V_D"), std::string::npos);
  }
  {
    MpcProblem p = base;
    p.initial_error = p.initial_error + Vector::Constant(3, 0.2);
    EXPECT_NE(invalidInputMessage([&] { (void)designMpc(p); }).find("E(t_0)"), std::string::npos);
  }
  {
    MpcProblem p = base;
    p.L = Matrix::Zero(3, 1);
    EXPECT_NE(invalidInputMessage([&] { (void)designMpc(p); }).find("not Schur"), std::string::npos);
  }
  {
    MpcProblem p = base;
    p.horizon = 0;
    EXPECT_EQ(codeOf([&] { (void)designMpc(p); }), ErrorCode::InvalidInput);
  }
  {
    // E(t_0) larger than X: the uncontrollable part of start index 0 leaves nothing of X
    // (a long horizon lets E(t_N) decay, so that the terminal set exists).
    MpcProblem p = base;
    p.horizon = 30;
    p.initial_error = Interval::symmetric(Vector::Constant(3, 6.0)).toZonotope();
    try {
      (void)designMpc(p);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::Infeasible) << e.what();
    }
  }
}

}  // namespace
}  // namespace safeset
