#include "safeset/core/decompositions.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/containment_witness.hpp"

#include <gtest/gtest.h>


#include <cmath>
#include <functional>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/sets/vertices.hpp"
#include "sets/random_sets.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

/// max over the vertices of Z of H_i v, per row (exact support of the vertex set).
Vector vertexSupport(const HPolytope& p, const std::vector<Vector>& verts) {
  Vector best = Vector::Constant(p.numHalfspaces(), -kInf);
  for (const Vector& v : verts) best = best.cwiseMax(p.H() * v);
  return best;
}

TEST(Containment, SlackAgreesWithVertexEnumeration) {  // (2.14)
  std::mt19937 rng(21);
  for (Index n : {2, 3}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Zonotope inner = test::randomZonotope(rng, n, n + 1 + trial % 5);
      const HPolytope outer = toHPolytope(test::randomZonotope(rng, n, n + 2, 2.0));
      const Vector slack = containmentSlack(outer, inner);
      const Vector exact = outer.h() - vertexSupport(outer, vertices(inner));
      EXPECT_LT((slack - exact).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_EQ(isContained(inner, outer), exact.minCoeff() >= 0.0);
      EXPECT_DOUBLE_EQ(containmentMargin(outer, inner), slack.minCoeff());
    }
  }
}

TEST(Containment, IntervalSpecialCase) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 20; ++trial) {
    const Zonotope z = test::randomZonotope(rng, 3, 4);
    const Interval box(-Vector::Constant(3, 4.0), Vector::Constant(3, 4.0));
    const Vector viaInterval = containmentSlack(box, z);
    const Vector viaPolytope = containmentSlack(box.toPolytope(), z);
    EXPECT_LT((viaInterval - viaPolytope).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(isContained(z, box), isContained(z, box.toPolytope()));
  }
  Matrix H(0, 2);
  EXPECT_EQ(containmentMargin(HPolytope(H, Vector(0)), Zonotope::origin(2)), kInf);
  EXPECT_THROW((void)containmentSlack(Interval(Vector::Zero(3), Vector::Ones(3)),
                                      Zonotope::origin(2)),
               Error);
}

TEST(Containment, IntervalHullIsTight) {  // (2.7): every face is touched by a vertex
  std::mt19937 rng(23);
  for (Index n : {2, 3}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Zonotope z = test::randomZonotope(rng, n, n + trial % 4);
      const Interval hull = z.intervalHull();
      const std::vector<Vector> verts = vertices(z);
      for (const Vector& v : verts) EXPECT_TRUE(hull.contains(v, 1e-12));
      for (Index i = 0; i < n; ++i) {
        double hi = -kInf, lo = kInf;
        for (const Vector& v : verts) {
          hi = std::max(hi, v(i));
          lo = std::min(lo, v(i));
        }
        EXPECT_NEAR(hi, hull.upper()(i), 1e-9);
        EXPECT_NEAR(lo, hull.lower()(i), 1e-9);
      }
    }
  }
}

TEST(Containment, LpCertificateIsSound) {  // (2.15) never contradicts the exact (2.14)
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> shrink(0.2, 1.2);
  int certified = 0, refuted = 0;
  for (Index n : {2, 3}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Zonotope outer = test::randomZonotope(rng, n, n + 1 + trial % 3, 1.0);
      // Inner: shrunk, rotated-ish copy of outer plus a random zonotope, so both answers occur.
      const Matrix map = shrink(rng) * (Matrix::Identity(n, n) + 0.2 * test::randomMatrix(rng, n, n));
      const Zonotope inner = Zonotope(outer.center() + test::randomVector(rng, n, 0.05),
                                      map * outer.generators()) +
                             Zonotope(Vector::Zero(n), test::randomMatrix(rng, n, 2, 0.1));
      const ZonotopeContainment c = containedIn(inner, outer);
      const double exact = containmentMargin(toHPolytope(outer), inner);
      if (c.contained) {
        ++certified;
        EXPECT_GE(exact, -1e-7) << "n=" << n << " trial=" << trial;
        EXPECT_LE(c.generator_residual, 1e-6);
        EXPECT_LE(c.center_residual, 1e-6);
        EXPECT_LE(c.scaling, 1.0 + 1e-7);
        EXPECT_EQ(c.gamma_matrix.rows(), outer.numGenerators());
        EXPECT_EQ(c.gamma_matrix.cols(), inner.numGenerators());
      }
      if (exact < -1e-7) {
        ++refuted;
        EXPECT_FALSE(c.contained);
        EXPECT_GT(c.scaling, 1.0);
      }
    }
  }
  EXPECT_GT(certified, 3);
  EXPECT_GT(refuted, 3);
}

