// Max-det IPM tests. The oracle is CSDP (libsdp-dev), used only here: log det is cast as an
// SDP through the geometric mean (Ben-Tal & Nemirovski): (det B)^(1/n) >= t iff some lower
// triangular D gives [[B, D], [D^T, Diag(D)]] >= 0 and geometric_mean(D_11..D_nn) >= t; the
// geometric mean of 2^k numbers is a tree of 2x2 blocks [[u, w], [w, v]] >= 0 (w^2 <= u v), the
// leaves beyond n being t itself.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <tuple>
#include <vector>

extern "C" {
#include <csdp/declarations.h>
}

#include "safeset/core/error.hpp"
#include "safeset/opt/interior_point.hpp"
#include "safeset/opt/log_sum.hpp"
#include "safeset/opt/maxdet.hpp"

namespace safeset {
namespace {

// ---- a minimal CSDP front end (max tr(C X) s.t. tr(A_i X) = a_i, X >= 0 block diagonal) ----

struct SdpEntry {
  int block;           // 1-based
  int i, j;            // 1-based, within the block
  double coefficient;  // of X_ij in the constraint (or objective), any i, j
};

struct SdpResult {
  int code = -1;
  double primal_objective = 0.0;
  std::vector<Matrix> blocks;  // X, one dense matrix per block (diagonal blocks as diagonals)
};

class CsdpProblem {
 public:
  int addMatrixBlock(int size) { return addBlock(MATRIX, size); }
  int addDiagBlock(int size) { return addBlock(DIAG, size); }
  void addConstraint(const std::vector<SdpEntry>& entries, double rhs) {
    constraints_.push_back(entries);
    rhs_.push_back(rhs);
  }
  void addObjective(const SdpEntry& e) { objective_.push_back(e); }

  SdpResult solve() const {
    const int nb = static_cast<int>(sizes_.size());
    const int k = static_cast<int>(constraints_.size());
    int total = 0;
    for (const int s : sizes_) total += s;
    // CSDP frees everything itself (free_prob), so all arrays come from malloc/calloc.
    blockmatrix c{};
    c.nblocks = nb;
    c.blocks =
        static_cast<blockrec*>(std::calloc(static_cast<std::size_t>(nb + 1), sizeof(blockrec)));
    for (int b = 1; b <= nb; ++b) {
      const int s = sizes_[static_cast<std::size_t>(b - 1)];
      c.blocks[b].blockcategory = kinds_[static_cast<std::size_t>(b - 1)];
      c.blocks[b].blocksize = s;
      const std::size_t count = kinds_[static_cast<std::size_t>(b - 1)] == MATRIX
                                    ? static_cast<std::size_t>(s) * static_cast<std::size_t>(s)
                                    : static_cast<std::size_t>(s + 1);
      c.blocks[b].data.mat = static_cast<double*>(std::calloc(count, sizeof(double)));
    }
    for (const SdpEntry& e : objective_) {
      blockrec& blk = c.blocks[e.block];
      if (blk.blockcategory == DIAG) {
        blk.data.vec[e.i] += e.coefficient;
      } else if (e.i == e.j) {
        blk.data.mat[ijtok(e.i, e.j, blk.blocksize)] += e.coefficient;
      } else {  // tr(C X) counts C_ij X_ij twice for a symmetric C
        blk.data.mat[ijtok(e.i, e.j, blk.blocksize)] += 0.5 * e.coefficient;
        blk.data.mat[ijtok(e.j, e.i, blk.blocksize)] += 0.5 * e.coefficient;
      }
    }
    double* a = static_cast<double*>(std::malloc(sizeof(double) * static_cast<std::size_t>(k + 1)));
    auto* cons = static_cast<constraintmatrix*>(
        std::calloc(static_cast<std::size_t>(k + 1), sizeof(constraintmatrix)));
    for (int r = 1; r <= k; ++r) {
      a[r] = rhs_[static_cast<std::size_t>(r - 1)];
      // Upper-triangle entries per block, duplicates summed, off-diagonal coefficients halved.
      std::map<int, std::map<std::pair<int, int>, double>> by_block;
      for (const SdpEntry& e : constraints_[static_cast<std::size_t>(r - 1)]) {
        const bool diag = e.i == e.j;
        by_block[e.block][{std::min(e.i, e.j), std::max(e.i, e.j)}] +=
            diag ? e.coefficient : 0.5 * e.coefficient;
      }
      // The list must run in increasing block order: prepend from the highest block down.
      for (auto it = by_block.rbegin(); it != by_block.rend(); ++it) {
        auto* sb = static_cast<sparseblock*>(std::calloc(1, sizeof(sparseblock)));
        const auto m = it->second.size();
        sb->blocknum = it->first;
        sb->blocksize = sizes_[static_cast<std::size_t>(it->first - 1)];
        sb->constraintnum = r;
        sb->numentries = static_cast<int>(m);
        sb->entries = static_cast<double*>(std::malloc(sizeof(double) * (m + 1)));
        sb->iindices = static_cast<int*>(std::malloc(sizeof(int) * (m + 1)));
        sb->jindices = static_cast<int*>(std::malloc(sizeof(int) * (m + 1)));
        int q = 1;
        for (const auto& [ij, v] : it->second) {
          sb->iindices[q] = ij.first;
          sb->jindices[q] = ij.second;
          sb->entries[q] = v;
          ++q;
        }
        sb->next = cons[r].blocks;
        cons[r].blocks = sb;
      }
    }
    blockmatrix x{}, z{};
    double* y = nullptr;
    double pobj = 0.0, dobj = 0.0;
    // CSDP prints its progress to stdout; silence it for the duration of the solve.
    std::fflush(stdout);
    const int saved = dup(STDOUT_FILENO);
    std::FILE* devnull = std::fopen("/dev/null", "w");
    dup2(fileno(devnull), STDOUT_FILENO);
    initsoln(total, k, c, a, cons, &x, &y, &z);
    SdpResult result;
    result.code = easy_sdp(total, k, c, a, cons, 0.0, &x, &y, &z, &pobj, &dobj);
    std::fflush(stdout);
    dup2(saved, STDOUT_FILENO);
    close(saved);
    std::fclose(devnull);
    result.primal_objective = pobj;
    for (int b = 1; b <= nb; ++b) {
      const int s = x.blocks[b].blocksize;
      Matrix m = Matrix::Zero(s, s);
      for (int i = 1; i <= s; ++i) {
        for (int j = 1; j <= s; ++j) {
          if (x.blocks[b].blockcategory == DIAG) {
            if (i == j) m(i - 1, i - 1) = x.blocks[b].data.vec[i];
          } else {
            m(i - 1, j - 1) = x.blocks[b].data.mat[ijtok(i, j, s)];
          }
        }
      }
      result.blocks.push_back(m);
    }
    free_prob(total, k, c, a, cons, x, y, z);
    return result;
  }

