#pragma once
/// Small dense strictly convex quadratic programs (docs/numerics.md §5.5):
///   minimize   0.5 x^T H x + g^T x
///   subject to A_eq x = b_eq,   l <= A_in x <= u,   lo <= x <= hi,
/// with H symmetric positive definite. Any side of a row or bound may be infinite; a row with
/// l == u (a variable with lo == hi) is an equality.
///
/// Solved by the dual active-set method of Goldfarb & Idnani (1983): it starts at the
/// unconstrained minimum -H^-1 g and adds violated constraints one at a time, dropping active
/// ones whose multiplier would turn negative, so every iterate minimises the objective on its
/// active set with multipliers >= 0 and the objective only grows. The factors are the Cholesky
/// factor of H, computed once by setup(), and a QR factorisation of J^T N (J = L^-T, N the
/// active normals) updated by Givens rotations. Meant for tens to a few hundred variables and
/// up to a few hundred rows, solved repeatedly with the same H (MPC, safety filter): a solve
/// into the same DenseQpSolution with the dimensions of the previous one allocates no memory
/// (except the message of a non-optimal status). Measurements: docs/numerics.md §5.5.
///
/// Multipliers follow the convention of LpSolution: at the answer
///   H x + g = A_eq^T y_eq + A_in^T y_in + y_bound,
/// with y_in[j] >= 0 when row j is at its lower side, <= 0 at its upper side, 0 when inactive
/// (the same for y_bound and the variable bounds); y_eq has any sign.
#include <chrono>
#include <memory>
#include <vector>

#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/solution.hpp"