TEST(Containment, LpScalingMatchesParallelotopeClosedForm) {
  // For a parallelotope outer set (2.15) is exact: s* = max_k (|G2^{-1} G1| 1 + |G2^{-1}(c1-c2)|)_k.
  std::mt19937 rng(25);
  for (int trial = 0; trial < 10; ++trial) {
    const Zonotope outer = test::randomZonotope(rng, 3, 3);
    const Zonotope inner = test::randomZonotope(rng, 3, 5, 0.3);
    const Matrix inv = outer.generators().inverse();
    const double expected = ((inv * inner.generators()).cwiseAbs().rowwise().sum() +
                             (inv * (inner.center() - outer.center())).cwiseAbs())
                                .maxCoeff();
    const ZonotopeContainment c = containedIn(inner, outer);
    ASSERT_TRUE(c.info.optimal());
    EXPECT_NEAR(c.scaling, expected, 1e-6 * (1.0 + expected));
    EXPECT_EQ(c.contained, expected <= 1.0);
  }
}

TEST(Containment, LpSpecialCases) {
  std::mt19937 rng(26);
  const Zonotope z = test::randomZonotope(rng, 3, 6);
  const ZonotopeContainment self = containedIn(z, z);
  EXPECT_TRUE(self.contained);
  EXPECT_NEAR(self.scaling, 1.0, 1e-7);
  const ZonotopeContainment half = containedIn(Zonotope(z.center(), 0.5 * z.generators()), z);
  EXPECT_TRUE(half.contained);
  EXPECT_NEAR(half.scaling, 0.5, 1e-7);
  // G1 outside the range of G2: infeasible LP, a regular "not contained".
  const Zonotope flat(Vector::Zero(3), Matrix::Identity(3, 2));
  const ZonotopeContainment out = containedIn(z, flat);
  EXPECT_FALSE(out.contained);
  EXPECT_EQ(out.scaling, kInf);
  // Point outer set.
  EXPECT_TRUE(containedIn(Zonotope::point(Vector::Ones(2)), Zonotope::point(Vector::Ones(2)))
                  .contained);
  EXPECT_FALSE(containedIn(z, Zonotope::point(Vector::Ones(3))).contained);
  // Point inner set.
  EXPECT_TRUE(containedIn(Zonotope::point(z.center()), z).contained);
  EXPECT_EQ(codeOf([&] { (void)containedIn(z, Zonotope::origin(2)); }), ErrorCode::InvalidInput);
}

// ---- rigorous witness check (verifyContainmentWitness, docs/numerics.md §9.6) ------------

/// <c2 - G2 γ0, G2 Γ0> with random Γ0, γ0 whose row sums |[Γ0 γ0]| 1 are `budget`: inside
/// <c2, G2> with margin 1 - budget (up to the rounding of G2 Γ0).
Zonotope innerWithWitness(std::mt19937& rng, const Zonotope& outer, Index m1, double budget,
                          Matrix& gamma0, Vector& gamma0_vector) {
  const Index m2 = outer.numGenerators();
  Matrix w = test::randomMatrix(rng, m2, m1 + 1).cwiseAbs() + Matrix::Constant(m2, m1 + 1, 0.1);
  const Vector row_scale = budget * w.rowwise().sum().cwiseInverse();
  w = row_scale.asDiagonal() * w;
  std::uniform_int_distribution<int> sign(0, 1);
  for (Index j = 0; j < w.cols(); ++j)
    for (Index k = 0; k < m2; ++k)
      if (sign(rng) == 1) w(k, j) = -w(k, j);
  gamma0 = w.leftCols(m1);
  gamma0_vector = w.col(m1);
  return Zonotope(outer.center() - outer.generators() * gamma0_vector, outer.generators() * gamma0);
}

