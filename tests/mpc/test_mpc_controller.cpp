// The online controller (Alg. 4.1): closed loops of the true plant (exact CT sub-steps) on the
// quadrotor of Sec. 4.5.2 and a random DT plant, with random uniform and bang-bang disturbances
// and noise; forced fallbacks (expired deadlines, an always infeasible contraction); the QP of
// one step against Clp's QP solver as an oracle; bad input.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <random>

#include "designs.hpp"
#include "opt/ipopt_qp_oracle.hpp"
#include "opt/qp_oracles.hpp"
#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/mpc/mpc_controller.hpp"
#include "safeset/mpc/mpc_simulation.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

const MpcDesign& randomDesign() {
  static const MpcDesign design = designMpc(test::problemOf(test::randomDetectablePlant(3), 6));
  return design;
}

int count(const MpcRunResult& r, MpcPlanSource s) { return r.sources[static_cast<size_t>(s)]; }

/// A random x(t_0) with x̂(t_0) feasible: a point of the terminal set scaled by `scale`.
Vector randomStart(const MpcDesign& d, std::mt19937& rng, double scale) {
  return scale * test::randomPoint(d.terminal.scaled.safe_set, rng, false);
}

struct Totals {
  int runs = 0, violations = 0, switched = 0, optimized = 0, fallbacks = 0, deadline = 0, terminal = 0;
};

Totals runMany(const MpcDesign& d, const MpcControllerOptions& options, int runs, int steps, double scale,
               const std::vector<int>& overrun_steps = {}) {
  MpcController controller(d, options);
  std::mt19937 rng(7);
  Totals t;
  for (int run = 0; run < runs; ++run) {
    MpcRunOptions o;
    o.steps = steps;
    o.seed = 100 + static_cast<std::uint64_t>(run);
    o.profile = run % 2 == 0 ? DisturbanceProfile::RandomUniform : DisturbanceProfile::BangBang;
    o.overrun_steps = overrun_steps;
    const MpcRunResult r = simulateMpcRun(controller, randomStart(d, rng, scale), o);
    ++t.runs;
    t.violations += r.violations();
    EXPECT_EQ(r.violations(), 0) << "run " << run << ": state " << r.state_violations << ", input "
                                 << r.input_violations << ", error " << r.error_violations;
    if (r.switch_step >= 0) ++t.switched;
    t.optimized += count(r, MpcPlanSource::Optimized);
    t.fallbacks += count(r, MpcPlanSource::Infeasible) + count(r, MpcPlanSource::CheckFailed) +
                   count(r, MpcPlanSource::DeadlineMissed);
    t.deadline += count(r, MpcPlanSource::DeadlineMissed);
    t.terminal += count(r, MpcPlanSource::Terminal);
    // Mode 2 starts only after N − 1 fallbacks in a row (the shifted plan is used up).
    if (r.switch_step >= 0) {
      const int N = d.horizon;
      EXPECT_GE(r.switch_step, N);
      for (int k = r.switch_step - N + 1; k < r.switch_step; ++k)
        EXPECT_NE(r.steps[static_cast<size_t>(k)].source, MpcPlanSource::Optimized) << "run " << run << " k " << k;
    }
  }
  std::cout << t.runs << " runs: " << t.optimized << " optimized, " << t.fallbacks << " fallback (" << t.deadline
            << " deadline) steps, " << t.switched << " switched to mode 2, " << t.terminal << " mode-2 steps\n";
  return t;
}

TEST(MpcController, ClosedLoopRandomPlantIsSafeAndSwitches) {
  const Totals t = runMany(randomDesign(), {}, 20, 40, 0.8);
  EXPECT_EQ(t.violations, 0);
  EXPECT_GT(t.optimized, 0);
  EXPECT_GT(t.fallbacks, 0);  // the contraction (4.11) ends the optimized phase
  EXPECT_EQ(t.switched, t.runs);
  EXPECT_GT(t.terminal, 0);
}

TEST(MpcController, ClosedLoopQuadrotorIsSafe) {
  const Totals t = runMany(test::quadrotorDesign(), {}, 4, 110, 0.9);
  EXPECT_EQ(t.violations, 0);
  EXPECT_GT(t.optimized, 0);
  EXPECT_GT(t.switched, 0);
}

TEST(MpcController, ForcedDeadlineOverrunsAreSafe) {
  const Totals t = runMany(test::quadrotorDesign(), {}, 4, 40, 0.9, {1, 2, 5, 6, 7, 8, 9});
  EXPECT_EQ(t.violations, 0);
  EXPECT_GE(t.deadline, 4 * 7);
  const Totals r = runMany(randomDesign(), {}, 10, 30, 0.8, {1, 3, 4});
  EXPECT_EQ(r.violations, 0);
  EXPECT_GE(r.deadline, 10 * 3);
}