 private:
  int addBlock(blockcat kind, int size) {
    kinds_.push_back(kind);
    sizes_.push_back(size);
    return static_cast<int>(sizes_.size());
  }
  std::vector<blockcat> kinds_;
  std::vector<int> sizes_;
  std::vector<std::vector<SdpEntry>> constraints_;
  std::vector<double> rhs_;
  std::vector<SdpEntry> objective_;
};

// ---- the test problem: the largest ellipsoid {c + B u : |u| <= 1} whose 2n points c +- B e_j
// lie in the polytope {x : a_k^T x <= b_k} (docs/numerics.md §3.8: c + B e_i in Z, max-det) ----

struct Polytope {
  Matrix a;
  Vector b;
};

Polytope randomPolytope(std::mt19937& rng, int n, int extra_facets) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.5, 1.5);
  const int k = 2 * n + extra_facets;
  Polytope p{Matrix::Zero(k, n), Vector(k)};
  for (int i = 0; i < n; ++i) {  // a box keeps it bounded
    p.a(2 * i, i) = 1.0;
    p.a(2 * i + 1, i) = -1.0;
  }
  for (int r = 2 * n; r < k; ++r) {
    for (int i = 0; i < n; ++i) p.a(r, i) = g(rng);
    p.a.row(r).normalize();
  }
  for (int r = 0; r < k; ++r) p.b[r] = (r < 2 * n ? 2.0 : 1.0) * u(rng);
  return p;
}

struct EllipsoidProblem {
  MaxDetProblem maxdet;
  VariableBlock centre;
};