TEST(ContainmentWitness, RepairsAPerturbedWitness) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 20; ++trial) {
    const Index n = 2 + trial % 4;
    const Zonotope outer = test::randomZonotope(rng, n, n + 1 + trial % 5);
    Matrix gamma0;
    Vector gamma0_vector;
    const Zonotope inner = innerWithWitness(rng, outer, n + 2, 0.9, gamma0, gamma0_vector);
    // A solver's answer: equality rows met to 1e-6 only, which the former tolerance test
    // (residual <= 1e-7 (1 + scale)) rejected.
    const Matrix gamma = gamma0 + test::randomMatrix(rng, gamma0.rows(), gamma0.cols(), 1e-6);
    const Vector gamma_vector = gamma0_vector + test::randomVector(rng, gamma0_vector.size(), 1e-6);
    const double before = (inner.generators() - outer.generators() * gamma).cwiseAbs().maxCoeff();
    EXPECT_GT(before, 1e-7 * (1.0 + outer.generators().cwiseAbs().maxCoeff()));

    const ZonotopeContainment c = verifyContainmentWitness(inner, outer, gamma, gamma_vector);
    EXPECT_TRUE(c.contained) << "trial " << trial << " scaling " << c.scaling;
    EXPECT_TRUE(c.repaired);
    EXPECT_LT(c.generator_residual, 1e-14);
    EXPECT_LT(c.center_residual, 1e-14);
    EXPECT_LT(c.correction_bound, 1e-12);
    EXPECT_NEAR(c.scaling, 0.9, 1e-4);  // the repair moves Γ by O(1e-6)
    EXPECT_EQ(c.gamma_matrix.rows(), outer.numGenerators());
    EXPECT_EQ(c.gamma_matrix.cols(), inner.numGenerators());
    EXPECT_EQ(c.gamma_vector.size(), outer.numGenerators());
  }
}

// One ContainmentWitnessChecker reused for many inner sets answers as a fresh
// verifyContainmentWitness per set, bit for bit: perturbed witnesses (repair with all rows),
// rows at exactly 1 (the repair on the remaining rows only), shifted centres, and an outer set
// with a flat dimension.
TEST(ContainmentWitness, CheckerReusedForManyInnerSetsAnswersAsFreshChecks) {
  std::mt19937 rng(35);
  const Zonotope outer = test::randomZonotope(rng, 4, 7);
  Matrix flat_generators = outer.generators();
  flat_generators.row(3).setZero();
  const Zonotope flat_outer(outer.center(), flat_generators);
  for (const Zonotope* o : {&outer, &flat_outer}) {
    const ContainmentWitnessChecker checker(*o);
    for (int trial = 0; trial < 12; ++trial) {
      Matrix gamma0;
      Vector gamma0_vector;
      const Zonotope inner = innerWithWitness(rng, *o, 3, trial % 3 == 0 ? 1.0 : 0.9, gamma0, gamma0_vector);
      const Matrix gamma = gamma0 + test::randomMatrix(rng, gamma0.rows(), gamma0.cols(), 1e-7);
      const Vector gamma_vector = gamma0_vector + test::randomVector(rng, gamma0_vector.size(), 1e-7);
      const Zonotope shifted(inner.center() + Vector::Constant(4, trial % 4 == 1 ? 1e-3 : 0.0), inner.generators());
      const ZonotopeContainment reused = checker.verify(shifted, gamma, gamma_vector);
      const ZonotopeContainment fresh = verifyContainmentWitness(shifted, *o, gamma, gamma_vector);
      EXPECT_EQ(reused.contained, fresh.contained) << "trial " << trial;
      EXPECT_EQ(reused.scaling, fresh.scaling);
      EXPECT_EQ(reused.correction_bound, fresh.correction_bound);
      EXPECT_EQ(reused.repaired, fresh.repaired);
      EXPECT_EQ(reused.gamma_matrix, fresh.gamma_matrix);
      EXPECT_EQ(reused.gamma_vector, fresh.gamma_vector);
      if (trial % 4 != 1 && trial % 3 != 0) {
        EXPECT_TRUE(reused.contained) << "trial " << trial;
      }
      if (o == &flat_outer && trial % 4 == 1) {
        EXPECT_FALSE(reused.contained);  // the shifted centre leaves the flat dimension 3
      }
    }
  }
}

