#include "safeset/synthesis/large_safe_set.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <random>
#include <vector>

#include "safeset/reach/simulation.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"
#include "synthesis/msd_chain.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

struct DoubleIntegrator {
  test::PlantWithSets plant;
  SafeSetProblem problem;
  SafeSetResult recurrent;  // S_Kx of Alg. 3.1
};

const DoubleIntegrator& doubleIntegrator() {
  static const DoubleIntegrator d = [] {
    DoubleIntegrator out;
    out.plant = test::doubleIntegratorPlant();
    out.problem = test::safeSetProblem(out.plant);
    out.recurrent = smallStateFeedback(out.problem);
    return out;
  }();
  return d;
}

/// Section 3.6.2 plant: x+ = [[1, 1], [0, 1]] x + [0; 1] u + [1; 1] w, |w| <= 0.1.
test::PlantWithSets discreteDoubleIntegrator() {
  test::PlantWithSets plant;
  plant.system = test::doubleIntegratorDT();
  plant.disturbance = Interval::symmetric(Vector::Constant(1, 0.1)).toZonotope();
  plant.state_constraints = Interval::symmetric(Vector::Constant(2, 1.0)).toPolytope();
  plant.input_constraints = Interval::symmetric(Vector::Constant(1, 1.0)).toPolytope();
  return plant;
}

LargeSafeSetOptions baseOptions(int steps) {
  LargeSafeSetOptions o;
  o.steps = steps;
  o.cost = VolumeCost::Sum;
  o.fixed_generators = halfCircleGenerators(10);
  return o;
}

/// Runs the exported controller on the true plant from random points of the safe set, with
/// the semantics of safe_set_result.hpp (StateFeedback or DisturbanceFeedback sequence, then
/// u = K x, Restart, or the terminal set's own u = K x), and checks X and U at every sub-step.
void monteCarlo(const test::PlantWithSets& plant, const SafeSetProblem& problem, const SafeSetResult& result,
                int runs, int steps) {
  const SampledModel& model = problem.model;
  const Index nx = model.nx();
  const Zonotope w_x = result.disturbance_set.project(0, nx);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int run = 0; run < runs; ++run) {
    Vector lambda0(result.safe_set.numGenerators());
    for (Index i = 0; i < lambda0.size(); ++i) lambda0(i) = unit(rng);
    const Vector x0 = result.safe_set.pointAt(lambda0);
    // Controller state: start of the current sequence, λ_{x,0}, λ_w so far, last x and u.
    int sequence_start = 0;
    Vector lambda;
    std::vector<Vector> lambda_w;
    Vector last_x, last_u;
    const SafeSetController& c = result.controller;
    const int L = static_cast<int>(c.correction.size());
    bool after_sequence = false;
    const Controller controller = [&](Index k_index, const Vector& x) -> Vector {
      const int k = static_cast<int>(k_index);
      if (k == 0 || (c.after == AfterSequence::Restart && k - sequence_start == L)) {
        sequence_start = k;
        lambda = parameterVector(result.safe_set, x);
        lambda_w.clear();
      } else if (c.kind == ControllerKind::DisturbanceFeedback && !after_sequence) {
        const Vector w = x - model.A_D * last_x - model.B_D * last_u;  // (2.24)
        lambda_w.push_back(parameterVector(w_x, w));
      }
      const int j = k - sequence_start;
      Vector u;
      if (j < L) {
        const Zonotope& z = c.correction[static_cast<size_t>(j)];
        Vector params(z.numGenerators());
        params.head(lambda.size()) = lambda;
        for (size_t i = 0; i < lambda_w.size() && c.kind == ControllerKind::DisturbanceFeedback; ++i)
          params.segment(lambda.size() + static_cast<Index>(i) * w_x.numGenerators(), w_x.numGenerators()) = lambda_w[i];
        u = z.center() + z.generators() * params;
        if (c.kind == ControllerKind::StateFeedback) u += c.K * x;
      } else {
        after_sequence = true;  // StateFeedback after (3.21), or the terminal set S_Kx's u = K x
        const Matrix& K = c.after == AfterSequence::Terminal ? c.terminal->controller.K : c.K;
        u = K * x;
      }
      last_x = x;
      last_u = u;
      return u;
    };
    SimulationOptions sim;
    sim.steps = steps;
    sim.substeps = 5;
    sim.seed = static_cast<std::uint64_t>(run + 1);
    sim.disturbance = run % 2 == 0 ? DisturbanceProfile::BangBang : DisturbanceProfile::RandomUniform;
    const Trajectory t = simulate(plant.system, plant.disturbance, x0, controller, sim);
    for (const Vector& x : t.substates) EXPECT_TRUE(problem.state_constraints.contains(x, 1e-9)) << x.transpose();
    for (const Vector& u : t.inputs) EXPECT_TRUE(problem.input_constraints.contains(u, 1e-9)) << u.transpose();
  }
}

