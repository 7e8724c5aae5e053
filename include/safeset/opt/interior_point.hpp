#pragma once
/// Structured primal-dual interior point method for block-angular LinearPrograms, optionally
/// with a weighted sum of logarithms (docs/numerics.md §5.6):
///   minimize   sigma (c^T x + c0) - sum_k w_k log x[v_k]     (sigma = +1, or -1 with maximize)
///   subject to row_lower <= A x <= row_upper,  col_lower <= x <= col_upper.
/// Mehrotra's predictor-corrector on the KKT conditions with bound and row slacks. The Newton
/// system is reduced to the normal equations A Theta A^T dy = r, ordered as [rows of block 1;
/// ...; rows of block B; linking rows] (LinearProgram::markLinking) and factored either block
/// by block (each block's normal matrix on its own, dense LLT for small blocks, sparse LLT with
/// AMD for large ones, the linking rows through a dense Schur complement; cost per iteration
/// ~ sum of block work + (#linking rows)^3) or as a whole by CHOLMOD's supernodal Cholesky
/// (fill-reducing ordering once, numeric refactorisation every iteration), which wins when
/// every block touches many linking rows (the reachable-set programs of the synthesis
/// methods). InteriorPointOptions::newton picks; the default estimates both from the
/// symbolic analysis. A program without a good marking (one giant block) is still solved;
/// InteriorPointStructure tells callers so.
///
/// Answers are re-checked on the unscaled data like the other back-ends (docs/numerics.md §6.2):
/// Optimal only after the recomputed primal residual, dual residual and gap pass the acceptance
/// tolerances; Infeasible / Unbounded only with a certificate that passes isFarkasCertificate /
/// isUnboundedRay on the original program. Otherwise IterationLimit, TimeLimit or
/// NumericalFailure with the last point, so callers can fall back to Clp or Ipopt.
/// No shared state: separate calls may run in parallel threads; the result of one call does
/// not depend on `threads` or on timing (same answer every run).
#include <span>

#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/log_sum.hpp"
#include "safeset/opt/solution.hpp"

