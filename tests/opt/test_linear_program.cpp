#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <thread>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/opt/interior_point.hpp"
#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

struct AlgorithmCase {
  LpAlgorithm algorithm;
  bool crossover;
};

const std::vector<AlgorithmCase> kAllAlgorithms = {
    {LpAlgorithm::DualSimplex, true}, {LpAlgorithm::PrimalSimplex, true},
    {LpAlgorithm::Barrier, true},     {LpAlgorithm::Barrier, false},
    {LpAlgorithm::Automatic, true},   {LpAlgorithm::StructuredBarrier, true},
};

LpOptions optionsFor(const AlgorithmCase& c) {
  LpOptions o;
  o.algorithm = c.algorithm;
  o.crossover = c.crossover;
  return o;
}

// min -x - y  s.t.  x + 2y <= 4,  3x + y <= 6,  x, y >= 0.  Optimum (1.6, 1.2), value -2.8.
LinearProgram textbookLp() {
  LinearProgram lp;
  const Index x = lp.addVariable(0.0, kInf, -1.0);
  const Index y = lp.addVariable(0.0, kInf, -1.0);
  lp.addRow({{x, 1.0}, {y, 2.0}}, -kInf, 4.0);
  lp.addRow({{x, 3.0}, {y, 1.0}}, -kInf, 6.0);
  return lp;
}

