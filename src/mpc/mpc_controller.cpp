#include "safeset/mpc/mpc_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/mpc/terminal_controller.hpp"

namespace safeset {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2.0;

/// γ_m = m u / (1 − m u): the relative error bound of a sum of m floating-point products
/// (Higham, Accuracy and Stability of Numerical Algorithms, Lemma 3.1).
double accumulationBound(Index m) {
  const double mu = static_cast<double>(m) * kUnitRoundoff;
  return mu / (1.0 - mu);
}

/// A right inverse Y of the terminal generators G restricted to the columns `free` (G_free Y ≈
/// I), with the bounds that turn it into an exact one: Z = Y (G_free Y)^{-1} satisfies
/// ||Z||_∞ <= norm / (1 − alpha) (docs/numerics.md §10.6).
struct GammaCorrection {
  std::vector<Index> free;  ///< columns of G_Z* with a positive (4.19b) box
  Matrix y;                 ///< |free| × n_x
  double norm = kInf;       ///< ||Y||_∞ (max row sum of |Y|), rounded up
  double alpha = kInf;      ///< upper bound of ||I − G_free Y||_∞, < 1/2
};

GammaCorrection gammaCorrection(const Matrix& G, const Vector& box) {
  GammaCorrection out;
  for (Index j = 0; j < G.cols(); ++j)
    if (box(j) > 0.0) out.free.push_back(j);
  const auto attempt = [&](const std::vector<Index>& columns) {
    if (static_cast<Index>(columns.size()) < G.rows()) return false;
    Matrix a(G.rows(), static_cast<Index>(columns.size()));
    for (size_t c = 0; c < columns.size(); ++c) a.col(static_cast<Index>(c)) = G.col(columns[c]);
    const Eigen::JacobiSVD<Matrix> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Vector& sigma = svd.singularValues();
    if (!(sigma(sigma.size() - 1) > 1e-12 * sigma(0))) return false;
    Matrix y = svd.matrixV() * sigma.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
    const Matrix residual = Matrix::Identity(a.rows(), a.rows()) - a * y;
    const Matrix magnitude = a.cwiseAbs() * y.cwiseAbs();
    const double alpha = (residual.cwiseAbs().rowwise().sum().maxCoeff() +
                          accumulationBound(a.cols() + 1) * (1.0 + magnitude.rowwise().sum().maxCoeff())) *
                         (1.0 + 1e-12);
    if (!(alpha < 0.5)) return false;
    out.y = std::move(y);
    out.norm = out.y.cwiseAbs().rowwise().sum().maxCoeff() * (1.0 + 1e-12);
    out.alpha = alpha;
    return true;
  };
  if (attempt(out.free)) return out;
  // Fewer free columns than needed: all columns absorb the correction (the check then passes
  // only where the box allows it).
  std::vector<Index> all(static_cast<size_t>(G.cols()));
  for (Index j = 0; j < G.cols(); ++j) all[static_cast<size_t>(j)] = j;
  out.free = all;
  if (attempt(all)) return out;
  throw Error(ErrorCode::InvalidInput,
              "mpc controller: the generators of the terminal set Z* do not have full row rank, so the terminal "
              "constraint (4.19a) cannot be checked");
}

/// A QP row of the tightened constraints: the original rows (of the block of step i) that give
/// its upper and its lower side (-1 for none; the lower one is the negation of the upper one).
struct TightenedRow {
  int step = 0;
  Index upper = -1;
  Index lower = -1;
};

}  // namespace

const char* toString(MpcPlanSource source) {
  switch (source) {
    case MpcPlanSource::Initial: return "initial";
    case MpcPlanSource::Optimized: return "optimized";
    case MpcPlanSource::Infeasible: return "infeasible";
    case MpcPlanSource::DeadlineMissed: return "deadline_missed";
    case MpcPlanSource::CheckFailed: return "check_failed";
    case MpcPlanSource::Terminal: return "terminal";
  }
  return "?";
}

struct MpcController::State {
  MpcDesign design;
  MpcControllerOptions options;
  LuenbergerObserver observer;
  TerminalModeController mode2;  ///< lines 14–16 with the terminal set's controller

  int N = 0;
  Index nx = 0, nu = 0, ng = 0;
  Index n_fixed = 0;   ///< nx + nu: [x̂; c_u(t_0)]
  Index n_free = 0;    ///< (N − 1) nu
  Index n_var = 0;     ///< n_free + ng + (N − 1)
  /// Variable layout z = [τ_{N−1} .. τ_1; c_u(t_1..t_{N−1}); γ]: the rows of step i then touch
  /// only the columns from τ_i to c_u(t_i), a band DenseQp's fixed matrices exploit (the rows
  /// of the late steps are dense, those of the early ones short).
  Index cu_offset = 0, gamma_offset = 0;
  [[nodiscard]] Index tauColumn(int i) const { return static_cast<Index>(N - 1 - i); }

  // Tightened rows, split per step i into the fixed part A_i^f and the free part A_i^z.
  std::vector<Matrix> fixed_part;
  std::vector<Index> check_width;  ///< per step: columns of p up to the last nonzero of A_i
  std::vector<TightenedRow> tightened;
  std::vector<std::vector<Index>> qp_row_of;        ///< [i][original row] -> QP row or -1
  std::vector<std::vector<Index>> fixed_rows;       ///< [i]: original rows without a free variable
  std::vector<double> tightened_norm;               ///< ||a_z||_2 per QP row
  Index epigraph_offset = 0, contraction_row = 0;
  // x̄(t_i) = X_i^f f + X_i^z z (i = 1..N) with f = [x̂; c_u(t_0)]; X_N = the terminal state map.
  std::vector<Matrix> state_fixed;
  std::vector<Matrix> state_free;
  Matrix gradient_map;  ///< g = gradient_map f
  std::vector<GammaCorrection> gamma_correction;  ///< per start index 0..N
  std::vector<double> contraction_floor;          ///< Σ_i (α + max_j r_j(t_i)) per start index
  Matrix terminal_abs;  ///< |T| (x̄(t_N) = T p)
  Matrix generators_abs;  ///< |G_Z*|

