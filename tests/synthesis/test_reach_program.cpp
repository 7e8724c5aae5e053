#include "safeset/synthesis/reach_program.hpp"

#include <gtest/gtest.h>

#include <random>

#include "safeset/opt/lp_solver.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "synthesis/msd_chain.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

Vector uniformVector(std::mt19937& rng, Index n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Vector v(n);
  for (Index i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

Matrix uniformMatrix(std::mt19937& rng, Index rows, Index cols, double lo, double hi) {
  Matrix m(rows, cols);
  for (Index j = 0; j < cols; ++j) m.col(j) = uniformVector(rng, rows, lo, hi);
  return m;
}

void fix(LinearProgram& lp, const VariableMatrix& v, const Matrix& values) {
  for (Index j = 0; j < v.cols; ++j)
    for (Index i = 0; i < v.rows; ++i) lp.setBounds(v(i, j), values(i, j), values(i, j));
}

/// Sets the epigraph variables of a time-interval set to their smallest value |a| + |H| 1,
/// for which the affine set equals (2.22b) exactly.
void tightenAbsSums(Vector& x, const AffineZonotope& interval, const Zonotope& point) {
  const Vector s = point.center().cwiseAbs() + point.generators().cwiseAbs().rowwise().sum();
  for (Index i = 0; i < interval.box_vars.rows; ++i) x(interval.box_vars(i, 0)) = s(i);
}

void expectSameSet(const Zonotope& a, const Zonotope& b, std::mt19937& rng, double tol) {
  ASSERT_EQ(a.dim(), b.dim());
  EXPECT_LT((a.center() - b.center()).cwiseAbs().maxCoeff(), tol);
  for (int d = 0; d < 40; ++d) {
    const Vector dir = uniformVector(rng, a.dim(), -1.0, 1.0);
    EXPECT_NEAR(a.support(dir), b.support(dir), tol * (1.0 + std::abs(a.support(dir))));
  }
}

/// Zero corrections for a program with a fixed Z_x(t_0) = z0 under state feedback: the input
/// rows of steps 0..N-1 are fixed to K times the state rows of the closed loop u = K x.
void fixZeroCorrections(LinearProgram& lp, const ReachProgram& program, const SampledModel& model, const Matrix& K,
                        const Zonotope& z0) {
  const Index nx = model.nx(), nu = model.nu();
  const Matrix step = model.exp_A_aug.topRows(nx);
  Matrix sc = z0.center(), sg = z0.generators();
  for (int k = 0; k < program.steps(); ++k) {
    fix(lp, program.center(k).middleRows(nx, nu), K * sc);
    fix(lp, program.generators(k).middleRows(nx, nu), K * sg);
    Matrix a(nx + nu, 1), h(nx + nu, sg.cols());
    a << sc, K * sc;
    h << sg, K * sg;
    sc = step * a;
    sg = step * h;
  }
}

struct Case {
  SafeSetProblem problem;
  Matrix g_fixed;
};

Case doubleIntegratorCase() {
  return {test::safeSetProblem(test::doubleIntegratorPlant()), halfCircleGenerators(6)};
}

TEST(ReachProgram, StateFeedbackSetsMatchTheHomogeneousPropagation) {
  const Case c = doubleIntegratorCase();
  const SampledModel& model = c.problem.model;
  const Index nx = model.nx(), nu = model.nu(), m = c.g_fixed.cols();
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    LinearProgram lp;
    InitialSetParameterization init;
    init.fixed_generators = c.g_fixed;
    ReachProgramOptions opt;
    opt.steps = 4;
    opt.K = c.problem.K;
    ReachProgram program(lp, model, init, opt);
    const Vector center = uniformVector(rng, nx, -0.5, 0.5);
    const Vector scaling = uniformVector(rng, m, 0.0, 0.3);
    fix(lp, program.initialCenter(), center);
    fix(lp, program.initialScaling(), scaling);
    // Corrections: the input rows minus K times the state rows, fixed through random values.
    std::vector<Vector> cu;
    std::vector<Matrix> gu;
    for (int k = 0; k < opt.steps; ++k) {
      cu.push_back(uniformVector(rng, nu, -0.2, 0.2));
      gu.push_back(uniformMatrix(rng, nu, m, -0.2, 0.2));
    }
    std::vector<AffineZonotope> intervals;
    for (int k = 0; k < opt.steps; ++k) intervals.push_back(program.timeInterval(k));
    // The corrections are fixed through the input rows (input = K · state + correction).
    Matrix state_c = center, state_g = c.g_fixed * scaling.asDiagonal();
    const Matrix step = model.exp_A_aug.topRows(nx);
    std::vector<Zonotope> expected;
    for (int k = 0; k <= opt.steps; ++k) {
      Vector a(nx + nu);
      Matrix h(nx + nu, m);
      const bool corrected = k < opt.steps;
      a << state_c.col(0), c.problem.K * state_c.col(0) + (corrected ? cu[static_cast<size_t>(k)] : Vector::Zero(nu));
      h << state_g, c.problem.K * state_g + (corrected ? gu[static_cast<size_t>(k)] : Matrix::Zero(nu, m));
      expected.emplace_back(a, h);
      if (corrected) {
        fix(lp, program.center(k).middleRows(nx, nu), a.tail(nu));
        fix(lp, program.generators(k).middleRows(nx, nu), h.bottomRows(nu));
      }
      state_c = step * a;
      state_g = step * h;
    }
    const LpSolution sol = solveLp(lp);
    ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
    Vector x = sol.x;
    for (int k = 0; k <= opt.steps; ++k) {
      const size_t kk = static_cast<size_t>(k);
      const Zonotope point = program.timePoint(k).evaluate(x);
      EXPECT_LT((point.center() - expected[kk].center()).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((point.generators() - expected[kk].generators()).cwiseAbs().maxCoeff(), 1e-9);
      if (k == opt.steps) break;
      tightenAbsSums(x, intervals[kk], expected[kk]);
      expectSameSet(intervals[kk].evaluate(x), reachTimeIntervalHomogeneous(model, expected[kk]), rng, 1e-9);
    }
    // Controller values reproduce the corrections; the initial set is <c, G_fixed diag(s)>.
    const SafeSetController controller = program.controllerAt(x);
    ASSERT_EQ(controller.correction.size(), static_cast<size_t>(opt.steps));
    for (size_t k = 0; k < cu.size(); ++k) {
      EXPECT_LT((controller.correction[k].center() - cu[k]).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((controller.correction[k].generators() - gu[k]).cwiseAbs().maxCoeff(), 1e-9);
    }
    EXPECT_TRUE(controller.K.isApprox(c.problem.K));
    const Zonotope z0 = program.initialSetAt(x);
    EXPECT_LT((z0.center() - center).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((z0.generators() - c.g_fixed * scaling.asDiagonal()).cwiseAbs().maxCoeff(), 1e-12);
    // Constant parts: the disturbance-only sequence of Theorem 3.6.
    const ReachSequence dist = disturbanceReach(model, c.problem.K, opt.steps);
    for (int k = 0; k < opt.steps; ++k) {
      const size_t kk = static_cast<size_t>(k);
      expectSameSet(program.constantPoint(k), dist.time_point[kk], rng, 1e-14);
      expectSameSet(program.constantInterval(k), dist.time_interval[kk], rng, 1e-14);
    }
  }
}

// Output feedback: Z_x(t_0) is the set of estimates, the constant parts are those of
// disturbanceReach with InitialSetOf::Estimates ([E; {0}] at t_0, (4.6a)); the variables are the
// state-feedback ones (the same number of columns).
TEST(ReachProgram, OutputFeedbackConstantPartsStartWithTheErrorInTheStateRows) {
  const Case c = doubleIntegratorCase();
  const SampledModel& model = c.problem.model;
  const Zonotope E(Vector::Zero(2), Matrix{{0.02, 0.01}, {0.0, 0.03}});
  LinearProgram lp, lp_state_feedback;
  InitialSetParameterization init;
  init.fixed_generators = c.g_fixed;
  ReachProgramOptions opt;
  opt.steps = 3;
  opt.K = c.problem.K;
  const ReachProgram state_feedback(lp_state_feedback, model, init, opt);
  opt.estimation_error = E;
  const ReachProgram program(lp, model, init, opt);
  EXPECT_EQ(lp.numVariables(), lp_state_feedback.numVariables());
  DisturbanceReachOptions reach;
  reach.estimation_error = E;
  reach.initial_set_of = InitialSetOf::Estimates;
  const ReachSequence dist = disturbanceReach(model, c.problem.K, opt.steps, reach);
  std::mt19937 rng(3);
  EXPECT_TRUE(program.constantPoint(0).generators().topRows(2) == E.generators());
  for (int k = 0; k < opt.steps; ++k) {
    const size_t kk = static_cast<size_t>(k);
    expectSameSet(program.constantPoint(k), dist.time_point[kk], rng, 1e-14);
    expectSameSet(program.constantInterval(k), dist.time_interval[kk], rng, 1e-14);
  }
  opt.controller = ControllerKind::DisturbanceFeedback;
  LinearProgram other;
  EXPECT_THROW((void)ReachProgram(other, model, init, opt), Error);
}

/// The full disturbance-feedback sequence (3.11) computed with set operations.
std::vector<Zonotope> disturbanceFeedbackReference(const SampledModel& model, const Zonotope& z0,
                                                   const Zonotope& w_x, const std::vector<Zonotope>& inputs) {
  const Index nx = model.nx();
  const Matrix step = model.exp_A_aug.topRows(nx);
  std::vector<Zonotope> seq;
  Zonotope state = z0;
  for (const Zonotope& u : inputs) {
    seq.push_back(state.stack(u));               // (3.11a)
    state = step * seq.back() + w_x;             // (3.11b)
  }
  return seq;
}

TEST(ReachProgram, DisturbanceFeedbackSetsMatchTheFullPropagation) {
  for (const bool dt : {false, true}) {
    SafeSetProblem problem = test::safeSetProblem(test::doubleIntegratorPlant());
    if (dt) {
      LinearSystem s = test::doubleIntegratorDT();
      problem.model = discretize(s, Interval::symmetric(Vector::Constant(1, 0.1)).toZonotope());
    }
    const SampledModel& model = problem.model;
    const Index nx = model.nx(), nu = model.nu();
    std::mt19937 rng(dt ? 3 : 4);
    for (const Index order : {Index{1}, Index{0}}) {
      LinearProgram lp;
      InitialSetParameterization init;
      init.kind = InitialSetParameterization::Kind::FreeGenerators;
      init.free_generator_count = 3;
      ReachProgramOptions opt;
      opt.controller = ControllerKind::DisturbanceFeedback;
      opt.steps = 3;
      opt.disturbance_order = order;
      ReachProgram program(lp, model, init, opt);
      Zonotope w_x = model.W_D().withoutZeroGenerators();
      if (order > 0) w_x = reduce(w_x, 1.0, ReductionMethod::Girard);
      const Index gw = w_x.numGenerators();
      EXPECT_TRUE(program.disturbanceSet().project(0, nx).center().isApprox(w_x.center()));
      EXPECT_EQ(program.disturbanceSet().numGenerators(), gw);
      EXPECT_TRUE(program.disturbanceSet().project(nx, nu).generators().isZero());

      const Zonotope z0(uniformVector(rng, nx, -0.5, 0.5), uniformMatrix(rng, nx, 3, -0.3, 0.3));
      fix(lp, program.initialCenter(), z0.center());
      fix(lp, program.initialGenerators(), z0.generators());
      std::vector<Zonotope> inputs;
      for (int k = 0; k <= opt.steps; ++k) {
        inputs.emplace_back(uniformVector(rng, nu, -0.2, 0.2), uniformMatrix(rng, nu, 3 + k * gw, -0.2, 0.2));
        fix(lp, program.center(k).middleRows(nx, nu), inputs.back().center());
        fix(lp, program.generators(k).middleRows(nx, nu), inputs.back().generators());
      }
      std::vector<AffineZonotope> intervals;
      for (int k = 0; k < opt.steps; ++k) intervals.push_back(program.timeInterval(k));
      const LpSolution sol = solveLp(lp);
      ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
      Vector x = sol.x;
      const std::vector<Zonotope> expected = disturbanceFeedbackReference(model, z0, w_x, inputs);
      for (int k = 0; k <= opt.steps; ++k) {
        const size_t kk = static_cast<size_t>(k);
        const Zonotope point = program.timePoint(k).evaluate(x);
        ASSERT_EQ(point.numGenerators(), expected[kk].numGenerators());
        EXPECT_LT((point.center() - expected[kk].center()).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_LT((point.generators() - expected[kk].generators()).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_EQ(program.constantPoint(k).numGenerators(), 0);
        if (k == opt.steps) break;
        if (!dt) tightenAbsSums(x, intervals[kk], expected[kk]);
        // Variable part ⊕ constant part = (2.22b) with the W~ in use.
        const Zonotope interval = intervals[kk].evaluate(x) + program.constantInterval(k);
        const Zonotope reference = dt ? expected[kk] : reachTimeIntervalHomogeneous(model, expected[kk]) + program.disturbanceSet();
        expectSameSet(interval, reference, rng, 1e-9);
      }
      const SafeSetController controller = program.controllerAt(x);
      ASSERT_EQ(controller.correction.size(), static_cast<size_t>(opt.steps));
      EXPECT_EQ(controller.kind, ControllerKind::DisturbanceFeedback);
      for (size_t k = 0; k < controller.correction.size(); ++k)
        EXPECT_LT((controller.correction[k].generators() - inputs[k].generators()).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((program.initialSetAt(x).generators() - z0.generators()).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

/// Solves the program (zero cost); returns whether it is feasible.
bool feasible(const LinearProgram& lp) {
  const LpSolution sol = solveLp(lp);
  EXPECT_TRUE(sol.info.status == SolveStatus::Optimal || sol.info.status == SolveStatus::Infeasible)
      << toString(sol.info.status);
  return sol.info.status == SolveStatus::Optimal;
}

TEST(ReachProgram, IntervalConstraintsAgreeWithTheExactTest) {
  // Fixed Z_x(t_0) and zero corrections: the (2.14) rows are feasible iff the numeric closed
  // loop (homogeneous interval ⊕ disturbance interval set) lies in X × U (minus the backoff).
  const Case c = doubleIntegratorCase();
  const HPolytope& X = c.problem.state_constraints;
  const HPolytope& U = c.problem.input_constraints;
  const int steps = 3;
  int feasible_cases = 0, infeasible_cases = 0;
  for (const bool points : {false, true}) {
    for (const double scale : {0.05, 0.2, 0.6}) {
      const Zonotope z0(Vector{{0.1, -0.1}}, scale * c.g_fixed);
      const ReachSequence seq = reachClosedLoop(c.problem.model, c.problem.K, z0, steps);
      double margin = kInf;
      for (int k = 0; k < steps; ++k) {
        const Zonotope& set = points ? seq.time_point[static_cast<size_t>(k)] : seq.time_interval[static_cast<size_t>(k)];
        margin = std::min({margin, containmentMargin(X, set.project(0, 2)), containmentMargin(U, set.project(2, 1))});
      }
      LinearProgram lp;
      InitialSetParameterization init;
      init.kind = InitialSetParameterization::Kind::Fixed;
      init.fixed_generators = z0.generators();
      init.fixed_center = z0.center();
      ReachProgramOptions opt;
      opt.steps = steps;
      opt.K = c.problem.K;
      opt.sampling_times_only = points;
      ReachProgram program(lp, c.problem.model, init, opt);
      program.constrainIntervals(X, U, 1e-6);
      fixZeroCorrections(lp, program, c.problem.model, c.problem.K, z0);
      const bool is_feasible = feasible(lp);
      (is_feasible ? feasible_cases : infeasible_cases) += 1;
      if (margin > 1e-4) {
        EXPECT_TRUE(is_feasible) << "scale " << scale << " margin " << margin;
      } else if (margin < -1e-4) {
        EXPECT_FALSE(is_feasible) << "scale " << scale << " margin " << margin;
      }
    }
  }
  EXPECT_GT(feasible_cases, 0);
  EXPECT_GT(infeasible_cases, 0);
}

TEST(ReachProgram, TerminalContainmentAgreesWithContainedIn) {
  const Case c = doubleIntegratorCase();
  const int steps = 2;
  const Zonotope z0(Vector{{0.2, 0.1}}, 0.1 * c.g_fixed);
  const ReachSequence seq = reachClosedLoop(c.problem.model, c.problem.K, z0, steps);
  const Zonotope terminal_reach = seq.time_point.back().project(0, 2);
  const Zonotope outer(Vector{{0.05, -0.02}}, Matrix{{0.3, 0.05, 0.0}, {0.0, 0.2, 0.1}});
  const double s_star = containedIn(terminal_reach, outer).scaling;
  ASSERT_TRUE(std::isfinite(s_star));
  for (const double factor : {0.95, 1.05}) {
    const Zonotope terminal(outer.center(), s_star * factor * outer.generators());
    LinearProgram lp;
    InitialSetParameterization init;
    init.kind = InitialSetParameterization::Kind::Fixed;
    init.fixed_generators = z0.generators();
    init.fixed_center = z0.center();
    ReachProgramOptions opt;
    opt.steps = steps;
    opt.K = c.problem.K;
    ReachProgram program(lp, c.problem.model, init, opt);
    fixZeroCorrections(lp, program, c.problem.model, c.problem.K, z0);
    program.addTerminalInZonotope(terminal, 1e-6);
    EXPECT_EQ(feasible(lp), factor > 1.0) << "factor " << factor;
  }
}

TEST(ReachProgram, ZeroTerminalAndSelfReturnSolve) {
  // (3.20)-like and (3.23)-like programs solve with cost 1^T s; the zero terminal makes the
  // homogeneous state part vanish at t_N.
  const Case c = doubleIntegratorCase();
  for (const bool zero_terminal : {true, false}) {
    LinearProgram lp;
    InitialSetParameterization init;
    init.fixed_generators = halfCircleGenerators(10);
    init.min_scaling = zero_terminal ? 0.0 : 1e-6;
    ReachProgramOptions opt;
    opt.steps = zero_terminal ? 5 : 1;
    opt.K = c.problem.K;
    ReachProgram program(lp, c.problem.model, init, opt);
    program.constrainIntervals(c.problem.state_constraints, c.problem.input_constraints, 1e-6);
    if (zero_terminal)
      program.addZeroTerminal();
    else
      program.addTerminalInInitialSet(1e-6);
    for (Index j = 0; j < program.initialScaling().rows; ++j) lp.setCost(program.initialScaling()(j, 0), 1.0);
    LpOptions lp_options;
    lp_options.maximize = true;
    const LpSolution sol = solveLp(lp, lp_options);
    ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
    EXPECT_GT(sol.info.objective, 0.1);
    const Zonotope terminal = program.timePoint(opt.steps).evaluate(sol.x).project(0, 2);
    if (zero_terminal) {
      EXPECT_LT(terminal.generators().cwiseAbs().maxCoeff() + terminal.center().cwiseAbs().maxCoeff(), 1e-9);
    }
    // The exported controller's reachable sets satisfy X × U (2.14) at every sampling time.
    const Zonotope s0 = program.initialSetAt(sol.x);
    const SafeSetController controller = program.controllerAt(sol.x);
    Zonotope state = s0;
    const Matrix step = c.problem.model.exp_A_aug.topRows(2);
    const ReachSequence dist = disturbanceReach(c.problem.model, c.problem.K, opt.steps);
    for (int k = 0; k < opt.steps; ++k) {
      const Zonotope& u = controller.correction[static_cast<size_t>(k)];
      Vector a(3);
      Matrix h(3, state.numGenerators());
      a << state.center(), c.problem.K * state.center() + u.center();
      h << state.generators(), c.problem.K * state.generators() + u.generators();
      const Zonotope aug(a, h);
      const Zonotope full = reachTimeIntervalHomogeneous(c.problem.model, aug) + dist.time_interval[static_cast<size_t>(k)];
      EXPECT_GE(containmentMargin(c.problem.state_constraints, full.project(0, 2)), -1e-9);
      EXPECT_GE(containmentMargin(c.problem.input_constraints, full.project(2, 1)), -1e-9);
      state = step * aug;
    }
    if (!zero_terminal) {
      const Zonotope back = state + dist.time_point.back().project(0, 2);
      EXPECT_TRUE(containedIn(back, s0).contained);
    }
  }
}

/// Every number of two programs (bounds, costs, matrix) is the same, bit for bit.
void expectSameProgram(const LinearProgram& a, const LinearProgram& b) {
  ASSERT_EQ(a.numVariables(), b.numVariables());
  ASSERT_EQ(a.numRows(), b.numRows());
  EXPECT_EQ(a.colLower(), b.colLower());
  EXPECT_EQ(a.colUpper(), b.colUpper());
  EXPECT_EQ(a.cost(), b.cost());
  EXPECT_EQ(a.rowLower(), b.rowLower());
  EXPECT_EQ(a.rowUpper(), b.rowUpper());
  const SparseMatrix ma = a.constraintMatrix(), mb = b.constraintMatrix();
  EXPECT_EQ(ma.nonZeros(), mb.nonZeros());
  EXPECT_EQ(Matrix(ma), Matrix(mb));
}

TEST(ReachProgram, SetDisturbanceGivesTheProgramOfAFreshConstruction) {
  // The CT double integrator (time intervals) and a DT model (time points, the filter's case).
  const test::PlantWithSets ct = test::doubleIntegratorPlant();
  test::PlantWithSets dt = ct;
  dt.system = LinearSystem{TimeDomain::Discrete, Matrix{{1.0, 0.1}, {-0.3, 0.8}}, Matrix{{0.0}, {0.1}},
                           Matrix::Identity(2, 2), 0.1};
  std::mt19937 rng(5);
  for (const test::PlantWithSets* plant : {&ct, static_cast<const test::PlantWithSets*>(&dt)}) {
    const SafeSetProblem problem = test::safeSetProblem(*plant);
    InitialSetParameterization init;
    init.fixed_generators = halfCircleGenerators(6);
    ReachProgramOptions opt;
    opt.steps = 5;
    opt.K = problem.K;
    LinearProgram kept;
    ReachProgram program(kept, problem.model, init, opt);
    program.constrainIntervals(problem.state_constraints, problem.input_constraints, 1e-6);
    program.constrainInputPoints(problem.input_constraints, 1, 3, 1e-6);
    program.addZeroTerminal();
    for (int trial = 0; trial < 3; ++trial) {
      const Vector lower = uniformVector(rng, 2, -0.15, -0.05), upper = uniformVector(rng, 2, 0.0, 0.12);
      const Zonotope w(0.5 * (lower + upper), (0.5 * (upper - lower)).asDiagonal().toDenseMatrix());
      const SampledModel model = discretize(plant->system, w);
      program.setDisturbance(model);
      LinearProgram fresh;
      ReachProgram built(fresh, model, init, opt);
      built.constrainIntervals(problem.state_constraints, problem.input_constraints, 1e-6);
      built.constrainInputPoints(problem.input_constraints, 1, 3, 1e-6);
      built.addZeroTerminal();
      expectSameProgram(kept, fresh);
      EXPECT_EQ(program.disturbanceSet().generators(), model.W_aug.generators());
      for (int k = 0; k < opt.steps; ++k) {
        EXPECT_EQ(program.constantPoint(k).generators(), built.constantPoint(k).generators());
        EXPECT_EQ(program.constantInterval(k).generators(), built.constantInterval(k).generators());
      }
    }
  }
}

TEST(ReachProgram, SetDisturbanceRefusesWhatItCannotRepose) {
  const Case c = doubleIntegratorCase();
  const test::PlantWithSets plant = test::doubleIntegratorPlant();
  const SampledModel larger = discretize(plant.system, Interval::symmetric(Vector::Constant(2, 0.2)).toZonotope());
  InitialSetParameterization init;
  init.fixed_generators = c.g_fixed;
  ReachProgramOptions opt;
  opt.steps = 2;
  opt.K = c.problem.K;
  {  // (3.22c): the terminal rows hold the constant part's generators in the matrix
    LinearProgram lp;
    ReachProgram program(lp, c.problem.model, init, opt);
    program.addTerminalInZonotope(Zonotope(Vector::Zero(2), Matrix::Identity(2, 2)), 1e-6);
    EXPECT_EQ(test::codeOf([&] { program.setDisturbance(larger); }), ErrorCode::InvalidInput);
  }
  {  // another plant
    LinearProgram lp;
    ReachProgram program(lp, c.problem.model, init, opt);
    test::PlantWithSets other = plant;
    other.system.A(0, 1) = 2.0;
    EXPECT_EQ(test::codeOf([&] { program.setDisturbance(discretize(other.system, plant.disturbance)); }),
              ErrorCode::InvalidInput);
  }
  {  // disturbance feedback carries W~ in the variables
    LinearProgram lp;
    ReachProgramOptions df = opt;
    df.controller = ControllerKind::DisturbanceFeedback;
    ReachProgram program(lp, c.problem.model, init, df);
    EXPECT_EQ(test::codeOf([&] { program.setDisturbance(larger); }), ErrorCode::InvalidInput);
  }
}

TEST(ReachProgram, InvalidInput) {
  const Case c = doubleIntegratorCase();
  LinearProgram lp;
  InitialSetParameterization init;
  init.fixed_generators = c.g_fixed;
  ReachProgramOptions opt;
  opt.K = c.problem.K;
  opt.steps = 0;
  EXPECT_EQ(test::codeOf([&] { ReachProgram p(lp, c.problem.model, init, opt); }), ErrorCode::InvalidInput);
  opt.steps = 2;
  opt.K = Matrix::Zero(2, 2);
  EXPECT_EQ(test::codeOf([&] { ReachProgram p(lp, c.problem.model, init, opt); }), ErrorCode::InvalidInput);
  opt.K = c.problem.K;
  init.fixed_generators = Matrix::Zero(3, 2);
  EXPECT_EQ(test::codeOf([&] { ReachProgram p(lp, c.problem.model, init, opt); }), ErrorCode::InvalidInput);
  init.kind = InitialSetParameterization::Kind::Fixed;
  init.fixed_generators = c.g_fixed;
  EXPECT_EQ(test::codeOf([&] { ReachProgram p(lp, c.problem.model, init, opt); }), ErrorCode::InvalidInput);
  init.kind = InitialSetParameterization::Kind::FreeGenerators;
  init.free_generator_count = 2;
  ReachProgram free(lp, c.problem.model, init, opt);
  EXPECT_EQ(test::codeOf([&] { (void)free.initialSetAsOuter(); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { (void)free.timePoint(3); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { (void)free.timeInterval(2); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { free.constrainIntervals(c.problem.input_constraints, c.problem.input_constraints, 1e-6); }),
            ErrorCode::InvalidInput);
  opt.controller = ControllerKind::DisturbanceFeedback;
  ReachProgram df(lp, c.problem.model, init, opt);
  EXPECT_EQ(test::codeOf([&] { df.addZeroTerminal(); }), ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