TEST(ContainmentWitness, ExactWitnessesCertifyWithoutSlack) {
  // Γ = I for inner = outer: every product is exact, the residual is provably 0 and the row
  // sums are exactly 1, so the margin is exactly 0 and the set certifies.
  std::mt19937 rng(32);
  const Zonotope z = test::randomZonotope(rng, 3, 5);
  const ZonotopeContainment self = verifyContainmentWitness(z, z, Matrix::Identity(5, 5), Vector::Zero(5));
  EXPECT_TRUE(self.contained);
  EXPECT_EQ(self.scaling, 1.0);
  EXPECT_EQ(self.correction_bound, 0.0);
  EXPECT_FALSE(self.repaired);
  // A matched generator (weight exactly 1) beside a solved box part: the matched row keeps its
  // exact sum 1, the correction goes to the box rows (cf. the W~ reductions).
  Matrix g2(2, 3);
  g2 << 0.3, 1.0, 0.0, 0.7, 0.0, 1.0;
  const Zonotope outer(Vector::Zero(2), g2);
  Matrix g1(2, 2);
  g1 << 0.3, 0.1 / 3.0, 0.7, 0.2 / 3.0;
  const Zonotope inner(Vector{{0.01, 0.02}}, g1);
  Matrix gamma = Matrix::Zero(3, 2);
  gamma(0, 0) = 1.0;
  gamma(1, 1) = 0.1 / 3.0;
  gamma(2, 1) = 0.2 / 3.0;
  const ZonotopeContainment matched = verifyContainmentWitness(inner, outer, gamma, Vector{{0.0, 0.01, 0.02}});
  EXPECT_TRUE(matched.contained) << matched.scaling;
  EXPECT_EQ(matched.scaling, 1.0);
}

TEST(ContainmentWitness, RejectsASetOutsideByOneInABillion) {
  // outer = <0, [I/2, I/2]> is the box [-1, 1]^3; inner is that box grown by 1e-9.
  Matrix g2(3, 6);
  g2 << 0.5 * Matrix::Identity(3, 3), 0.5 * Matrix::Identity(3, 3);
  const Zonotope outer(Vector::Zero(3), g2);
  const Zonotope inner(Vector::Zero(3), (1.0 + 1e-9) * Matrix::Identity(3, 3));
  Matrix witness(6, 3);
  witness << (1.0 + 1e-9) * Matrix::Identity(3, 3), (1.0 + 1e-9) * Matrix::Identity(3, 3);
  const ZonotopeContainment direct = verifyContainmentWitness(inner, outer, witness, Vector::Zero(6));
  EXPECT_FALSE(direct.contained);
  EXPECT_GT(direct.scaling, 1.0);
  // The LP finds s* = 1 + 1e-9: the former acceptance (scaling <= 1 + tol, tol = 1e-7) said
  // "contained".
  const ZonotopeContainment lp = containedIn(inner, outer);
  EXPECT_FALSE(lp.contained);
  EXPECT_GT(lp.scaling, 1.0);
  EXPECT_LT(lp.scaling, 1.0 + 1e-7);
  ContainmentOptions verdict_only;
  verdict_only.minimize_scaling = false;
  EXPECT_FALSE(containedIn(inner, outer, verdict_only).contained);
  // Shrunk by 1e-9 instead, it certifies: the rigorous bound costs far less than 1e-9.
  const Zonotope smaller(Vector::Zero(3), (1.0 - 1e-9) * Matrix::Identity(3, 3));
  EXPECT_TRUE(containedIn(smaller, outer).contained);
  EXPECT_TRUE(containedIn(smaller, outer, verdict_only).contained);
}