  DenseQp matrices;  ///< H, A_eq, A_in of the QP, fixed in the solver (its vectors unused)
  DenseQp qp;        ///< the vectors of the current QP (no matrices: the solver's fixed ones)
  DenseQpSolver solver;
  DenseQpSolution solution;
  /// The relaxation solved first: variables [c_u; γ] (the trailing n_reduced columns), the
  /// tightened rows and (4.19) only.
  Index n_reduced = 0;
  DenseQp reduced_matrices, reduced_qp;
  DenseQpSolver reduced_solver;
  DenseQpSolution reduced_solution;
  /// Farkas certificates of earlier infeasible QPs (most recently used first): with the fixed
  /// matrices each proves every later QP infeasible whose vectors give it a value above its
  /// residual times a bound of |z| (docs/numerics.md §10.6).
  struct StoredCertificate {
    std::vector<QpCertificateTerm> terms;
    double residual = 0.0;
  };
  static constexpr size_t kMaxCertificates = 8;
  std::vector<StoredCertificate> certificates = std::vector<StoredCertificate>(kMaxCertificates);
  std::vector<size_t> certificate_order;  ///< the used slots of `certificates`, most recently used first
  int k_current = 0;            ///< start index of the QP being set up (optimize)
  bool certificate_hit = false;  ///< the last optimize() was decided by a stored certificate
  double cu_bound = 0.0;  ///< |c_u(t_i)| <= cu_bound for every z meeting the rows −r <= a_i <= r
  [[nodiscard]] bool provenInfeasible(const StoredCertificate& c, double previous_sum) const;
  void storeCertificate(const DenseQpSolution& s, bool reduced);
  bool last_reduced = true;                        ///< the last solve was the relaxation
  std::vector<QpActiveConstraint> accepted_active;  ///< the accepted answer's active set (full indices)

  // Per-step workspace (sized by build(), so that a step allocates little).
  Vector fixed_parameters, parameters, row_values;  ///< f = [x̂; c_u(t_0)], p = [f; c_u(t_1..)], A_i p
  std::vector<Vector> fixed_value;

  // Running state.
  bool started = false;
  int k = 0;
  Vector xhat;
  std::vector<Vector> plan;    ///< c*_u(t_i|t_j), i = 0..
  std::vector<double> costs;   ///< d_x(t_i|t_j), i = 1..N−1
  bool terminal = false;
  int switch_step = -1;
  std::vector<QpActiveConstraint> warm;  ///< active set of the last accepted plan
  int warm_step = 0;                     ///< the step it belongs to
  MpcStepInfo last;

  State(MpcDesign d, const MpcControllerOptions& o)
      : design(std::move(d)), options(o), observer(design.observer()), mode2(design.model, design.terminal.set()) {}

  void build();
  [[nodiscard]] std::vector<QpActiveConstraint> shiftedWarmStart(int steps) const;
  /// Solves the QP of start index k for x̂, c_u(t_0) = c0 and the previous sum (kInf: none);
  /// on success writes the plan and its d_x.
  MpcPlanSource optimize(int step_index, const Vector& xhat_k, const Vector& c0, double previous_sum, Clock::time_point deadline,
                         std::vector<Vector>& new_plan, std::vector<double>& new_costs, int& iterations);
  /// The a-posteriori checks of c_u(t_1..t_{N−1}) and γ (with f = fixed_parameters): Optimized
  /// if they pass (writes p = parameters and the plan's d_x), else CheckFailed (contraction_failed
  /// if only (4.11) failed) or DeadlineMissed.
  MpcPlanSource checkPlan(int start, const Eigen::Ref<const Vector>& corrections, const Eigen::Ref<const Vector>& gamma,
                          double previous_sum, Clock::time_point deadline, std::vector<double>& plan_costs,
                          bool& contraction_failed);
  [[nodiscard]] bool gammaCheck(int start, const Vector& p, const Eigen::Ref<const Vector>& gamma) const;
};

