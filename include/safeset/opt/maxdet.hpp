#pragma once
/// Max-det program (docs/numerics.md §3.8 "log det", §5.4):
///   maximize   log det B + c^T z + c0
///   subject to the rows and bounds of a LinearProgram over all variables z,
/// where B (n × n, symmetric, implicitly positive definite) is stored in a block of z as its
/// upper triangle, column by column: B(i, j) with i <= j is z[block.start + j (j + 1) / 2 + i]
/// (see symmetricIndex). The LinearProgram's cost c, c0 is read in the MAXIMISATION sense.
///
/// Solved by a dense primal-dual interior point method on Eigen (Mehrotra predictor-corrector
/// on the KKT conditions, infeasible start); docs/numerics.md §5.4 measured this 10–40× faster than the
/// SDP solvers in Debian. Every dense matrix is (numVariables + numEqualities)², so it is meant
/// for up to a few thousand variables (rows may be many more). No shared state: thread-safe.
#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/solution.hpp"

namespace safeset {

/// Position of B(i, j) (either order) inside the upper-triangle block.
[[nodiscard]] constexpr Index symmetricIndex(Index i, Index j) {
  return i <= j ? j * (j + 1) / 2 + i : i * (i + 1) / 2 + j;
}

/// Adds the n(n+1)/2 free variables of a symmetric n × n matrix to `lp`; returns their block.
VariableBlock addSymmetricMatrix(LinearProgram& lp, Index n);

/// The symmetric matrix stored in block `block` of `z`.
[[nodiscard]] Matrix symmetricFromVariables(const Eigen::Ref<const Vector>& z,
                                            VariableBlock block, Index n);

struct MaxDetProblem {
  LinearProgram lp;          ///< all variables (including B's), rows, bounds, linear cost
  VariableBlock sym_matrix;  ///< the n(n+1)/2 variables of B, see symmetricIndex
  Index n = 0;               ///< order of B, >= 1
};

struct MaxDetOptions {
  /// Stop when the relative primal residual, dual residual and gap are all below this.
  double tolerance = 1e-9;
  int max_iterations = 100;
  /// If the method stalls or hits max_iterations, its best iterate with primal residual and
  /// gap below `tolerance` is still reported Optimal when its relative dual residual is below
  /// this (the residual can reach a rounding floor near the optimum); the message says so.
  double acceptable_tolerance = 1e-6;
  /// Acceptance of the recomputed residual, as LpOptions::residual_tolerance.
  double residual_tolerance = 1e-7;
  /// Iterates beyond this magnitude (of z / rho, rho the largest |right-hand side|, so
  /// relative to the data's scale) are reported as Unbounded. A heuristic (the method has no
  /// certificate of unboundedness), but needed: along an unbounded direction the gradient of
  /// log det decays like 1/|B|, so without it a point with |B| ~ 1/tolerance would pass the
  /// convergence test. Checked before convergence; raise it for badly scaled data.
  double divergence_threshold = 1e8;
};

struct MaxDetSolution {
  SolveInfo info;       ///< objective log det B + c^T z + c0; max_dual_residual is the KKT
                        ///< stationarity residual; relative_gap = s^T lambda / (1 + |objective|)
  Vector x;             ///< all variables; empty for Infeasible/Unbounded
  Matrix b;             ///< B assembled from x (n × n); empty with x
  Vector row_activity;  ///< A x, recomputed
};

/// Solves the max-det program. InvalidInput if the block does not fit the program or n < 1.
/// Infeasible is reported when the method fails and an LP feasibility check (Clp) of the
/// linear constraints alone proves them infeasible.
[[nodiscard]] MaxDetSolution solveMaxDet(const MaxDetProblem& problem,
                                         const MaxDetOptions& options = {});

}  // namespace safeset
