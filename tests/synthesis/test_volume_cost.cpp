#include "safeset/synthesis/volume_cost.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "safeset/sets/containment.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

HPolytope box(const Vector& lower, const Vector& upper) {
  const Index n = lower.size();
  Matrix H(2 * n, n);
  H << Matrix::Identity(n, n), -Matrix::Identity(n, n);
  Vector h(2 * n);
  h << upper, -lower;
  return HPolytope(H, h);
}

/// A program with Z = <c, G diag(s)> ⊆ X by (2.14) (addContainmentRows; exact), s >= 0, c
/// free unless `fixed_center` is given.
struct ScaledProgram {
  LinearProgram lp;
  ScaledZonotopeVariables set;
};

ScaledProgram scaledInPolytope(const Matrix& G, const HPolytope& X, const Vector* fixed_center = nullptr) {
  ScaledProgram p;
  const Index n = G.rows(), m = G.cols();
  p.set.generators = G;
  p.set.scaling = addVariableMatrix(p.lp, m, 1, 0.0, kInf);
  AffineZonotope z;
  z.dim = n;
  if (fixed_center != nullptr) {
    p.set.center_offset = *fixed_center;
  } else {
    p.set.center_offset = Vector::Zero(n);
    p.set.center = addVariableMatrix(p.lp, n, 1);
    z.center.push_back({Matrix::Identity(n, n), p.set.center});
  }
  z.center_offset = p.set.center_offset;
  for (Index j = 0; j < m; ++j) z.generators.push_back({G.col(j), p.set.scaling.middleRows(j, 1)});
  z.constant_generators = Matrix(n, 0);
  z.box_weights = Matrix(n, 0);
  (void)addContainmentRows(p.lp, z, X);
  return p;
}

VolumeCostOptions exactOptions() {
  VolumeCostOptions o;
  o.backoff = 0.0;
  return o;
}

TEST(VolumeCost, NamesRoundTrip) {
  for (VolumeCost c : {VolumeCost::Sum, VolumeCost::GeometricMean, VolumeCost::LogDet, VolumeCost::Box})
    EXPECT_EQ(parseVolumeCost(toString(c)), c);
  EXPECT_EQ(test::codeOf([] { (void)parseVolumeCost("volume"); }), ErrorCode::InvalidInput);
}

// G = I in X = [-2, 2] x [-1, 1], centre 0: s = (2, 1). Sum 3, geometric mean sqrt 2,
// log det S = log det diag(4, 1) = 2 log 2, largest box radii (2, 1).
TEST(VolumeCost, AxisAlignedBoxHasTheAnalyticOptimum) {
  const HPolytope X = box(Vector::Constant(2, -1.0).cwiseProduct(Vector{{2.0, 1.0}}), Vector{{2.0, 1.0}});
  const Vector origin = Vector::Zero(2);
  const ScaledProgram p = scaledInPolytope(Matrix::Identity(2, 2), X, &origin);

  const VolumeCostSolution sum = solveWithVolumeCost(p.lp, VolumeCost::Sum, p.set, exactOptions());
  ASSERT_TRUE(sum.info.optimal()) << sum.info.message;
  EXPECT_NEAR(sum.cost, 3.0, 1e-7);
  EXPECT_NEAR(p.set.scaling.valueIn(sum.x)(0, 0), 2.0, 1e-7);

  const VolumeCostSolution mean = solveWithVolumeCost(p.lp, VolumeCost::GeometricMean, p.set, exactOptions());
  ASSERT_TRUE(mean.info.optimal()) << mean.info.message;
  EXPECT_NEAR(mean.cost, std::sqrt(2.0), 1e-6);

  const VolumeCostSolution logdet = solveWithVolumeCost(p.lp, VolumeCost::LogDet, p.set, exactOptions());
  ASSERT_TRUE(logdet.info.optimal()) << logdet.info.message;
  EXPECT_NEAR(logdet.cost, 2.0 * std::log(2.0), 1e-6);
  ASSERT_TRUE(logdet.ellipsoid.has_value());
  EXPECT_TRUE(logdet.ellipsoid->shape().isApprox(Matrix(Vector{{4.0, 1.0}}.asDiagonal()), 1e-6));
  EXPECT_NEAR(logdet.ellipsoid->center().norm(), 0.0, 1e-12);

  const VolumeCostSolution inner = solveWithVolumeCost(p.lp, VolumeCost::Box, p.set, exactOptions());
  ASSERT_TRUE(inner.info.optimal()) << inner.info.message;
  EXPECT_NEAR(inner.cost, std::sqrt(2.0), 1e-6);
  ASSERT_TRUE(inner.inner_box.has_value());
  EXPECT_TRUE(inner.inner_box->generators().isApprox(Matrix(Vector{{2.0, 1.0}}.asDiagonal()), 1e-6));

}