void MpcController::State::build() {
  const MpcControllerOptions& o = options;
  require(std::isfinite(o.alpha) && o.alpha > 0.0, "mpc controller: alpha must be > 0");
  require(std::isfinite(o.state_weight) && o.state_weight > 0.0, "mpc controller: state_weight must be > 0");
  require(std::isfinite(o.input_weight) && o.input_weight > 0.0, "mpc controller: input_weight must be > 0");
  require(std::isfinite(o.terminal_weight) && o.terminal_weight >= 0.0, "mpc controller: terminal_weight must be >= 0");
  require(std::isfinite(o.auxiliary_weight) && o.auxiliary_weight > 0.0,
          "mpc controller: auxiliary_weight must be > 0");
  require(std::isfinite(o.row_margin) && o.row_margin > 0.0 && o.row_margin <= 1e-3,
          "mpc controller: row_margin must be in (0, 1e-3]");
  require(!std::isnan(o.deadline_seconds) && o.deadline_seconds > 0.0,
          "mpc controller: the deadline must be > 0 seconds");

  N = design.horizon;
  require(N >= 2, "mpc controller: the horizon N must be >= 2 (the QP optimizes c_u(t_1..t_{N-1}))");
  nx = design.model.nx();
  nu = design.model.nu();
  const TerminalConstraint& tc = design.terminal_constraint;
  ng = tc.terminal_set.numGenerators();
  n_fixed = nx + nu;
  n_free = static_cast<Index>(N - 1) * nu;
  cu_offset = N - 1;
  gamma_offset = cu_offset + n_free;
  n_var = gamma_offset + ng;

  // Tightened rows (4.13d, e) for i = 1..N−1; rows without a free variable are checks.
  const TightenedConstraints& tcons = design.constraints;
  fixed_part.resize(static_cast<size_t>(N));
  qp_row_of.assign(static_cast<size_t>(N), {});
  fixed_rows.assign(static_cast<size_t>(N), {});
  std::vector<Matrix> free_part(static_cast<size_t>(N));
  check_width.assign(static_cast<size_t>(N), 0);
  for (int i = 0; i < N; ++i) {
    const Matrix& A = tcons.coefficients[static_cast<size_t>(i)];
    for (Index c = A.cols(); c > 0; --c)
      if (A.col(c - 1).cwiseAbs().maxCoeff() > 0.0) {
        check_width[static_cast<size_t>(i)] = c;
        break;
      }
    fixed_part[static_cast<size_t>(i)] = A.leftCols(n_fixed);
    free_part[static_cast<size_t>(i)] = A.rightCols(n_free);
    const Matrix& Az = free_part[static_cast<size_t>(i)];
    const Matrix& Af = fixed_part[static_cast<size_t>(i)];
    std::vector<Index>& row_of = qp_row_of[static_cast<size_t>(i)];
    row_of.assign(static_cast<size_t>(A.rows()), -1);
    for (Index r = 0; r < A.rows(); ++r) {
      if (i == 0 || Az.row(r).cwiseAbs().maxCoeff() == 0.0) {
        fixed_rows[static_cast<size_t>(i)].push_back(r);
        continue;
      }
      if (row_of[static_cast<size_t>(r)] >= 0) continue;  // the lower side of an earlier row
      TightenedRow row{i, r, -1};
      for (Index s = r + 1; s < A.rows(); ++s)
        if (row_of[static_cast<size_t>(s)] < 0 && Az.row(s) == -Az.row(r) && Af.row(s) == -Af.row(r)) {
          row.lower = s;
          break;
        }
      row_of[static_cast<size_t>(r)] = static_cast<Index>(tightened.size());
      if (row.lower >= 0) row_of[static_cast<size_t>(row.lower)] = static_cast<Index>(tightened.size());
      tightened.push_back(row);
    }
  }
  const Index n_tight = static_cast<Index>(tightened.size());
  epigraph_offset = n_tight;
  contraction_row = n_tight + 2 * nx * (N - 1);
  const Index n_rows = contraction_row + 1;

  // x̄(t_i) maps, i = 1..N (index i − 1).
  for (int i = 1; i <= N; ++i) {
    const Matrix X = i < N ? Matrix(design.maps.time_point[static_cast<size_t>(i)].topRows(nx))
                           : design.maps.terminal_state;
    state_fixed.push_back(X.leftCols(n_fixed));
    state_free.push_back(X.rightCols(n_free));
  }

  // The cost J_MPC of Sec. 4.5 in z: ½ zᵀ H z + (gradient_map f)ᵀ z.
  Matrix Hc = 2.0 * o.input_weight * Matrix::Identity(n_free, n_free);
  gradient_map = Matrix::Zero(n_free, n_fixed);
  for (int i = 1; i <= N; ++i) {
    const double w = i < N ? o.state_weight : o.terminal_weight;
    const Matrix& Xz = state_free[static_cast<size_t>(i - 1)];
    Hc += 2.0 * w * Xz.transpose() * Xz;
    gradient_map += 2.0 * w * Xz.transpose() * state_fixed[static_cast<size_t>(i - 1)];
  }
  const double auxiliary = o.auxiliary_weight * Hc.diagonal().maxCoeff();
  Matrix& hessian = matrices.hessian;
  hessian = Matrix::Zero(n_var, n_var);
  hessian.diagonal().setConstant(auxiliary);
  hessian.block(cu_offset, cu_offset, n_free, n_free) = 0.5 * (Hc + Hc.transpose());
  qp.gradient = Vector::Zero(n_var);

  // Constant coefficients: tightened rows, epigraph rows, the contraction row, (4.19a).
  Matrix& ineq = matrices.ineq_matrix;
  ineq = Matrix::Zero(n_rows, n_var);
  qp.ineq_lower = Vector::Constant(n_rows, -kInf);
  qp.ineq_upper = Vector::Constant(n_rows, kInf);
  tightened_norm.resize(static_cast<size_t>(n_tight));
  for (Index q = 0; q < n_tight; ++q) {
    const TightenedRow& row = tightened[static_cast<size_t>(q)];
    ineq.row(q).segment(cu_offset, n_free) = free_part[static_cast<size_t>(row.step)].row(row.upper);
    tightened_norm[static_cast<size_t>(q)] = ineq.row(q).norm();
  }
  for (int i = 1; i < N; ++i)
    for (Index j = 0; j < nx; ++j)
      for (int s = 0; s < 2; ++s) {
        const Index q = epigraph_offset + ((static_cast<Index>(i) - 1) * nx + j) * 2 + s;
        const double sign = s == 0 ? 1.0 : -1.0;
        ineq.row(q).segment(cu_offset, n_free) = sign * state_free[static_cast<size_t>(i - 1)].row(j);
        ineq(q, tauColumn(i)) = -1.0;
      }
  ineq.row(contraction_row).head(N - 1).setOnes();
  Matrix& eq = matrices.eq_matrix;
  eq = Matrix::Zero(nx, n_var);
  eq.middleCols(cu_offset, n_free) = state_free.back();
  eq.middleCols(gamma_offset, ng) = tc.terminal_set.generators();
  qp.eq_rhs = Vector::Zero(nx);
  qp.lower = Vector::Constant(n_var, -kInf);
  qp.upper = Vector::Constant(n_var, kInf);
  // The rows as images of the predicted points a_i = M_i p (i = 1..N−1) and of τ: the
  // tightened rows of step i are G M_i with G = [H (P_c + S); H (P_c − S); I; −I]
  // (tightened_constraints.hpp), the epigraph rows ±e_j M_i − e_τi, (4.11) Σ τ_i. DenseQp then
  // computes the activities as left (right z): 16k instead of 39k products on the platoon.
  {
    const HPolytope& X = design.terminal.problem.state_constraints;
    const HPolytope& U = design.terminal.problem.input_constraints;
    const Index na = nx + nu;
    Matrix H = Matrix::Zero(X.numHalfspaces() + U.numHalfspaces(), na);
    if (X.dim() == nx && U.dim() == nu) {
      H.topLeftCorner(X.numHalfspaces(), nx) = X.H();
      H.bottomRightCorner(U.numHalfspaces(), nu) = U.H();
    }
    const ControllableMaps& maps = design.maps;
    Matrix G(2 * H.rows() + 2 * na, na);
    G << H * (maps.interval_center + maps.interval_segment), H * (maps.interval_center - maps.interval_segment),
        Matrix::Identity(na, na), -Matrix::Identity(na, na);
    bool exact = maps.interval_center.rows() == na;
    for (int i = 1; i < N && exact; ++i) {
      const Matrix& M = maps.time_point[static_cast<size_t>(i)];
      const Matrix& A = tcons.coefficients[static_cast<size_t>(i)];
      exact = M.rows() == na && A.rows() == G.rows() && A.cols() == M.cols() &&
              ((G * M - A).cwiseAbs() - 1e-13 * (G.cwiseAbs() * M.cwiseAbs())).maxCoeff() <= 0.0;
    }
    if (exact) {
      // Images per step i: [a_i; τ_i] (na + 1 rows), so that every row of step i lies in one
      // block of columns of left.
      const Index width = na + 1;
      Matrix right = Matrix::Zero(static_cast<Index>(N - 1) * width, n_var);
      Matrix left = Matrix::Zero(n_rows, right.rows());
      for (int i = 1; i < N; ++i) {
        const Index block = static_cast<Index>(i - 1) * width;
        right.block(block, cu_offset, na, n_free) = maps.time_point[static_cast<size_t>(i)].rightCols(n_free);
        right(block + na, tauColumn(i)) = 1.0;
      }
      for (Index q = 0; q < n_tight; ++q) {
        const TightenedRow& row = tightened[static_cast<size_t>(q)];
        left.block(q, static_cast<Index>(row.step - 1) * width, 1, na) = G.row(row.upper);
      }
      for (int i = 1; i < N; ++i)
        for (Index j = 0; j < nx; ++j)
          for (int side = 0; side < 2; ++side) {
            const Index q = epigraph_offset + ((static_cast<Index>(i) - 1) * nx + j) * 2 + side;
            left(q, static_cast<Index>(i - 1) * width + j) = side == 0 ? 1.0 : -1.0;
            left(q, static_cast<Index>(i - 1) * width + na) = -1.0;
          }
      for (int i = 1; i < N; ++i) left(contraction_row, static_cast<Index>(i - 1) * width + na) = 1.0;
      solver.setup(matrices, left, right);
    } else {
      solver.setup(matrices);
    }
  }
  // |K x̄ + c_u| <= r_u and |x̄| <= r_x (rows of every step i >= 1) bound |c_u(t_i)|.
  {
    const Vector& r = tcons.center_bound;
    const Vector bound = r.tail(nu) + design.K.cwiseAbs() * r.head(nx);
    cu_bound = bound.maxCoeff();
  }
  n_reduced = n_free + ng;
  reduced_matrices.hessian = hessian.bottomRightCorner(n_reduced, n_reduced);
  reduced_matrices.eq_matrix = eq.rightCols(n_reduced);
  reduced_matrices.ineq_matrix = ineq.topLeftCorner(n_tight, n_var).rightCols(n_reduced);
  reduced_solver.setup(reduced_matrices);

  for (const Vector& box : tc.gamma_bound) gamma_correction.push_back(gammaCorrection(tc.terminal_set.generators(), box));
  for (const UncontrollableRadii& r : design.radii) {
    double floor = 0.0;
    for (int i = 1; i < N; ++i) floor += o.alpha + r.radius[static_cast<size_t>(i)].maxCoeff();
    contraction_floor.push_back(floor);
  }
  terminal_abs = design.maps.terminal_state.cwiseAbs();
  generators_abs = tc.terminal_set.generators().cwiseAbs();

  fixed_parameters.resize(n_fixed);
  parameters.resize(n_fixed + n_free);
  fixed_value.assign(static_cast<size_t>(N), Vector());
  Index max_rows = 0;
  for (const Matrix& A : tcons.coefficients) max_rows = std::max(max_rows, A.rows());
  row_values.resize(max_rows);
}