TEST(LargeSafeSet, ZeroTerminalCostIsNondecreasingInSteps) {
  const DoubleIntegrator& d = doubleIntegrator();
  LargeSafeSetOptions o = baseOptions(1);
  o.auto_steps = true;
  o.cost_tolerance = 0.0;  // never converges: runs k_x0 = 1..10
  o.max_steps = 10;
  std::vector<std::string> lines;
  o.progress = [&](const std::string& line) { lines.push_back(line); };
  const SafeSetResult r = largeZeroTerminal(d.problem, d.recurrent, o);
  EXPECT_EQ(r.method, "cop3.20");
  ASSERT_EQ(r.series.at("cost").size(), 10u);
  ASSERT_EQ(lines.size(), 10u);
  EXPECT_EQ(lines[4].rfind("k_x0=5 cost=", 0), 0u) << lines[4];
  const std::vector<double>& cost = r.series.at("cost");
  for (size_t k = 1; k < cost.size(); ++k) EXPECT_GE(cost[k], cost[k - 1] - 1e-6) << "k_x0 = " << k + 1;  // Thm. 3.13
  EXPECT_GT(cost.back(), cost.front());
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_EQ(r.return_step, 10);
  EXPECT_EQ(r.controller.correction.size(), 10u);
  EXPECT_EQ(r.controller.after, AfterSequence::StateFeedback);
  EXPECT_EQ(r.notes.at("auto_steps"), "max_steps reached");
  EXPECT_NEAR(r.cost, r.series.at("cost").back(), 1e-12);
  EXPECT_EQ(r.solver.programs, 10);
  EXPECT_GT(r.timing.model_seconds, 0.0);
  EXPECT_TRUE(isContained(r.safe_set, d.problem.state_constraints, 1e-9));
  monteCarlo(d.plant, d.problem, r, 4, 25);
}

TEST(LargeSafeSet, ZeroTerminalAutoStepsConverges) {
  // The DT plant converges within a few steps (the CT one at k_x0 = 33, too slow for a unit
  // test: 33 programs of up to 33 steps).
  const test::PlantWithSets plant = discreteDoubleIntegrator();
  const SafeSetProblem problem = test::safeSetProblem(plant);
  const SafeSetResult recurrent = smallStateFeedback(problem);
  LargeSafeSetOptions o = baseOptions(1);
  o.auto_steps = true;
  const SafeSetResult r = largeZeroTerminal(problem, recurrent, o);
  EXPECT_EQ(r.notes.at("auto_steps"), "converged");
  const std::vector<double>& cost = r.series.at("cost");
  ASSERT_GE(cost.size(), 2u);
  EXPECT_LT(std::abs(cost.back() - cost[cost.size() - 2]), o.cost_tolerance);
  EXPECT_EQ(r.return_step, static_cast<int>(r.series.at("steps").back()));
  EXPECT_TRUE(r.certificate.holds);
  // The converged set is much larger than the recurrent S_Kx it hands over to.
  EXPECT_GT(r.safe_set.generators().cwiseAbs().sum(), 2.0 * recurrent.safe_set.generators().cwiseAbs().sum());
  monteCarlo(plant, problem, r, 4, 20);
}