namespace safeset {

/// The data of one QP (value type). Empty matrices and vectors mean "none": eq_matrix /
/// ineq_matrix with 0 rows (any number of columns when there are no rows), lower / upper empty
/// for no bound on that side. Otherwise: hessian n × n, gradient n, eq_matrix me × n with
/// eq_rhs me, ineq_matrix mi × n with ineq_lower and ineq_upper mi, lower and upper n.
struct DenseQp {
  Matrix hessian;  ///< symmetric positive definite; may be empty for DenseQpSolver::solve
  Vector gradient;
  Matrix eq_matrix;
  Vector eq_rhs;
  Matrix ineq_matrix;
  Vector ineq_lower;  ///< -kInf for none
  Vector ineq_upper;  ///< kInf for none
  Vector lower;       ///< variable bounds; -kInf for none, or empty
  Vector upper;       ///< kInf for none, or empty
};

/// Which inequality an active-set entry is: a row of ineq_matrix or a variable bound.
enum class QpConstraintKind { Row, Bound };

/// One active inequality, at its lower or upper side. Equalities (rows of eq_matrix, rows with
/// l == u, fixed variables) are always active and never listed.
struct QpActiveConstraint {
  QpConstraintKind kind = QpConstraintKind::Row;
  Index index = 0;     ///< row of ineq_matrix or variable
  bool upper = false;  ///< at ineq_upper / upper, else at ineq_lower / lower
  friend bool operator==(const QpActiveConstraint&, const QpActiveConstraint&) = default;
};

/// One term of an infeasibility certificate (DenseQpSolution::certificate): a constraint side
/// with a weight w. The side is the lower one (σ = +1, bound b = ineq_lower / lower) or, with
/// `upper`, the upper one (σ = −1, b = ineq_upper / upper); a row of eq_matrix (`equality_row`,
/// kind ignored) has σ = +1, b = eq_rhs. w >= 0 for inequality sides; equalities (rows of
/// eq_matrix, rows with l == u, variables with lo == hi, taken at their lower side) may have
/// any sign.
struct QpCertificateTerm {
  QpConstraintKind kind = QpConstraintKind::Row;
  Index index = 0;
  bool upper = false;
  bool equality_row = false;
  double weight = 0.0;
};

struct DenseQpOptions {
  /// Primal feasibility tolerance: a row counts as satisfied if a^T x >= l - tolerance * (||a||
  /// + |l|) (and likewise at u; Euclidean norm of the row), a bound if x_i >= lo_i - tolerance
  /// * (1 + |lo_i|). Must be positive.
  double tolerance = 1e-9;
  /// Limit on the iterations (constraints added or dropped by the dual method; the warm start
  /// is not counted). >= 0.
  int max_iterations = 10000;
  /// Wall-clock budget of one solve, seconds, from the call (kInf: none; 0: stops before the
  /// first iteration). >= 0.
  double time_limit_seconds = kInf;
  /// Absolute wall-clock deadline (steady clock), for a budget shared with other work in a
  /// control period; the earlier of it and time_limit_seconds applies. max(): none.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Initial active set, typically the previous solve's DenseQpSolution::active_set. Its
  /// constraints are taken as equalities (in this order) on top of the problem's equalities;
  /// an entry whose side is infinite, that is already active (duplicate, or the other side of
  /// the same row or bound) or whose normal depends linearly on those before it is skipped.
  /// Then, while some of them have a negative multiplier, the most negative is dropped, so
  /// the method starts from a dual feasible point (the minimum of the objective with the
  /// remaining constraints as equalities). Indices must exist in the problem (InvalidInput).
  std::vector<QpActiveConstraint> warm_start;
};

struct DenseQpSolution {
  /// status Optimal, Infeasible, IterationLimit or TimeLimit (NumericalFailure if a step
  /// direction is not finite); objective 0.5 x^T H x + g^T x (for the limits a lower bound of
  /// the optimum: every iterate is dual feasible); iterations as DenseQpOptions::max_iterations;
  /// max_primal_residual on the caller's data; max_dual_residual the larger of the
  /// stationarity residual |H x + g - A^T y|_inf and any multiplier of the wrong sign;
  /// relative_gap |sum y_i (a_i^T x - bound_i)| / (1 + |objective|); solver "dense-qp-gi".
  SolveInfo info;
  /// The answer; for IterationLimit / TimeLimit the last iterate (the minimum on its active set,
  /// generally violating other constraints, see info.max_primal_residual). Empty if Infeasible.
  Vector x;
  Vector eq_multipliers;     ///< y_eq (me); empty with x
  Vector ineq_multipliers;   ///< y_in (mi); empty with x
  Vector bound_multipliers;  ///< y_bound (n, zeros without bounds); empty with x
  /// Active inequalities at x, in the order they were added; a warm start for the next solve.
  std::vector<QpActiveConstraint> active_set;
  /// Entries of DenseQpOptions::warm_start that were used and survived the start (see there).
  Index warm_start_kept = 0;
  /// For status Infeasible found by the dual iterations (or a zero row excluding 0; empty
  /// otherwise): a Farkas certificate, weights scaled to max |w| = 1, such that
  /// ρ = Σ w σ a (a the row of the term's side, e_k for a bound) is zero up to rounding
  /// (certificate_residual = ||ρ||_1, on the data of the solve) while its value
  /// V = Σ w σ b (certificateValue) is positive. Every x satisfying the constraints has
  /// ρ^T x >= V, so V > certificate_residual · ||x||_∞ proves infeasibility. Only the vectors
  /// enter V: with fixed matrices the certificate proves any program with the same matrices
  /// infeasible whose vectors give V > certificate_residual · ||x||_∞ (the MPC reuses it).
  std::vector<QpCertificateTerm> certificate;
  double certificate_residual = 0.0;
};

/// V = Σ w σ b of `certificate` on the vectors of `qp` (see DenseQpSolution::certificate);
/// `magnitude`, if given, receives Σ |w b| (the scale of the rounding of V). Terms whose side
/// is infinite in `qp` make V = −inf (no proof). InvalidInput for an index out of range.
[[nodiscard]] double certificateValue(const DenseQp& qp, const std::vector<QpCertificateTerm>& certificate,
                                      double* magnitude = nullptr);

/// A Goldfarb–Idnani solver for one Hessian, with preallocated storage. Holds mutable
/// workspace: one instance per thread (separate instances may run in parallel). Copyable.
class DenseQpSolver {
 public:
  DenseQpSolver();
  /// setup(hessian).
  explicit DenseQpSolver(const Eigen::Ref<const Matrix>& hessian);
  DenseQpSolver(const DenseQpSolver& other);
  DenseQpSolver& operator=(const DenseQpSolver& other);
  DenseQpSolver(DenseQpSolver&&) noexcept;
  DenseQpSolver& operator=(DenseQpSolver&&) noexcept;
  ~DenseQpSolver();