TEST(MpcController, InfeasibleQpsRunTheShiftedPlanThenMode2) {
  // α = 100 makes every contraction row (4.11) infeasible: the initial plan runs to its end.
  MpcControllerOptions options;
  options.alpha = 100.0;
  const MpcDesign& d = test::quadrotorDesign();
  MpcController controller(d, options);
  std::mt19937 rng(3);
  MpcRunOptions o;
  o.steps = 40;
  o.profile = DisturbanceProfile::BangBang;
  const MpcRunResult r = simulateMpcRun(controller, randomStart(d, rng, 0.5), o);
  EXPECT_EQ(r.violations(), 0);
  EXPECT_EQ(r.switch_step, d.horizon);
  EXPECT_EQ(count(r, MpcPlanSource::Optimized), 0);
  EXPECT_EQ(count(r, MpcPlanSource::Infeasible) + count(r, MpcPlanSource::CheckFailed), d.horizon - 1);
  EXPECT_EQ(count(r, MpcPlanSource::Terminal), 40 - d.horizon);
}

// The QP of (4.13) is checked by its KKT conditions on the caller's data (a proof of optimality
// for a strictly convex QP) on the quadrotor, and against Ipopt (an independent interior point
// method) on the random plant's smaller instances (Ipopt needed 40 s per quadrotor QP). Clp's
// QP solver is no oracle here: it returned objectives off by up to 25 (49.6 vs -1.09 at k = 0)
// on the quadrotor's QPs while the KKT residuals of the dense QP's answers were 1e-15.
TEST(MpcController, QpIsOptimalAndWarmStartAgrees) {
  const MpcDesign& d = test::quadrotorDesign();
  MpcControllerOptions cold_options;
  cold_options.warm_start = false;
  MpcController warm(d), cold(d, cold_options);
  std::mt19937 rng(11);
  const Vector x0 = randomStart(d, rng, 0.9);
  warm.reset(x0);
  cold.reset(x0);
  std::cout << "QP: " << warm.qpSize().variables << " variables, " << warm.qpSize().inequalities << " rows, "
            << warm.qpSize().equalities << " equalities, " << warm.qpSize().fixed_rows << " fixed rows\n";
  int warm_iterations = 0, cold_iterations = 0, compared = 0;
  for (int k = 0; k < 6; ++k) {
    const Vector y = d.output.C_D * warm.estimate();  // the plan's own prediction, no noise
    const Vector uw = warm.step(y);
    const Vector uc = cold.step(y);
    EXPECT_LE((uw - uc).cwiseAbs().maxCoeff(), 1e-6) << "k " << k;
    if (warm.lastStep().source != MpcPlanSource::Optimized) continue;
    warm_iterations += warm.lastStep().qp_iterations;
    cold_iterations += cold.lastStep().qp_iterations;
    test::expectKkt(warm.lastQp(), warm.lastQpSolution(), 1e-9);
    ++compared;
  }
  EXPECT_GT(compared, 0);
  std::cout << "iterations over " << compared << " QPs: warm " << warm_iterations << ", cold " << cold_iterations
            << "\n";
  EXPECT_LE(warm_iterations, cold_iterations);
}

TEST(MpcController, RelaxationFirstThenTheFullQpWhereTheContractionBinds) {
  // Along closed loops of the sampled quadrotor: steps whose relaxation (no τ, epigraph rows,
  // (4.11)) was accepted, and steps where (4.11) bound and the full QP was solved and accepted;
  // both answers optimal for the QP solved (KKT), the full one with (4.11) active or not.
  const MpcDesign& d = test::quadrotorDesign();
  MpcController controller(d);
  const Index full_size = controller.qpSize().variables;
  const Index relaxed_size = full_size - (d.horizon - 1);
  const Zonotope W = d.model.W_aug.project(0, d.model.nx());
  std::mt19937 rng(1);
  int relaxed = 0, full = 0;
  for (int run = 0; run < 2; ++run) {
    Vector x = randomStart(d, rng, 0.9);
    controller.reset(x - test::randomPoint(d.errors.at(0), rng, false));
    for (int k = 0; k < 80 && !controller.terminalMode(); ++k) {
      const Vector u = controller.step(d.output.C_D * x + test::randomPoint(d.output.V_D, rng, false));
      if (controller.lastStep().source == MpcPlanSource::Optimized) {
        const DenseQp qp = controller.lastQp();
        test::expectKkt(qp, controller.lastQpSolution(), 1e-9);
        if (qp.gradient.size() == relaxed_size) ++relaxed;
        if (qp.gradient.size() == full_size) ++full;
      }
      x = d.model.A_D * x + d.model.B_D * u + test::randomPoint(W, rng, false);
    }
  }
  std::cout << "accepted: " << relaxed << " relaxations, " << full << " full QPs\n";
  EXPECT_GT(relaxed, 0);
  EXPECT_GT(full, 0);
}

