// SafeSetControllerRuntime on hand-built results: the inputs of (3.4), (3.10) and the after
// rules, and the errors for states the guarantee excludes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "safeset/control/safe_set_controller.hpp"
#include "safeset/core/error.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

/// DT scalar plant x+ = 0.5 x + u + w, |w| <= 0.1.
SampledModel scalarModel() {
  LinearSystem s;
  s.time = TimeDomain::Discrete;
  s.A = Matrix{{0.5}};
  s.B = Matrix{{1.0}};
  s.E = Matrix{{1.0}};
  s.dt = 1.0;
  return discretize(s, Zonotope(Vector::Zero(1), Matrix{{0.1}}));
}

/// DT double integrator of Section 3.6.2: A = [[1, 1], [0, 1]], B = [0; 1], E = [1; 1], |w| <= 0.1.
SampledModel doubleIntegratorModel() {
  LinearSystem s;
  s.time = TimeDomain::Discrete;
  s.A = Matrix{{1.0, 1.0}, {0.0, 1.0}};
  s.B = Matrix{{0.0}, {1.0}};
  s.E = Matrix{{1.0}, {1.0}};
  s.dt = 1.0;
  return discretize(s, Zonotope(Vector::Zero(1), Matrix{{0.1}}));
}

/// S = [-1, 1] with u = K x, K = -0.25: x+ = 0.25 x + w ∈ [-0.35, 0.35] ⊆ S (certified by hand),
/// |u| <= 0.25.
SafeSetResult scalarRecurrent() {
  SafeSetResult r;
  r.method = "alg3.1";
  r.safe_set = Zonotope(Vector::Zero(1), Matrix{{1.0}});
  r.controller.kind = ControllerKind::StateFeedback;
  r.controller.K = Matrix{{-0.25}};
  r.controller.after = AfterSequence::StateFeedback;
  r.return_step = 1;
  return r;
}

TEST(SafeSetController, RecurrentStateFeedbackIsKx) {
  const SampledModel model = scalarModel();
  const SafeSetResult result = scalarRecurrent();
  SafeSetControllerRuntime runtime(model, result);
  runtime.reset(Vector::Constant(1, 0.8));
  EXPECT_DOUBLE_EQ(runtime.input(Vector::Constant(1, 0.8))(0), -0.2);
  EXPECT_DOUBLE_EQ(runtime.input(Vector::Constant(1, -0.4))(0), 0.1);
  EXPECT_EQ(runtime.stepInSequence(), 2);
  EXPECT_EQ(runtime.activeStage(), 0);
  // A copy carries the running state over and then evolves on its own.
  SafeSetControllerRuntime copy = runtime;
  (void)copy.input(Vector::Zero(1));
  EXPECT_EQ(copy.stepInSequence(), 3);
  EXPECT_EQ(runtime.stepInSequence(), 2);
}

