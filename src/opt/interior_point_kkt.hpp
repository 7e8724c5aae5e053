#pragma once
// Internal to safeset_opt: the structured normal-equations solver of the interior point method
// (opt/interior_point.hpp, docs/numerics.md §5.6).
//
// M = A Theta A^T + delta I with rows ordered [block 1; ...; block B; linking]. The blocks are
// the connected components of the variables through the non-linking rows, so M restricted to
// the non-linking rows is block diagonal:
//   M = [ M_1            M_1L ]
//       [      ...       ...  ]
//       [          M_B   M_BL ]
//       [ M_L1 ...  M_LB M_LL ],   S = M_LL - sum_b M_Lb M_b^{-1} M_bL  (Schur complement).
// With P_b M_b P_b^T = L_b L_b^T and W_b = L_b^{-1} P_b M_bL, S = M_LL - sum_b W_b^T W_b, and a
// solve is two triangular sweeps per block around one dense solve with S. W_b only has the
// columns of the linking rows block b touches (the containment row sums touch all, the
// synthesis chains few).
#include <memory>
#include <numeric>
#include <span>
#include <vector>

#include <Eigen/SparseCholesky>

#include "safeset/core/linalg.hpp"
#include "safeset/opt/interior_point.hpp"

namespace safeset::detail {

// Union-find with path halving; the components are the blocks (of both structured solvers).
struct DisjointSets {
  std::vector<Index> parent;
  explicit DisjointSets(Index n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), Index{0});
  }
  Index find(Index v) {
    while (parent[static_cast<std::size_t>(v)] != v) {
      auto& p = parent[static_cast<std::size_t>(v)];
      p = parent[static_cast<std::size_t>(p)];
      v = p;
    }
    return v;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[static_cast<std::size_t>(a)] = b;  // the smaller index is the root: deterministic
  }
};

// M = A Theta A^T + delta I factored and solved, by one of the two methods.
class NormalSolver {
 public:
  virtual ~NormalSolver() = default;
  NormalSolver() = default;
  NormalSolver(const NormalSolver&) = delete;
  NormalSolver& operator=(const NormalSolver&) = delete;
  /// Factors A diag(theta) A^T + delta I. False if a pivot was not positive (the caller raises
  /// delta and retries).
  [[nodiscard]] virtual bool factor(const Vector& theta, double delta) = 0;
  /// Overwrites rhs (m) with M^{-1} rhs for the last successful factor().
  virtual void solve(Vector& rhs) = 0;
  /// Re-reads the values of columns `cols` from the matrix given at construction (same
  /// pattern, explicit zeros included). The log det term of the interior point method keeps
  /// its dense block of A D^-1 A^T in such columns, U = A_G L^-T, rewritten every iteration.
  virtual void refreshColumns(std::span<const Index> cols) = 0;
  [[nodiscard]] InteriorPointStructure& stats() { return stats_; }

 protected:
  InteriorPointStructure stats_;
};

class StructuredNormalSolver final : public NormalSolver {
 public:
  /// Analyses the structure of `a` (m x N, column-major) with the given linking rows.
  StructuredNormalSolver(const SparseMatrix& a, const std::vector<char>& linking,
                         const InteriorPointOptions& options);
  /// The large per-block matrices are allocated by the first factor(), so that constructing
  /// the solver only to read its flop estimate (stats().block_flops) is cheap.
  ~StructuredNormalSolver() override;

  [[nodiscard]] bool factor(const Vector& theta, double delta) override;
  void solve(Vector& rhs) override;
  /// Only for columns in linking rows alone (num_rowless_variables).
  void refreshColumns(std::span<const Index> cols) override;

 private:
  struct Block;
  struct Chunk;
  void allocate();
  void factorChunk(Chunk& chunk, const Vector& theta, double delta);

  const SparseMatrix& a_;
  Index m_ = 0;
  bool allocated_ = false;
  std::vector<Index> local_row_;  // row -> its index in its block (-1 for linking rows)
  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<Chunk> chunks_;
  std::vector<Index> linking_rows_;  // internal row index per linking position
  // Per variable, its entries in linking rows (CSC restricted to the linking rows).
  std::vector<Index> link_ptr_;
  std::vector<Index> link_pos_;
  std::vector<double> link_val_;
  Matrix schur_;
  Vector rl_;   // solve workspace: linking part of the right-hand side
  int threads_ = 1;
};