  /// Factors H (Cholesky) and keeps J = L^-T. InvalidInput if H is empty, not square, not
  /// finite, not symmetric (|H_ij - H_ji| > 1e-10 max |H|) or not numerically positive definite
  /// (the Cholesky factorisation fails or a pivot L_ii^2 <= 1e-14 max H_ii).
  void setup(const Eigen::Ref<const Matrix>& hessian);
  /// Fixes the matrices of the programs to be solved (MPC: the same H and rows every step, only
  /// the vectors change): setup(matrices.hessian), and eq_matrix and ineq_matrix are kept (the
  /// vectors of `matrices` are ignored). What depends on them alone is computed once: the row
  /// norms, each inequality row's range of nonzero columns (the activity products and J^T n
  /// skip the zeros outside it: banded or block-triangular rows cost their band), and the
  /// factorisation after the rows of eq_matrix, which every solve adds first (a solve copies
  /// it; the answers are those of the full program up to rounding). InvalidInput as setup()
  /// and for matrices with a wrong number of columns or NaN / infinite entries.
  void setup(const DenseQp& matrices);
  /// setup(matrices) with a factorisation ineq_matrix = left · right (left mi × r, right r × n,
  /// e.g. constraints on r linear images of x such as the predicted states of an MPC): the
  /// activities A_in x of every iteration are then computed as left (right x) over the nonzeros
  /// of left and the nonzero column ranges of right's rows, which is cheaper when left is
  /// sparse and r small. Everything else uses ineq_matrix. InvalidInput as setup(matrices), for
  /// wrong dimensions, non-finite entries, or a product that differs from ineq_matrix by more
  /// than 1e-12 (|left| |right|) entrywise.
  void setup(const DenseQp& matrices, const Matrix& left, const Matrix& right);
  /// Whether setup(const DenseQp&) fixed the matrices (setup(hessian) drops them).
  [[nodiscard]] bool hasFixedMatrices() const;
  /// Number of variables of the Hessian set up; 0 before setup().
  [[nodiscard]] Index numVariables() const;

  /// Solves `qp`. With fixed matrices (setup(const DenseQp&)), a program whose hessian,
  /// eq_matrix and ineq_matrix are all empty takes the fixed ones (its vectors must match
  /// them). Otherwise the program's matrices are used: if qp.hessian is empty, the Hessian of
  /// setup() (InvalidInput if there is none); if it differs from that one, setup(qp.hessian)
  /// runs first (dropping fixed matrices). InvalidInput for
  /// dimension mismatches (see DenseQp), NaN or infinite matrix entries, gradient entries or
  /// right-hand sides, a lower side of +inf or an upper side of -inf, lower > upper, invalid
  /// options or warm-start indices; every other outcome is a status in the solution.
  [[nodiscard]] DenseQpSolution solve(const DenseQp& qp, const DenseQpOptions& options = {});
  /// The same, writing into `solution` and reusing its storage.
  void solve(const DenseQp& qp, const DenseQpOptions& options, DenseQpSolution& solution);

 private:
  struct Workspace;
  std::unique_ptr<Workspace> workspace_;
};

/// One-off solve: DenseQpSolver(qp.hessian).solve(qp, options).
[[nodiscard]] DenseQpSolution solveDenseQp(const DenseQp& qp, const DenseQpOptions& options = {});

}  // namespace safeset