TEST(LargeSafeSet, ZeroTerminalProgramCacheMatchesFreshPrograms) {
  // The safety filter's updates (Sec. 5.4.4): the same (3.20) for other disturbance sets. The
  // kept program, re-posed for W, gives what a freshly built program warm-started from the same
  // basis gives (the programs are the same, test_reach_program.cpp), and the optimal cost of a
  // fresh cold solve (this plant's optimum is not unique: the vertices may differ).
  const test::PlantWithSets plant = discreteDoubleIntegrator();
  LargeSafeSetOptions o = baseOptions(4);
  ZeroTerminalProgramCache cache;
  LargeSafeSetOptions cached = o;
  cached.program_cache = &cache;
  LpBasis basis;
  LargeSafeSetOptions warm = o;
  warm.solver.lp.basis = &basis;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> radius(0.05, 0.11), shift(-0.01, 0.01);
  for (int trial = 0; trial < 5; ++trial) {
    test::PlantWithSets p = plant;
    p.disturbance = Zonotope(Vector::Constant(1, shift(rng)), Matrix::Constant(1, 1, radius(rng)));
    const SafeSetProblem problem = test::safeSetProblem(p);
    const SafeSetResult recurrent = smallStateFeedback(problem);
    const SafeSetResult cold = largeZeroTerminal(problem, recurrent, o);
    const SafeSetResult fresh = largeZeroTerminal(problem, recurrent, warm);
    const SafeSetResult kept = largeZeroTerminal(problem, recurrent, cached);
    ASSERT_TRUE(kept.certificate.holds) << kept.certificate.summary;
    EXPECT_NEAR(kept.cost, cold.cost, 1e-9 * (1.0 + std::abs(cold.cost)));
    EXPECT_NEAR(kept.cost, fresh.cost, 1e-9 * (1.0 + std::abs(fresh.cost)));
    EXPECT_LT((kept.safe_set.center() - fresh.safe_set.center()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((kept.safe_set.generators() - fresh.safe_set.generators()).cwiseAbs().maxCoeff(), 1e-9);
    for (size_t k = 0; k < kept.controller.correction.size(); ++k)
      EXPECT_LT((kept.controller.correction[k].generators() - fresh.controller.correction[k].generators())
                    .cwiseAbs()
                    .maxCoeff(),
                1e-9);
    EXPECT_EQ(kept.values.at("program_reused"), trial == 0 ? 0.0 : 1.0);
    EXPECT_EQ(fresh.values.count("program_reused"), 0u);
  }
  EXPECT_TRUE(cache.holdsProgram());
  EXPECT_EQ(cache.builds(), 1);
  EXPECT_EQ(cache.reuses(), 4);
  // Another k_x0 or other constraints: a new program, kept instead.
  const SafeSetProblem problem = test::safeSetProblem(plant);
  const SafeSetResult recurrent = smallStateFeedback(problem);
  cached.steps = 5;
  EXPECT_TRUE(largeZeroTerminal(problem, recurrent, cached).certificate.holds);
  EXPECT_EQ(cache.builds(), 2);
  SafeSetProblem narrower = problem;
  narrower.input_constraints = Interval::symmetric(Vector::Constant(1, 0.9)).toPolytope();
  const SafeSetResult r = largeZeroTerminal(narrower, smallStateFeedback(narrower), cached);
  EXPECT_TRUE(r.certificate.holds);
  EXPECT_EQ(r.values.at("program_reused"), 0.0);
  EXPECT_EQ(cache.builds(), 3);
  EXPECT_EQ(cache.reuses(), 4);
  // auto_steps and the other methods ignore the cache.
  cached.auto_steps = true;
  (void)largeZeroTerminal(problem, recurrent, cached);
  EXPECT_EQ(cache.builds() + cache.reuses(), 7);
  cache.clear();
  EXPECT_FALSE(cache.holdsProgram());
}

TEST(LargeSafeSet, SamplingTimesOnlyGivesALargerSet) {
  const DoubleIntegrator& d = doubleIntegrator();
  LargeSafeSetOptions o = baseOptions(6);
  const SafeSetResult ct = largeZeroTerminal(d.problem, d.recurrent, o);
  o.sampling_times_only = true;
  const SafeSetResult dt = largeZeroTerminal(d.problem, d.recurrent, o);
  EXPECT_TRUE(dt.certificate.holds) << dt.certificate.summary;
  EXPECT_EQ(dt.notes.at("constraints"), "sampling-times");
  EXPECT_GE(dt.cost, ct.cost - 1e-7);
}

TEST(LargeSafeSet, IntoTerminalBothControllers) {
  const DoubleIntegrator& d = doubleIntegrator();
  for (const ControllerKind kind : {ControllerKind::StateFeedback, ControllerKind::DisturbanceFeedback}) {
    LargeSafeSetOptions o = baseOptions(5);
    o.controller = kind;
    const SafeSetResult r = largeTerminal(d.problem, d.recurrent, o);
    EXPECT_EQ(r.method, "cop3.22");
    EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
    EXPECT_EQ(r.controller.after, AfterSequence::Terminal);
    ASSERT_TRUE(r.controller.terminal);
    EXPECT_EQ(r.controller.terminal->method, d.recurrent.method);
    EXPECT_EQ(r.return_step, 5);
    EXPECT_GT(r.cost, 0.0);
    monteCarlo(d.plant, d.problem, r, 3, 20);
  }
}

TEST(LargeSafeSet, SelfReturningRciSetBothControllers) {
  const DoubleIntegrator& d = doubleIntegrator();
  for (const ControllerKind kind : {ControllerKind::StateFeedback, ControllerKind::DisturbanceFeedback}) {
    LargeSafeSetOptions o = baseOptions(1);  // k_x0 = 1: an RCI set (Prop. 3.15)
    o.controller = kind;
    const SafeSetResult r = largeSelfReturning(d.problem, o);
    EXPECT_EQ(r.method, "cop3.23");
    EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
    EXPECT_EQ(r.controller.after, AfterSequence::Restart);
    EXPECT_EQ(r.return_step, 1);
    EXPECT_GT(r.cost, 0.5);
    for (Index j = 0; j < r.safe_set.numGenerators(); ++j)  // s >= min_scaling, unit G_fixed columns
      EXPECT_GE(r.safe_set.generators().col(j).norm(), o.min_scaling * (1.0 - 1e-9));
    monteCarlo(d.plant, d.problem, r, 3, 15);
  }
}

TEST(LargeSafeSet, DiscreteTimeModel) {
  const test::PlantWithSets plant = discreteDoubleIntegrator();
  const SafeSetProblem problem = test::safeSetProblem(plant);
  for (const ControllerKind kind : {ControllerKind::StateFeedback, ControllerKind::DisturbanceFeedback}) {
    LargeSafeSetOptions o = baseOptions(2);
    o.controller = kind;
    const SafeSetResult r = largeSelfReturning(problem, o);
    EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
    monteCarlo(plant, problem, r, 3, 12);
  }
}

TEST(LargeSafeSet, ScaleInvariantCostsIgnoreColumnLengths) {
  // Log det, box and geometric mean do not depend on the lengths of G_fixed's columns: with
  // columns shrunk to 1e-10 (as a reduction leaves rounding noise) the program, internally
  // normalised, gives the same cost (geometric mean: scaled by the factors' geometric mean).
  const DoubleIntegrator& d = doubleIntegrator();
  for (const VolumeCost cost : {VolumeCost::LogDet, VolumeCost::GeometricMean, VolumeCost::Box}) {
    LargeSafeSetOptions o = baseOptions(3);
    o.cost = cost;
    const SafeSetResult plain = largeZeroTerminal(d.problem, d.recurrent, o);
    ASSERT_EQ(o.fixed_generators.cols(), 10);
    Vector factor(10);
    factor << 1.0, 1e-10, 1.0, 1.0, 3e-10, 1.0, 1.0, 1e3, 1.0, 1.0;
    o.fixed_generators = o.fixed_generators * factor.asDiagonal();
    const SafeSetResult scaled = largeZeroTerminal(d.problem, d.recurrent, o);
    const double expected =
        cost == VolumeCost::GeometricMean
            ? plain.cost / std::exp(factor.array().log().mean())
            : plain.cost;
    EXPECT_NEAR(scaled.cost, expected, 1e-6 * (1.0 + std::abs(expected))) << toString(cost);
    // The geometric mean's maximiser s is unique (strictly concave in s), hence the set; log det
    // and box fix only the ellipsoid or the box inside it.
    if (cost == VolumeCost::GeometricMean) {
      EXPECT_NEAR(scaled.safe_set.intervalHull().radius().maxCoeff(),
                  plain.safe_set.intervalHull().radius().maxCoeff(), 1e-6);
    }
    EXPECT_TRUE(scaled.certificate.holds) << scaled.certificate.summary;
  }
}

// Output feedback (Sec. 4.3.3): u = K x̂ + c_k + G_k λ with λ of x̂(t_0) and x − x̂ ∈ E at every
// sample. The (3.22) set is a set of estimates ((4.6a)), certified with E; the true plant from
// x(t_0) = x̂(t_0) + e(t_0) with x̂(t_0) anywhere in it and e(t_k) anywhere in E (extreme or uniform)
// stays in X × U between samples.
struct OutputFeedbackCase {
  SafeSetProblem problem;
  SafeSetResult terminal;  // output-feedback Alg. 3.1 (a set of states)
};

const OutputFeedbackCase& outputFeedbackCase() {
  static const OutputFeedbackCase c = [] {
    OutputFeedbackCase out;
    out.problem = doubleIntegrator().problem;
    out.problem.estimation_error = Zonotope(Vector::Zero(2), Matrix{{0.02, 0.01}, {0.0, 0.02}});
    out.terminal = smallStateFeedback(out.problem);
    return out;
  }();
  return c;
}

void monteCarloOutputFeedback(const test::PlantWithSets& plant, const SafeSetProblem& problem,
                              const SafeSetResult& result, int runs, int steps) {
  const Zonotope& E = problem.estimation_error;
  const SafeSetController& c = result.controller;
  const int L = static_cast<int>(c.correction.size());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  for (int run = 0; run < runs; ++run) {
    const bool extreme = run % 2 == 0;
    const auto draw = [&](Index n) {
      Vector v(n);
      for (Index i = 0; i < n; ++i) v(i) = extreme ? (coin(rng) ? 1.0 : -1.0) : unit(rng);
      return v;
    };
    const Vector xhat0 = result.safe_set.pointAt(draw(result.safe_set.numGenerators()));
    const Vector e0 = E.pointAt(draw(E.numGenerators()));
    Vector lambda;
    const Controller controller = [&](Index k_index, const Vector& x) -> Vector {
      const int k = static_cast<int>(k_index);
      const Vector xhat = k == 0 ? xhat0 : Vector(x - E.pointAt(draw(E.numGenerators())));
      if (k == 0) lambda = parameterVector(result.safe_set, xhat);  // λ of x̂(t_0)
      if (k < L) {
        const Zonotope& z = c.correction[static_cast<size_t>(k)];
        return Vector(c.K * xhat + z.center() + z.generators() * lambda);
      }
      return Vector(c.terminal->controller.K * xhat);  // the terminal set's u = K x̂
    };
    SimulationOptions sim;
    sim.steps = steps;
    sim.substeps = 5;
    sim.seed = static_cast<std::uint64_t>(run + 11);
    sim.disturbance = extreme ? DisturbanceProfile::BangBang : DisturbanceProfile::RandomUniform;
    const Trajectory t = simulate(plant.system, plant.disturbance, Vector(xhat0 + e0), controller, sim);
    for (const Vector& x : t.substates) ASSERT_TRUE(problem.state_constraints.contains(x, 1e-9)) << run;
    for (const Vector& u : t.inputs) ASSERT_TRUE(problem.input_constraints.contains(u, 1e-9)) << run;
    ASSERT_TRUE(containsPoint(c.terminal->safe_set, t.states[static_cast<size_t>(L)])) << run;
  }
}

TEST(LargeSafeSet, IntoTerminalOutputFeedback) {
  const OutputFeedbackCase& of = outputFeedbackCase();
  ASSERT_TRUE(of.terminal.certificate.holds);
  const SafeSetResult r = largeTerminal(of.problem, of.terminal, baseOptions(5));
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_EQ(r.safe_set_of, InitialSetOf::Estimates);
  EXPECT_EQ(r.controller.after, AfterSequence::Terminal);
  EXPECT_GT(r.cost, 0.0);
  // The certificate needs E for a set of estimates, and with it re-checks the (4.6a) sets.
  EXPECT_EQ(test::codeOf([&] { (void)certifySafeSet(doubleIntegrator().problem, r); }), ErrorCode::InvalidInput);
  EXPECT_TRUE(certifySafeSet(of.problem, r).holds);
  // The state-feedback set of the same program is larger: E costs room.
  const SafeSetResult sf = largeTerminal(doubleIntegrator().problem, doubleIntegrator().recurrent, baseOptions(5));
  EXPECT_LT(r.cost, sf.cost);
  monteCarloOutputFeedback(doubleIntegrator().plant, of.problem, r, 40, 25);
}

TEST(LargeSafeSet, ZeroTerminalOutputFeedback) {
  const OutputFeedbackCase& of = outputFeedbackCase();
  const SafeSetResult r = largeZeroTerminal(of.problem, of.terminal, baseOptions(5));
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_EQ(r.safe_set_of, InitialSetOf::Estimates);
  // (3.23) with output feedback would need the return of the estimate: rejected.
  EXPECT_EQ(test::codeOf([&] { (void)largeSelfReturning(of.problem, baseOptions(5)); }), ErrorCode::InvalidInput);
}

TEST(LargeSafeSet, InvalidInputAndInfeasible) {
  const DoubleIntegrator& d = doubleIntegrator();
  LargeSafeSetOptions o = baseOptions(1);
  o.fixed_generators = Matrix::Zero(2, 3);
  EXPECT_EQ(test::codeOf([&] { (void)largeSelfReturning(d.problem, o); }), ErrorCode::InvalidInput);
  o = baseOptions(0);
  EXPECT_EQ(test::codeOf([&] { (void)largeSelfReturning(d.problem, o); }), ErrorCode::InvalidInput);
  o = baseOptions(1);
  o.min_scaling = 0.0;
  EXPECT_EQ(test::codeOf([&] { (void)largeSelfReturning(d.problem, o); }), ErrorCode::InvalidInput);
  o = baseOptions(1);
  o.controller = ControllerKind::DisturbanceFeedback;
  EXPECT_EQ(test::codeOf([&] { (void)largeZeroTerminal(d.problem, d.recurrent, o); }), ErrorCode::InvalidInput);
  // One generator direction cannot return into itself under a 2-D disturbance.
  o = baseOptions(1);
  o.fixed_generators = Matrix{{1.0}, {0.0}};
  EXPECT_EQ(test::codeOf([&] { (void)largeSelfReturning(d.problem, o); }), ErrorCode::Infeasible);
}

}  // namespace
}  // namespace safeset