EllipsoidProblem ellipsoidMaxDet(const Polytope& p) {
  const auto n = p.a.cols();
  EllipsoidProblem e;
  e.maxdet.n = n;
  e.centre = e.maxdet.lp.addVariables(n);
  e.maxdet.sym_matrix = addSymmetricMatrix(e.maxdet.lp, n);
  std::vector<Term> row;
  for (Index k = 0; k < p.a.rows(); ++k) {
    for (Index j = 0; j < n; ++j) {
      for (const double sign : {1.0, -1.0}) {  // a_k^T (c +- B e_j) <= b_k
        row.clear();
        for (Index i = 0; i < n; ++i) {
          row.push_back({e.centre[i], p.a(k, i)});
          row.push_back({e.maxdet.sym_matrix[symmetricIndex(i, j)], sign * p.a(k, i)});
        }
        e.maxdet.lp.addRow(row, -kInf, p.b[k]);
      }
    }
  }
  return e;
}

struct OracleAnswer {
  int code;
  double log_det;
  Matrix b;
};

OracleAnswer csdpEllipsoid(const Polytope& p) {
  const int n = static_cast<int>(p.a.cols());
  const int facets = static_cast<int>(p.a.rows());
  int leaves = 1;
  while (leaves < n) leaves *= 2;
  CsdpProblem sdp;
  const int big = sdp.addMatrixBlock(2 * n);  // [[B, D], [D^T, Diag(D)]]
  std::vector<int> nodes;                     // the geometric-mean tree, root first
  for (int v = 0; v < leaves - 1; ++v) nodes.push_back(sdp.addMatrixBlock(2));
  const int lp = sdp.addDiagBlock(2 * n + 2 * n * facets);  // c+, c-, slacks
  for (int i = 1; i <= n; ++i) {
    for (int j = i + 1; j <= n; ++j) {
      sdp.addConstraint({{big, i, n + j, 1.0}}, 0.0);      // D lower triangular
      sdp.addConstraint({{big, n + i, n + j, 1.0}}, 0.0);  // Diag(D) diagonal
    }
    sdp.addConstraint({{big, n + i, n + i, 1.0}, {big, i, n + i, -1.0}}, 0.0);
  }
  // Tree in heap order: node v has children 2v+1, 2v+2; indices >= leaves-1 are leaves.
  const SdpEntry root_value{nodes[0], 1, 2, 1.0};
  auto value = [&](int v) -> SdpEntry {
    if (v < leaves - 1) return {nodes[static_cast<std::size_t>(v)], 1, 2, 1.0};
    const int leaf = v - (leaves - 1);
    return leaf < n ? SdpEntry{big, n + leaf + 1, n + leaf + 1, 1.0} : root_value;
  };
  for (int v = 0; v < leaves - 1; ++v) {
    const int blk = nodes[static_cast<std::size_t>(v)];
    for (int side = 0; side < 2; ++side) {
      SdpEntry child = value(2 * v + 1 + side);
      child.coefficient = -1.0;
      sdp.addConstraint({{blk, side + 1, side + 1, 1.0}, child}, 0.0);
    }
  }
  sdp.addObjective(root_value);
  int slack = 2 * n + 1;
  for (int k = 0; k < facets; ++k) {
    for (int j = 0; j < n; ++j) {
      for (const double sign : {1.0, -1.0}) {
        std::vector<SdpEntry> row;
        for (int i = 0; i < n; ++i) {
          row.push_back({lp, i + 1, i + 1, p.a(k, i)});
          row.push_back({lp, n + i + 1, n + i + 1, -p.a(k, i)});
          row.push_back({big, i + 1, j + 1, sign * p.a(k, i)});
        }
        row.push_back({lp, slack, slack, 1.0});
        ++slack;
        sdp.addConstraint(row, p.b[k]);
      }
    }
  }
  const SdpResult r = sdp.solve();
  return {r.code, n * std::log(r.primal_objective), r.blocks[0].topLeftCorner(n, n)};
}

TEST(MaxDet, UnitDiagonalGivesIdentity) {
  // max log det B  s.t.  B_ii <= 1: Hadamard's inequality gives B = I.
  for (Index n = 1; n <= 5; ++n) {
    MaxDetProblem problem;
    problem.n = n;
    problem.sym_matrix = addSymmetricMatrix(problem.lp, n);
    for (Index i = 0; i < n; ++i) {
      problem.lp.setBounds(problem.sym_matrix[symmetricIndex(i, i)], -kInf, 1.0);
    }
    const MaxDetSolution sol = solveMaxDet(problem);
    ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
    EXPECT_NEAR(sol.info.objective, 0.0, 1e-8);
    EXPECT_LE((sol.b - Matrix::Identity(n, n)).lpNorm<Eigen::Infinity>(), 1e-7);
  }
}