namespace safeset {

/// How the normal equations of the Newton step are factored (docs/numerics.md §5.6).
enum class InteriorPointNewton {
  /// Blocks, Supernodal or Reduced, whichever the flop estimates of the symbolic analyses
  /// favour (deterministic: a function of the sparsity pattern and the linking marks only).
  Automatic,
  /// Per-block factorisations and a dense Schur complement on the linking rows (many small
  /// blocks touching few linking rows: the (2.15) containment LPs).
  Blocks,
  /// CHOLMOD supernodal LLT of the whole matrix A Theta A^T + delta I (AMD ordering of A A^T).
  Supernodal,
  /// Per block: the inequality rows eliminated into the variables, the equalities by a
  /// null-space basis, the epigraph variables of |e| <= t analytically; a dense matrix of order
  /// (variables - equalities) per block and the Schur complement on the linking rows, by
  /// BLAS-3 (the synthesis programs (3.15)-(3.23), whose blocks are long time chains). Needs
  /// every block's equalities to have full row rank; otherwise Automatic does not take it and
  /// a forced Reduced falls back to Automatic's choice among the others.
  Reduced,
};

struct InteriorPointOptions {
  /// Objective sense of c^T x + c0. The log terms always enter as "maximise w log x": with
  /// maximize = false the program is  min c^T x + c0 - sum w log x,  with maximize = true
  /// max c^T x + c0 + sum w log x.
  bool maximize = false;
  /// The iteration stops when the relative primal residual ||b - A x|| / (1 + ||b||), the
  /// relative dual residual ||c - A^T y - z|| / (1 + ||c||) and the relative complementarity
  /// gap (sum of bound slacks times multipliers) / (1 + |objective|) of the scaled program
  /// are all below this (max norms).
  double tolerance = 1e-9;
  /// Limit on interior point iterations (one factorisation, two or three solves each).
  int max_iterations = 200;
  /// Wall-clock limit, seconds (checked once per iteration); kInf = none. TimeLimit status
  /// with the last point when hit.
  double time_limit_seconds = kInf;
  /// Acceptance of the recomputed primal residual, as LpOptions::residual_tolerance: a row or
  /// bound counts as satisfied if its violation is <= residual_tolerance * (1 + scale).
  double residual_tolerance = 1e-7;
  /// Acceptance of the recomputed dual point, as LpOptions::dual_tolerance (a multiplier of the
  /// wrong sign on an infinite bound <= dual_tolerance * (1 + |c_j| + sum_i |a_ij y_i|)) ...
  double dual_tolerance = 1e-6;
  /// ... and of the recomputed gap, as LpOptions::gap_tolerance: |primal - dual objective|
  /// <= gap_tolerance * (1 + |primal objective|) (with log terms: the complementarity gap).
  double gap_tolerance = 1e-6;
  /// Warm start: a primal point (numVariables entries), e.g. the optimum of a neighbouring
  /// program; empty = the default start. It is shifted into the interior of the bounds by
  /// warm_start_shift (relative) before the first iteration.
  Vector initial_point;
  /// Optional row duals for the warm start (numRows entries, the sign convention of
  /// InteriorPointSolution::row_duals); empty = estimated from the cost. Used only together
  /// with initial_point.
  Vector initial_row_duals;
  /// Relative distance a warm start is pushed into the interior of its bounds: x - l >=
  /// warm_start_shift * (1 + |x|) (and likewise to the upper bound, at most half the box).
  double warm_start_shift = 1e-3;
  /// Factorisation of the Newton system.
  InteriorPointNewton newton = InteriorPointNewton::Automatic;
  /// Blocks method: blocks with at most this many rows are factored densely (Eigen LLT on A_b Theta A_b^T)
  /// unless they are sparse chains (more than 64 rows and under 10% nonzeros: banded in time,
  /// where the sparse factorisation does far fewer flops); the others by Eigen's
  /// SimplicialLLT with an AMD ordering computed once. 0 = every block sparse.
  Index dense_block_max_rows = 400;
  /// A block with more rows than this counts as poor structure (InteriorPointStructure::
  /// poor_structure): still solved, but a caller may prefer Clp for such programs.
  Index large_block_rows = 20000;
  /// Worker threads for the per-block factorisations of the Blocks method (1 or more; the
  /// Supernodal method is single-threaded). The blocks are split into
  /// fixed contiguous ranges and the Schur contributions summed in a fixed order, so the answer
  /// is the same for every thread count.
  int threads = 1;
  /// Rescale rows and columns (Ruiz equilibration in powers of 2, so exact in floating point)
  /// before iterating. Off only for tests of the unscaled path.
  bool scaling = true;
};

/// How the program decomposed and where the time went.
struct InteriorPointStructure {
  Index num_blocks = 0;           ///< blocks with at least one row (connected components)
  Index num_rowless_variables = 0;///< variables in no non-linking row (only in linking rows)
  Index largest_block_rows = 0;
  Index largest_block_variables = 0;
  Index num_sparse_blocks = 0;    ///< blocks factored by the sparse LLT
  Index num_linking_rows = 0;     ///< linking rows kept (after dropping free and empty rows)
  Index schur_size = 0;           ///< order of the dense Schur complement (= linking rows)
  bool poor_structure = false;    ///< largest block has more than large_block_rows rows
  /// The method used (Blocks or Supernodal, never Automatic).
  InteriorPointNewton newton = InteriorPointNewton::Blocks;
  double block_flops = 0.0;       ///< estimated flops of one Blocks factorisation
  double reduced_flops = 0.0;     ///< estimated flops of one Reduced factorisation (0: not applicable)
  /// Reduced: block factorisations that needed a diagonal shift (see interior_point_reduced.cpp).
  Index shifted_factorizations = 0;
  /// Reduced: iterations factored by the fallback (Blocks/Supernodal) instead, after a failed
  /// reduced factorisation or an inaccurate reduced solve.
  Index fallback_factorizations = 0;
  /// Reduced: conjugate gradient steps on M y = r preconditioned by the reduced solves (probes
  /// included), and solves whose CG ended above the accepted error (used nevertheless).
  Index reduced_refinements = 0;
  Index inaccurate_solves = 0;
  /// The part of block_flops in blocks factored by the sparse LLT (its estimate is coarser and
  /// its kernels slower per flop than the dense blocks').
  double sparse_block_flops = 0.0;
  /// CHOLMOD's flop count of one supernodal factorisation (0 if it was not analysed) and the
  /// nonzeros of its factor L.
  double supernodal_flops = 0.0;
  double factor_nonzeros = 0.0;
  double analysis_seconds = 0.0;  ///< symbolic analyses (block structure, CHOLMOD ordering)
  double block_seconds = 0.0;     ///< Blocks: forming and factoring the block normal matrices
  double schur_seconds = 0.0;     ///< Blocks: forming and factoring the Schur complement
  double factor_seconds = 0.0;    ///< Supernodal: numeric factorisations (CHOLMOD)
  double solve_seconds = 0.0;     ///< triangular solves of the Newton systems
};

struct InteriorPointSolution {
  /// status, objective (in the caller's sense, log terms included), recomputed residuals,
  /// solver "structured-ipm", build (analysis) and solve seconds, iterations.
  SolveInfo info;
  /// Primal point (numVariables); empty for Infeasible/Unbounded, the last iterate for the
  /// limit and failure statuses.
  Vector x;
  Vector row_activity;  ///< A x recomputed (numRows); empty when x is
  /// Row duals y and reduced costs d with c = A^T y + d (with log terms: c plus the gradient
  /// of the log part at x, in the caller's sense), as in LpSolution. Rows the solver dropped
  /// (free rows) have dual 0.
  Vector row_duals;
  Vector reduced_costs;
  /// Infeasible: row multipliers y of a certificate that passed isFarkasCertificate.
  Vector farkas;
  /// Unbounded: a direction that passed isUnboundedRay (max norm 1).
  Vector ray;
  InteriorPointStructure structure;
};

/// Solves the program above. `log_terms` are (variable, weight) pairs with weight > 0 and
/// finite; a variable may repeat (weights add); every log variable gets the lower bound
/// max(lower, 0) (the domain of log), InvalidInput if its upper bound is <= 0. Throws only on
/// invalid input or options (InvalidInput).
[[nodiscard]] InteriorPointSolution solveInteriorPoint(const LinearProgram& lp,
                                                       std::span<const Term> log_terms = {},
                                                       const InteriorPointOptions& options = {});

/// The same with a log det term: w log det B enters like the log terms (maximised, with
/// maximize = false subtracted), B the symmetric matrix of `log_det` (layout of
/// opt/maxdet.hpp). Its Hessian block is dense (n(n+1)/2 squared entries) and joins the
/// normal equations as a dense contribution on the rows B appears in (which the Blocks method
/// treats as linking rows). Steps keep B positive definite; the cold start has
/// lambda_min(B) >= 1. Unbounded is never claimed with a log det term (no ray check for it);
/// the limit statuses are reported instead. InvalidInput also if the block does not fit the
/// program, n < 1, the weight is not finite and > 0, or a log variable lies in the block.
[[nodiscard]] InteriorPointSolution solveInteriorPoint(const LinearProgram& lp, std::span<const Term> log_terms,
                                                       const LogDetTerm& log_det,
                                                       const InteriorPointOptions& options = {});

/// True if `y` (numRows entries) proves the rows and bounds of `lp` inconsistent (Farkas):
/// with y scaled to max |y_i| = 1 and g = A^T y, the lower bound of y^T A x over the rows,
/// sum_i (y_i > 0 ? y_i row_lower_i : y_i row_upper_i), exceeds the upper bound of g^T x over
/// the bounds, sum_j (g_j > 0 ? g_j col_upper_j : g_j col_lower_j), by more than tol times
/// (1 + the magnitudes of both sums). Multipliers |y_i| <= tol on an infinite row bound are
/// dropped first; entries |g_j| <= tol (1 + sum_i |a_ij y_i|) on an infinite bound count as 0.
[[nodiscard]] bool isFarkasCertificate(const LinearProgram& lp, const Eigen::Ref<const Vector>& y,
                                       double tol = 1e-7);

/// True if `d` (numVariables entries) is an improving recession direction of `lp` (scaled to
/// max |d_j| = 1): A d in the recession cone of the rows ((A d)_i >= -tol s_i where row_lower_i
/// is finite, <= tol s_i where row_upper_i is, s_i = 1 + sum_j |a_ij d_j|), d in the recession
/// cone of the bounds (within tol), and the objective improves along d: sigma c^T d < -tol
/// (1 + sum_j |c_j d_j|) in the minimisation sense (sigma = -1 with maximize), or, with log
/// terms, sigma c^T d <= tol (1 + ...) and d_v > tol for a log variable v (the log domain
/// x_v >= 0 is part of the bounds). It proves unboundedness together with any feasible point.
[[nodiscard]] bool isUnboundedRay(const LinearProgram& lp, const Eigen::Ref<const Vector>& d,
                                  bool maximize = false, std::span<const Term> log_terms = {},
                                  double tol = 1e-7);

}  // namespace safeset