// The reduced method: the rows of each block with a private column (a column in no other
// row: the slack of an inequality row) are eliminated into the block's variables, the block's
// rows without one (equalities) by a null-space basis Z_b computed once, and the block
// variables that only such rows couple pairwise ("leaves": the epigraph variables t of
// |e| <= t) analytically; what remains per block is the small dense matrix
// H_b = Z_b^T K~_b Z_b (dof_b = variables - equalities) and the linking rows' Schur complement
// S = delta I + A_Lo Theta A_Lo^T + sum_b V_b V_b^T, V_b = A~_Lb Z_b C_b^-T (H_b = C_b C_b^T),
// formed by BLAS-3 (dsyrk). The equalities of a block hold exactly (no delta on them).
// docs/numerics.md §5.6 has the derivation.
class ReducedNormalSolver final : public NormalSolver {
 public:
  /// Structure analysis, O(nonzeros): see applicable() and estimatedFlops(). Keeps a reference
  /// to `a`. free_columns (one per column, nonzero: no bounds, no log term) steers the basis
  /// of each block's null space (prepare()).
  ReducedNormalSolver(const SparseMatrix& a, const std::vector<char>& linking, std::vector<char> free_columns);
  ~ReducedNormalSolver() override;
  /// False when a block has more equalities than variables (no null space to work in).
  [[nodiscard]] bool applicable() const { return applicable_; }
  /// Flops of one factor() (the dense kernels) plus the Schur complement's Cholesky.
  [[nodiscard]] double estimatedFlops() const { return flops_; }
  /// The numeric setup (QR of each block's equalities, Z_b, A_Q Z_b): false if the equalities
  /// of a block are rank deficient (then the method does not apply). Before the first factor();
  /// repeated calls return the first answer.
  [[nodiscard]] bool prepare();

  [[nodiscard]] bool factor(const Vector& theta, double delta) override;
  void solve(Vector& rhs) override;
  /// Only for columns in linking rows alone (their values are read at every factor()).
  void refreshColumns(std::span<const Index> cols) override;

 private:
  struct Block;
  void blockSolve(Block& b, const Vector& rhs, bool with_links);
  [[nodiscard]] bool factorNullSpaceMatrix(Block& b);
  [[nodiscard]] bool prepareBlocks();

  const SparseMatrix& a_;
  std::vector<char> free_;
  bool applicable_ = true;
  int prepared_ = 0;  // prepare(): 0 not yet, 1 done, -1 failed
  double flops_ = 0.0;
  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<Index> linking_rows_;   // internal row per linking position
  std::vector<Index> lonely_rows_;    // rows with private columns only
  std::vector<Index> linking_only_;   // columns in linking rows alone
  std::vector<Index> link_pos_of_row_;  // row -> linking position (-1 otherwise)
  // Private columns per non-linking row (CSR over rows: column, coefficient).
  std::vector<Index> priv_ptr_;
  std::vector<Index> priv_col_;
  std::vector<double> priv_val_;
  Vector lonely_d_;
  Matrix schur_;
  Matrix spread_;  // factor() workspace: a block's V over all linking rows
  Vector rl_;
  Vector yl_;
};

// CHOLMOD's supernodal LLT of the whole of A Theta A^T + delta I: CHOLMOD factors
// F F^T + delta I from F = A Theta^1/2 directly (no explicit product), with a fill-reducing
// ordering of A A^T computed once.
class SupernodalNormalSolver final : public NormalSolver {
 public:
  /// Keeps a reference to `a` for refreshColumns.
  explicit SupernodalNormalSolver(const SparseMatrix& a);
  ~SupernodalNormalSolver() override;

  [[nodiscard]] bool factor(const Vector& theta, double delta) override;
  void solve(Vector& rhs) override;
  void refreshColumns(std::span<const Index> cols) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace safeset::detail
