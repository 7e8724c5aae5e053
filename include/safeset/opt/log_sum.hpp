#pragma once
/// Concave program: a weighted sum of logarithms plus a linear term under linear constraints
/// (docs/numerics.md §3.8 "geometric mean", §5.3), solved with Ipopt (exact Hessian) or, for a
/// program with a block-angular layout (LinearProgram::markLinking), with the structured
/// interior point method (opt/interior_point.hpp, §5.6; Ipopt is its fallback).
///   maximize   sum_k w_k log(x[v_k]) + c^T x + c0
///   subject to the rows and bounds of a LinearProgram (whose cost c, c0 is read here in the
///   MAXIMISATION sense).
/// Ipopt's Debian build is not thread-safe (two solves in two threads abort the process in
/// MUMPS, docs/numerics.md §6.3): every solve holds one process-wide mutex, so concurrent calls are safe
/// but run one after another.
#include <span>

#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/solution.hpp"

namespace safeset {

enum class LogSumBackend {
  /// StructuredInteriorPoint if the program has linking rows, else Ipopt. Measured on the
  /// geometric-mean (3.20) programs of the MSD chain (k_x0 = 10): N = 2 0.29 s vs Ipopt's
  /// 0.37 s, N = 4 3.8 s vs 4.2 s, objectives within 3e-5 relative (docs/numerics.md §5.6);
  /// it is thread-safe, where Ipopt solves one program at a time.
  Automatic,
  Ipopt,
  /// solveInteriorPoint; if it ends without an accepted answer (Optimal, or Unbounded with a
  /// verified ray; Infeasible with a verified Farkas certificate), Ipopt solves the program
  /// and info.message says so.
  StructuredInteriorPoint,
};

struct LogSumOptions {
  /// Back-end of maximizeLogSum and maximizeLogDetLogSum.
  LogSumBackend backend = LogSumBackend::Automatic;
  /// Ipopt's (scaled) optimality tolerance `tol`.
  double tolerance = 1e-8;
  /// Ipopt's absolute `constr_viol_tol` (docs/numerics.md §5.3: the default left 5e-6 violations).
  double constraint_tolerance = 1e-10;
  int max_iterations = 3000;
  /// Ipopt's `max_cpu_time` / the structured method's wall clock, seconds; kInf = none.
  double time_limit_seconds = kInf;
  /// MUMPS fill-reducing ordering (Ipopt's `mumps_pivot_order`): 0 AMD, 2 AMF, 3 SCOTCH,
  /// 4 PORD, 5 METIS, 6 QAMD, 7 automatic. Measured on the inner-box program of
  /// bench/bench_opt.cpp (1.6k variables, 34k nonzeros): 7 and 2 take 0.25–0.3 s CPU, 0 and 6
  /// 2.8–2.9 s, 3 and 4 3.5–5 s, so the default is 7; docs/numerics.md §6.3: 7 stalled on a max-det
  /// identification problem where 0 or 6 worked — switch if a solve stalls.
  int mumps_pivot_order = 7;
  /// Acceptance of the recomputed residual, as LpOptions::residual_tolerance.
  double residual_tolerance = 1e-7;
  /// Optional starting point (numVariables entries); empty = 1 for log variables, 0 for the
  /// others, projected into the bounds (Ipopt then pushes it into the interior).
  Vector initial_point;
};

struct LogSumSolution {
  SolveInfo info;       ///< objective in the maximisation sense; max_dual_residual = Ipopt's
                        ///< unscaled dual infeasibility; relative_gap is not computed (0)
  /// Empty for Infeasible/Unbounded, else the final point; when the structured method and then
  /// Ipopt both fail, the one of the two last points with the smaller primal residual (not
  /// optimal; a caller may use it as a feasible point only after checking it).
  Vector x;
  Vector row_activity;  ///< A x, recomputed
};

/// Solves the program above. `log_terms` lists (variable, weight) pairs, weight > 0 and
/// finite; a variable may appear more than once (weights add). Every log variable gets the
/// lower bound max(lower, 0) (the domain of log); InvalidInput if its upper bound is <= 0,
/// if a weight is not positive, or an index is out of range. When no back-end finds an
/// optimum, or its optimum has a log argument <= 1e-6 (possibly a point of the
/// tolerance-relaxed domain only), an LP checks the log domain (max over the constraints of the smallest log
/// argument): if that is <= 1e-9 the objective is -inf on the whole feasible set and the
/// status is Infeasible, the message giving the LP's value. Unbounded only with a recession
/// direction verified by LP (Ipopt's diverging iterates alone are a NumericalFailure).
[[nodiscard]] LogSumSolution maximizeLogSum(const LinearProgram& lp,
                                            std::span<const Term> log_terms,
                                            const LogSumOptions& options = {});

/// A weighted log det term w log det B for a symmetric n × n matrix B stored in a block of
/// the program's variables as its upper triangle (layout of opt/maxdet.hpp, symmetricIndex).
struct LogDetTerm {
  VariableBlock sym_matrix;  ///< n (n + 1) / 2 variables
  Index n = 0;               ///< >= 1
  double weight = 1.0;       ///< > 0
};

/// maximize  w log det B + sum_k w_k log(x[v_k]) + c^T x + c0  under the LinearProgram's rows
/// and bounds: the sparse counterpart of solveMaxDet (dense, for up to a few thousand
/// variables), for large synthesis programs with a small B. The log det block is dense
/// (n(n+1)/2 squared entries), everything else stays sparse. Back-ends as maximizeLogSum:
/// with linking rows (Automatic) the structured interior point method (its dense block joins
/// the normal equations on B's rows, docs/numerics.md §5.6), else or as its fallback Ipopt
/// with the exact Hessian, whose iterates with B not positive definite are rejected (Ipopt
/// shortens the step). The start has B = I unless options.initial_point is given. Unboundedness is not detected (bounded
/// feasible sets are the caller's precondition). Errors and the log domain check as
/// maximizeLogSum (with B_ii > 0, necessary for B > 0, among the arguments).
[[nodiscard]] LogSumSolution maximizeLogDetLogSum(const LinearProgram& lp, std::span<const Term> log_terms,
                                                  const LogDetTerm& log_det,
                                                  const LogSumOptions& options = {});

}  // namespace safeset