TEST(ContainmentWitness, RankDeficientOuterGenerators) {
  // Zero rows of G2 (a set embedded in a larger space): exact on those rows, full rank on the
  // others.
  Matrix g2 = Matrix::Zero(3, 3);
  g2.topRows(2) << 1.0, 0.0, 0.5, 0.0, 1.0, 0.5;
  const Zonotope outer(Vector::Zero(3), g2);
  Matrix g1 = Matrix::Zero(3, 1);
  g1.topRows(2) << 0.3, 0.2;
  const Zonotope flat(Vector::Zero(3), g1);
  const ZonotopeContainment embedded = verifyContainmentWitness(flat, outer, Matrix{{0.3}, {0.2}, {0.0}}, Vector::Zero(3));
  EXPECT_TRUE(embedded.contained);
  EXPECT_TRUE(containedIn(flat, outer).contained);
  // 1e-17 off the embedding plane is outside (the former tolerance test accepted it).
  const Zonotope off(Vector::Zero(3), Matrix{{0.3}, {0.2}, {1e-17}});
  const ZonotopeContainment lifted = containedIn(off, outer);
  EXPECT_FALSE(lifted.contained);
  EXPECT_EQ(lifted.scaling, kInf);

  // A rank-one G2 without zero rows: a witness certifies only if its residual is provably 0.
  const Zonotope line(Vector::Zero(2), Matrix{{1.0, 2.0}, {1.0, 2.0}});
  const Zonotope part(Vector{{0.25, 0.25}}, Matrix{{0.5}, {0.5}});
  const ZonotopeContainment exact = verifyContainmentWitness(part, line, Matrix{{0.5}, {0.0}}, Vector{{-0.25, 0.0}});
  EXPECT_TRUE(exact.contained);
  EXPECT_EQ(exact.correction_bound, 0.0);
  EXPECT_EQ(exact.scaling, 0.75);
  // Off the line by 1e-12 (no witness exists at all), and an inexact witness of a point on it.
  const Zonotope beside(Vector{{0.25, 0.25}}, Matrix{{0.5}, {0.5 + 1e-12}});
  const ZonotopeContainment no = verifyContainmentWitness(beside, line, Matrix{{0.5}, {0.0}}, Vector{{-0.25, 0.0}});
  EXPECT_FALSE(no.contained);
  EXPECT_EQ(no.correction_bound, kInf);
  // containedIn accepts such a residual within tol only, and says so; tol = 0 does not.
  const ZonotopeContainment loose = containedIn(beside, line);
  EXPECT_TRUE(loose.contained);
  EXPECT_TRUE(loose.within_tolerance);
  ContainmentOptions rigorous;
  rigorous.tol = 0.0;
  EXPECT_FALSE(containedIn(beside, line, rigorous).contained);
  EXPECT_FALSE(containedIn(part, line, rigorous).within_tolerance);
  const ZonotopeContainment inexact =
      verifyContainmentWitness(part, line, Matrix{{0.5 + 1e-12}, {0.0}}, Vector{{-0.25, 0.0}});
  EXPECT_FALSE(inexact.contained);
  EXPECT_FALSE(inexact.repaired);
}

TEST(ContainmentWitness, FlatOuterSetsNeedTheTolerance) {
  // An outer set 1e-17 thick in x3 (full row rank, condition 1e17) and an inner set whose
  // rounding-size x3 part, 1e-16, pokes out of it: truly not contained, and the rigorous check
  // says so; the LP's witness meets x3 within its tolerance, which containedIn accepts for
  // such flat sets only, flagged.
  const Zonotope outer(Vector::Zero(3), Matrix{{1.0, 0.5, 0.0, 0.2}, {0.0, 0.5, 1.0, 0.2}, {1e-17, 0.0, 0.0, 0.0}});
  const Zonotope inner(Vector::Zero(3), Matrix{{0.3}, {0.3}, {1e-16}});
  const ZonotopeContainment exact = verifyContainmentWitness(inner, outer, Matrix{{0.0}, {0.6}, {0.0}, {0.0}}, Vector::Zero(4));
  EXPECT_FALSE(exact.contained);
  EXPECT_FALSE(exact.within_tolerance);
  const ZonotopeContainment flat = containedIn(inner, outer);
  EXPECT_TRUE(flat.contained);
  EXPECT_TRUE(flat.within_tolerance);
  EXPECT_LE(flat.scaling, 1.0);
  ContainmentOptions rigorous;
  rigorous.tol = 0.0;
  EXPECT_FALSE(containedIn(inner, outer, rigorous).contained);
  // The same sets without the x3 part are no longer flat: nothing is accepted within tol.
  const Zonotope outer2(Vector::Zero(2), Matrix{{1.0, 0.5, 0.0, 0.2}, {0.0, 0.5, 1.0, 0.2}});
  const ZonotopeContainment plain = containedIn(Zonotope(Vector::Zero(2), Matrix{{0.3}, {0.3}}), outer2);
  EXPECT_TRUE(plain.contained);
  EXPECT_FALSE(plain.within_tolerance);
  ContainmentOptions negative;
  negative.tol = -1.0;
  EXPECT_EQ(codeOf([&] { (void)containedIn(inner, outer, negative); }), ErrorCode::InvalidInput);
}