std::vector<QpActiveConstraint> MpcController::State::shiftedWarmStart(int steps) const {
  std::vector<QpActiveConstraint> out;
  if (!options.warm_start) return out;
  for (const QpActiveConstraint& c : warm) {
    if (c.kind == QpConstraintKind::Bound) {
      out.push_back(c);  // the box of γ: same variable
      continue;
    }
    if (c.index == contraction_row) {
      out.push_back(c);
    } else if (c.index >= epigraph_offset) {
      const Index shifted = c.index - 2 * nx * steps;
      if (shifted >= epigraph_offset) out.push_back({QpConstraintKind::Row, shifted, c.upper});
    } else {
      const TightenedRow& row = tightened[static_cast<size_t>(c.index)];
      const int step = row.step - steps;
      if (step < 1) continue;
      const Index original = c.upper ? row.upper : row.lower;
      const Index q = qp_row_of[static_cast<size_t>(step)][static_cast<size_t>(original)];
      if (q < 0) continue;
      out.push_back({QpConstraintKind::Row, q, tightened[static_cast<size_t>(q)].upper == original});
    }
  }
  return out;
}

bool MpcController::State::provenInfeasible(const StoredCertificate& c, double previous_sum) const {
  // Every z meeting the rows of the QP has ρᵀz >= V (DenseQpSolution::certificate), and
  // |ρᵀz| <= ||ρ||_1 ||z||_∞ with ||z||_∞ <= max(cu_bound, the γ box, Σ τ_i bound): τ_i > 0 by
  // the epigraph rows, so τ_i <= the (4.11) bound. Without a finite (4.11) bound only
  // certificates without τ can apply: τ is bounded by nothing else, so none is used.
  if (!std::isfinite(previous_sum)) return false;
  double magnitude = 0.0;
  const double value = certificateValue(qp, c.terms, &magnitude);
  if (!(value > 0.0)) return false;
  const Vector& box = design.terminal_constraint.gamma_bound[static_cast<size_t>(std::min(k_current, N))];
  const double z_bound = std::max({cu_bound, box.size() > 0 ? box.maxCoeff() : 0.0,
                                   std::abs(qp.ineq_upper(contraction_row))});
  const double rounding = 2.0 * accumulationBound(static_cast<Index>(c.terms.size()) + 1) * magnitude;
  return value > c.residual * z_bound * (1.0 + 1e-12) + rounding;
}

