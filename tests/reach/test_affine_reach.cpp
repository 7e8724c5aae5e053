#include <gtest/gtest.h>

#include <random>

#include "safeset/core/error.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/reach/affine_reach.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {
namespace {

struct Fixture {
  SampledModel model;
  SampledModel homogeneous_model;  // same plant with W = {0}
  Matrix K;
  Zonotope x0;
  int steps = 3;
};

Fixture makeFixture() {
  Fixture f;
  LinearSystem s;
  s.A = Matrix{{0.2, 1.0, 0.0}, {-1.0, -0.3, 0.5}, {0.0, 0.4, -0.8}};
  s.B = Matrix{{0.0}, {1.0}, {0.3}};
  s.E = Matrix::Identity(3, 3);
  s.dt = 0.1;
  f.model = discretize(s, Interval::symmetric(Vector::Constant(3, 0.05)).toZonotope());
  f.homogeneous_model = discretize(s, Zonotope::origin(3));
  f.K = dlqr(f.model.A_D, f.model.B_D, Matrix::Identity(3, 3), Matrix::Identity(1, 1));
  f.x0 = Zonotope(Vector{{0.3, -0.2, 0.1}}, Matrix{{0.2, 0.05, 0.0, 0.1}, {0.0, 0.1, 0.02, 0.0}, {0.03, 0.0, 0.1, 0.05}});
  return f;
}

/// Variables of the homogeneous closed loop (3.5) with zero correction, sparse form.
struct ClosedLoopProgram {
  LinearProgram lp;
  std::vector<VariableMatrix> centers, generators;
};

ClosedLoopProgram buildClosedLoop(const Fixture& f) {
  ClosedLoopProgram p;
  const Index n = f.model.naug(), nx = f.model.nx(), nu = f.model.nu(), m = f.x0.numGenerators();
  for (int k = 0; k <= f.steps; ++k) {
    p.centers.push_back(addVariableMatrix(p.lp, n, 1));
    p.generators.push_back(addVariableMatrix(p.lp, n, m));
    const VariableMatrix &a = p.centers.back(), &h = p.generators.back();
    addFeedbackRows(p.lp, f.K, a.middleRows(0, nx), a.middleRows(nx, nu));
    addFeedbackRows(p.lp, f.K, h.middleRows(0, nx), h.middleRows(nx, nu));
    if (k > 0) {
      const size_t prev = static_cast<size_t>(k - 1);
      addTimePointRows(p.lp, f.model, p.centers[prev], p.generators[prev], a.middleRows(0, nx),
                       h.middleRows(0, nx));
    }
  }
  // Z_x(t_0) fixed through the bounds.
  for (Index i = 0; i < nx; ++i) {
    p.lp.setBounds(p.centers[0](i, 0), f.x0.center()(i), f.x0.center()(i));
    for (Index j = 0; j < m; ++j)
      p.lp.setBounds(p.generators[0](i, j), f.x0.generators()(i, j), f.x0.generators()(i, j));
  }
  return p;
}

void setValues(Vector& x, const VariableMatrix& v, const Matrix& values) {
  for (Index j = 0; j < v.cols; ++j)
    for (Index i = 0; i < v.rows; ++i) x(v(i, j)) = values(i, j);
}

TEST(AffineReach, SparseRowsReproduceTheClosedLoop) {
  const Fixture f = makeFixture();
  ClosedLoopProgram p = buildClosedLoop(f);
  const ReachSequence hom = reachClosedLoop(f.homogeneous_model, f.K, f.x0, f.steps);
  ASSERT_EQ(f.homogeneous_model.W_aug.numGenerators(), 0);
  Vector x = Vector::Zero(p.lp.numVariables());
  for (int k = 0; k <= f.steps; ++k) {
    const size_t kk = static_cast<size_t>(k);
    ASSERT_EQ(hom.time_point[kk].numGenerators(), f.x0.numGenerators());
    setValues(x, p.centers[kk], hom.time_point[kk].center());
    setValues(x, p.generators[kk], hom.time_point[kk].generators());
  }
  EXPECT_LT(maxPrimalResidual(p.lp, x), 1e-13);
  // A perturbed value violates the link rows.
  x(p.generators[2](0, 1)) += 1e-6;
  EXPECT_GT(maxPrimalResidual(p.lp, x), 1e-7);
}

TEST(AffineReach, TimeIntervalMatchesSetComputation) {
  const Fixture f = makeFixture();
  ClosedLoopProgram p = buildClosedLoop(f);
  const ReachSequence hom = reachClosedLoop(f.homogeneous_model, f.K, f.x0, f.steps);
  std::vector<VariableMatrix> sums;
  for (int k = 0; k < f.steps; ++k) {
    const size_t kk = static_cast<size_t>(k);
    sums.push_back(addAbsRowSumBound(p.lp, p.centers[kk], p.generators[kk]));
  }
  Vector x = Vector::Zero(p.lp.numVariables());
  std::mt19937_64 rng(21);
  std::normal_distribution<double> normal;
  for (int k = 0; k < f.steps; ++k) {
    const size_t kk = static_cast<size_t>(k);
    const Zonotope& z = hom.time_point[kk];
    setValues(x, p.centers[kk], z.center());
    setValues(x, p.generators[kk], z.generators());
    setValues(x, sums[kk], z.center().cwiseAbs() + z.generators().cwiseAbs().rowwise().sum());
    const Zonotope affine = timeIntervalHomogeneous(f.model, p.centers[kk], p.generators[kk], sums[kk]).evaluate(x);
    const Zonotope exact = reachTimeIntervalHomogeneous(f.model, z);
    EXPECT_TRUE(affine.center().isApprox(exact.center(), 1e-14));
    for (int d = 0; d < 50; ++d) {
      Vector dir(f.model.naug());
      for (Index i = 0; i < dir.size(); ++i) dir(i) = normal(rng);
      EXPECT_NEAR(affine.support(dir), exact.support(dir), 1e-12);
    }
  }
}

TEST(AffineReach, ContainmentRowsAreExactForFixedSets) {
  const Fixture f = makeFixture();
  const ReachSequence hom = reachClosedLoop(f.homogeneous_model, f.K, f.x0, f.steps);
  const size_t k = 2;
  const Zonotope exact = reachTimeIntervalHomogeneous(f.model, hom.time_point[k]);
  // Faces: random directions at the exact support plus the tightened disturbance part.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  Matrix H(8, f.model.naug());
  for (Index i = 0; i < H.size(); ++i) H.data()[i] = normal(rng);
  Vector h(8);
  for (Index i = 0; i < 8; ++i) h(i) = exact.support(H.row(i).transpose());
  for (double margin : {1e-6, -1e-4}) {
    ClosedLoopProgram p = buildClosedLoop(f);
    const VariableMatrix s = addAbsRowSumBound(p.lp, p.centers[k], p.generators[k]);
    const AffineZonotope z = timeIntervalHomogeneous(f.model, p.centers[k], p.generators[k], s);
    Vector hh = h + Vector::Constant(8, margin * (1.0 + h.cwiseAbs().maxCoeff()));
    if (margin < 0) hh = h, hh(3) += margin;  // one face cuts the set
    addContainmentRows(p.lp, z, HPolytope(H, hh));
    const LpSolution sol = solveLp(p.lp);
    if (margin > 0) {
      EXPECT_EQ(sol.info.status, SolveStatus::Optimal) << toString(sol.info.status);
    } else {
      EXPECT_EQ(sol.info.status, SolveStatus::Infeasible) << toString(sol.info.status);
    }
  }
}

TEST(AffineReach, ProjectionAndConstantSum) {
  const Fixture f = makeFixture();
  ClosedLoopProgram p = buildClosedLoop(f);
  const size_t k = 1;
  const VariableMatrix s = addAbsRowSumBound(p.lp, p.centers[k], p.generators[k]);
  const AffineZonotope z = timeIntervalHomogeneous(f.model, p.centers[k], p.generators[k], s);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> normal;
  Vector x(p.lp.numVariables());
  for (Index i = 0; i < x.size(); ++i) x(i) = std::abs(normal(rng));
  const Zonotope full = z.evaluate(x);
  const Zonotope constant(Vector{{0.1, -0.2, 0.3, 0.0}}, Matrix{{0.1, 0.0}, {0.2, 0.1}, {0.0, 0.0}, {0.0, 0.3}});
  for (const auto& [first, count] : {std::pair<Index, Index>{0, 3}, {3, 1}, {1, 2}}) {
    const Zonotope projected = z.project(first, count).evaluate(x);
    const Zonotope reference = full.project(first, count);
    EXPECT_TRUE(projected.center().isApprox(reference.center(), 1e-14));
    for (int d = 0; d < 20; ++d) {
      Vector dir(count);
      for (Index i = 0; i < count; ++i) dir(i) = normal(rng);
      EXPECT_NEAR(projected.support(dir), reference.support(dir), 1e-12);
    }
  }
  const Zonotope sum = (z + constant).evaluate(x);
  const Zonotope reference = full + constant;
  EXPECT_TRUE(sum.center().isApprox(reference.center(), 1e-14));
  for (int d = 0; d < 20; ++d) {
    Vector dir(4);
    for (Index i = 0; i < 4; ++i) dir(i) = normal(rng);
    EXPECT_NEAR(sum.support(dir), reference.support(dir), 1e-12);
  }
  EXPECT_THROW((void)z.project(2, 3), Error);
  EXPECT_THROW((void)(z + Zonotope::origin(3)), Error);
}

TEST(AffineReach, TimePointRowsWithCentreOffset) {
  const Fixture f = makeFixture();
  LinearProgram lp;
  const Index n = f.model.naug(), nx = f.model.nx();
  const VariableMatrix a = addVariableMatrix(lp, n, 1), h = addVariableMatrix(lp, n, 2);
  const VariableMatrix next_a = addVariableMatrix(lp, nx, 1), next_h = addVariableMatrix(lp, nx, 2);
  const Vector offset{{0.1, -0.2, 0.05}};
  addTimePointRows(lp, f.model, a, h, next_a, next_h, offset);
  Vector x = Vector::Zero(lp.numVariables());
  const Vector av{{0.3, 0.1, -0.2, 0.4}};
  for (Index i = 0; i < n; ++i) x(a(i, 0)) = av(i);
  const Vector next = f.model.exp_A_aug.topRows(nx) * av + offset;
  for (Index i = 0; i < nx; ++i) x(next_a(i, 0)) = next(i);
  EXPECT_LT(maxPrimalResidual(lp, x), 1e-14);
  x(next_a(0, 0)) -= offset(0);
  EXPECT_GT(maxPrimalResidual(lp, x), 0.09);
  EXPECT_THROW(addTimePointRows(lp, f.model, a, h, next_a, next_h, Vector::Zero(2)), Error);
}

TEST(AffineReach, TighteningByDisturbance) {
  const HPolytope box = Interval(Vector::Constant(2, -1.0), Vector::Constant(2, 1.0)).toPolytope();
  const HPolytope tight = tightenByDisturbance(box, Zonotope(Vector{{0.1, 0.0}}, Matrix{{0.1, 0.1}, {0.0, 0.2}}));
  // Faces x <= 1 - 0.3, y <= 1 - 0.2, -x <= 1 + 0.1 - 0.2, -y <= 1 - 0.2.
  EXPECT_TRUE(tight.contains(Vector{{0.7, 0.8}}, 1e-15));
  EXPECT_FALSE(tight.contains(Vector{{0.71, 0.0}}));
  EXPECT_TRUE(tight.contains(Vector{{-0.9, -0.8}}, 1e-15));
  EXPECT_FALSE(tight.contains(Vector{{-0.91, 0.0}}));
  EXPECT_THROW((void)tightenByDisturbance(box, Zonotope::origin(3)), Error);
}

TEST(AffineReach, InvalidArguments) {
  const Fixture f = makeFixture();
  LinearProgram lp;
  const VariableMatrix a = addVariableMatrix(lp, 4, 1), h = addVariableMatrix(lp, 4, 2);
  const VariableMatrix bad = addVariableMatrix(lp, 2, 2);
  EXPECT_THROW(addTimePointRows(lp, f.model, a, h, a.middleRows(0, 3), bad), Error);
  EXPECT_THROW(addFeedbackRows(lp, Matrix::Zero(2, 3), h.middleRows(0, 3), h.middleRows(3, 1)), Error);
  EXPECT_THROW((void)a.middleRows(2, 3), Error);
  const VariableMatrix outside{lp.numVariables(), 4, 1, 4};
  EXPECT_THROW((void)addAbsRowSumBound(lp, outside, h), Error);
}

}  // namespace
}  // namespace safeset