TEST(ContainmentWitness, AgreesWithTheLpOnRandomPairs) {
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> shrink(0.3, 1.3);
  ContainmentOptions verdict_only;
  verdict_only.minimize_scaling = false;
  int certified = 0, refuted = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Index n = 2 + trial % 3;
    const Zonotope outer = test::randomZonotope(rng, n, n + 1 + trial % 4);
    const Matrix map = shrink(rng) * (Matrix::Identity(n, n) + 0.2 * test::randomMatrix(rng, n, n));
    const Zonotope inner = Zonotope(outer.center() + test::randomVector(rng, n, 0.05), map * outer.generators()) +
                           Zonotope(Vector::Zero(n), test::randomMatrix(rng, n, 2, 0.1));
    const ZonotopeContainment lp = containedIn(inner, outer);
    const ZonotopeContainment fast = containedIn(inner, outer, verdict_only);
    ASSERT_TRUE(std::isfinite(lp.scaling));
    // Sets the LP finds inside with a margin of at least 1e-6 certify, by either path.
    if (lp.scaling <= 1.0 - 1e-6) {
      ++certified;
      EXPECT_TRUE(lp.contained) << "trial " << trial;
      EXPECT_TRUE(fast.contained) << "trial " << trial;
      EXPECT_LE(fast.scaling, 1.0);
      EXPECT_LE(lp.scaling, fast.scaling + 1e-9);  // the LP's s* is the smallest
    }
    if (lp.scaling > 1.0) {
      ++refuted;
      EXPECT_FALSE(lp.contained);
      EXPECT_FALSE(fast.contained);
    }
    // Never a false "contained": (2.14) on the exact half-space form agrees.
    if (lp.contained || fast.contained) {
      EXPECT_GE(containmentMargin(toHPolytope(outer), inner), -1e-12) << "trial " << trial;
    }
  }
  EXPECT_GT(certified, 10);
  EXPECT_GT(refuted, 10);
}

TEST(ContainmentWitness, ClosedFormWitnessesSkipTheLp) {
  // The return of (3.15): reached generators are (1 - backoff) times initial ones, up to the
  // program's residual, plus generators the LP-free least-norm step absorbs.
  std::mt19937 rng(36);
  ContainmentOptions verdict_only;
  verdict_only.minimize_scaling = false;
  const Zonotope outer = test::randomZonotope(rng, 4, 12);
  Matrix g1(4, 10);
  for (Index j = 0; j < 8; ++j) g1.col(j) = (1.0 - 1e-6) * outer.generators().col(j + 2);
  g1.leftCols(8) += test::randomMatrix(rng, 4, 8, 1e-12);
  g1.rightCols(2) = test::randomMatrix(rng, 4, 2, 1e-14);
  const Zonotope inner(outer.center() + test::randomVector(rng, 4, 1e-14), g1);
  const ZonotopeContainment c = containedIn(inner, outer, verdict_only);
  EXPECT_TRUE(c.contained) << c.scaling;
  EXPECT_EQ(c.info.solver, "closed form (parallel generators)");
  EXPECT_EQ(c.info.num_variables, 0);  // no LP
  EXPECT_GT(1.0 - c.scaling, 5e-7);
  // An inner set deep inside: the least-norm witness certifies.
  const Zonotope small(outer.center(), 0.01 * test::randomMatrix(rng, 4, 5));
  const ZonotopeContainment ln = containedIn(small, outer, verdict_only);
  EXPECT_TRUE(ln.contained);
  EXPECT_EQ(ln.info.solver, "closed form (least norm)");
  // With minimize_scaling (the default) the LP decides and gives the smaller s*.
  const ZonotopeContainment lp = containedIn(small, outer);
  EXPECT_TRUE(lp.contained);
  EXPECT_LE(lp.scaling, ln.scaling + 1e-9);
}