void MpcController::State::storeCertificate(const DenseQpSolution& s, bool reduced) {
  if (!options.certificates || s.certificate.empty() || !std::isfinite(s.certificate_residual)) return;
  // The least recently used slot (or a free one) takes it, at the front of the order.
  size_t slot = certificate_order.size();
  if (slot < kMaxCertificates) {
    certificate_order.push_back(slot);
  } else {
    slot = certificate_order.back();
  }
  std::rotate(certificate_order.begin(), certificate_order.end() - 1, certificate_order.end());
  StoredCertificate& c = certificates[slot];
  c.terms = s.certificate;
  c.residual = s.certificate_residual;
  if (reduced)  // the relaxation's variables are the trailing columns; its rows the first ones
    for (QpCertificateTerm& t : c.terms)
      if (!t.equality_row && t.kind == QpConstraintKind::Bound) t.index += cu_offset;
}

bool MpcController::State::gammaCheck(int start, const Vector& p, const Eigen::Ref<const Vector>& gamma) const {
  const TerminalConstraint& tc = design.terminal_constraint;
  const Vector& box = tc.gamma_bound[static_cast<size_t>(start)];
  const Vector clamped = gamma.cwiseMax(-box).cwiseMin(box);
  const Vector& cz = tc.terminal_set.center();
  const Vector& cr = tc.uncontrollable_center[static_cast<size_t>(start)];
  const Vector xbar = design.maps.terminal_state * p;
  const Vector residual = cz - cr - xbar - tc.terminal_set.generators() * clamped;
  // Rounding of the residual's evaluation (twice the bound of each accumulated product).
  const double g = 2.0 * accumulationBound(std::max(p.size(), ng) + 4);
  const Vector rounding =
      g * (cz.cwiseAbs() + cr.cwiseAbs() + terminal_abs * p.cwiseAbs() + generators_abs * clamped.cwiseAbs());
  const double residual_norm = (residual.cwiseAbs() + rounding).maxCoeff();
  const GammaCorrection& corr = gamma_correction[static_cast<size_t>(start)];
  const double correction = corr.norm * residual_norm / (1.0 - corr.alpha) * (1.0 + 1e-12);
  for (const Index j : corr.free)
    if (!(std::abs(clamped(j)) + correction <= box(j))) return false;
  for (Index j = 0; j < ng; ++j)
    if (!(std::abs(clamped(j)) <= box(j))) return false;
  return true;
}