TEST(MaxDet, EllipsoidInPolytopeMatchesCsdp) {
  std::mt19937 rng(2024);
  for (int n = 2; n <= 6; ++n) {
    for (int trial = 0; trial < (n <= 4 ? 2 : 1); ++trial) {
      const Polytope p = randomPolytope(rng, n, 2 * n);
      const EllipsoidProblem e = ellipsoidMaxDet(p);
      const MaxDetSolution sol = solveMaxDet(e.maxdet);
      SCOPED_TRACE("n=" + std::to_string(n) + " trial=" + std::to_string(trial));
      ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
      EXPECT_LE(sol.info.max_primal_residual, 1e-8);
      const OracleAnswer oracle = csdpEllipsoid(p);
      ASSERT_TRUE(oracle.code == 0 || oracle.code == 3) << "csdp code " << oracle.code;
      EXPECT_NEAR(sol.info.objective, oracle.log_det, 1e-6 * (1.0 + std::abs(oracle.log_det)));
      EXPECT_LE((sol.b - oracle.b).lpNorm<Eigen::Infinity>(), 1e-4);
      // Every point c +- B e_j lies in the polytope.
      const Vector c = sol.x.segment(e.centre.start, n);
      for (Index j = 0; j < n; ++j) {
        EXPECT_LE((p.a * (c + sol.b.col(j)) - p.b).maxCoeff(), 1e-8);
        EXPECT_LE((p.a * (c - sol.b.col(j)) - p.b).maxCoeff(), 1e-8);
      }
    }
  }
}

TEST(MaxDet, IpoptLogDetPathAgreesWithTheDenseMethod) {
  // maximizeLogDetLogSum (sparse, Ipopt) is the dense IPM's counterpart for large programs.
  std::mt19937 rng(77);
  for (int n = 2; n <= 5; ++n) {
    const Polytope p = randomPolytope(rng, n, 2 * n);
    const EllipsoidProblem e = ellipsoidMaxDet(p);
    const MaxDetSolution dense = solveMaxDet(e.maxdet);
    ASSERT_EQ(dense.info.status, SolveStatus::Optimal) << dense.info.message;
    const LogSumSolution sparse =
        maximizeLogDetLogSum(e.maxdet.lp, {}, LogDetTerm{e.maxdet.sym_matrix, n, 1.0});
    SCOPED_TRACE("n=" + std::to_string(n));
    ASSERT_EQ(sparse.info.status, SolveStatus::Optimal) << sparse.info.message;
    EXPECT_NEAR(sparse.info.objective, dense.info.objective, 1e-6 * (1.0 + std::abs(dense.info.objective)));
    const Matrix b = symmetricFromVariables(sparse.x, e.maxdet.sym_matrix, n);
    EXPECT_LE((b - dense.b).lpNorm<Eigen::Infinity>(), 1e-4);
  }
  LinearProgram bad;
  const VariableBlock sym = addSymmetricMatrix(bad, 2);
  EXPECT_THROW((void)maximizeLogDetLogSum(bad, {}, LogDetTerm{sym, 3, 1.0}), Error);
  EXPECT_THROW((void)maximizeLogDetLogSum(bad, {}, LogDetTerm{sym, 2, 0.0}), Error);
}