TEST(ContainmentWitness, SmallInnerGeneratorsAreBoxedForTheVerdict) {
  // A return set: a few large generators (here a contracted, mixed copy of the outer ones, so
  // that no closed form applies) and hundreds of small disturbance generators. The verdict
  // needs only the LP with the small ones replaced by their box, with 2 gen(outer) + n kept.
  std::mt19937 rng(37);
  ContainmentOptions verdict_only;
  verdict_only.minimize_scaling = false;
  const Zonotope outer = test::randomZonotope(rng, 3, 10);
  Matrix g1(3, 310);
  g1 << 0.8 * outer.generators() * (Matrix::Identity(10, 10) + 0.05 * test::randomMatrix(rng, 10, 10)),
      test::randomMatrix(rng, 3, 300, 1e-4);
  const Zonotope inner(outer.center(), g1);
  const ZonotopeContainment full = containedIn(inner, outer);
  ASSERT_TRUE(full.contained) << full.scaling;
  const ZonotopeContainment boxed = containedIn(inner, outer, verdict_only);
  EXPECT_TRUE(boxed.contained);
  EXPECT_NE(boxed.info.solver.find("boxed"), std::string::npos) << boxed.info.solver;
  EXPECT_LT(boxed.info.num_variables, full.info.num_variables / 10);
  EXPECT_GE(boxed.scaling, full.scaling - 1e-9);  // boxing can only cost margin
  EXPECT_EQ(boxed.gamma_matrix.cols(), 310);
}

TEST(ContainmentWitness, LpStoppedEarly) {
  // An LP that ends at its iteration limit is no failure if its point, repaired, certifies (or
  // a closed-form witness does); it is one if nothing certifies, and the message says why.
  std::mt19937 rng(35);
  const Zonotope outer = test::randomZonotope(rng, 3, 7);
  const Zonotope inside(outer.center(), 0.5 * outer.generators() + test::randomMatrix(rng, 3, 7, 0.01));
  ContainmentOptions stopped;
  stopped.lp.algorithm = LpAlgorithm::DualSimplex;
  stopped.lp.max_iterations = 1;
  const ZonotopeContainment c = containedIn(inside, outer, stopped);
  EXPECT_TRUE(c.contained) << c.info.solver;
  EXPECT_LE(c.scaling, 1.0);
  const Zonotope outside(outer.center(), 1.5 * outer.generators());
  try {
    (void)containedIn(outside, outer, stopped);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::SolverFailure);
    EXPECT_NE(std::string(e.what()).find("iteration_limit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not certify"), std::string::npos) << e.what();
  }
}

TEST(ContainmentWitness, InvalidInputs) {
  std::mt19937 rng(34);
  const Zonotope inner = test::randomZonotope(rng, 2, 3);
  const Zonotope outer = test::randomZonotope(rng, 2, 4);
  EXPECT_EQ(codeOf([&] { (void)verifyContainmentWitness(inner, outer, Matrix::Zero(3, 4), Vector::Zero(4)); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)verifyContainmentWitness(inner, outer, Matrix::Zero(4, 3), Vector::Zero(3)); }),
            ErrorCode::InvalidInput);
  Matrix nan = Matrix::Zero(4, 3);
  nan(1, 1) = std::nan("");
  EXPECT_EQ(codeOf([&] { (void)verifyContainmentWitness(inner, outer, nan, Vector::Zero(4)); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)verifyContainmentWitness(inner, Zonotope::origin(3), Matrix::Zero(0, 3), Vector::Zero(0)); }),
            ErrorCode::InvalidInput);
}

TEST(Containment, HausdorffDistanceToInterval) {  // (2.8g), closed form
  const Zonotope z(Vector::Zero(2), Matrix::Identity(2, 2));  // [-1, 1]^2
  Vector lo(2), hi(2);
  lo << -0.5, -2.0;
  hi << 2.0, 0.25;
  const Interval box(lo, hi);
  EXPECT_NEAR(hausdorffDistance(z, box), 0.75, 1e-15);
  Vector w(2);
  w << 0.25, 2.0;
  EXPECT_NEAR(hausdorffDistance(z, box, &w), 2.0, 1e-15);  // max(0.5 / 0.25, 0.75 / 2)
  EXPECT_EQ(hausdorffDistance(z, Interval(-Vector::Ones(2), Vector::Ones(2))), 0.0);
  Vector bad(2);
  bad << 1.0, 0.0;
  EXPECT_EQ(codeOf([&] { (void)hausdorffDistance(z, box, &bad); }), ErrorCode::InvalidInput);
  const Vector shortW = Vector::Ones(3);
  EXPECT_EQ(codeOf([&] { (void)hausdorffDistance(z, box, &shortW); }), ErrorCode::InvalidInput);
}