MpcPlanSource MpcController::State::optimize(int step_index, const Vector& xhat_k, const Vector& c0, double previous_sum,
                                             Clock::time_point deadline, std::vector<Vector>& new_plan,
                                             std::vector<double>& new_costs, int& iterations) {
  const int start = std::min(step_index, N);
  const size_t ks = static_cast<size_t>(start);
  const double alpha = options.alpha;
  const double margin = options.row_margin;
  Vector& f = fixed_parameters;
  f << xhat_k, c0;
  iterations = 0;
  k_current = start;
  certificate_hit = false;
  // A deadline that has passed (before or during the solve) makes the answer unusable: it would
  // arrive after t_{k+1}, when c_u(t_1|t_k) is due (Sec. 4.4.1: aborted, treated as infeasible).
  if (Clock::now() >= deadline) return MpcPlanSource::DeadlineMissed;
  // (4.11) cannot hold if even zero centres miss it: d_x(t_i) >= α + max_j r_j(t_i) for every
  // plan, so Σ_i (α + max_j r_j(t_i)) >= Σ d_x(·|t_{k−1}) − α proves the QP infeasible.
  if (std::isfinite(previous_sum) && !(contraction_floor[ks] < previous_sum - alpha)) return MpcPlanSource::Infeasible;

  // Right-hand sides; fixed rows are checked (no tolerance).
  for (int i = 0; i < N; ++i) {
    fixed_value[static_cast<size_t>(i)].noalias() = fixed_part[static_cast<size_t>(i)] * f;
    const Vector& b = design.constraints.upper[ks][static_cast<size_t>(i)];
    for (const Index r : fixed_rows[static_cast<size_t>(i)])
      if (!(fixed_value[static_cast<size_t>(i)](r) <= b(r))) return MpcPlanSource::Infeasible;
  }
  for (size_t q = 0; q < tightened.size(); ++q) {
    const TightenedRow& row = tightened[q];
    const Vector& b = design.constraints.upper[ks][static_cast<size_t>(row.step)];
    const Vector& v = fixed_value[static_cast<size_t>(row.step)];
    const double scale = tightened_norm[q] + 1.0;
    const double upper = b(row.upper) - v(row.upper);
    qp.ineq_upper(static_cast<Index>(q)) = upper - margin * (std::abs(upper) + scale);
    if (row.lower >= 0) {
      const double lower = v(row.lower) - b(row.lower);
      qp.ineq_lower(static_cast<Index>(q)) = lower + margin * (std::abs(lower) + scale);
    }
  }
  const UncontrollableRadii& radii = design.radii[ks];
  for (int i = 1; i < N; ++i) {
    const Vector xf = state_fixed[static_cast<size_t>(i - 1)] * f;
    const Vector& c = radii.center[static_cast<size_t>(i)];
    const Vector& r = radii.radius[static_cast<size_t>(i)];
    for (Index j = 0; j < nx; ++j) {
      const Index q = epigraph_offset + ((static_cast<Index>(i) - 1) * nx + j) * 2;
      const double scale = state_free[static_cast<size_t>(i - 1)].row(j).norm() + 2.0;
      const double plus = -xf(j) - c(j) - r(j) - alpha;
      const double minus = xf(j) + c(j) - r(j) - alpha;
      qp.ineq_upper(q) = plus - margin * (std::abs(plus) + scale);
      qp.ineq_upper(q + 1) = minus - margin * (std::abs(minus) + scale);
    }
  }
  qp.ineq_upper(contraction_row) =
      std::isfinite(previous_sum)
          ? previous_sum - alpha - margin * (std::abs(previous_sum) + std::sqrt(static_cast<double>(N - 1)) + 1.0)
          : kInf;
  const TerminalConstraint& tc = design.terminal_constraint;
  qp.eq_rhs = tc.terminal_set.center() - tc.uncontrollable_center[ks] - state_fixed.back() * f;
  const Vector& box = tc.gamma_bound[ks];
  for (Index j = 0; j < ng; ++j) {
    const double b = std::max(0.0, box(j) - margin * (box(j) + 1.0));
    qp.lower(gamma_offset + j) = -b;
    qp.upper(gamma_offset + j) = b;
  }
  qp.gradient.segment(cu_offset, n_free).noalias() = gradient_map * f;

  // A stored Farkas certificate may prove this QP infeasible at once (most recently used
  // first; a hit moves to the front).
  for (size_t c = 0; c < certificate_order.size(); ++c) {
    if (!provenInfeasible(certificates[certificate_order[c]], previous_sum)) continue;
    std::rotate(certificate_order.begin(), certificate_order.begin() + static_cast<std::ptrdiff_t>(c),
                certificate_order.begin() + static_cast<std::ptrdiff_t>(c) + 1);
    certificate_hit = true;
    return MpcPlanSource::Infeasible;
  }

  DenseQpOptions qp_options = options.qp;
  qp_options.time_limit_seconds = kInf;
  qp_options.deadline = deadline;
  const std::vector<QpActiveConstraint> shifted = shiftedWarmStart(step_index - warm_step);

  // 1. The relaxation without τ, the epigraph rows and (4.11) (see the top of the header).
  const Index n_tight = epigraph_offset;
  reduced_qp.gradient = qp.gradient.tail(n_reduced);
  reduced_qp.ineq_lower = qp.ineq_lower.head(n_tight);
  reduced_qp.ineq_upper = qp.ineq_upper.head(n_tight);
  reduced_qp.eq_rhs = qp.eq_rhs;
  reduced_qp.lower = qp.lower.tail(n_reduced);
  reduced_qp.upper = qp.upper.tail(n_reduced);
  qp_options.warm_start.clear();
  for (const QpActiveConstraint& c : shifted) {
    if (c.kind == QpConstraintKind::Row && c.index < n_tight) qp_options.warm_start.push_back(c);
    if (c.kind == QpConstraintKind::Bound && c.index >= cu_offset)
      qp_options.warm_start.push_back({QpConstraintKind::Bound, c.index - cu_offset, c.upper});
  }
  if (Clock::now() >= deadline) return MpcPlanSource::DeadlineMissed;
  reduced_solver.solve(reduced_qp, qp_options, reduced_solution);  // the fixed matrices of build()
  last_reduced = true;
  iterations = reduced_solution.info.iterations;
  switch (reduced_solution.info.status) {
    case SolveStatus::Optimal: break;
    case SolveStatus::Infeasible:  // so is (4.13): it has these rows too
      storeCertificate(reduced_solution, true);
      return MpcPlanSource::Infeasible;
    case SolveStatus::TimeLimit:
    case SolveStatus::IterationLimit: return MpcPlanSource::DeadlineMissed;
    default: return MpcPlanSource::CheckFailed;
  }
  bool contraction_failed = false;
  MpcPlanSource source = checkPlan(start, reduced_solution.x.head(n_free), reduced_solution.x.tail(ng), previous_sum,
                                   deadline, new_costs, contraction_failed);
  if (source == MpcPlanSource::Optimized) {
    accepted_active.clear();
    for (const QpActiveConstraint& c : reduced_solution.active_set)
      accepted_active.push_back(c.kind == QpConstraintKind::Bound
                                    ? QpActiveConstraint{QpConstraintKind::Bound, c.index + cu_offset, c.upper}
                                    : c);
  } else if (contraction_failed) {
    // 2. (4.11) binds: the QP (4.13) with τ, the epigraph rows and (4.11), warm-started from the
    // relaxation's answer: its active set and, per step i, the epigraph row of the j that
    // attains d_x(t_i) (τ_i at its minimum), so that the start is the minimum without (4.11).
    qp_options.warm_start.clear();
    for (const QpActiveConstraint& c : reduced_solution.active_set)
      qp_options.warm_start.push_back(c.kind == QpConstraintKind::Bound
                                          ? QpActiveConstraint{QpConstraintKind::Bound, c.index + cu_offset, c.upper}
                                          : c);
    const UncontrollableRadii& unc = design.radii[ks];
    for (int i = 1; i < N; ++i) {
      const Vector shifted_state = state_fixed[static_cast<size_t>(i - 1)] * f +
                                   state_free[static_cast<size_t>(i - 1)] * parameters.tail(n_free) +
                                   unc.center[static_cast<size_t>(i)];  // x̄(t_i) + c(t_i)
      Index j = 0;
      (shifted_state.cwiseAbs() + unc.radius[static_cast<size_t>(i)]).maxCoeff(&j);
      const Index row = epigraph_offset + ((static_cast<Index>(i) - 1) * nx + j) * 2 + (shifted_state(j) >= 0.0 ? 0 : 1);
      qp_options.warm_start.push_back({QpConstraintKind::Row, row, true});
    }
    if (Clock::now() >= deadline) return MpcPlanSource::DeadlineMissed;
    solver.solve(qp, qp_options, solution);  // qp has no matrices: the fixed ones of build()
    last_reduced = false;
    iterations += solution.info.iterations;
    switch (solution.info.status) {
      case SolveStatus::Optimal: break;
      case SolveStatus::Infeasible:
        storeCertificate(solution, false);
        return MpcPlanSource::Infeasible;
      case SolveStatus::TimeLimit:
      case SolveStatus::IterationLimit: return MpcPlanSource::DeadlineMissed;
      default: return MpcPlanSource::CheckFailed;
    }
    source = checkPlan(start, solution.x.segment(cu_offset, n_free), solution.x.segment(gamma_offset, ng), previous_sum,
                       deadline, new_costs, contraction_failed);
    if (source == MpcPlanSource::Optimized) accepted_active = solution.active_set;
  }
  if (source != MpcPlanSource::Optimized) return source;
  new_plan.assign(static_cast<size_t>(N), Vector());
  new_plan[0] = c0;
  for (int i = 1; i < N; ++i) new_plan[static_cast<size_t>(i)] = parameters.segment(n_fixed + (i - 1) * nu, nu);
  return MpcPlanSource::Optimized;
}

