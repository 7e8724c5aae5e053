#include "safeset/filter/safety_filter.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/core/linalg.hpp"
#include "safeset/sets/containment.hpp"

namespace safeset {

namespace {

// Weight of Γ, γ and their bounds T, t in the Hessian of (5.9): DenseQp needs it positive
// definite, and the cost is only ||ū − ũ||² (docs/numerics.md §11.5).
constexpr double kAuxiliaryWeight = 1e-6;
// Membership in U of u(t_0): H_U u <= h_U + this (1 + |h_U|).
constexpr double kInputTolerance = 1e-9;
// G_x* has full row rank for the null-space form of (5.9) if σ_min > this σ_max (else the
// equality form; docs/numerics.md §11.5).
constexpr double kMinSingularRatio = 1e-10;

bool inPolytope(const HPolytope& p, const Vector& v, double tolerance) {
  const Vector lhs = p.H() * v;
  for (Index i = 0; i < lhs.size(); ++i) {
    if (lhs[i] > p.h()[i] + tolerance * (1.0 + std::abs(p.h()[i]))) return false;
  }
  return true;
}

std::string count(Index n) { return std::to_string(n); }

}  // namespace

SafetyFilter::SafetyFilter(const SafeSetProblem& problem, const FilterDesign& design, const SafetyFilterOptions& options)
    : problem_(&problem),
      design_(&design),
      options_(options),
      backup_(problem.model, design.safe_set),
      containment_(design.safe_set.safe_set) {
  require(std::isfinite(options.backoff) && options.backoff >= 0.0 && options.backoff <= 1e-3,
          "safety filter: backoff must be in [0, 1e-3]");
  require(std::isfinite(options.conformance_tolerance) && options.conformance_tolerance >= 0.0,
          "safety filter: conformance_tolerance must be >= 0");
  require(options.max_sign_rows_per_generator >= 0, "safety filter: max_sign_rows_per_generator must be >= 0");
  const SampledModel& m = problem.model;
  require(!m.continuous(), "safety filter: the model must be discrete-time (an identified model)");
  const Index nx = m.nx(), nu = m.nu();
  const Zonotope& z = design.safe_set.safe_set;
  require(z.dim() == nx, "safety filter: Z_x*(t_0) has dimension " + count(z.dim()) + ", expected n_x = " + count(nx));
  require(design.G_P.rows() == nx, "safety filter: G_P has " + count(design.G_P.rows()) + " rows, expected n_x = " +
                                       count(nx));
  require(design.c_P_offset.size() == nx,
          "safety filter: c_P offset has " + count(design.c_P_offset.size()) + " entries, expected n_x = " + count(nx));
  require(problem.input_constraints.dim() == nu,
          "safety filter: U has dimension " + count(problem.input_constraints.dim()) + ", expected n_u = " + count(nu));
  if (design.G_P_inverse) {
    require(design.G_P_inverse->rows() == design.G_P.cols() && design.G_P_inverse->cols() == nx,
            "safety filter: G_P^-1 does not match G_P");
  }
  A2_ = m.A_D * m.A_D;
  AB_ = m.A_D * m.B_D;
  conformance_fitter_ = std::make_shared<const ZonotopeParameterFitter>(m.system.E * m.disturbance);

  buildFilterProgram();
}

void SafetyFilter::buildFilterProgram() {
  // (5.9) as a QP. Its auxiliary terms are Γ_ij and γ_i of each generator i of Z_x*(t_0):
  //   min 0.5 ||ū||² − ũᵀū + 0.5 ρ ||(Γ, γ)||²
  //   (5.9e) G_x Γ = G_P;  (5.9f) G_x γ + B̂ ū = d := c_x − Â²x − ÂB̂u − c_P offset;
  //   (5.9g) Σ_j |Γ_ij| + |γ_i| <= 1;  (5.9b) H_U ū <= h_U.
  // Null-space form (G_x of full row rank): with G_x = U Σ Vᵀ, G⁺ = V Σ⁻¹ Uᵀ and N an orthonormal
  // basis of null(G_x), every solution of (5.9e, f) is Γ = G⁺G_P + N Y, γ = G⁺(d − B̂ū) + N y,
  // so the variables are [ū; Y; y] without equalities; as G⁺(·) ⊥ N, ||Γ||² = ||G⁺G_P||² + ||Y||²
  // and ||γ||² = ||G⁺(d − B̂ū)||² + ||y||²: the same objective up to a constant. Otherwise the
  // equality form, variables [ū; Γ_i·, γ_i per generator] with (5.9e, f) as rows.
  // (5.9g) is the maximum of the 2^{g+1} signed sums ±Γ_i1 .. ± γ_i, so it is exactly those rows
  // (sign rows); for many columns g epigraph variables T_ij >= |Γ_ij|, t_i >= |γ_i| with
  // T_i 1 + t_i <= 1 instead (docs/numerics.md §11.5). Every term Γ_ij, γ_i is an affine function
  // of the variables (term_coefficients_, term_offsets_, and in the null-space form + G⁺d for γ_i).
  const SampledModel& m = problem_->model;
  const Index nx = m.nx(), nu = m.nu();
  const Zonotope& z = design_->safe_set.safe_set;
  const Matrix& G = z.generators();
  const Index p = z.numGenerators(), g = design_->G_P.cols();
  terms_ = g + 1;  // |Γ_i1| .. |Γ_ig|, |γ_i|
  const Index sign_rows = terms_ < 31 ? (Index{1} << terms_) : std::numeric_limits<Index>::max();
  sign_rows_ = sign_rows <= options_.max_sign_rows_per_generator;

  null_space_ = false;
  Matrix N;
  if (p >= nx && nx > 0) {
    const Eigen::JacobiSVD<Matrix> svd(G, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vector& sigma = svd.singularValues();
    if (sigma[nx - 1] > kMinSingularRatio * sigma[0]) {
      null_space_ = true;
      gamma_pseudo_inverse_ = svd.matrixV().leftCols(nx) * sigma.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
      N = svd.matrixV().rightCols(p - nx);
      input_to_gamma_ = gamma_pseudo_inverse_ * m.B_D;
    }
  }
  const Index r = N.cols();
  const Index n_core = null_space_ ? terms_ * r : p * terms_;
  const Index n_epigraph = sign_rows_ ? 0 : p * terms_;
  const Index nv = nu + n_core + n_epigraph;
  term_coefficients_ = Matrix::Zero(p * terms_, nv);
  term_offsets_ = Vector::Zero(p * terms_);
  const auto term = [&](Index i, Index c) { return i * terms_ + c; };
  if (null_space_) {
    const Matrix gamma_0 = gamma_pseudo_inverse_ * design_->G_P;
    for (Index i = 0; i < p; ++i) {
      for (Index c = 0; c < terms_; ++c) term_coefficients_.row(term(i, c)).segment(nu + c * r, r) = N.row(i);
      for (Index j = 0; j < g; ++j) term_offsets_[term(i, j)] = gamma_0(i, j);
      term_coefficients_.row(term(i, g)).head(nu) = -input_to_gamma_.row(i);
    }
  } else {
    for (Index t = 0; t < p * terms_; ++t) term_coefficients_(t, nu + t) = 1.0;
  }

  DenseQp matrices;
  Vector diag = Vector::Constant(nv, kAuxiliaryWeight);
  diag.head(nu).setOnes();
  matrices.hessian = diag.asDiagonal();
  if (null_space_) matrices.hessian.topLeftCorner(nu, nu) += kAuxiliaryWeight * input_to_gamma_.transpose() * input_to_gamma_;
  if (null_space_) {
    matrices.eq_matrix = Matrix::Zero(0, nv);
    qp_.eq_rhs = Vector::Zero(0);
  } else {
    matrices.eq_matrix = Matrix::Zero(nx * g + nx, nv);
    qp_.eq_rhs = Vector::Zero(nx * g + nx);
    for (Index i = 0; i < p; ++i) {
      for (Index j = 0; j < g; ++j) matrices.eq_matrix.block(j * nx, nu + term(i, j), nx, 1) = G.col(i);  // (5.9e)
      matrices.eq_matrix.block(nx * g, nu + term(i, g), nx, 1) = G.col(i);                               // (5.9f)
    }
    for (Index j = 0; j < g; ++j) qp_.eq_rhs.segment(j * nx, nx) = design_->G_P.col(j);
    matrices.eq_matrix.block(nx * g, 0, nx, nu) = m.B_D;
  }

  const Index per_generator = sign_rows_ ? sign_rows : 2 * terms_ + 1;
  const Index nU = problem_->input_constraints.numHalfspaces();
  const Index rows = p * per_generator + nU;
  matrices.ineq_matrix = Matrix::Zero(rows, nv);
  qp_.ineq_lower = Vector::Constant(rows, -kInf);
  qp_.ineq_upper = Vector::Constant(rows, kInf);
  // Per row: the weight w of γ_i's step offset e_i = (G⁺d)_i, entering the finite side as − w e_i.
  row_offset_weight_ = Vector::Zero(rows);
  row_generator_.assign(static_cast<std::size_t>(rows), 0);
  for (Index i = 0; i < p; ++i) {
    const Index first_row = i * per_generator;
    for (Index q = first_row; q < first_row + per_generator; ++q) row_generator_[static_cast<std::size_t>(q)] = i;
    if (sign_rows_) {
      for (Index s = 0; s < sign_rows; ++s) {  // (5.9g): Σ_c ±term_c <= 1 for every sign pattern s
        double offset = 0.0;
        for (Index c = 0; c < terms_; ++c) {
          const double sign = ((s >> c) & 1) ? -1.0 : 1.0;
          matrices.ineq_matrix.row(first_row + s) += sign * term_coefficients_.row(term(i, c));
          offset += sign * term_offsets_[term(i, c)];
        }
        qp_.ineq_upper[first_row + s] = 1.0 - options_.backoff - offset;
        row_offset_weight_[first_row + s] = ((s >> g) & 1) ? -1.0 : 1.0;
      }
      continue;
    }
    for (Index c = 0; c < terms_; ++c) {  // T − term >= 0, T + term >= 0
      const Index row = first_row + 2 * c;
      const Index t_var = nu + n_core + term(i, c);
      matrices.ineq_matrix.row(row) = -term_coefficients_.row(term(i, c));
      matrices.ineq_matrix(row, t_var) = 1.0;
      matrices.ineq_matrix.row(row + 1) = term_coefficients_.row(term(i, c));
      matrices.ineq_matrix(row + 1, t_var) = 1.0;
      qp_.ineq_lower[row] = term_offsets_[term(i, c)];
      qp_.ineq_lower[row + 1] = -term_offsets_[term(i, c)];
      if (c == g) {
        row_offset_weight_[row] = -1.0;
        row_offset_weight_[row + 1] = 1.0;
      }
    }
    const Index row = first_row + 2 * terms_;  // (5.9g): T_i 1 + t_i <= 1
    matrices.ineq_matrix.block(row, nu + n_core + term(i, 0), 1, terms_).setOnes();
    qp_.ineq_upper[row] = 1.0 - options_.backoff;
  }
  matrices.ineq_matrix.block(p * per_generator, 0, nU, nu) = problem_->input_constraints.H();  // (5.9b)
  base_lower_ = qp_.ineq_lower;
  base_upper_ = qp_.ineq_upper;
  setInputRowsBackoff(true);
  qp_.gradient = Vector::Zero(nv);
  qp_.lower = Vector::Constant(nv, -kInf);
  qp_.upper = Vector::Constant(nv, kInf);
  // The matrices never change (only x, u, ũ enter the vectors): the solver keeps them (and in
  // the equality form their factorisation after the equalities); qp_ carries the vectors only.
  solver_.setup(matrices);
}

void SafetyFilter::setStepData(const Vector& d, const Vector& desired) {
  const Index nu = problem_->model.nu();
  qp_.gradient.head(nu) = -desired;
  if (!null_space_) {
    qp_.eq_rhs.tail(d.size()) = d;  // (5.9f)
    return;
  }
  const Vector e = gamma_pseudo_inverse_ * d;  // γ = e − G⁺B̂ ū + N y
  qp_.gradient.head(nu) -= kAuxiliaryWeight * (input_to_gamma_.transpose() * e);
  const Index generator_rows = static_cast<Index>(row_generator_.size()) - problem_->input_constraints.numHalfspaces();
  for (Index q = 0; q < generator_rows; ++q) {
    const double w = row_offset_weight_[q];
    if (w == 0.0) continue;
    const double shift = w * e[row_generator_[static_cast<std::size_t>(q)]];
    if (std::isfinite(base_lower_[q])) qp_.ineq_lower[q] = base_lower_[q] - shift;
    if (std::isfinite(base_upper_[q])) qp_.ineq_upper[q] = base_upper_[q] - shift;
  }
}

void SafetyFilter::setInputRowsBackoff(bool on) {
  const Vector& h = problem_->input_constraints.h();
  const double b = on ? options_.backoff : 0.0;
  qp_.ineq_upper.tail(h.size()) = h.array() - b * (1.0 + h.array().abs());
}

void SafetyFilter::reset(const Vector& u0) {
  const Index nu = problem_->model.nu();
  require(u0.size() == nu, "safety filter: u(t_0) has " + count(u0.size()) + " entries, expected n_u = " + count(nu));
  requireFinite(u0, "safety filter: u(t_0)");
  require(inPolytope(problem_->input_constraints, u0, kInputTolerance), "safety filter: u(t_0) is not in U");
  started_ = true;
  k_ = 0;
  in_backup_ = false;
  last_ = Solution{};
  last_.feasible = true;  // Alg. 5.1 line 1: ū*(t_0) = u(t_0)
  last_.input = u0;
  before_ = Solution{};
  last_state_.resize(0);
  last_input_.resize(0);
  last_desired_.resize(0);
  counts_ = SafetyFilterCounts{};
  violations_.clear();
  fixed_options_.warm_start.clear();  // a reset run repeats a fresh filter's run
  projection_options_.warm_start.clear();
  projection_first_ = false;
}

void SafetyFilter::checkConformance(const Vector& x, SafetyFilterStep& result) {
  const SampledModel& m = problem_->model;
  const Vector residual = x - m.A_D * last_state_ - m.B_D * last_input_;  // Def. 5.1
  const ParameterFit fit = conformance_fitter_->fit(residual);
  result.conformance_scaling = fit.found ? fit.scaling : std::numeric_limits<double>::infinity();
  result.conformant = fit.found && fit.scaling <= 1.0 + options_.conformance_tolerance;
  if (!result.conformant) {
    ++counts_.conformance_violations;
    violations_.push_back(ConformanceViolation{k_, last_state_, last_input_, x, residual, result.conformance_scaling});
  }
}

void SafetyFilter::checkInitialState(const Vector& x) const {
  // Thm. 5.6: x(t_0) ∈ Z_x*(t_0) and {Â x(t_0) + B̂ u(t_0)} ⊕ E Ŵ ⊆ Z_x*(t_0), by (2.15)
  // (rigorous, sets/containment.hpp).
  const SampledModel& m = problem_->model;
  const Zonotope& z = design_->safe_set.safe_set;
  // On the boundary within the controller runtime's tolerance counts as inside (as there).
  const ParameterFit fit = ZonotopeParameterFitter(z).fit(x);
  if (!fit.found || fit.scaling > 1.0 + backup_.tolerance) {
    char excess[32];
    std::snprintf(excess, sizeof excess, "%.3g", fit.scaling - 1.0);
    throw Error(ErrorCode::InvalidInput, std::string("safety filter: x(t_0) is not in the safe set Z_x*(t_0) (Thm. 5.6): ") +
                                             "its parameter vector (2.1) has ||lambda||_inf = 1 + " + excess);
  }
  const Zonotope next = m.system.E * m.disturbance + Vector(m.A_D * x + m.B_D * last_.input);
  ContainmentOptions options;
  options.minimize_scaling = false;
  require(containedIn(next, z, options).contained,
          "safety filter: u(t_0) does not keep x(t_1) in the safe set: {A x(t_0) + B u(t_0)} + W is not "
          "contained in Z_x*(t_0) (Thm. 5.6)");
}

bool SafetyFilter::startBackup(const Vector& x) {
  ++counts_.backup_starts;
  // (5.10) with the (5.9) solution made two steps earlier for t_k: x(t_k) ∈ P(t_k) ⊆ Z_x*(t_0).
  // At k = 1 there is none (ū*(t_0) = u(t_0) was not computed by (5.9)).
  if (before_.feasible && before_.gamma.size() == design_->safe_set.safe_set.numGenerators() && design_->G_P_inverse) {
    const Vector lambda = -before_.gamma + before_.Gamma * (*design_->G_P_inverse * (x - before_.c_P));
    try {
      backup_.reset(x, lambda);
      return false;
    } catch (const Error&) {
      // Not a parameter vector of x to the accuracy of (2.1) (e.g. a non-conformant sample
      // left P(t_k)): fit one instead, which throws if x is outside Z_x*(t_0).
    }
  }
  ++counts_.backup_fits;
  try {
    backup_.reset(x);
  } catch (const Error& e) {
    // x(t_k) ∉ Z_x*(t_0): the guarantee is void (a non-conformant sample); no backup exists.
    throw Error(ErrorCode::NotCertified, "safety filter: no backup at step " + std::to_string(k_) + ": " + e.what());
  }
  return true;
}

void SafetyFilter::requireState(const Vector& x) const {
  require(started_, "safety filter: step() called before reset()");
  const Index nx = problem_->model.nx();
  require(x.size() == nx, "safety filter: x(t_k) has " + count(x.size()) + " entries, expected n_x = " + count(nx));
  requireFinite(x, "safety filter: x(t_k)");
}

void SafetyFilter::requireDesired(const Vector& desired_next) const {
  const Index nu = problem_->model.nu();
  require(desired_next.size() == nu, "safety filter: the desired input has " + count(desired_next.size()) +
                                         " entries, expected n_u = " + count(nu));
  requireFinite(desired_next, "safety filter: the desired input");
}

void SafetyFilter::applyBackup(const Vector& x, SafetyFilterStep& result) {  // Alg. 5.1 lines 7-12
  if (!in_backup_) {
    result.backup_fitted = startBackup(x);
    in_backup_ = true;
    result.backup_start = true;
  }
  result.input = backup_.input(x);  // (3.4), (3.21)
  result.backup = true;
  ++counts_.backup_steps;
}

void SafetyFilter::finishStep(const Vector& x, const SafetyFilterStep& result, const Vector& desired_next,
                              Solution next) {
  before_ = std::move(last_);
  last_ = std::move(next);
  last_state_ = x;
  last_input_ = result.input;
  last_desired_ = desired_next;
  ++k_;
  ++counts_.steps;
}

SafetyFilterStep SafetyFilter::step(const Vector& x, const Vector& desired_next) {
  requireState(x);
  requireDesired(desired_next);
  const Index nu = problem_->model.nu();
  SafetyFilterStep result;
  if (k_ > 0) {
    checkConformance(x, result);
  } else {
    checkInitialState(x);
  }

  if (last_.feasible) {  // Alg. 5.1 lines 4-6
    result.input = last_.input;
    in_backup_ = false;
  } else {
    applyBackup(x, result);
  }
  result.intervened = last_desired_.size() == nu && (result.input - last_desired_).cwiseAbs().maxCoeff() > 0.0;
  if (result.intervened) ++counts_.interventions;

  Solution next;
  solveFilterProgram(x, result.input, desired_next, next);  // line 15
  result.solved = next.feasible;
  if (!next.feasible) ++counts_.infeasible;
  finishStep(x, result, desired_next, std::move(next));
  return result;
}

SafetyFilterStep SafetyFilter::stepBackup(const Vector& x) {
  require(started_ && k_ > 0, "safety filter: stepBackup() needs a step() after reset() first (Thm. 5.6 at k = 0)");
  requireState(x);
  SafetyFilterStep result;
  checkConformance(x, result);
  applyBackup(x, result);  // ū*(t_k) = ∅ (Sec. 5.4.4)
  result.intervened = last_desired_.size() == problem_->model.nu() &&
                      (result.input - last_desired_).cwiseAbs().maxCoeff() > 0.0;
  if (result.intervened) ++counts_.interventions;
  const Vector no_desired;  // ũ(t_{k+1}) is not checked: ū*(t_{k+1}) = ∅ in any case
  finishStep(x, result, no_desired, Solution{});
  return result;
}

bool SafetyFilter::adopt(int k, const Vector& x, const Vector& u, const Vector& desired_next) {
  const Index nx = problem_->model.nx(), nu = problem_->model.nu();
  require(k >= 1, "safety filter: adopt() needs k >= 1");
  require(x.size() == nx, "safety filter: x(t_k) has " + count(x.size()) + " entries, expected n_x = " + count(nx));
  require(u.size() == nu, "safety filter: u(t_k) has " + count(u.size()) + " entries, expected n_u = " + count(nu));
  require(desired_next.size() == nu, "safety filter: the desired input has " + count(desired_next.size()) +
                                         " entries, expected n_u = " + count(nu));
  requireFinite(x, "safety filter: x(t_k)");
  requireFinite(u, "safety filter: u(t_k)");
  requireFinite(desired_next, "safety filter: the desired input");
  require(inPolytope(problem_->input_constraints, u, kInputTolerance), "safety filter: u(t_k) is not in U");
  Solution next;
  solveFilterProgram(x, u, desired_next, next);  // Alg. 5.1 line 15 for the new model
  if (!next.feasible) return false;
  started_ = true;
  in_backup_ = false;
  before_ = Solution{};
  last_ = std::move(next);
  last_state_ = x;
  last_input_ = u;
  last_desired_ = desired_next;
  k_ = k + 1;
  counts_ = SafetyFilterCounts{};
  violations_.clear();
  return true;
}

bool SafetyFilter::solveWithDesired(const Vector& desired, const Vector& c_fixed, Solution& out) {
  // ū = ũ fixed; (5.9b) is then checked exactly, so ũ on the boundary of U passes too.
  const Index nu = problem_->model.nu();
  qp_.lower.head(nu) = desired;
  qp_.upper.head(nu) = desired;
  setInputRowsBackoff(false);
  solver_.solve(qp_, fixed_options_, qp_solution_);
  setInputRowsBackoff(true);
  qp_.lower.head(nu).setConstant(-kInf);
  qp_.upper.head(nu).setConstant(kInf);
  if (qp_solution_.info.status != SolveStatus::Optimal) return false;
  fixed_options_.warm_start = qp_solution_.active_set;  // the next step's start (Goldfarb-Idnani)
  Vector v = qp_solution_.x;
  v.head(nu) = desired;
  return acceptSolution(v, c_fixed, out);
}

void SafetyFilter::solveFilterProgram(const Vector& x, const Vector& u, const Vector& desired, Solution& out) {
  const Zonotope& z = design_->safe_set.safe_set;
  // (5.9c, f): c_P = Â²x + ÂB̂u + B̂ū + centre(ÂŴ ⊕ Ŵ); the part without ū is fixed here.
  const Vector c_fixed = A2_ * x + AB_ * u + design_->c_P_offset;
  setStepData(z.center() - c_fixed, desired);
  const bool desired_in_U = inPolytope(problem_->input_constraints, desired, 0.0);

  // Unchanged when safe: with ū = ũ first, unless the last step intervened (then ũ is likely
  // unsafe again and the projection goes first; ũ is still tried unless it is proven unsafe).
  if (desired_in_U && !projection_first_) {
    if (solveWithDesired(desired, c_fixed, out)) return;
  }
  solver_.solve(qp_, projection_options_, qp_solution_);  // (5.9a): the projection
  bool projected = false;
  if (qp_solution_.info.status == SolveStatus::Optimal) {
    projection_options_.warm_start = qp_solution_.active_set;
    projected = acceptSolution(qp_solution_.x, c_fixed, out);
  }
  if (desired_in_U && projection_first_) {
    // If ũ were feasible with ū fixed, then (ũ, Γ, γ, |Γ|, |γ|) would be feasible for the
    // projection whenever ũ meets the backed-off U rows, at auxiliary cost <= ρ B / 2 (B of
    // auxiliaryNormBound), so the projection's ||ū* − ũ||₂ <= sqrt(ρ B). Farther away: ũ is unsafe.
    const double radius = std::sqrt(auxiliaryNormBound() * kAuxiliaryWeight);
    const bool proven_unsafe = projected && insideBackedOff(desired) &&
                               (out.input - desired).norm() > 1.001 * radius + 1e-8;
    Solution unchanged;
    if (!proven_unsafe && solveWithDesired(desired, c_fixed, unchanged)) {
      out = std::move(unchanged);
      projection_first_ = false;
      return;
    }
  }
  projection_first_ = true;
  out.feasible = projected;
}

double SafetyFilter::auxiliaryNormBound() const {
  const double p = static_cast<double>(design_->safe_set.safe_set.numGenerators());
  return sign_rows_ ? p : 2.0 * p;  // Σ_c v_c² <= (Σ_c |v_c|)² <= 1 per generator, twice with T, t
}

bool SafetyFilter::insideBackedOff(const Vector& v) const {
  const HPolytope& U = problem_->input_constraints;
  const Vector lhs = U.H() * v;
  for (Index i = 0; i < lhs.size(); ++i) {
    if (lhs[i] > U.h()[i] - options_.backoff * (1.0 + std::abs(U.h()[i]))) return false;
  }
  return true;
}

bool SafetyFilter::acceptSolution(const Vector& v, const Vector& c_fixed, Solution& out) const {
  const SampledModel& m = problem_->model;
  const Index nu = m.nu();
  const Zonotope& z = design_->safe_set.safe_set;
  const Index p = z.numGenerators(), g = design_->G_P.cols();
  const Vector u_bar = v.head(nu);
  if (!inPolytope(problem_->input_constraints, u_bar, 0.0)) return false;  // (5.9b), exact
  // (5.9c-g): P(t_{k+2}) = <c_P, G_P> ⊆ Z_x*(t_0) with the QP's Γ, γ as the (2.15) witness,
  // repaired and verified rigorously (docs/numerics.md §9.6).
  const Vector c_P = c_fixed + m.B_D * u_bar;
  Vector terms = term_coefficients_ * v + term_offsets_;
  if (null_space_) {
    const Vector e = gamma_pseudo_inverse_ * (z.center() - c_fixed);
    for (Index i = 0; i < p; ++i) terms[i * terms_ + g] += e[i];
  }
  Matrix Gamma(p, g);
  Vector gamma(p);
  for (Index i = 0; i < p; ++i) {
    Gamma.row(i) = terms.segment(i * terms_, g).transpose();
    gamma[i] = terms[i * terms_ + g];
  }
  const ZonotopeContainment check = containment_.verify(Zonotope(c_P, design_->G_P), Gamma, gamma);
  if (!check.contained) return false;
  out.feasible = true;
  out.input = u_bar;
  out.gamma = check.gamma_vector;
  out.Gamma = check.gamma_matrix;
  out.c_P = c_P;
  return true;
}

}  // namespace safeset