TEST(SafeSetController, StateOutsideSafeSetOrNonFiniteIsInvalidInput) {
  const SampledModel model = scalarModel();
  const SafeSetResult result = scalarRecurrent();
  SafeSetControllerRuntime runtime(model, result);
  EXPECT_EQ(codeOf([&] { runtime.reset(Vector::Constant(1, 1.01)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { runtime.reset(Vector::Constant(1, std::numeric_limits<double>::quiet_NaN())); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { runtime.reset(Vector::Zero(2)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)runtime.input(Vector::Zero(1)); }), ErrorCode::InvalidInput);  // before reset
  // On the boundary (within the tolerance) is inside.
  runtime.reset(Vector::Constant(1, 1.0 + 1e-12));
  EXPECT_EQ(codeOf([&] { (void)runtime.input(Vector::Constant(1, std::numeric_limits<double>::infinity())); }),
            ErrorCode::InvalidInput);
}

TEST(SafeSetController, InconsistentResultsAreRejected) {
  const SampledModel model = scalarModel();
  SafeSetResult wrong_k = scalarRecurrent();
  wrong_k.controller.K = Matrix{{1.0, 2.0}};
  EXPECT_EQ(codeOf([&] { SafeSetControllerRuntime r(model, wrong_k); }), ErrorCode::InvalidInput);

  SafeSetResult restart_without_sequence = scalarRecurrent();
  restart_without_sequence.controller.after = AfterSequence::Restart;
  EXPECT_EQ(codeOf([&] { SafeSetControllerRuntime r(model, restart_without_sequence); }), ErrorCode::InvalidInput);

  SafeSetResult terminal_missing = scalarRecurrent();
  terminal_missing.controller.after = AfterSequence::Terminal;
  EXPECT_EQ(codeOf([&] { SafeSetControllerRuntime r(model, terminal_missing); }), ErrorCode::InvalidInput);

  SafeSetResult bad_correction = scalarRecurrent();
  bad_correction.controller.correction.push_back(Zonotope(Vector::Zero(1), Matrix::Zero(1, 2)));
  EXPECT_EQ(codeOf([&] { SafeSetControllerRuntime r(model, bad_correction); }), ErrorCode::InvalidInput);
}

TEST(SafeSetController, StateFeedbackCorrectionThenRestart) {
  // S = <0.1, 2> = [-1.9, 2.1]; one correction u = K x + c_0 + G_0 λ_{x,0}, then restart.
  const SampledModel model = scalarModel();
  SafeSetResult r;
  r.safe_set = Zonotope(Vector::Constant(1, 0.1), Matrix{{2.0}});
  r.controller.kind = ControllerKind::StateFeedback;
  r.controller.K = Matrix{{-0.5}};
  r.controller.correction.push_back(Zonotope(Vector::Constant(1, 0.05), Matrix{{0.2}}));
  r.controller.after = AfterSequence::Restart;
  r.return_step = 1;
  SafeSetControllerRuntime runtime(model, r);
  runtime.reset(Vector::Constant(1, 1.1));  // λ = (1.1 - 0.1) / 2 = 0.5
  EXPECT_NEAR(runtime.input(Vector::Constant(1, 1.1))(0), -0.55 + 0.05 + 0.1, 1e-15);
  // Restart at step 1: λ = (-0.9 - 0.1) / 2 = -0.5.
  EXPECT_NEAR(runtime.input(Vector::Constant(1, -0.9))(0), 0.45 + 0.05 - 0.1, 1e-15);
  EXPECT_EQ(runtime.stepInSequence(), 1);
  // A state outside S at a restart breaks the guarantee: NotCertified.
  EXPECT_EQ(codeOf([&] { (void)runtime.input(Vector::Constant(1, 2.5)); }), ErrorCode::NotCertified);
}

TEST(SafeSetController, GivenParameterVectorIsCheckedAndUsed) {
  // S = <0.1, 2> as above; λ_{x,0} = 0.5 is the parameter of x = 1.1 (e.g. from (5.10)).
  const SampledModel model = scalarModel();
  SafeSetResult r;
  r.safe_set = Zonotope(Vector::Constant(1, 0.1), Matrix{{2.0}});
  r.controller.kind = ControllerKind::StateFeedback;
  r.controller.K = Matrix{{-0.5}};
  r.controller.correction.push_back(Zonotope(Vector::Constant(1, 0.05), Matrix{{0.2}}));
  r.controller.after = AfterSequence::Restart;
  r.return_step = 1;
  SafeSetControllerRuntime runtime(model, r);
  runtime.reset(Vector::Constant(1, 1.1), Vector::Constant(1, 0.5));
  EXPECT_NEAR(runtime.input(Vector::Constant(1, 1.1))(0), -0.55 + 0.05 + 0.1, 1e-15);
  const Vector x = Vector::Constant(1, 1.1);
  EXPECT_EQ(codeOf([&] { runtime.reset(x, Vector::Constant(1, 0.4)); }), ErrorCode::InvalidInput);  // wrong λ
  EXPECT_EQ(codeOf([&] { runtime.reset(Vector::Constant(1, 2.5), Vector::Constant(1, 1.2)); }),
            ErrorCode::InvalidInput);  // |λ| > 1
  EXPECT_EQ(codeOf([&] { runtime.reset(x, Vector::Zero(2)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { runtime.reset(x, Vector::Constant(1, std::nan(""))); }), ErrorCode::InvalidInput);
}

TEST(SafeSetController, InfNormParameterOfANonSquareGeneratorMatrix) {
  // Z = <0, [[1, 0, 1], [0, 1, 1]]>: for x = (1, 1) the minimiser of ||λ||_inf is (0.5, 0.5, 0.5)
  // (unique), so u = c_0 + [0 0 1] λ = 0.3 + 0.5.
  LinearSystem s;
  s.time = TimeDomain::Discrete;
  s.A = Matrix::Identity(2, 2) * 0.5;
  s.B = Matrix{{1.0}, {0.0}};
  s.E = Matrix::Identity(2, 2);
  s.dt = 1.0;
  const SampledModel model = discretize(s, Zonotope(Vector::Zero(2), Matrix::Identity(2, 2) * 0.01));
  SafeSetResult r;
  r.safe_set = Zonotope(Vector::Zero(2), Matrix{{1.0, 0.0, 1.0}, {0.0, 1.0, 1.0}});
  r.controller.K = Matrix::Zero(1, 2);
  r.controller.correction.push_back(Zonotope(Vector::Constant(1, 0.3), Matrix{{0.0, 0.0, 1.0}}));
  r.controller.after = AfterSequence::Restart;
  SafeSetControllerRuntime runtime(model, r);
  const Vector x{{1.0, 1.0}};
  runtime.reset(x);
  EXPECT_NEAR(runtime.input(x)(0), 0.8, 1e-7);
  // (2, 2) is a vertex (λ = 1); (2.1, 2) is outside.
  runtime.reset(Vector{{2.0, 2.0}});
  EXPECT_EQ(codeOf([&] { runtime.reset(Vector{{2.1, 2.0}}); }), ErrorCode::InvalidInput);
  // Outside the affine hull of a degenerate set.
  SafeSetResult flat = r;
  flat.safe_set = Zonotope(Vector::Zero(2), Matrix{{1.0}, {1.0}});
  flat.controller.correction[0] = Zonotope(Vector::Constant(1, 0.3), Matrix{{1.0}});
  SafeSetControllerRuntime flat_runtime(model, flat);
  flat_runtime.reset(Vector{{0.5, 0.5}});
  EXPECT_EQ(codeOf([&] { flat_runtime.reset(Vector{{0.5, 0.4}}); }), ErrorCode::InvalidInput);
}

TEST(SafeSetController, DisturbanceFeedbackUsesMeasuredDisturbanceParameters) {
  const SampledModel model = doubleIntegratorModel();
  SafeSetResult r;
  r.safe_set = Zonotope(Vector::Zero(2), Matrix::Identity(2, 2));
  r.disturbance_set = model.W_aug;  // [E W; 0], one generator (0.1, 0.1, 0)
  ASSERT_EQ(r.disturbance_set.numGenerators(), 1);
  r.controller.kind = ControllerKind::DisturbanceFeedback;
  r.controller.correction.push_back(Zonotope(Vector::Constant(1, 0.1), Matrix{{0.2, -0.3}}));
  r.controller.correction.push_back(Zonotope(Vector::Constant(1, -0.1), Matrix{{0.5, 0.25, 2.0}}));
  r.controller.after = AfterSequence::Restart;
  r.return_step = 2;
  SafeSetControllerRuntime runtime(model, r);

  const Vector x0{{0.4, -0.2}};  // λ_{x,0} = x0
  runtime.reset(x0);
  const Vector u0 = runtime.input(x0);
  EXPECT_NEAR(u0(0), 0.1 + 0.2 * 0.4 - 0.3 * -0.2, 1e-12);
  const double w = 0.05;  // λ_{w,0} = 0.5
  const Vector x1 = model.A_D * x0 + model.B_D * u0 + Vector{{w, w}};
  const Vector u1 = runtime.input(x1);
  EXPECT_NEAR(u1(0), -0.1 + 0.5 * 0.4 + 0.25 * -0.2 + 2.0 * 0.5, 1e-7);

  // Restart at step 2 with a fresh λ_{x,0}.
  const Vector x2{{-0.5, 0.25}};
  EXPECT_NEAR(runtime.input(x2)(0), 0.1 + 0.2 * -0.5 - 0.3 * 0.25, 1e-12);
  EXPECT_EQ(runtime.stepInSequence(), 1);
  // A disturbance outside W~ (w = 0.2, λ = 2) is a broken guarantee.
  runtime.reset(x0);
  const Vector v0 = runtime.input(x0);
  const Vector bad = model.A_D * x0 + model.B_D * v0 + Vector{{0.2, 0.2}};
  EXPECT_EQ(codeOf([&] { (void)runtime.input(bad); }), ErrorCode::NotCertified);
}

TEST(SafeSetController, TerminalHandOver) {
  // Stage 0: S = [-2, 2] with one step of u = -0.5 x (zero correction), x+ = w ∈ [-0.1, 0.1],
  // then the recurrent scalar set [-1, 1] of u = -0.25 x.
  const SampledModel model = scalarModel();
  SafeSetResult r;
  r.safe_set = Zonotope(Vector::Zero(1), Matrix{{2.0}});
  r.controller.kind = ControllerKind::StateFeedback;
  r.controller.K = Matrix{{-0.5}};
  r.controller.correction.push_back(Zonotope(Vector::Zero(1), Matrix{{0.0}}));
  r.controller.after = AfterSequence::Terminal;
  r.controller.terminal = std::make_shared<SafeSetResult>(scalarRecurrent());
  r.return_step = 1;
  SafeSetControllerRuntime runtime(model, r);
  runtime.reset(Vector::Constant(1, 1.6));
  EXPECT_DOUBLE_EQ(runtime.input(Vector::Constant(1, 1.6))(0), -0.8);
  EXPECT_EQ(runtime.activeStage(), 0);
  EXPECT_DOUBLE_EQ(runtime.input(Vector::Constant(1, 0.4))(0), -0.1);  // terminal: K = -0.25
  EXPECT_EQ(runtime.activeStage(), 1);
  EXPECT_DOUBLE_EQ(runtime.input(Vector::Constant(1, 0.2))(0), -0.05);
  EXPECT_EQ(runtime.activeStage(), 1);

  // The state at the hand-over is outside the terminal set: NotCertified.
  runtime.reset(Vector::Constant(1, 1.6));
  (void)runtime.input(Vector::Constant(1, 1.6));
  EXPECT_EQ(codeOf([&] { (void)runtime.input(Vector::Constant(1, 1.5)); }), ErrorCode::NotCertified);
}

}  // namespace
}  // namespace safeset
