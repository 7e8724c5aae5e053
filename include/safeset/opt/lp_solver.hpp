#pragma once
/// Solving a LinearProgram: with COIN-OR Clp (docs/numerics.md §5.1), or, with
/// LpAlgorithm::StructuredBarrier, with the structured interior point method of
/// opt/interior_point.hpp (§5.6), falling back to Clp if that does not succeed. Automatic does not
/// choose it: measured against Clp, it is faster on (2.15) containment LPs (1.6-4.7×) and on the
/// (3.20) programs of the MSD chain N = 4 / 6 / 10 (1.9× / 4.4× / Ipopt 240 s vs 37-50 s), but
/// 2× slower on the small DI (3.20) programs and 28-46× slower on (3.15) with 100 generators.
///
/// Every call builds its own ClpSimplex from the program's column-major arrays; there is no
/// shared state, so separate calls may run in parallel threads. Clp's log is silenced.
///
/// The answer is never trusted blindly (docs/numerics.md §6.2: Clp may report "optimal" at an infeasible
/// point; measured here, its barrier also reports "optimal" for unbounded programs): the row
/// activity A x, the bound violations, the dual feasibility of Clp's row duals and the duality
/// gap are recomputed on the unscaled data. If Clp says optimal but the certificate fails the
/// acceptance tolerances (see LpOptions), the solve is retried once from Clp's final point with
/// a simplex method (primal after dual simplex, dual otherwise) and scaling off; if the answer
/// is still not accepted the status is NumericalFailure.
#include <limits>
#include <vector>

#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/solution.hpp"

