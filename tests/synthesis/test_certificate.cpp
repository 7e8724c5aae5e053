#include "safeset/synthesis/certificate.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <string>
#include <utility>

#include "safeset/core/error.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/containment_rows.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"
#include "synthesis/msd_chain.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

/// Alg. 3.1 for the CT double integrator (K = dlqr(I, 1)), computed once for all tests here.
const SafeSetProblem& doubleIntegratorProblem() {
  static const SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
  return problem;
}

const SafeSetResult& doubleIntegratorSafeSet() {
  static const SafeSetResult result = smallStateFeedback(doubleIntegratorProblem());
  return result;
}

bool holds(const SafeSetResult& r) { return certifySafeSet(doubleIntegratorProblem(), r).holds; }

TEST(Certificate, RecurrentSetOfAlg31Holds) {
  const SafeSetResult& r = doubleIntegratorSafeSet();
  const Certificate c = certifySafeSet(doubleIntegratorProblem(), r);
  EXPECT_TRUE(c.holds) << c.summary;
  EXPECT_GE(c.min_margin, 0.0);
  // safe set in X, k_r >= 1, k_Kx interval checks, the return check.
  EXPECT_EQ(c.checks.size(), static_cast<size_t>(r.return_step) + 3);
  for (const CertificateCheck& check : c.checks) EXPECT_TRUE(check.holds) << check.condition;
  EXPECT_NE(c.summary.find("checks hold"), std::string::npos);
}

TEST(Certificate, MarginsAreThoseOfTheControllerReachSets) {
  // The certificate evaluates (2.14) on the separated parts step by step; the margins must be
  // those of the sets controllerReach returns.
  const SafeSetProblem& problem = doubleIntegratorProblem();
  SafeSetResult r = doubleIntegratorSafeSet();
  r.controller.correction.assign(3, Zonotope(Vector::Constant(1, 0.05), Matrix::Constant(1, 2, 0.01)));
  r.return_step = 3;
  const Certificate c = certifySafeSet(problem, r, &doubleIntegratorSafeSet());
  const ReachSequence seq = controllerReach(problem, r, 3);
  Matrix H = Matrix::Zero(6, 3);
  H.topLeftCorner(4, 2) = problem.state_constraints.H();
  H.bottomRightCorner(2, 1) = problem.input_constraints.H();
  Vector h(6);
  h << problem.state_constraints.h(), problem.input_constraints.h();
  const HPolytope xu(H, h);
  for (int k = 0; k < 3; ++k) {
    const CertificateCheck& check = c.checks[static_cast<size_t>(1 + k)];
    EXPECT_EQ(check.condition, "R~([t_k, t_k+1)) in X x U k=" + std::to_string(k));
    EXPECT_NEAR(check.margin, containmentMargin(xu, seq.time_interval[static_cast<size_t>(k)]), 1e-13);
  }
}

TEST(Certificate, ShrunkenOrShiftedSetFails) {
  SafeSetResult shrunk = doubleIntegratorSafeSet();
  shrunk.safe_set = Zonotope(shrunk.safe_set.center(), 0.5 * shrunk.safe_set.generators());
  const Certificate c = certifySafeSet(doubleIntegratorProblem(), shrunk);
  EXPECT_FALSE(c.holds);
  EXPECT_LT(c.min_margin, 0.0);
  EXPECT_NE(c.summary.find("fail"), std::string::npos);

  SafeSetResult shifted = doubleIntegratorSafeSet();
  shifted.safe_set = shifted.safe_set + Vector{{0.3, 0.0}};
  EXPECT_FALSE(holds(shifted));

  SafeSetResult early = doubleIntegratorSafeSet();
  early.return_step = 1;
  EXPECT_FALSE(holds(early));
  early.return_step = 0;
  EXPECT_FALSE(holds(early));
}

TEST(Certificate, WrongGainFails) {
  SafeSetResult wrong = doubleIntegratorSafeSet();
  wrong.controller.K = 8.0 * wrong.controller.K;  // violates U
  EXPECT_FALSE(holds(wrong));
  wrong.controller.K = 0.2 * doubleIntegratorSafeSet().controller.K;  // too weak to return
  EXPECT_FALSE(holds(wrong));
}