TEST(MaxDet, StructuredLogDetAgreesWithTheDenseMethod) {
  // The structured interior point method with a log det term, both Newton methods, with and
  // without the rows of B marked linking (the blocks method then has one block per centre
  // coordinate chain and B in linking rows alone), and with the point of B e_j as variables
  // (the (3.20) form: B e_j = G mu_j in equality rows).
  std::mt19937 rng(78);
  for (int n = 2; n <= 6; ++n) {
    const Polytope p = randomPolytope(rng, n, 2 * n);
    EllipsoidProblem e = ellipsoidMaxDet(p);
    const MaxDetSolution dense = solveMaxDet(e.maxdet);
    ASSERT_EQ(dense.info.status, SolveStatus::Optimal) << dense.info.message;
    for (const bool mark : {false, true}) {
      LinearProgram lp = e.maxdet.lp;
      if (mark) lp.markLinking(0, lp.numRows());
      for (const InteriorPointNewton newton : {InteriorPointNewton::Blocks, InteriorPointNewton::Supernodal}) {
        SCOPED_TRACE("n=" + std::to_string(n) + " linking=" + std::to_string(mark) +
                     " newton=" + std::to_string(static_cast<int>(newton)));
        InteriorPointOptions o;
        o.maximize = true;
        o.newton = newton;
        const InteriorPointSolution s = solveInteriorPoint(lp, {}, LogDetTerm{e.maxdet.sym_matrix, n, 1.0}, o);
        ASSERT_EQ(s.info.status, SolveStatus::Optimal) << s.info.message;
        EXPECT_NEAR(s.info.objective, dense.info.objective, 1e-6 * (1.0 + std::abs(dense.info.objective)));
        const Matrix b = symmetricFromVariables(s.x, e.maxdet.sym_matrix, n);
        EXPECT_LE((b - dense.b).lpNorm<Eigen::Infinity>(), 1e-4);
        EXPECT_LE(s.info.max_primal_residual, 1e-7);
      }
    }
    // Through maximizeLogDetLogSum's structured back-end, with a weighted log term and a
    // linear cost on the centre as well, against Ipopt.
    LinearProgram lp = e.maxdet.lp;
    const VariableBlock t = lp.addVariables(1, 0.0, 1.0);
    lp.addRow({{t[0], 1.0}, {e.centre[0], -0.1}}, -kInf, 0.5);
    lp.setCost(e.centre[1], 0.3);
    LogSumOptions structured;
    structured.backend = LogSumBackend::StructuredInteriorPoint;
    LogSumOptions ipopt;
    ipopt.backend = LogSumBackend::Ipopt;
    const std::vector<Term> logs{{t[0], 0.5}};
    const LogSumSolution a = maximizeLogDetLogSum(lp, logs, LogDetTerm{e.maxdet.sym_matrix, n, 2.0}, structured);
    const LogSumSolution b = maximizeLogDetLogSum(lp, logs, LogDetTerm{e.maxdet.sym_matrix, n, 2.0}, ipopt);
    ASSERT_EQ(a.info.status, SolveStatus::Optimal) << a.info.message;
    ASSERT_EQ(b.info.status, SolveStatus::Optimal) << b.info.message;
    EXPECT_EQ(a.info.solver, "structured-ipm");
    EXPECT_NEAR(a.info.objective, b.info.objective, 1e-6 * (1.0 + std::abs(b.info.objective)));
  }
  LinearProgram bad;
  const VariableBlock sym = addSymmetricMatrix(bad, 2);
  EXPECT_THROW((void)solveInteriorPoint(bad, {}, LogDetTerm{sym, 3, 1.0}), Error);
  EXPECT_THROW((void)solveInteriorPoint(bad, {}, LogDetTerm{sym, 2, -1.0}), Error);
  const std::vector<Term> inside{{sym[0], 1.0}};
  EXPECT_THROW((void)solveInteriorPoint(bad, inside, LogDetTerm{sym, 2, 1.0}), Error);
}

TEST(MaxDet, ScalingThePolytopeShiftsTheObjective) {
  // Scaling the polytope by alpha scales B by alpha: log det grows by n log(alpha).
  std::mt19937 rng(8);
  const int n = 4;
  const Polytope p = randomPolytope(rng, n, 2 * n);
  const MaxDetSolution base = solveMaxDet(ellipsoidMaxDet(p).maxdet);
  ASSERT_EQ(base.info.status, SolveStatus::Optimal) << base.info.message;
  for (const double alpha : {1e-6, 1e-3, 1e3, 1e6}) {
    Polytope scaled = p;
    scaled.b *= alpha;
    const MaxDetSolution sol = solveMaxDet(ellipsoidMaxDet(scaled).maxdet);
    SCOPED_TRACE("alpha=" + std::to_string(alpha));
    ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
    EXPECT_NEAR(sol.info.objective, base.info.objective + n * std::log(alpha), 1e-7);
    EXPECT_LE((sol.b / alpha - base.b).lpNorm<Eigen::Infinity>(), 1e-6);
  }
}

