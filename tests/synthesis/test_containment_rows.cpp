#include "safeset/synthesis/containment_rows.hpp"

#include <gtest/gtest.h>

#include <random>

#include "safeset/opt/lp_solver.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "sets/random_sets.hpp"
#include "synthesis/msd_chain.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

AffineZonotope constantSet(const Zonotope& z) {
  AffineZonotope a;
  a.dim = z.dim();
  a.center_offset = z.center();
  a.constant_generators = z.generators();
  a.box_weights = Matrix(z.dim(), 0);
  return a;
}

SolveStatus solveStatus(const LinearProgram& lp) { return solveLp(lp).info.status; }

/// The (2.15) rows agree with containedIn: with the outer generators scaled so that the
/// certified scaling s* of containedIn is 1/factor, the rows are feasible iff factor > 1.
TEST(ContainmentRows, ConstantSetsAgreeWithContainedIn) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 6; ++trial) {
    const Index n = 2 + trial % 3;
    const Zonotope inner = test::randomZonotope(rng, n, n + 1, 0.3);
    const Zonotope outer0 = test::randomZonotope(rng, n, n + 3, 1.0);
    const double s_star = containedIn(inner, outer0).scaling;
    ASSERT_TRUE(std::isfinite(s_star));
    for (const double factor : {0.97, 1.03}) {
      // Either a constant outer set or the same set as <c, G diag(s)> with s and c variables
      // fixed by bounds.
      for (const bool variable : {false, true}) {
        LinearProgram lp;
        ScaledZonotopeVariables outer;
        const Vector s = test::randomLambda(rng, outer0.numGenerators()).cwiseAbs() + Vector::Constant(outer0.numGenerators(), 0.5);
        if (variable) {
          outer.center_offset = Vector::Zero(n);
          outer.center = addVariableMatrix(lp, n, 1);
          outer.scaling = addVariableMatrix(lp, outer0.numGenerators(), 1, 0.0);
          outer.generators = s_star * factor * outer0.generators() * s.cwiseInverse().asDiagonal();
          for (Index i = 0; i < n; ++i) lp.setBounds(outer.center(i, 0), outer0.center()(i), outer0.center()(i));
          for (Index j = 0; j < s.size(); ++j) lp.setBounds(outer.scaling(j, 0), s(j), s(j));
        } else {
          outer.center_offset = outer0.center();
          outer.generators = s_star * factor * outer0.generators();
        }
        const VariableMatrix split = addZonotopeContainmentRows(lp, constantSet(inner), outer, 1e-6);
        EXPECT_EQ(split.rows, outer0.numGenerators());
        EXPECT_EQ(split.cols, 2 * (inner.numGenerators() + 1));
        EXPECT_EQ(solveStatus(lp), factor > 1.0 ? SolveStatus::Optimal : SolveStatus::Infeasible)
            << "trial " << trial << " factor " << factor << " variable " << variable;
      }
    }
  }
}

/// An inner set with variable generators, a variable centre and a box block, all fixed by
/// bounds: the rows certify exactly what containedIn certifies for the evaluated set.
TEST(ContainmentRows, VariableInnerSetAgreesWithContainedIn) {
  std::mt19937 rng(23);
  const Index n = 3;
  for (int trial = 0; trial < 4; ++trial) {
    LinearProgram lp;
    AffineZonotope inner;
    inner.dim = n;
    inner.center_offset = test::randomVector(rng, n, 0.05);
    const VariableMatrix c = addVariableMatrix(lp, 2, 1), g = addVariableMatrix(lp, 2, 3);
    const VariableMatrix box = addVariableMatrix(lp, 2, 1, 0.0);
    inner.center.push_back({test::randomMatrix(rng, n, 2, 0.2), c});
    inner.generators.push_back({test::randomMatrix(rng, n, 2, 0.2), g});
    inner.constant_generators = test::randomMatrix(rng, n, 1, 0.1);
    inner.box_weights = test::randomMatrix(rng, n, 2, 0.1).cwiseAbs();
    inner.box_vars = box;
    Vector x = Vector::Zero(lp.numVariables());
    for (Index v = 0; v < lp.numVariables(); ++v) {
      const double value = std::abs(test::randomVector(rng, 1)(0));
      lp.setBounds(v, value, value);
      x(v) = value;
    }
    const Zonotope evaluated = inner.evaluate(x);
    const Zonotope outer0 = test::randomZonotope(rng, n, 5, 1.0);
    const double s_star = containedIn(evaluated, outer0).scaling;
    ASSERT_TRUE(std::isfinite(s_star));
    for (const double factor : {0.97, 1.03}) {
      LinearProgram copy = lp;
      ScaledZonotopeVariables outer{outer0.center(), {}, s_star * factor * outer0.generators(), {}};
      (void)addZonotopeContainmentRows(copy, inner, outer, 1e-6);
      EXPECT_EQ(solveStatus(copy), factor > 1.0 ? SolveStatus::Optimal : SolveStatus::Infeasible)
          << "trial " << trial << " factor " << factor;
    }
  }
}

TEST(ContainmentRows, ScaledPolytopeGivesTheExactScaling) {
  std::mt19937 rng(5);
  const HPolytope box = Interval(Vector{{-1.0, -2.0}}, Vector{{1.0, 1.0}}).toPolytope();
  const Vector x_hat{{0.2, -0.5}};
  for (int trial = 0; trial < 5; ++trial) {
    const Zonotope inner = test::randomZonotope(rng, 2, 3, 0.5);
    // Smallest s with H (y - x̂) <= s (h - H x̂) on the inner set, (2.14) row by row.
    const Vector distance = box.h() - box.H() * x_hat;
    const Vector reach = box.H() * (inner.center() - x_hat) + (box.H() * inner.generators()).cwiseAbs().rowwise().sum();
    const double exact = (reach.array() / distance.array()).maxCoeff();
    LinearProgram lp;
    const Index scale = lp.addVariable(0.0, kInf, 1.0);
    addScaledPolytopeContainmentRows(lp, constantSet(inner), box, x_hat, scale, 1e-7);
    const LpSolution sol = solveLp(lp);
    ASSERT_EQ(sol.info.status, SolveStatus::Optimal);
    EXPECT_NEAR(sol.x(scale), std::max(exact, 0.0), 1e-5);
    EXPECT_GE(sol.x(scale), exact);  // the backoff only tightens
  }
}

TEST(ContainmentRows, InvalidInput) {
  LinearProgram lp;
  const Zonotope inner(Vector::Zero(2), Matrix::Identity(2, 2));
  ScaledZonotopeVariables outer{Vector::Zero(3), {}, Matrix::Identity(3, 3), {}};
  EXPECT_EQ(test::codeOf([&] { (void)addZonotopeContainmentRows(lp, constantSet(inner), outer, 1e-6); }),
            ErrorCode::InvalidInput);
  outer = {Vector::Zero(2), {}, Matrix(2, 0), {}};
  EXPECT_EQ(test::codeOf([&] { (void)addZonotopeContainmentRows(lp, constantSet(inner), outer, 1e-6); }),
            ErrorCode::InvalidInput);
  const HPolytope box = Interval(Vector::Constant(2, -1.0), Vector::Constant(2, 1.0)).toPolytope();
  const Index s = lp.addVariable();
  EXPECT_EQ(test::codeOf([&] { addScaledPolytopeContainmentRows(lp, constantSet(inner), box, Vector{{2.0, 0.0}}, s, 0.0); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(test::codeOf([&] { addScaledPolytopeContainmentRows(lp, constantSet(inner), box, Vector::Zero(2), s + 5, 0.0); }),
            ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