TEST(Certificate, CorrectionSequenceIntoTheRecurrentSet) {
  const SafeSetProblem& problem = doubleIntegratorProblem();
  const SafeSetResult& recurrent = doubleIntegratorSafeSet();
  // S_Kx with a zero correction sequence of length k_Kx: (3.21) holds because S_Kx returns
  // into itself after k_Kx steps.
  SafeSetResult sequence = recurrent;
  const int L = recurrent.return_step;
  sequence.controller.correction.assign(static_cast<size_t>(L),
                                        Zonotope(Vector::Zero(1), Matrix::Zero(1, recurrent.safe_set.numGenerators())));
  sequence.return_step = L;
  const Certificate ok = certifySafeSet(problem, sequence, &recurrent);
  EXPECT_TRUE(ok.holds) << ok.summary;
  // Nested checks of the recurrent set are reported with a prefix.
  bool nested = false;
  for (const CertificateCheck& c : ok.checks) nested = nested || c.condition.rfind("recurrent: ", 0) == 0;
  EXPECT_TRUE(nested);

  // A correction that pushes the input (and then the state) outside the constraints.
  SafeSetResult pushed = sequence;
  pushed.controller.correction[2] = Zonotope(Vector::Constant(1, 0.9), Matrix::Zero(1, recurrent.safe_set.numGenerators()));
  const Certificate bad = certifySafeSet(problem, pushed, &recurrent);
  EXPECT_FALSE(bad.holds);
  EXPECT_NE(bad.summary.find("k=2"), std::string::npos) << bad.summary;

  EXPECT_EQ(test::codeOf([&] { (void)certifySafeSet(problem, sequence); }), ErrorCode::InvalidInput);
  SafeSetResult other_k = recurrent;
  other_k.controller.K *= 1.1;
  EXPECT_EQ(test::codeOf([&] { (void)certifySafeSet(problem, sequence, &other_k); }), ErrorCode::InvalidInput);
}

/// The disturbance feedback c_k + G_k [λ_x; λ_w] that reproduces u = K x(t_k) exactly: the
/// corrections are K times the state rows of the (3.11) sets.
SafeSetResult disturbanceFeedbackCopy(const SafeSetProblem& problem, const SafeSetResult& sf, int L) {
  SafeSetResult df = sf;
  df.controller.kind = ControllerKind::DisturbanceFeedback;
  df.controller.correction.clear();
  const Matrix& K = sf.controller.K;
  const Zonotope wx = sf.disturbance_set.project(0, problem.model.nx());
  const Matrix step = problem.model.exp_A_aug.topRows(problem.model.nx());
  Zonotope x = sf.safe_set;
  for (int k = 0; k < L; ++k) {
    df.controller.correction.push_back(K * x);
    const Zonotope aug = x.stack(K * x);
    Matrix g(x.dim(), x.numGenerators() + wx.numGenerators());
    g << step * aug.generators(), wx.generators();
    x = Zonotope(step * aug.center() + wx.center(), g);
  }
  return df;
}

TEST(Certificate, DisturbanceFeedbackReachMatchesStateFeedback) {
  const SafeSetProblem& problem = doubleIntegratorProblem();
  const SafeSetResult& sf = doubleIntegratorSafeSet();
  const int L = 5;
  const SafeSetResult df = disturbanceFeedbackCopy(problem, sf, L);
  const ReachSequence a = controllerReach(problem, sf, L);
  const ReachSequence b = controllerReach(problem, df, L);
  ASSERT_EQ(b.time_point.size(), static_cast<size_t>(L) + 1);
  ASSERT_EQ(b.time_interval.size(), static_cast<size_t>(L));
  EXPECT_EQ(b.time_point[3].numGenerators(), sf.safe_set.numGenerators() + 3 * sf.disturbance_set.numGenerators());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    const Vector d = Vector::NullaryExpr(problem.model.naug(), [&] { return normal(rng); });
    for (size_t k = 0; k <= static_cast<size_t>(L); ++k)
      EXPECT_NEAR(a.time_point[k].support(d), b.time_point[k].support(d), 1e-12 * (1.0 + d.norm()));
    // Time intervals: the separated sets of Theorem 3.6 only over-approximate.
    for (size_t k = 0; k < static_cast<size_t>(L); ++k)
      EXPECT_LE(b.time_interval[k].support(d), a.time_interval[k].support(d) + 1e-12 * (1.0 + d.norm()));
  }
  // Handing over to u = K x after the copy is the recurrent set itself.
  SafeSetResult df_full = disturbanceFeedbackCopy(problem, sf, sf.return_step);
  df_full.controller.after = AfterSequence::Restart;
  const Certificate c = certifySafeSet(problem, df_full);
  EXPECT_TRUE(c.holds) << c.summary;
  EXPECT_EQ(c.checks[1].condition, "W~ of the model in disturbance_set");

  // A disturbance set smaller than the model's cannot carry the λ_w of (2.24).
  SafeSetResult small_w = df_full;
  small_w.disturbance_set = 0.5 * small_w.disturbance_set;
  EXPECT_FALSE(certifySafeSet(problem, small_w).holds);
  // Restart needs k_r = L.
  SafeSetResult wrong_return = df_full;
  wrong_return.return_step = 1;
  EXPECT_FALSE(certifySafeSet(problem, wrong_return).holds);
}

TEST(Certificate, TerminalSetIsCertifiedRecursively) {
  const SafeSetProblem& problem = doubleIntegratorProblem();
  const SafeSetResult& sf = doubleIntegratorSafeSet();
  SafeSetResult into = disturbanceFeedbackCopy(problem, sf, sf.return_step);
  into.controller.after = AfterSequence::Terminal;
  into.controller.terminal = std::make_shared<SafeSetResult>(sf);
  const Certificate c = certifySafeSet(problem, into);
  EXPECT_TRUE(c.holds) << c.summary;
  // A terminal set that fails its own certificate makes the chain fail.
  SafeSetResult broken = sf;
  broken.controller.K *= 8.0;
  into.controller.terminal = std::make_shared<SafeSetResult>(broken);
  EXPECT_FALSE(certifySafeSet(problem, into).holds);
  into.controller.terminal = nullptr;
  EXPECT_EQ(test::codeOf([&] { (void)certifySafeSet(problem, into); }), ErrorCode::InvalidInput);
}