TEST(LinearProgram, ConstraintMatrixSumsDuplicatesAndDropsCancellations) {
  LinearProgram lp;
  const VariableBlock v = lp.addVariables(3, -1.0, 1.0);
  lp.addRow({{v[0], 1.0}, {v[0], 2.0}, {v[2], 1.0}, {v[2], -1.0}}, 0.0, 1.0);
  lp.addToRow(0, v[1], 4.0);
  const SparseMatrix a = lp.constraintMatrix();
  EXPECT_EQ(a.rows(), 1);
  EXPECT_EQ(a.cols(), 3);
  EXPECT_DOUBLE_EQ(a.coeff(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(a.coeff(0, 1), 4.0);
  EXPECT_EQ(a.nonZeros(), 2);
}

TEST(LinearProgram, DenseRowsHonourDropTolerance) {
  LinearProgram lp;
  const VariableBlock v = lp.addVariables(2);
  Matrix m(2, 2);
  m << 1.0, 1e-12, 0.0, -2.0;
  const std::vector<Index> vars = {v[1], v[0]};
  const Index first =
      lp.addDenseRows(m, vars, Vector::Constant(2, -1.0), Vector::Constant(2, 1.0), 1e-10);
  EXPECT_EQ(first, 0);
  const SparseMatrix a = lp.constraintMatrix();
  EXPECT_EQ(a.nonZeros(), 2);
  EXPECT_DOUBLE_EQ(a.coeff(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(a.coeff(1, 0), -2.0);
}

TEST(LinearProgram, LinkingRowsAreMarkedAndCounted) {
  LinearProgram lp;
  const VariableBlock x = lp.addVariables(3);
  for (Index i = 0; i < 4; ++i) lp.addRow({{x[i % 3], 1.0}}, -1.0, 1.0);
  EXPECT_EQ(lp.numLinkingRows(), 0);
  lp.markLinking(1, 2);
  lp.markLinking(2);  // marking twice counts once
  EXPECT_EQ(lp.numLinkingRows(), 2);
  EXPECT_FALSE(lp.isLinking(0));
  EXPECT_TRUE(lp.isLinking(1));
  EXPECT_TRUE(lp.isLinking(2));
  EXPECT_FALSE(lp.isLinking(3));
  EXPECT_FALSE(lp.isLinking(7));
  EXPECT_EQ(codeOf([&] { lp.markLinking(3, 2); }), ErrorCode::InvalidInput);
}

TEST(LinearProgram, SetRowBoundsReplacesTheBoundsOfARow) {
  LinearProgram lp;
  const VariableBlock v = lp.addVariables(2, 0.0, kInf);
  lp.addRow({{v[0], 1.0}, {v[1], 1.0}}, -kInf, 1.0);
  lp.addRow({{v[0], 1.0}}, 0.0, 2.0);
  lp.setRowBounds(0, 0.5, 3.0);
  EXPECT_EQ(lp.rowLower(), (std::vector<double>{0.5, 0.0}));
  EXPECT_EQ(lp.rowUpper(), (std::vector<double>{3.0, 2.0}));
  EXPECT_EQ(lp.numNonzeros(), 3);
  EXPECT_EQ(test::codeOf([&] { lp.setRowBounds(2, 0.0, 1.0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { lp.setRowBounds(1, 2.0, 1.0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { lp.setRowBounds(1, kInf, kInf); }), ErrorCode::InvalidInput);
}

TEST(LinearProgram, RejectsInvalidInput) {
  LinearProgram lp;
  const Index x = lp.addVariable();
  EXPECT_EQ(codeOf([&] { lp.addRow({{x + 1, 1.0}}, 0.0, 1.0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { lp.addRow({{-1, 1.0}}, 0.0, 1.0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { lp.addRow({{x, std::nan("")}}, 0.0, 1.0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { lp.addRow({{x, 1.0}}, 2.0, 1.0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { lp.addRow({{x, 1.0}}, std::nan(""), 1.0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { lp.addVariables(2, 1.0, 0.0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { lp.addVariable(kInf, kInf); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { lp.setBounds(5, 0.0, 1.0); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { lp.setCost(x, kInf); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { lp.addToRow(0, x, 1.0); }), ErrorCode::InvalidInput);  // no row yet
  Matrix m = Matrix::Ones(1, 2);
  const std::vector<Index> one = {x};
  EXPECT_EQ(codeOf([&] { lp.addDenseRows(m, one, Vector::Zero(1), Vector::Ones(1)); }),
            ErrorCode::InvalidInput);
  // A failed call leaves the program unchanged.
  EXPECT_EQ(lp.numRows(), 0);
  EXPECT_EQ(lp.numVariables(), 1);
  EXPECT_EQ(lp.numNonzeros(), 0);
  EXPECT_EQ(codeOf([&] {
              LpOptions o;
              o.max_iterations = 0;
              (void)solveLp(lp, o);
            }),
            ErrorCode::InvalidInput);
}

TEST(LpSolver, TextbookLpEveryAlgorithm) {
  const LinearProgram lp = textbookLp();
  for (const AlgorithmCase& c : kAllAlgorithms) {
    const LpSolution sol = solveLp(lp, optionsFor(c));
    SCOPED_TRACE(sol.info.solver);
    ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
    EXPECT_NEAR(sol.info.objective, -2.8, 1e-7);
    EXPECT_NEAR(sol.x[0], 1.6, 1e-6);
    EXPECT_NEAR(sol.x[1], 1.2, 1e-6);
    EXPECT_LE(sol.info.max_primal_residual, 1e-7);
    EXPECT_EQ(sol.info.num_variables, 2);
    EXPECT_EQ(sol.info.num_constraints, 2);
    EXPECT_EQ(sol.info.num_nonzeros, 4);
    EXPECT_NEAR(maxPrimalResidual(lp, sol.x), sol.info.max_primal_residual, 1e-15);
  }
}

TEST(LpSolver, MaximizeAndDuals) {
  LinearProgram lp = textbookLp();
  lp.setCost(0, 1.0);
  lp.setCost(1, 1.0);
  lp.setObjectiveOffset(10.0);
  LpOptions o;
  o.maximize = true;
  o.algorithm = LpAlgorithm::DualSimplex;
  const LpSolution sol = solveLp(lp, o);
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal);
  EXPECT_NEAR(sol.info.objective, 12.8, 1e-9);
  // c = A^T y + d at the optimum.
  const SparseMatrix a = lp.constraintMatrix();
  const Eigen::Map<const Vector> c(lp.cost().data(), 2);
  ASSERT_EQ(sol.row_duals.size(), 2);
  ASSERT_EQ(sol.reduced_costs.size(), 2);
  EXPECT_LE((c - a.transpose() * sol.row_duals - sol.reduced_costs).norm(), 1e-9);
  // Both rows are active, so the duals are the unique solution of A^T y = c: (0.4, 0.2).
  EXPECT_NEAR(sol.row_duals[0], 0.4, 1e-9);
  EXPECT_NEAR(sol.row_duals[1], 0.2, 1e-9);
  EXPECT_LE(sol.info.relative_gap, 1e-12);
}

TEST(LpSolver, InfeasibleEveryAlgorithm) {
  LinearProgram lp;
  const Index x = lp.addVariable(0.0, kInf, 1.0);
  const Index y = lp.addVariable(0.0, kInf, 1.0);
  lp.addRow({{x, 1.0}, {y, 1.0}}, -kInf, -1.0);
  for (const AlgorithmCase& c : kAllAlgorithms) {
    for (const bool presolve : {true, false}) {
      LpOptions o = optionsFor(c);
      o.presolve = presolve;
      const LpSolution sol = solveLp(lp, o);
      SCOPED_TRACE(sol.info.solver + (presolve ? " presolve" : " no presolve"));
      EXPECT_EQ(sol.info.status, SolveStatus::Infeasible) << sol.info.message;
      EXPECT_EQ(sol.x.size(), 0);
      EXPECT_TRUE(isFarkasCertificate(lp, sol.farkas, 1e-9)) << "every Infeasible carries a checked certificate";
    }
  }
}

TEST(LpSolver, InfeasibleRandomProgramsCarryCheckedCertificates) {
  // Random rows with a box, plus one row that the box excludes (a sum above its maximum):
  // infeasibility that needs many multipliers. Every algorithm must answer Infeasible with a
  // certificate that passes the independent check.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coef(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    LinearProgram lp;
    const int n = 12;
    std::vector<Index> v;
    for (int j = 0; j < n; ++j) v.push_back(lp.addVariable(-1.0, 1.0, coef(rng)));
    for (int i = 0; i < 8; ++i) {
      std::vector<Term> row;
      for (int j = 0; j < n; ++j) row.push_back({v[static_cast<std::size_t>(j)], coef(rng)});
      lp.addRow(row, -2.0, 2.0);
    }
    std::vector<Term> sum;
    for (int j = 0; j < n; ++j) sum.push_back({v[static_cast<std::size_t>(j)], 1.0 + 0.1 * j});
    lp.addRow(sum, 30.0, kInf);  // max of the sum over the box is 18.6
    for (const AlgorithmCase& c : kAllAlgorithms) {
      const LpSolution sol = solveLp(lp, optionsFor(c));
      SCOPED_TRACE(sol.info.solver);
      if (c.algorithm == LpAlgorithm::Barrier && !c.crossover) {
        // Clp's barrier without the crossover stops without a verdict on these programs.
        EXPECT_NE(sol.info.status, SolveStatus::Optimal) << sol.info.message;
        if (sol.info.status != SolveStatus::Infeasible) continue;
      }
      ASSERT_EQ(sol.info.status, SolveStatus::Infeasible) << sol.info.message;
      EXPECT_TRUE(isFarkasCertificate(lp, sol.farkas, 1e-9));
    }
  }
}

TEST(LpSolver, UnboundedEveryAlgorithm) {
  // min -x  s.t.  x - y <= 1,  x >= 0,  y free.
  LinearProgram lp;
  const Index x = lp.addVariable(0.0, kInf, -1.0);
  const Index y = lp.addVariable();
  lp.addRow({{x, 1.0}, {y, -1.0}}, -kInf, 1.0);
  for (const AlgorithmCase& c : kAllAlgorithms) {
    const LpSolution sol = solveLp(lp, optionsFor(c));
    SCOPED_TRACE(sol.info.solver);
    // Clp's barrier calls this optimal (at x ~ 3e13); the dual check must catch it.
    EXPECT_EQ(sol.info.status, SolveStatus::Unbounded) << sol.info.message;
  }
}

TEST(LpSolver, EqualityRowsFreeVariablesAndAbsEpigraph) {
  // min |x - 3| + |y + 1|  s.t.  x + y = 5, x and y free: optimal value 3 for x in [3, 6].
  LinearProgram lp;
  const Index x = lp.addVariable();
  const Index y = lp.addVariable();
  lp.addRow({{x, 1.0}, {y, 1.0}}, 5.0, 5.0);
  const std::vector<Term> ex = {{x, 1.0}};
  const std::vector<Term> ey = {{y, 1.0}};
  const Index tx = lp.addAbsEpigraph(ex, -3.0);
  const Index ty = lp.addAbsEpigraph(ey, 1.0);
  lp.setCost(tx, 1.0);
  lp.setCost(ty, 1.0);
  EXPECT_EQ(lp.numRows(), 5);
  for (const AlgorithmCase& c : kAllAlgorithms) {
    const LpSolution sol = solveLp(lp, optionsFor(c));
    SCOPED_TRACE(sol.info.solver);
    ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
    EXPECT_NEAR(sol.info.objective, 3.0, 1e-7);
    EXPECT_NEAR(sol.x[x] + sol.x[y], 5.0, 1e-7);
    EXPECT_GE(sol.x[x], 3.0 - 1e-6);
    EXPECT_LE(sol.x[x], 6.0 + 1e-6);
    EXPECT_NEAR(sol.x[tx], std::abs(sol.x[x] - 3.0), 1e-6);
    EXPECT_NEAR(sol.row_activity[0], 5.0, 1e-7);
  }
}

TEST(LpSolver, EmptyAndRowlessPrograms) {
  LinearProgram empty;
  empty.setObjectiveOffset(2.0);
  LpSolution sol = solveLp(empty);
  EXPECT_EQ(sol.info.status, SolveStatus::Optimal);
  EXPECT_DOUBLE_EQ(sol.info.objective, 2.0);

  LinearProgram bounds_only;
  bounds_only.addVariable(-2.0, 3.0, 1.0);
  bounds_only.addVariable(-2.0, 3.0, -1.0);
  sol = solveLp(bounds_only);
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
  EXPECT_NEAR(sol.info.objective, -5.0, 1e-9);
}

// Random feasible, bounded LP: rows A x <= A x0 + slack (some as equalities), box bounds.
LinearProgram randomLp(std::mt19937& rng, int n, int m, double density) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> p(0.0, 1.0);
  LinearProgram lp;
  const VariableBlock v = lp.addVariables(n, -10.0, 10.0);
  Vector x0(n);
  for (int j = 0; j < n; ++j) {
    x0[j] = u(rng);
    lp.setCost(v[j], u(rng));
    if (p(rng) < 0.1) lp.setBounds(v[j], -kInf, kInf);  // some free variables
  }
  // Bound the free variables through a box row so the LP stays bounded.
  for (int i = 0; i < m; ++i) {
    std::vector<Term> terms;
    double activity = 0.0;
    for (int j = 0; j < n; ++j) {
      if (p(rng) < density) {
        const double a = u(rng);
        terms.push_back({v[j], a});
        activity += a * x0[j];
      }
    }
    if (p(rng) < 0.2) {
      lp.addRow(terms, activity, activity);
    } else {
      lp.addRow(terms, -kInf, activity + p(rng));
    }
  }
  for (int j = 0; j < n; ++j) {
    if (lp.colLower()[static_cast<std::size_t>(j)] == -kInf) lp.addRow({{v[j], 1.0}}, -10.0, 10.0);
  }
  return lp;
}

// A fixed random program (box [-1, 1]^30, 20 dense rows) whose right-hand sides move by `shift`:
// neighbours of one shape, as the safety filter's updates re-solve them.
LinearProgram shiftedLp(double shift) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LinearProgram lp;
  const VariableBlock v = lp.addVariables(30, -1.0, 1.0);
  for (int j = 0; j < 30; ++j) lp.setCost(v[j], u(rng));
  for (int i = 0; i < 20; ++i) {
    std::vector<Term> terms;
    for (int j = 0; j < 30; ++j) terms.push_back({v[j], u(rng)});
    lp.addRow(terms, -kInf, 0.5 + shift * (1.0 + 0.1 * i));
  }
  return lp;
}

TEST(LpSolver, WarmStartFromAStoredBasis) {
  LpBasis basis;
  LpOptions warm;
  warm.basis = &basis;
  const LpSolution first = solveLp(shiftedLp(0.0), warm);
  ASSERT_EQ(first.info.status, SolveStatus::Optimal) << first.info.message;
  EXPECT_EQ(basis.status.size(), std::size_t{50});
  const LinearProgram next = shiftedLp(0.02);
  const LpSolution cold = solveLp(next);
  const LpSolution again = solveLp(next, warm);
  ASSERT_EQ(again.info.status, SolveStatus::Optimal) << again.info.message;
  EXPECT_NE(again.info.message.find("warm start"), std::string::npos) << again.info.message;
  EXPECT_NEAR(again.info.objective, cold.info.objective, 1e-9 * (1.0 + std::abs(cold.info.objective)));
  EXPECT_LE(again.info.iterations, cold.info.iterations);
  // A program of another shape starts cold and leaves its own basis.
  const LpSolution other = solveLp(textbookLp(), warm);
  ASSERT_EQ(other.info.status, SolveStatus::Optimal);
  EXPECT_NEAR(other.info.objective, -2.8, 1e-9);
  EXPECT_EQ(other.info.message.find("warm start"), std::string::npos);
  EXPECT_EQ(basis.num_variables, 2);
  // An infeasible neighbour of the same shape (rows <= -99.5 while |a_i^T x| <= 30 on the box):
  // the warm start does not end optimal, so the program is solved cold, and the verdict carries
  // a checked certificate.
  (void)solveLp(shiftedLp(0.0), warm);
  const LinearProgram infeasible = shiftedLp(-100.0);
  const LpSolution verdict = solveLp(infeasible, warm);
  EXPECT_EQ(verdict.info.status, SolveStatus::Infeasible) << verdict.info.message;
  EXPECT_NE(verdict.info.message.find("warm start ended"), std::string::npos) << verdict.info.message;
  EXPECT_TRUE(isFarkasCertificate(infeasible, verdict.farkas, 1e-9));
}

TEST(LpSolver, RandomLpsAllAlgorithmsAgree) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 20 + 30 * trial;
    const LinearProgram lp = randomLp(rng, n, n / 2 + 5, 0.3);
    const LpSolution reference = solveLp(lp, optionsFor({LpAlgorithm::DualSimplex, true}));
    ASSERT_EQ(reference.info.status, SolveStatus::Optimal) << reference.info.message;
    for (const AlgorithmCase& c : kAllAlgorithms) {
      const LpSolution sol = solveLp(lp, optionsFor(c));
      SCOPED_TRACE(sol.info.solver + " n=" + std::to_string(n));
      ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
      EXPECT_NEAR(sol.info.objective, reference.info.objective,
                  1e-6 * (1.0 + std::abs(reference.info.objective)));
      EXPECT_LE(sol.info.max_primal_residual, 1e-6);
      EXPECT_LE(sol.info.max_dual_residual, 1e-6);
      EXPECT_LE(sol.info.relative_gap, 1e-6);
      EXPECT_NEAR(maxPrimalResidual(lp, sol.x), sol.info.max_primal_residual, 1e-12);
    }
  }
}

TEST(LpSolver, RandomLpsMaximizeMatchesNegatedMinimize) {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 3; ++trial) {
    const LinearProgram lp = randomLp(rng, 40 + 20 * trial, 30, 0.3);
    LinearProgram negated = lp;
    for (Index j = 0; j < lp.numVariables(); ++j) {
      negated.setCost(j, -lp.cost()[static_cast<std::size_t>(j)]);
    }
    const LpSolution reference = solveLp(negated, optionsFor({LpAlgorithm::DualSimplex, true}));
    ASSERT_EQ(reference.info.status, SolveStatus::Optimal) << reference.info.message;
    for (const AlgorithmCase& c : kAllAlgorithms) {
      LpOptions o = optionsFor(c);
      o.maximize = true;
      const LpSolution sol = solveLp(lp, o);
      SCOPED_TRACE(sol.info.solver);
      ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
      EXPECT_NEAR(sol.info.objective, -reference.info.objective,
                  1e-6 * (1.0 + std::abs(reference.info.objective)));
      EXPECT_EQ(sol.info.solver.find('+'), std::string::npos);  // accepted without a retry
      EXPECT_LE(sol.info.max_dual_residual, 1e-6);
      EXPECT_LE(sol.info.relative_gap, 1e-6);
    }
  }
}

TEST(LpSolver, RejectedCertificateIsRetried) {
  // The first program of RandomLpsAllAlgorithmsAgree: its interior (non-crossover) answer has
  // a relative gap ~1.7e-9, so a 1e-12 gap tolerance rejects it and the dual simplex retry,
  // started from that point, must deliver an accepted vertex.
  std::mt19937 rng(12345);
  const LinearProgram lp = randomLp(rng, 20, 15, 0.3);
  LpOptions strict_gap;
  strict_gap.algorithm = LpAlgorithm::Barrier;
  strict_gap.crossover = false;
  strict_gap.gap_tolerance = 1e-12;
  const LpSolution repaired = solveLp(lp, strict_gap);
  EXPECT_EQ(repaired.info.status, SolveStatus::Optimal) << repaired.info.message;
  EXPECT_EQ(repaired.info.solver, "clp-barrier-nocross+dual");
  EXPECT_LE(repaired.info.relative_gap, 1e-12);
  const LpSolution reference = solveLp(lp);
  EXPECT_NEAR(repaired.info.objective, reference.info.objective, 1e-9);
}

// min x + y s.t. x + y >= 1 (a linking row), 0 <= x, y <= 1: the optimal face is a segment.
// The structured method answers its centre, the vertex options a vertex (docs/numerics.md §5.7).
TEST(LpSolver, VertexSolutionOptionsAvoidTheInteriorOptimum) {
  LinearProgram lp;
  const VariableBlock v = lp.addVariables(2, 0.0, 1.0);
  lp.setCost(v[0], 1.0);
  lp.setCost(v[1], 1.0);
  lp.addRow({{v[0], 1.0}, {v[1], 1.0}}, 1.0, kInf);
  lp.markLinking(0);
  LpOptions automatic;
  automatic.structured_min_nonzeros = 0;  // this tiny program takes the structured method
  const LpSolution interior = solveLp(lp, automatic);
  ASSERT_TRUE(interior.info.optimal()) << interior.info.message;
  EXPECT_TRUE(answeredByStructuredBarrier(interior.info)) << interior.info.solver;
  EXPECT_NEAR(interior.x(0), 0.5, 1e-6);
  EXPECT_NEAR(interior.x(1), 0.5, 1e-6);

  const LpSolution vertex = solveLp(lp, vertexSolutionOptions(automatic));
  ASSERT_TRUE(vertex.info.optimal()) << vertex.info.message;
  EXPECT_FALSE(answeredByStructuredBarrier(vertex.info)) << vertex.info.solver;
  EXPECT_NEAR(vertex.info.objective, 1.0, 1e-9);
  EXPECT_NEAR(std::min(vertex.x(0), vertex.x(1)), 0.0, 1e-12);

  SolveInfo fallback;
  fallback.solver = "clp-barrier>structured-ipm";
  EXPECT_TRUE(answeredByStructuredBarrier(fallback));
  fallback.solver = "structured-ipm>clp-barrier";
  EXPECT_FALSE(answeredByStructuredBarrier(fallback));
  // Other algorithms are the caller's choice and stay.
  LpOptions forced;
  forced.algorithm = LpAlgorithm::StructuredBarrier;
  EXPECT_EQ(vertexSolutionOptions(forced).algorithm, LpAlgorithm::StructuredBarrier);
  EXPECT_EQ(vertexSolutionOptions(forced).structured_min_nonzeros, forced.structured_min_nonzeros);
}

TEST(LpSolver, IterationLimitIsReported) {
  std::mt19937 rng(7);
  const LinearProgram lp = randomLp(rng, 200, 120, 0.3);
  LpOptions o;
  o.algorithm = LpAlgorithm::PrimalSimplex;
  o.presolve = false;
  o.max_iterations = 1;
  const LpSolution sol = solveLp(lp, o);
  EXPECT_EQ(sol.info.status, SolveStatus::IterationLimit) << sol.info.message;
}

TEST(LpSolver, ConcurrentSolvesAreIndependent) {
  std::mt19937 rng(99);
  const LinearProgram lp = randomLp(rng, 120, 70, 0.3);
  const double expected = solveLp(lp).info.objective;
  std::vector<double> results(4, 0.0);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < results.size(); ++t) {
    threads.emplace_back([&, t] {
      LpOptions o;
      o.algorithm = t % 2 == 0 ? LpAlgorithm::DualSimplex : LpAlgorithm::Barrier;
      results[t] = solveLp(lp, o).info.objective;
    });
  }
  for (std::thread& th : threads) th.join();
  for (const double r : results) EXPECT_NEAR(r, expected, 1e-6 * (1.0 + std::abs(expected)));
}

}  // namespace
}  // namespace safeset