TEST(Containment, HausdorffUpperBound) {
  std::mt19937 rng(27);
  for (int trial = 0; trial < 8; ++trial) {
    const Zonotope inner = test::randomZonotope(rng, 3, 5);
    const Interval outerBox(-Vector::Constant(3, 0.5), Vector::Constant(3, 0.8));
    Vector w = Vector::Ones(3);
    w(trial % 3) = 0.5;
    const double exact = hausdorffDistance(inner, outerBox, &w);
    // For a box outer set the augmented generator matrix is a box again, so (2.15) is exact.
    const double bound = hausdorffDistanceUpperBound(inner, outerBox.toZonotope(), &w);
    EXPECT_NEAR(bound, exact, 1e-6 * (1.0 + exact));
    // A general outer zonotope: the bound certifies inner ⊆ outer ⊕ δ box (exact check).
    const Zonotope outer = test::randomZonotope(rng, 3, 4);
    const double d = hausdorffDistanceUpperBound(inner, outer, &w);
    EXPECT_GE(d, 0.0);
    const Zonotope grown = outer + Zonotope(Vector::Zero(3), Matrix((d * w).asDiagonal()));
    EXPECT_GE(containmentMargin(toHPolytope(grown), inner), -1e-7);
  }
  EXPECT_NEAR(hausdorffDistanceUpperBound(Zonotope::origin(2),
                                          Zonotope(Vector::Zero(2), Matrix::Identity(2, 2))),
              0.0, 1e-9);
}

TEST(Containment, ParameterVector) {  // (2.1), (2.2)
  std::mt19937 rng(28);
  const Zonotope z = test::randomZonotope(rng, 3, 7);
  for (int k = 0; k < 10; ++k) {
    const Vector lambda0 = test::randomLambda(rng, 7);
    const Vector p = z.pointAt(lambda0);
    for (ParameterCost cost :
         {ParameterCost::InfNorm, ParameterCost::OneNorm, ParameterCost::Feasibility}) {
      const Vector lambda = parameterVector(z, p, cost);
      ASSERT_EQ(lambda.size(), 7);
      EXPECT_LE(lambda.cwiseAbs().maxCoeff(), 1.0);
      EXPECT_LT((z.pointAt(lambda) - p).cwiseAbs().maxCoeff(), 1e-6);
      if (cost == ParameterCost::InfNorm) {
        EXPECT_LE(lambda.cwiseAbs().maxCoeff(), lambda0.cwiseAbs().maxCoeff() + 1e-7);
      }
      if (cost == ParameterCost::OneNorm) {
        EXPECT_LE(lambda.cwiseAbs().sum(), lambda0.cwiseAbs().sum() + 1e-7);
      }
    }
  }
  // Outside: the support-maximising vertex pushed outwards.
  const Vector d = test::randomDirection(rng, 3);
  const Vector far = z.center() + z.generators() * (z.generators().transpose() * d)
                                                       .cwiseSign() + 0.01 * d;
  EXPECT_EQ(codeOf([&] { (void)parameterVector(z, far); }), ErrorCode::Infeasible);
  EXPECT_EQ(codeOf([&] { (void)parameterVector(z, Vector::Zero(2)); }), ErrorCode::InvalidInput);

  // Parallelotope: closed form (2.2).
  const Zonotope par = test::randomZonotope(rng, 3, 3);
  const Vector l0 = test::randomLambda(rng, 3);
  EXPECT_LT((parameterVector(par, par.pointAt(l0)) - l0).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(codeOf([&] { (void)parameterVector(par, par.pointAt(1.01 * Vector::Ones(3))); }),
            ErrorCode::Infeasible);
  // Point zonotope.
  EXPECT_EQ(parameterVector(Zonotope::point(Vector::Ones(2)), Vector::Ones(2)).size(), 0);
  EXPECT_EQ(codeOf([&] {
              (void)parameterVector(Zonotope::point(Vector::Ones(2)), Vector::Zero(2));
            }),
            ErrorCode::Infeasible);
}

}  // namespace
}  // namespace safeset
