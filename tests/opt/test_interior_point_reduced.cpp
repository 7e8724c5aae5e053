// The reduced Newton method of the interior point method (src/opt/interior_point_reduced.cpp)
// against the explicit normal matrix M = A Theta A^T + delta I (its block equalities exact),
// and inside solveInteriorPoint against Clp on a (3.20)-like chain program.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "../../src/opt/interior_point_kkt.hpp"
#include "safeset/opt/interior_point.hpp"
#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/lp_solver.hpp"

namespace safeset {
namespace {

// The internal layout of a block-angular synthesis program: per block equality rows over the
// core columns (a chain), epigraph pairs a^T x - t - s = 0 (slack s private, leaf t), one Q row
// without a leaf, linking rows over the leaves (and one core column), a column in linking
// rows alone, and slacks for every inequality row.
struct InternalProgram {
  SparseMatrix a;
  std::vector<char> linking, equality, free_columns;
};

InternalProgram internalProgram(unsigned seed, int blocks, int core, int eqs, int leaves, int links,
                                bool bounded_core) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Triplet> tr;
  InternalProgram p;
  int row = 0, col = 0;
  std::vector<std::vector<int>> leaf_cols(static_cast<std::size_t>(blocks));
  std::vector<int> bounded;
  for (int b = 0; b < blocks; ++b) {
    const int c0 = col;
    col += core;
    if (bounded_core) bounded.push_back(c0 + core - 1);
    for (int e = 0; e < eqs; ++e, ++row) {  // chain-like: a diagonal entry keeps full row rank
      tr.emplace_back(row, c0 + e, 1.0);
      for (int c = 0; c < core; ++c)
        if (c != e && u(rng) > 0.3) tr.emplace_back(row, c0 + c, u(rng));
      p.linking.push_back(0);
      p.equality.push_back(1);
    }
    for (int t = 0; t < leaves; ++t) {
      const int tc = col++;
      leaf_cols[static_cast<std::size_t>(b)].push_back(tc);
      bounded.push_back(tc);
      for (int sign = 0; sign < 2; ++sign, ++row) {
        for (int c = 0; c < core; ++c)
          if (u(rng) > 0.0) tr.emplace_back(row, c0 + c, (sign == 0 ? 1.0 : -1.0) * u(rng));
        tr.emplace_back(row, tc, -1.0);
        p.linking.push_back(0);
        p.equality.push_back(0);
      }
    }
    for (int c = 0; c < core; ++c)
      if (u(rng) > 0.0) tr.emplace_back(row, c0 + c, u(rng));
    tr.emplace_back(row, c0, 0.5);
    p.linking.push_back(0);
    p.equality.push_back(0);
    ++row;
  }
  for (int l = 0; l < links; ++l, ++row) {
    for (int b = 0; b < blocks; ++b) tr.emplace_back(row, leaf_cols[static_cast<std::size_t>(b)][static_cast<std::size_t>(l % leaves)], 1.0);
    tr.emplace_back(row, 0, 0.5);
    p.linking.push_back(1);
    p.equality.push_back(0);
  }
  const int only_linking = col++;
  tr.emplace_back(row - 1, only_linking, 1.0);
  tr.emplace_back(row - 2, only_linking, -2.0);
  bounded.push_back(only_linking);
  const int m = row;
  for (int i = 0; i < m; ++i)
    if (p.equality[static_cast<std::size_t>(i)] == 0) {
      bounded.push_back(col);
      tr.emplace_back(i, col++, -1.0);
    }
  p.a.resize(m, col);
  p.a.setFromTriplets(tr.begin(), tr.end());
  p.free_columns.assign(static_cast<std::size_t>(col), 1);
  for (const int c : bounded) p.free_columns[static_cast<std::size_t>(c)] = 0;
  return p;
}

TEST(ReducedNormalSolver, SolvesTheNormalEquationsWithExactBlockEqualities) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    const bool bounded_core = seed % 2 == 0;
    const InternalProgram p = internalProgram(seed, 3, 7, 3, 4, 3, bounded_core);
    detail::ReducedNormalSolver solver(p.a, p.linking, p.free_columns);
    ASSERT_TRUE(solver.applicable());
    EXPECT_GT(solver.estimatedFlops(), 0.0);
    ASSERT_TRUE(solver.prepare());
    EXPECT_EQ(solver.stats().num_blocks, 3);
    EXPECT_EQ(solver.stats().num_linking_rows, 3);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // Weights over many orders of magnitude, as near an optimum: bounds and slacks at 1e-8..1e8.
    for (const double spread : {1.0, 4.0, 8.0}) {
      SCOPED_TRACE(spread);
      Vector theta(p.a.cols());
      for (Index j = 0; j < theta.size(); ++j)
        theta[j] = p.free_columns[static_cast<std::size_t>(j)] != 0 ? 1e6 : std::pow(10.0, spread * u(rng));
      const double delta = 1e-10;
      ASSERT_TRUE(solver.factor(theta, delta));
      const Matrix ad(p.a);
      Matrix m = ad * theta.asDiagonal() * ad.transpose();
      for (Index i = 0; i < m.rows(); ++i)
        if (p.equality[static_cast<std::size_t>(i)] == 0) m(i, i) += delta;
      // The backward error of one solve grows with the spread (the variable-space matrices
      // lose what the active rows' small d_i carry); a few refinement steps, as the interior
      // point method makes them, recover it.
      const Vector r = Vector::Random(p.a.rows());
      Vector y = r;
      solver.solve(y);
      const double m_norm = m.cwiseAbs().rowwise().sum().maxCoeff();
      const auto backward = [&](const Vector& v) {  // normwise backward error
        return (m * v - r).lpNorm<Eigen::Infinity>() / (r.lpNorm<Eigen::Infinity>() + m_norm * v.lpNorm<Eigen::Infinity>());
      };
      EXPECT_LE(backward(y), spread <= 4.0 ? 1e-10 : 1e-2);
      for (int step = 0; step < 4; ++step) {
        Vector correction = r - m * y;
        solver.solve(correction);
        y += correction;
      }
      EXPECT_LE(backward(y), spread <= 4.0 ? 1e-14 : 1e-6);
    }
  }
}