MpcPlanSource MpcController::State::checkPlan(int start, const Eigen::Ref<const Vector>& corrections,
                                              const Eigen::Ref<const Vector>& gamma, double previous_sum,
                                              Clock::time_point deadline, std::vector<double>& plan_costs,
                                              bool& contraction_failed) {
  // A-posteriori checks on p = [x̂; c_u(t_0..t_{N−1})] with the design's numbers.
  const size_t ks = static_cast<size_t>(start);
  const double alpha = options.alpha;
  const Vector& f = fixed_parameters;
  Vector& p = parameters;
  contraction_failed = false;
  p << f, corrections;
  // Each row A_i p <= b_{k,i} (TightenedConstraints::violation), over the columns up to the
  // last nonzero of A_i: the later ones are zero (causality), so the value is the same.
  for (int i = 1; i < N; ++i) {
    const Matrix& A = design.constraints.coefficients[static_cast<size_t>(i)];
    const Index w = check_width[static_cast<size_t>(i)];
    auto values = row_values.head(A.rows());
    values.noalias() = A.leftCols(w) * p.head(w);
    if (!((values - design.constraints.upper[ks][static_cast<size_t>(i)]).maxCoeff() <= 0.0))
      return MpcPlanSource::CheckFailed;
  }
  const UncontrollableRadii& radii = design.radii[ks];
  plan_costs.resize(static_cast<size_t>(N - 1));
  double sum = 0.0;
  for (int i = 1; i < N; ++i) {
    const Vector xbar = state_fixed[static_cast<size_t>(i - 1)] * f +
                        state_free[static_cast<size_t>(i - 1)] * p.tail(n_free);  // x̄(t_i)
    const Vector d = (xbar + radii.center[static_cast<size_t>(i)]).cwiseAbs() + radii.radius[static_cast<size_t>(i)];
    const double dx = alpha + d.maxCoeff();  // (4.10) with (2.8g)
    if (!(dx > alpha)) return MpcPlanSource::CheckFailed;
    plan_costs[static_cast<size_t>(i - 1)] = dx;
    sum += dx;
  }
  if (!gammaCheck(start, p, gamma)) return MpcPlanSource::CheckFailed;
  if (std::isfinite(previous_sum) && !(sum - previous_sum < -alpha)) {  // (4.11)
    contraction_failed = true;
    return MpcPlanSource::CheckFailed;
  }
  if (Clock::now() > deadline) return MpcPlanSource::DeadlineMissed;
  return MpcPlanSource::Optimized;
}

MpcController::MpcController(MpcDesign design, const MpcControllerOptions& options)
    : state_(std::make_unique<State>(std::move(design), options)) {
  state_->build();
}

MpcController::MpcController(const MpcController& other) : state_(std::make_unique<State>(*other.state_)) {}
MpcController& MpcController::operator=(const MpcController& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}
MpcController::MpcController(MpcController&&) noexcept = default;
MpcController& MpcController::operator=(MpcController&&) noexcept = default;
MpcController::~MpcController() = default;

