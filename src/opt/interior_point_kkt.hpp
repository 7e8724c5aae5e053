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
#include <vector>

#include <Eigen/SparseCholesky>

#include "safeset/core/linalg.hpp"
#include "safeset/opt/interior_point.hpp"

namespace safeset::detail {

class StructuredNormalSolver {
 public:
  /// Analyses the structure of `a` (m x N, column-major) with the given linking rows.
  StructuredNormalSolver(const SparseMatrix& a, const std::vector<char>& linking,
                         const InteriorPointOptions& options);
  ~StructuredNormalSolver();
  StructuredNormalSolver(const StructuredNormalSolver&) = delete;
  StructuredNormalSolver& operator=(const StructuredNormalSolver&) = delete;

  /// Factors A diag(theta) A^T + delta I. False if a pivot was not positive (the caller raises
  /// delta and retries).
  [[nodiscard]] bool factor(const Vector& theta, double delta);
  /// Overwrites rhs (m) with M^{-1} rhs for the last successful factor().
  void solve(Vector& rhs);

  [[nodiscard]] InteriorPointStructure& stats() { return stats_; }

 private:
  struct Block;
  struct Chunk;
  void factorChunk(Chunk& chunk, const Vector& theta, double delta);

  const SparseMatrix& a_;
  Index m_ = 0;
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
  InteriorPointStructure stats_;
};

}  // namespace safeset::detail