// A free centre: X = [0, 2] x [0, 4] gives c = (1, 2), s = (1, 2), S = diag(1, 4).
TEST(VolumeCost, FreeCentreIsPlacedInTheMiddle) {
  const HPolytope X = box(Vector::Zero(2), Vector{{2.0, 4.0}});
  const ScaledProgram p = scaledInPolytope(Matrix::Identity(2, 2), X);
  const VolumeCostSolution logdet = solveWithVolumeCost(p.lp, VolumeCost::LogDet, p.set, exactOptions());
  ASSERT_TRUE(logdet.info.optimal()) << logdet.info.message;
  EXPECT_NEAR(logdet.cost, std::log(4.0), 1e-6);
  EXPECT_TRUE(logdet.ellipsoid->center().isApprox(Vector{{1.0, 2.0}}, 1e-6));
  const VolumeCostSolution mean = solveWithVolumeCost(p.lp, VolumeCost::GeometricMean, p.set, exactOptions());
  ASSERT_TRUE(mean.info.optimal()) << mean.info.message;
  EXPECT_NEAR(mean.cost, std::sqrt(2.0), 1e-6);
  EXPECT_TRUE(p.set.center.valueIn(mean.x).col(0).isApprox(Vector{{1.0, 2.0}}, 1e-6));
}

// The structured interior point method (the default back-end of the log det cost) and Ipopt
// agree.
TEST(VolumeCost, StructuredLogDetAgreesWithIpopt) {
  const HPolytope X = box(Vector{{-1.0, -0.5}}, Vector{{1.5, 1.0}});
  const ScaledProgram p = scaledInPolytope(halfCircleGenerators(6), X);
  const VolumeCostSolution dense = solveWithVolumeCost(p.lp, VolumeCost::LogDet, p.set);
  EXPECT_EQ(dense.info.solver, "structured-ipm");
  VolumeCostOptions sparse_options;
  sparse_options.log_sum.backend = LogSumBackend::Ipopt;
  const VolumeCostSolution sparse = solveWithVolumeCost(p.lp, VolumeCost::LogDet, p.set, sparse_options);
  ASSERT_TRUE(dense.info.optimal()) << dense.info.message;
  ASSERT_TRUE(sparse.info.optimal()) << sparse.info.message;
  EXPECT_NEAR(dense.cost, sparse.cost, 1e-6);
  EXPECT_TRUE(dense.ellipsoid->shape().isApprox(sparse.ellipsoid->shape(), 1e-4));
}

// A constant parallelogram <0, [[1, 1], [0, 1]]> (no scaling variables, s = 1): the largest
// centred box has r_1 + r_2 <= 1 at its corner (r_1, -r_2), so r = (1/2, 1/2); (2.15) is
// exact for a square invertible G.
TEST(VolumeCost, BoxInAConstantParallelogram) {
  ScaledZonotopeVariables set;
  set.center_offset = Vector::Zero(2);
  set.generators = Matrix{{1.0, 1.0}, {0.0, 1.0}};
  const VolumeCostSolution inner = solveWithVolumeCost(LinearProgram{}, VolumeCost::Box, set, exactOptions());
  ASSERT_TRUE(inner.info.optimal()) << inner.info.message;
  EXPECT_NEAR(inner.cost, 0.5, 1e-6);
  EXPECT_TRUE(inner.inner_box->generators().isApprox(Matrix(Vector{{0.5, 0.5}}.asDiagonal()), 1e-5));
  EXPECT_LT(inner.inner_box->center().norm(), 1e-5);
}

// The backoff shrinks the added rows: |μ| <= (1 - b) s gives log det S = 4 log(1 - b) in [-1, 1]².
TEST(VolumeCost, BackoffShrinksTheEllipsoidPoints) {
  const HPolytope X = box(Vector::Constant(2, -1.0), Vector::Constant(2, 1.0));
  const Vector origin = Vector::Zero(2);
  const ScaledProgram p = scaledInPolytope(Matrix::Identity(2, 2), X, &origin);
  VolumeCostOptions o;
  o.backoff = 1e-2;
  const VolumeCostSolution logdet = solveWithVolumeCost(p.lp, VolumeCost::LogDet, p.set, o);
  ASSERT_TRUE(logdet.info.optimal()) << logdet.info.message;
  EXPECT_NEAR(logdet.cost, 4.0 * std::log(0.99), 1e-6);
}