void MpcController::reset(const Vector& initial_estimate) {
  State& s = *state_;
  require(initial_estimate.size() == s.nx && initial_estimate.allFinite(),
          "mpc controller: x^(t_0) must have n_x = " + std::to_string(s.nx) + " finite entries");
  s.started = false;
  s.warm.clear();
  s.warm_step = 0;
  std::vector<Vector> plan;
  std::vector<double> costs;
  int iterations = 0;
  const MpcPlanSource source =
      s.optimize(0, initial_estimate, Vector::Zero(s.nu), kInf, Clock::time_point::max(), plan, costs, iterations);
  if (source != MpcPlanSource::Optimized) {
    const DenseQpSolution& last = s.last_reduced ? s.reduced_solution : s.solution;
    if (source == MpcPlanSource::CheckFailed && last.info.status == SolveStatus::NumericalFailure)
      throw Error(ErrorCode::SolverFailure, "mpc controller: the QP of the initial plan failed (" +
                                                last.info.message + ")");
    throw Error(ErrorCode::Infeasible, std::string("mpc controller: no feasible initial plan c_u(.|t_0) for x^(t_0) (") +
                                           (source == MpcPlanSource::Infeasible ? "QP (4.13) infeasible"
                                                                                : "its answer failed the checks") +
                                           ")");
  }
  s.plan = std::move(plan);
  s.costs = std::move(costs);
  s.warm = s.accepted_active;
  s.xhat = initial_estimate;
  s.k = 0;
  s.terminal = false;
  s.switch_step = -1;
  s.started = true;
  s.last = MpcStepInfo{};
  s.last.qp_iterations = iterations;
}

Vector MpcController::step(const Vector& measurement) {
  const double budget = state_->options.deadline_seconds;
  const Clock::time_point now = Clock::now();
  const Clock::time_point deadline =
      std::isinf(budget) ? Clock::time_point::max()
                         : now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget));
  return step(measurement, deadline);
}

Vector MpcController::step(const Vector& measurement, Clock::time_point deadline) {
  State& s = *state_;
  require(s.started, "mpc controller: step() before reset()");
  require(measurement.size() == s.observer.ny() && measurement.allFinite(),
          "mpc controller: y(t_k) must have n_y = " + std::to_string(s.observer.ny()) + " finite entries");
  const Stopwatch total;
  MpcStepInfo info;
  info.k = s.k;
  info.estimate = s.xhat;

  // Alg. 4.1 line 2: mode 1 while d_x(t_1|t_{k−1}) > α (the plan of t_0 for k = 0).
  if (!s.terminal && s.k > 0 && !(s.costs.front() > s.options.alpha)) {
    s.terminal = true;
    s.switch_step = s.k;
    s.mode2.start(s.xhat);  // line 14
    s.plan.clear();
    s.warm.clear();
  }
  info.terminal_mode = s.terminal;
  Vector u;
  if (s.terminal) {
    u = s.mode2.input(s.xhat);  // line 16
    info.source = MpcPlanSource::Terminal;
  } else {
    const Vector c0 = s.k == 0 ? s.plan.front() : s.plan[1];  // (4.8)
    u = s.design.K * s.xhat + c0;                              // line 3
    if (s.k == 0) {
      info.source = MpcPlanSource::Initial;
      info.qp_iterations = s.last.qp_iterations;
    } else {
      double previous_sum = 0.0;
      for (const double d : s.costs) previous_sum += d;
      const Stopwatch qp_clock;
      std::vector<Vector> plan;
      std::vector<double> costs;
      info.source = s.optimize(s.k, s.xhat, c0, previous_sum, deadline, plan, costs, info.qp_iterations);
      info.qp_seconds = qp_clock.seconds();
      info.certificate = s.certificate_hit;
      if (info.source == MpcPlanSource::Optimized) {  // lines 5–6
        s.plan = std::move(plan);
        s.costs = std::move(costs);
        s.warm = s.accepted_active;
        s.warm_step = s.k;
      } else {  // lines 8–9: (4.9) and (4.12)
        s.plan.erase(s.plan.begin());
        s.costs.erase(s.costs.begin());
        s.costs.push_back(0.0);
      }
    }
  }
  info.input = u;
  {
    const Stopwatch observer_clock;
    s.xhat = s.observer.update(s.xhat, u, measurement);
    info.observer_seconds = observer_clock.seconds();
  }
  for (const double d : s.costs) info.cost_sum += d;
  if (s.terminal) info.cost_sum = 0.0;
  ++s.k;
  info.bookkeeping_seconds = std::max(0.0, total.seconds() - info.qp_seconds - info.observer_seconds);
  s.last = std::move(info);
  return u;
}

const MpcDesign& MpcController::design() const { return state_->design; }
const MpcControllerOptions& MpcController::options() const { return state_->options; }
MpcQpSize MpcController::qpSize() const {
  const State& s = *state_;
  MpcQpSize size;
  size.variables = s.n_var;
  size.equalities = s.matrices.eq_matrix.rows();
  size.inequalities = s.matrices.ineq_matrix.rows();
  for (const auto& rows : s.fixed_rows) size.fixed_rows += static_cast<Index>(rows.size());
  return size;
}
int MpcController::time() const { return state_->k; }
const Vector& MpcController::estimate() const { return state_->xhat; }
bool MpcController::terminalMode() const { return state_->terminal; }
int MpcController::switchStep() const { return state_->switch_step; }
const std::vector<Vector>& MpcController::plan() const { return state_->plan; }
const std::vector<double>& MpcController::costs() const { return state_->costs; }
const MpcStepInfo& MpcController::lastStep() const { return state_->last; }
DenseQp MpcController::lastQp() const {
  const State& s = *state_;
  const DenseQp& m = s.last_reduced ? s.reduced_matrices : s.matrices;
  DenseQp qp = s.last_reduced ? s.reduced_qp : s.qp;
  qp.hessian = m.hessian;
  qp.eq_matrix = m.eq_matrix;
  qp.ineq_matrix = m.ineq_matrix;
  return qp;
}
const DenseQpSolution& MpcController::lastQpSolution() const {
  return state_->last_reduced ? state_->reduced_solution : state_->solution;
}

}  // namespace safeset
