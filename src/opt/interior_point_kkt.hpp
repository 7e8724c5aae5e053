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
#include <span>
#include <vector>

#include <Eigen/SparseCholesky>

#include "safeset/core/linalg.hpp"
#include "safeset/opt/interior_point.hpp"

namespace safeset::detail {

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