// Sum agrees with a direct LP maximising 1^T s on ten half-circle generators.
TEST(VolumeCost, SumAgreesWithADirectLp) {
  const HPolytope X = box(Vector{{-1.0, -0.5}}, Vector{{1.5, 1.0}});
  const Matrix G = halfCircleGenerators(10);
  const ScaledProgram p = scaledInPolytope(G, X);
  const VolumeCostSolution sum = solveWithVolumeCost(p.lp, VolumeCost::Sum, p.set, exactOptions());
  ASSERT_TRUE(sum.info.optimal()) << sum.info.message;

  LinearProgram direct = p.lp;
  for (Index j = 0; j < G.cols(); ++j) direct.setCost(p.set.scaling(j, 0), 1.0);
  LpOptions max;
  max.maximize = true;
  const LpSolution ref = solveLp(direct, max);
  ASSERT_TRUE(ref.info.optimal());
  EXPECT_NEAR(sum.cost, ref.info.objective, 1e-7 * (1.0 + std::abs(ref.info.objective)));

  // Every cost's answer keeps Z inside X (the caller's rows are kept).
  for (VolumeCost c : {VolumeCost::GeometricMean, VolumeCost::LogDet, VolumeCost::Box}) {
    const VolumeCostSolution sol = solveWithVolumeCost(p.lp, c, p.set);
    ASSERT_TRUE(sol.info.optimal()) << toString(c) << ": " << sol.info.message;
    const Zonotope z(p.set.center.valueIn(sol.x).col(0), G * p.set.scaling.valueIn(sol.x).col(0).asDiagonal());
    EXPECT_GE(containmentMargin(X, z), -1e-7) << toString(c);
    EXPECT_GT(sol.cost, c == VolumeCost::LogDet ? -10.0 : 0.0) << toString(c);
  }
}

SolveStatus statusOfInfeasibleProgram(VolumeCost c) {
  const HPolytope X = box(Vector::Constant(2, -1.0), Vector::Constant(2, 1.0));
  ScaledProgram p = scaledInPolytope(Matrix::Identity(2, 2), X);
  p.lp.setBounds(p.set.scaling(0, 0), 2.0, kInf);  // s_0 >= 2 but Z ⊆ [-1, 1]² needs s_0 <= 1
  VolumeCostOptions o;
  o.lp.presolve = false;  // CoinUtils' presolve leaks memory when it detects this infeasibility (LeakSanitizer)
  return solveWithVolumeCost(p.lp, c, p.set, o).info.status;
}

TEST(VolumeCost, InfeasibleSumIsReportedNotThrown) {
  EXPECT_EQ(statusOfInfeasibleProgram(VolumeCost::Sum), SolveStatus::Infeasible);
}
TEST(VolumeCost, InfeasibleGeometricMeanIsReportedNotThrown) {
  EXPECT_EQ(statusOfInfeasibleProgram(VolumeCost::GeometricMean), SolveStatus::Infeasible);
}
TEST(VolumeCost, InfeasibleLogDetIsReportedNotThrown) {
  EXPECT_EQ(statusOfInfeasibleProgram(VolumeCost::LogDet), SolveStatus::Infeasible);
}
TEST(VolumeCost, InfeasibleBoxIsReportedNotThrown) {
  EXPECT_EQ(statusOfInfeasibleProgram(VolumeCost::Box), SolveStatus::Infeasible);
}

TEST(VolumeCost, RejectsInvalidPrograms) {
  const HPolytope X = box(Vector::Constant(2, -1.0), Vector::Constant(2, 1.0));
  ScaledProgram p = scaledInPolytope(Matrix::Identity(2, 2), X);
  LinearProgram with_cost = p.lp;
  with_cost.setCost(0, 1.0);
  EXPECT_EQ(test::codeOf([&] { (void)solveWithVolumeCost(with_cost, VolumeCost::Sum, p.set); }),
            ErrorCode::InvalidInput);
  ScaledZonotopeVariables no_scaling = p.set;
  no_scaling.scaling = {};
  EXPECT_EQ(test::codeOf([&] { (void)solveWithVolumeCost(p.lp, VolumeCost::Sum, no_scaling); }),
            ErrorCode::InvalidInput);
  ScaledZonotopeVariables bad = p.set;
  bad.center_offset = Vector::Zero(3);
  EXPECT_EQ(test::codeOf([&] { (void)solveWithVolumeCost(p.lp, VolumeCost::LogDet, bad); }),
            ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