namespace safeset {

enum class LpAlgorithm {
  /// A program with linking rows (LinearProgram::markLinking) and more than
  /// LpOptions::structured_min_nonzeros nonzeros: StructuredBarrier (Clp as its fallback).
  /// Otherwise DualSimplex up to LpOptions::barrier_min_nonzeros nonzeros, else Barrier; if Clp
  /// ends NumericalFailure or IterationLimit on a program with linking rows, the structured
  /// method tries next with the remaining time. info.solver / message name every attempt.
  Automatic,
  DualSimplex,
  PrimalSimplex,
  Barrier,        ///< Clp's interior point method (ClpInterior), crossover per LpOptions
  /// solveInteriorPoint (block normal equations + Schur complement on the linking rows; no
  /// crossover: the answer is an interior optimum). If it ends without an accepted answer
  /// (Optimal, or Infeasible/Unbounded with a verified certificate), Clp solves the program as
  /// Automatic would without linking rows, and info.message says so.
  StructuredBarrier,
};

/// A simplex basis: Clp's status of every column, then of every row, of a program with
/// num_variables columns and num_rows rows. Empty until a solve stored one.
struct LpBasis {
  Index num_variables = 0;
  Index num_rows = 0;
  std::vector<unsigned char> status;
};

struct LpOptions {
  LpAlgorithm algorithm = LpAlgorithm::Automatic;
  /// Barrier only: follow the interior point by a crossover to a vertex (basic) solution.
  /// Without crossover the answer is an interior (possibly non-vertex) optimum and slightly
  /// less accurate (row violations ~1e-10 instead of ~1e-13), but 20–35% faster on large
  /// programs (docs/numerics.md §5.1, bench/README.md).
  bool crossover = true;
  /// Let Clp presolve the program (recommended; the answer is always mapped back).
  bool presolve = true;
  /// Maximise c^T x + c0 instead of minimising it.
  bool maximize = false;
  /// Limit on the solve time, seconds: Clp's CPU time, the structured method's wall clock
  /// (the fallback gets what remains). kInf = none.
  double time_limit_seconds = kInf;
  /// Limit on simplex iterations (barrier iterations are capped by Clp separately).
  int max_iterations = std::numeric_limits<int>::max();
  /// Clp's primal feasibility tolerance (on its scaled model).
  double primal_tolerance = 1e-7;
  /// Acceptance tolerance of the recomputed residual: a row or bound l <= v <= u counts as
  /// satisfied if its violation is <= residual_tolerance * (1 + scale), where scale is
  /// max(|violated bound|, sum_j |a_ij x_j|) for rows and |violated bound| for bounds (the
  /// floating-point error of a row activity grows with that sum).
  double residual_tolerance = 1e-7;
  /// Acceptance of the dual certificate: a multiplier of the wrong sign on an infinite bound
  /// (dual infeasibility) must be <= dual_tolerance * (1 + |c_j| + sum_i |a_ij y_i|) ...
  double dual_tolerance = 1e-6;
  /// ... and |primal - dual objective| <= gap_tolerance * (1 + |primal objective|).
  double gap_tolerance = 1e-6;
  /// Automatic: programs with more nonzeros than this use Barrier (with crossover as set
  /// above), smaller ones DualSimplex. On (2.15) containment LPs the barrier was 1.3–3× faster
  /// than the dual simplex from ~5k nonzeros up (bench/README.md, "## opt" and "## sets");
  /// below, both take about a millisecond and the simplex needs no crossover.
  Index barrier_min_nonzeros = 5000;
  /// Automatic: programs with linking rows and more nonzeros than this go to the structured
  /// interior point method first. Measured (one run each, docs/numerics.md §5.6): Clp was 2×
  /// faster on the DI (3.20) programs (a few thousand to 40k nonzeros); the structured method
  /// faster on the MSD (3.20) programs from N = 4 (1.5 s vs 2.9 s) and on (3.15) with 100
  /// generators, N = 4 (191k nonzeros: 2.9 s vs 7.2 s, where Clp's answer also needed a
  /// retry), and 1.6–4.7× faster on the (2.15) certificate LPs.
  Index structured_min_nonzeros = 50000;
  /// Warm start for a sequence of neighbouring programs of one shape (the safety filter's
  /// updates re-solve (3.20) with new constant parts of the rows): where Clp solves the program
  /// and `basis` holds a basis of the same numbers of columns and rows, the dual simplex starts
  /// from it (no presolve; a changed right-hand side keeps it dual feasible), and every optimal
  /// Clp answer stores its final basis there. Null: cold starts. The answer is checked as
  /// always; a warm start that does not end optimal is repeated cold. Not shared between
  /// concurrent solves.
  LpBasis* basis = nullptr;
};

struct LpSolution {
  SolveInfo info;            ///< status, objective (in the caller's sense), residual, timings
  /// Primal point (numVariables). Empty for Infeasible/Unbounded; for the limit and failure
  /// statuses it is Clp's last point, which may violate the rows (see info.max_primal_residual).
  Vector x;
  Vector row_activity;       ///< A x recomputed by safeset (numRows); empty when x is
  /// Row duals y and reduced costs d with c = A^T y + d at optimality, for the minimisation
  /// (or, with maximize, the maximisation) as posed. Empty if Clp provided none.
  Vector row_duals;
  Vector reduced_costs;
  /// Infeasible: row multipliers y that passed isFarkasCertificate (opt/interior_point.hpp) on
  /// `lp` itself, scaled to max |y_i| = 1. Every Infeasible answer carries one.
  Vector farkas;
};

/// Solves `lp`. Returns a solution whose info.status says what was found; throws only on
/// invalid options (InvalidInput). Optimal means: Clp reported optimality AND the recomputed
/// residual passed the acceptance test above.
[[nodiscard]] LpSolution solveLp(const LinearProgram& lp, const LpOptions& options = {});

/// True when the structured method gave the answer `info` describes (info.solver
/// "structured-ipm", or "<first attempt>>structured-ipm"): an interior optimum, which on a
/// degenerate program is the centre of the optimal face, not a vertex.
[[nodiscard]] bool answeredByStructuredBarrier(const SolveInfo& info);

/// `options` for a vertex (basic) solution where the algorithm is Automatic: Clp without the
/// structured method, its barrier followed by the crossover. Other algorithms are kept.
[[nodiscard]] LpOptions vertexSolutionOptions(LpOptions options);

/// Max violation of rows and bounds of `lp` at `x` (absolute, unscaled data); also returns
/// the row activity A x through `row_activity` if it is non-null.
[[nodiscard]] double maxPrimalResidual(const LinearProgram& lp, const Eigen::Ref<const Vector>& x,
                                       Vector* row_activity = nullptr);

}  // namespace safeset