TEST(Certificate, InvalidInputs) {
  const SafeSetProblem& problem = doubleIntegratorProblem();
  SafeSetResult r = doubleIntegratorSafeSet();
  EXPECT_EQ(test::codeOf([&] { (void)controllerReach(problem, r, -1); }), ErrorCode::InvalidInput);
  SafeSetResult wrong_dim = r;
  wrong_dim.safe_set = Zonotope::origin(3);
  EXPECT_EQ(test::codeOf([&] { (void)certifySafeSet(problem, wrong_dim); }), ErrorCode::InvalidInput);
  SafeSetResult no_k = r;
  no_k.controller.K = Matrix();
  EXPECT_EQ(test::codeOf([&] { (void)certifySafeSet(problem, no_k); }), ErrorCode::InvalidInput);
  SafeSetResult bad_correction = r;
  bad_correction.controller.correction.push_back(Zonotope::origin(1));  // 0 generators, needs 2
  bad_correction.controller.after = AfterSequence::Restart;
  bad_correction.return_step = 1;
  EXPECT_EQ(test::codeOf([&] { (void)certifySafeSet(problem, bad_correction); }), ErrorCode::InvalidInput);
  SafeSetResult restart = r;
  restart.controller.after = AfterSequence::Restart;
  EXPECT_EQ(test::codeOf([&] { (void)controllerReach(problem, restart, 2); }), ErrorCode::InvalidInput);
}

TEST(Certificate, DiscreteTimeModelChecksTimePoints) {
  LinearSystem s = test::doubleIntegratorCT(0.1);
  SafeSetProblem ct = doubleIntegratorProblem();
  // The DT version of the sampled plant: constraints at sampling times only, so the Alg. 3.1
  // set of the CT plant (which satisfies the stronger interval conditions) is safe for it too.
  LinearSystem dt;
  dt.time = TimeDomain::Discrete;
  dt.A = ct.model.A_D;
  dt.B = ct.model.B_D;
  dt.E = Matrix::Identity(2, 2);
  dt.dt = s.dt;
  SafeSetProblem problem = ct;
  problem.model = discretize(dt, ct.model.W_D());
  SafeSetResult r = doubleIntegratorSafeSet();
  r.disturbance_set = problem.model.W_aug;
  const Certificate c = certifySafeSet(problem, r);
  EXPECT_TRUE(c.holds) << c.summary;
  EXPECT_NE(c.checks[2].condition.find("at t_k"), std::string::npos) << c.checks[2].condition;
}

TEST(Certificate, ProblemShapeChecksNameTheMethod) {
  const auto message = [](const SafeSetProblem& problem, const char* method, bool needs_K) {
    try {
      requireProblemShape(problem, method, needs_K);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const SafeSetProblem& good = doubleIntegratorProblem();
  EXPECT_EQ(message(good, "alg3.1", true), "no error");
  SafeSetProblem p = good;
  p.state_constraints = Interval::symmetric(Vector::Ones(3)).toPolytope();
  EXPECT_EQ(message(p, "alg3.2", false), "alg3.2: state constraints have dimension 3, expected n_x = 2");
  p = good;
  p.input_constraints = Interval::symmetric(Vector::Ones(2)).toPolytope();
  EXPECT_EQ(message(p, "cop3.15", false), "cop3.15: input constraints have dimension 2, expected n_u = 1");
  p = good;
  p.K = Matrix();
  EXPECT_EQ(message(p, "cop3.23", false), "no error");  // K unused
  EXPECT_EQ(message(p, "alg2.1", true), "alg2.1: K must be given as 1x2, got 0x0");
  p.state_constraints = Interval::symmetric(Vector::Ones(3)).toPolytope();
  EXPECT_EQ(message(p, "certifySafeSet", false),
            "certifySafeSet: state constraints have dimension 3, expected n_x = 2");
  EXPECT_NE(message(p, "x", false), "no error");
}

TEST(Certificate, ScalingPointIsGivenOrTheChebyshevCentre) {
  const HPolytope X = Interval(Vector::Constant(2, 0.0), Vector::Constant(2, 2.0)).toPolytope();
  EXPECT_LT((scalingPointIn(X, std::nullopt, "alg3.2") - Vector::Ones(2)).norm(), 1e-9);
  const Vector inside = Vector::Constant(2, 0.5);
  EXPECT_EQ(scalingPointIn(X, inside, "alg3.2"), inside);
  for (const auto& [point, text] : {std::pair{Vector(Vector::Constant(2, 3.0)), "cop3.15: scaling_point must lie in X"},
                                    std::pair{Vector(Vector::Ones(3)), "cop3.15: scaling_point must have n_x finite entries"}}) {
    try {
      (void)scalingPointIn(X, point, "cop3.15");
      ADD_FAILURE() << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
      EXPECT_STREQ(e.what(), text);
    }
  }
}

}  // namespace
}  // namespace safeset