TEST(MaxDet, SparseNormalMatrixPathAgreesWithDense) {
  // The ellipsoid rows are dense enough for the BLAS-3 path; 60 extra box variables (cost -1,
  // optimum 0) make G sparse, so the same B must come out of the sparse accumulation.
  std::mt19937 rng(5);
  const Polytope p = randomPolytope(rng, 4, 4);
  EllipsoidProblem dense = ellipsoidMaxDet(p);
  EllipsoidProblem sparse = ellipsoidMaxDet(p);
  const VariableBlock extra = sparse.maxdet.lp.addVariables(60, 0.0, 1.0);
  for (Index k = 0; k < extra.size; ++k) sparse.maxdet.lp.setCost(extra[k], -1.0);
  const MaxDetSolution a = solveMaxDet(dense.maxdet);
  const MaxDetSolution b = solveMaxDet(sparse.maxdet);
  ASSERT_EQ(a.info.status, SolveStatus::Optimal) << a.info.message;
  ASSERT_EQ(b.info.status, SolveStatus::Optimal) << b.info.message;
  EXPECT_NEAR(a.info.objective, b.info.objective, 1e-7);
  EXPECT_LE((a.b - b.b).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LE(b.x.segment(extra.start, extra.size).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(MaxDet, EqualityRowsAndLinearCost) {
  // max log det B - lambda t  s.t.  B_ii <= u, u - t = 0:  B = (n / lambda) I, t = n / lambda.
  const Index n = 3;
  const double lambda = 2.0;
  MaxDetProblem problem;
  problem.n = n;
  const Index t = problem.lp.addVariable(-kInf, kInf, -lambda);
  const Index u = problem.lp.addVariable();
  problem.sym_matrix = addSymmetricMatrix(problem.lp, n);
  problem.lp.addRow({{u, 1.0}, {t, -1.0}}, 0.0, 0.0);
  for (Index i = 0; i < n; ++i) {
    problem.lp.addRow({{problem.sym_matrix[symmetricIndex(i, i)], 1.0}, {u, -1.0}}, -kInf, 0.0);
  }
  const MaxDetSolution sol = solveMaxDet(problem);
  ASSERT_EQ(sol.info.status, SolveStatus::Optimal) << sol.info.message;
  const double ts = static_cast<double>(n) / lambda;
  EXPECT_NEAR(sol.x[t], ts, 1e-7);
  EXPECT_LE((sol.b - ts * Matrix::Identity(n, n)).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_NEAR(sol.info.objective, static_cast<double>(n) * std::log(ts) - lambda * ts, 1e-8);
  EXPECT_LE(sol.info.max_primal_residual, 1e-9);
}

TEST(MaxDet, FailuresAreReported) {
  {  // linear constraints infeasible
    MaxDetProblem problem;
    problem.n = 2;
    problem.sym_matrix = addSymmetricMatrix(problem.lp, 2);
    problem.lp.addRow({{problem.sym_matrix[0], 1.0}}, 1.0, kInf);
    problem.lp.addRow({{problem.sym_matrix[0], 1.0}}, -kInf, 0.0);
    EXPECT_EQ(solveMaxDet(problem).info.status, SolveStatus::Infeasible);
  }
  {  // linear constraints feasible, but no positive definite B
    MaxDetProblem problem;
    problem.n = 2;
    problem.sym_matrix = addSymmetricMatrix(problem.lp, 2);
    problem.lp.setBounds(problem.sym_matrix[symmetricIndex(1, 1)], -kInf, 0.0);
    const MaxDetSolution sol = solveMaxDet(problem);
    EXPECT_NE(sol.info.status, SolveStatus::Optimal) << sol.info.message;
  }
  {  // log det unbounded
    MaxDetProblem problem;
    problem.n = 2;
    problem.sym_matrix = addSymmetricMatrix(problem.lp, 2);
    problem.lp.setBounds(problem.sym_matrix[symmetricIndex(0, 1)], 0.0, 0.0);
    const MaxDetSolution sol = solveMaxDet(problem);
    EXPECT_EQ(sol.info.status, SolveStatus::Unbounded) << sol.info.message;
  }
  {  // block does not fit
    MaxDetProblem problem;
    problem.n = 3;
    problem.sym_matrix = addSymmetricMatrix(problem.lp, 2);
    EXPECT_THROW((void)solveMaxDet(problem), Error);
  }
}

TEST(MaxDet, SymmetricIndexing) {
  EXPECT_EQ(symmetricIndex(0, 0), 0);
  EXPECT_EQ(symmetricIndex(0, 1), 1);
  EXPECT_EQ(symmetricIndex(1, 1), 2);
  EXPECT_EQ(symmetricIndex(2, 0), 3);
  EXPECT_EQ(symmetricIndex(2, 2), 5);
  Vector z(4);
  z << 9.0, 1.0, 2.0, 3.0;
  const Matrix b = symmetricFromVariables(z, VariableBlock{1, 3}, 2);
  EXPECT_DOUBLE_EQ(b(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(b(0, 1), 2.0);
  EXPECT_DOUBLE_EQ(b(1, 0), 2.0);
  EXPECT_DOUBLE_EQ(b(1, 1), 3.0);
}

}  // namespace
}  // namespace safeset