TEST(ReducedNormalSolver, RankDeficientEqualitiesAreNotPrepared) {
  InternalProgram p = internalProgram(3, 2, 5, 2, 2, 2, false);
  // Make the second equality of block 0 a copy of the first.
  Matrix ad(p.a);
  ad.row(1) = ad.row(0);
  p.a = ad.sparseView();
  detail::ReducedNormalSolver solver(p.a, p.linking, p.free_columns);
  EXPECT_FALSE(solver.prepare());
  EXPECT_FALSE(solver.prepare());  // the same answer again (the Automatic choice asks twice)
}

// A (3.20)-like program: per generator column a chain of free state variables g_k (equality
// rows g_{k+1} = A g_k + B v_k), |h_i^T g_k| <= t_ik epigraphs, and linking row sums
// sum_j t_ijk <= 1 - h_i^T c; maximise the scalings s_j (g_0 = s_j e_j).
LinearProgram chainProgram(unsigned seed, int n, int gens, int steps) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix a = Matrix::Identity(n, n) * 0.9;
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = 0.1 * u(rng);
  LinearProgram lp;
  std::vector<std::vector<std::vector<Index>>> t(static_cast<std::size_t>(gens));
  for (int j = 0; j < gens; ++j) {
    const Index s = lp.addVariable(0.0, 10.0, 1.0);
    VariableBlock g = lp.addVariables(n);
    for (int i = 0; i < n; ++i) lp.addRow({{g[i], 1.0}, {s, i == j % n ? -1.0 : 0.0}}, 0.0, 0.0);
    for (int k = 0; k < steps; ++k) {
      const VariableBlock next = lp.addVariables(n);
      const Index v = lp.addVariable(-5.0, 5.0);
      for (int i = 0; i < n; ++i) {
        std::vector<Term> terms{{next[i], -1.0}, {v, i == n - 1 ? 1.0 : 0.0}};
        for (int c = 0; c < n; ++c)
          if (a(i, c) != 0.0) terms.push_back({g[c], a(i, c)});
        lp.addRow(terms, 0.0, 0.0);
      }
      g = next;
      t[static_cast<std::size_t>(j)].emplace_back();
      for (int i = 0; i < n; ++i) {
        const Term e{g[i], 1.0};
        t[static_cast<std::size_t>(j)].back().push_back(lp.addAbsEpigraph(std::span<const Term>(&e, 1)));
      }
    }
  }
  for (int k = 0; k < steps; ++k)
    for (int i = 0; i < n; ++i) {
      std::vector<Term> terms;
      for (int j = 0; j < gens; ++j) terms.push_back({t[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)][static_cast<std::size_t>(i)], 1.0});
      const Index row = lp.addRow(terms, -kInf, 1.0);
      lp.markLinking(row);
    }
  return lp;
}

TEST(ReducedNormalSolver, ChainProgramAgreesWithClp) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const LinearProgram lp = chainProgram(seed, 4, 6, 6);
    LpOptions clp;
    clp.maximize = true;
    clp.algorithm = LpAlgorithm::DualSimplex;
    const LpSolution reference = solveLp(lp, clp);
    ASSERT_EQ(reference.info.status, SolveStatus::Optimal) << reference.info.message;
    for (const double sign : {1.0, -1.0}) {  // maximise and minimise (scalings at their bounds)
      InteriorPointOptions o;
      o.maximize = sign > 0.0;
      o.newton = InteriorPointNewton::Reduced;
      const InteriorPointSolution sol = solveInteriorPoint(lp, {}, o);
      ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
      EXPECT_EQ(sol.structure.newton, InteriorPointNewton::Reduced);
      // The probe hands an iteration to the fallback where the reduced solve is too inaccurate
      // (near the optimum of these small programs, once or twice); most stay reduced.
      EXPECT_LE(2 * sol.structure.fallback_factorizations, sol.info.iterations) << sol.info.message;
      EXPECT_GT(sol.structure.reduced_flops, 0.0);
      const double expected = sign > 0.0 ? reference.info.objective : 0.0;
      EXPECT_NEAR(sol.info.objective, expected, 1e-6 * (1.0 + std::abs(expected)));
    }
  }
}

}  // namespace
}  // namespace safeset