TEST(MpcController, StoredCertificatesDecideAsTheSolverWould) {
  // Two controllers in lockstep on the same measurements along closed loops of the random
  // plant (whose infeasible QPs come in chains), with and without the stored Farkas
  // certificates: the same plan source and
  // input at every step; where a certificate decided, the other controller's QP was infeasible
  // (by DenseQp and by Clp's dual simplex on its constraints).
  const MpcDesign& d = randomDesign();
  MpcControllerOptions without_options;
  without_options.certificates = false;
  MpcController with(d), without(d, without_options);
  const Zonotope W = d.model.W_aug.project(0, d.model.nx());
  std::mt19937 rng(5);
  int claims = 0, infeasible = 0, clp_checked = 0;
  for (int run = 0; run < 20; ++run) {
    Vector x = randomStart(d, rng, 0.9);
    const Vector estimate = x - test::randomPoint(d.errors.at(0), rng, run % 2 == 1);
    with.reset(estimate);
    without.reset(estimate);
    for (int k = 0; k < 100 && !with.terminalMode(); ++k) {
      const Vector y = d.output.C_D * x + test::randomPoint(d.output.V_D, rng, run % 2 == 1);
      const Vector u = with.step(y);
      const Vector v = without.step(y);
      ASSERT_EQ(with.lastStep().source, without.lastStep().source) << "run " << run << " k " << k;
      ASSERT_LE((u - v).cwiseAbs().maxCoeff(), 1e-9) << "run " << run << " k " << k;
      EXPECT_FALSE(without.lastStep().certificate);
      if (without.lastStep().source == MpcPlanSource::Infeasible) ++infeasible;
      if (with.lastStep().certificate) {
        ++claims;
        EXPECT_EQ(with.lastStep().qp_iterations, 0);
        const DenseQpSolution& s = without.lastQpSolution();
        if (without.lastStep().qp_iterations > 0) {  // not the (4.11) floor shortcut
          EXPECT_EQ(s.info.status, SolveStatus::Infeasible);
          if (clp_checked < 10) {
            EXPECT_TRUE(test::clpProvesInfeasible(without.lastQp())) << "run " << run << " k " << k;
            ++clp_checked;
          }
        }
      }
      x = d.model.A_D * x + d.model.B_D * u + test::randomPoint(W, rng, run % 2 == 1);
    }
  }
  std::cout << claims << " of " << infeasible << " infeasible QPs decided by a stored certificate (" << clp_checked
            << " confirmed by Clp)\n";
  EXPECT_GT(claims, 0);
}

TEST(MpcController, QpMatchesIpoptOracle) {
  const MpcDesign& d = randomDesign();
  MpcController controller(d);
  // Away from the origin, so that the contraction (4.11) leaves the first steps feasible.
  std::mt19937 rng(2);
  controller.reset(randomStart(d, rng, 0.8));
  int compared = 0;
  for (int k = 0; k < 6; ++k) {
    (void)controller.step(d.output.C_D * controller.estimate());
    if (controller.lastStep().source != MpcPlanSource::Optimized) continue;
    const DenseQp qp = controller.lastQp();
    test::expectKkt(qp, controller.lastQpSolution(), 1e-9);
    const std::optional<double> reference = test::ipoptObjective(qp);
    ASSERT_TRUE(reference.has_value()) << "Ipopt did not solve the QP of step " << k;
    const double objective = controller.lastQpSolution().info.objective;
    EXPECT_NEAR(objective, *reference, 1e-6 * (1.0 + std::abs(*reference))) << "k " << k;
    ++compared;
  }
  EXPECT_GT(compared, 0);
}

TEST(MpcController, BadInput) {
  const MpcDesign& d = randomDesign();
  MpcControllerOptions bad;
  bad.deadline_seconds = 0.0;
  EXPECT_EQ(codeOf([&] { MpcController c(d, bad); }), ErrorCode::InvalidInput);
  bad.deadline_seconds = -1.0;
  EXPECT_EQ(codeOf([&] { MpcController c(d, bad); }), ErrorCode::InvalidInput);
  MpcControllerOptions bad_alpha;
  bad_alpha.alpha = 0.0;
  EXPECT_EQ(codeOf([&] { MpcController c(d, bad_alpha); }), ErrorCode::InvalidInput);
  MpcController c(d);
  EXPECT_EQ(codeOf([&] { (void)c.step(Vector::Zero(1)); }), ErrorCode::InvalidInput);  // before reset
  EXPECT_EQ(codeOf([&] { c.reset(Vector::Zero(2)); }), ErrorCode::InvalidInput);
  // x̂(t_0) far outside X: no feasible initial plan.
  EXPECT_EQ(codeOf([&] { c.reset(Vector::Constant(3, 4.9)); }), ErrorCode::Infeasible);
  c.reset(Vector::Zero(3));
  EXPECT_EQ(codeOf([&] { (void)c.step(Vector::Zero(2)); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)c.step(Vector::Constant(1, std::nan(""))); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
