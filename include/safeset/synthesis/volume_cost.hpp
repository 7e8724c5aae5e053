#pragma once
/// Costs J_{Z_x(t_0)} of Subsection 3.5.4 for a generator-scaled set Z = <c, G_fixed diag(s)>
/// and the solve of the resulting program (LP, sum of logs, or log det):
///   Sum            1^T s                                    (LP, Clp)
///   GeometricMean  (Π s_i)^{1/m}: maximise (1/m) Σ log s_i   (maximizeLogSum)
///   LogDet         ellipsoid <c_E, B B> with c_E + B e_i ∈ Z (i = 1..n_x; each a point
///                  p = c + G_fixed μ, |μ| <= s), maximise log det B (maximizeLogDetLogSum); c_E = c,
///                  the zonotope's centre (a free c_E makes the program unbounded: c_E - t 1
///                  with B + t 1 1^T keeps every point c_E + B e_i); the
///                  reported cost is log det S = 2 log det B, S = B² the shape matrix. (The
///                  column "log(det(S*))" of Tables 3.6/3.7 holds det(B)^(1/n_x) =
///                  exp(cost / (2 n_x)): that matches ours to 0.5 %, and log det S <= 0 here
///                  since B_ii <= 1 in X = [-1, 1]^n and Hadamard's inequality; docs/tables.md.)
///   Box            <c_I, diag(s_I)> ⊆ Z by (2.15) (addZonotopeContainmentRows), maximise the
///                  geometric mean of s_I (reported as that mean)
#include <optional>
#include <string>
#include <string_view>

#include "safeset/opt/lp_solver.hpp"
#include "safeset/opt/log_sum.hpp"
#include "safeset/opt/maxdet.hpp"
#include "safeset/reach/affine_reach.hpp"
#include "safeset/sets/ellipsoid.hpp"
#include "safeset/synthesis/containment_rows.hpp"

namespace safeset {

enum class VolumeCost { Sum, GeometricMean, LogDet, Box };

/// "sum", "geomean", "logdet", "box" (InvalidInput otherwise, listing the names).
[[nodiscard]] VolumeCost parseVolumeCost(std::string_view name);
[[nodiscard]] std::string toString(VolumeCost cost);

struct VolumeCostOptions {
  LpOptions lp;
  LogSumOptions log_sum;
  /// Sum: programs with more nonzeros than this are not solved by Clp (on the (3.20) program of
  /// the MSD chain N = 10, k_x0 = 10, 1M nonzeros, its barrier spent more than 10 minutes in its
  /// normal-equation Cholesky) but by the structured interior point method if they have linking
  /// rows (LinearProgram::markLinking; every ReachProgram: 37-50 s there), else by Ipopt (240 s).
  Index sparse_ipm_min_nonzeros = 300000;
  double backoff = 1e-6;  ///< for the rows this module adds (SynthesisTolerances)
};

struct VolumeCostSolution {
  SolveInfo info;                   ///< of the solver used; Optimal or a failure status
  Vector x;                         ///< primal point of the caller's variables (+ added ones)
  double cost = 0.0;                ///< as documented above
  std::optional<Ellipsoid> ellipsoid;  ///< LogDet
  std::optional<Zonotope> inner_box;   ///< Box
};

/// Adds the cost's variables and rows for Z (centre variables `center` n_x × 1 or the
/// constant `center_offset` if center.rows == 0; s = `scaling`, m × 1) to a copy of `lp`
/// and solves it (maximisation). The caller's rows and variables are kept; `lp`'s own cost
/// must be zero. Infeasible programs return status Infeasible (no throw); back-end errors
/// throw SolverFailure.
[[nodiscard]] VolumeCostSolution solveWithVolumeCost(const LinearProgram& lp, VolumeCost cost,
                                                     const ScaledZonotopeVariables& set,
                                                     const VolumeCostOptions& options = {});

}  // namespace safeset
