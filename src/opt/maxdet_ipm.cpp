// Dense primal-dual interior point method for max-det programs (docs/numerics.md §5.4).
//
// Minimise f(z) = -log det B(z) - c^T z  subject to  G z <= h,  E z = e,
// where G, h collect the finite sides of the rows and bounds and E, e the equalities. KKT
// conditions with slacks s and multipliers lambda >= 0, nu:
//   r_d  = grad f + G^T lambda + E^T nu = 0,   r_pi = G z + s - h = 0,   r_pe = E z - e = 0,
//   s o lambda = 0.
// Each iteration linearises them, eliminates ds and dlambda and solves the reduced system
//   [ Hf + G^T S^-1 Lambda G   E^T ] [dz ]   [-r_d - G^T S^-1 (Lambda r_pi - r_c)]
//   [ E                        0   ] [dnu] = [-r_pe                              ],
// with Mehrotra's predictor-corrector choice of the centring target in r_c. B(z) stays
// positive definite by backtracking. The Hessian of -log det B in the upper-triangle
// coordinates is tr(W E_k W E_l), W = B^-1 (see hessianLogDet).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "residual.hpp"
#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/opt/maxdet.hpp"

namespace safeset {

namespace {

using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// The (i, j), i <= j, of every position k of the upper-triangle block, and the factor alpha_k
// with E_k = alpha_k (e_i e_j^T + e_j e_i^T): 1/2 on the diagonal, 1 off it.
struct TriangleMap {
  std::vector<int> row, col;
  std::vector<double> alpha;
  explicit TriangleMap(Index n) {
    for (Index j = 0; j < n; ++j) {
      for (Index i = 0; i <= j; ++i) {
        row.push_back(static_cast<int>(i));
        col.push_back(static_cast<int>(j));
        alpha.push_back(i == j ? 0.5 : 1.0);
      }
    }
  }
  [[nodiscard]] std::size_t size() const { return row.size(); }
};

void assembleB(const Vector& z, Index offset, const TriangleMap& tri, Matrix& b) {
  for (std::size_t k = 0; k < tri.size(); ++k) {
    const double v = z[offset + static_cast<Index>(k)];
    b(tri.row[k], tri.col[k]) = v;
    b(tri.col[k], tri.row[k]) = v;
  }
}

// d^2(-log det B)/dz_k dz_l = tr(W E_k W E_l) = 2 alpha_k alpha_l (W_ip W_jq + W_iq W_jp)
// for k = (i, j), l = (p, q); written into the leading block of h.
void hessianLogDet(const Matrix& w, const TriangleMap& tri, Index offset, Matrix& h) {
  const auto nb = tri.size();
  for (std::size_t k = 0; k < nb; ++k) {
    const int i = tri.row[k], j = tri.col[k];
    for (std::size_t l = 0; l <= k; ++l) {
      const int p = tri.row[l], q = tri.col[l];
      const double v = 2.0 * tri.alpha[k] * tri.alpha[l] * (w(i, p) * w(j, q) + w(i, q) * w(j, p));
      h(offset + static_cast<Index>(k), offset + static_cast<Index>(l)) += v;
    }
  }
}

// Largest step in (0, 1] keeping v + step * dv >= 0 (before the fraction-to-boundary factor).
double maxStep(const Vector& v, const Vector& dv) {
  double step = 1.0;
  for (Index i = 0; i < v.size(); ++i) {
    if (dv[i] < 0.0) step = std::min(step, -v[i] / dv[i]);
  }
  return step;
}

// The inequality and equality forms G z <= h, E z = e of a LinearProgram.
struct StandardForm {
  RowSparse g;
  Vector h;
  RowSparse e;
  Vector e_rhs;
  Matrix g_dense;  // filled when G is dense enough for the BLAS-3 path
  bool use_dense = false;
};

StandardForm standardForm(const LinearProgram& lp) {
  const RowSparse a(lp.constraintMatrix());
  std::vector<Triplet> gt, et;
  std::vector<double> h, e;
  auto addRow = [&](std::vector<Triplet>& out, std::vector<double>& rhs, Index i, double sign,
                    double bound) {
    const int r = static_cast<int>(rhs.size());
    for (RowSparse::InnerIterator it(a, i); it; ++it)
      out.emplace_back(r, it.col(), sign * it.value());
    rhs.push_back(sign * bound);
  };
  for (Index i = 0; i < lp.numRows(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double l = lp.rowLower()[k], u = lp.rowUpper()[k];
    if (l == u) {
      addRow(et, e, i, 1.0, u);
      continue;
    }
    if (u < kInf) addRow(gt, h, i, 1.0, u);
    if (l > -kInf) addRow(gt, h, i, -1.0, l);
  }
  for (Index j = 0; j < lp.numVariables(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double l = lp.colLower()[k], u = lp.colUpper()[k];
    const int col = static_cast<int>(j);
    if (l == u) {
      et.emplace_back(static_cast<int>(e.size()), col, 1.0);
      e.push_back(u);
      continue;
    }
    if (u < kInf) {
      gt.emplace_back(static_cast<int>(h.size()), col, 1.0);
      h.push_back(u);
    }
    if (l > -kInf) {
      gt.emplace_back(static_cast<int>(h.size()), col, -1.0);
      h.push_back(-l);
    }
  }
  StandardForm f;
  const Index n = lp.numVariables();
  f.g.resize(static_cast<Index>(h.size()), n);
  f.g.setFromTriplets(gt.begin(), gt.end());
  f.h = Eigen::Map<const Vector>(h.data(), static_cast<Index>(h.size()));
  f.e.resize(static_cast<Index>(e.size()), n);
  f.e.setFromTriplets(et.begin(), et.end());
  f.e_rhs = Eigen::Map<const Vector>(e.data(), static_cast<Index>(e.size()));
  // Above ~1/4 density the dense rank update (vectorised, cache-blocked) beats the
  // row-by-row sparse accumulation of G^T D G.
  const double cells = static_cast<double>(f.g.rows()) * static_cast<double>(n);
  f.use_dense = cells > 0.0 && static_cast<double>(f.g.nonZeros()) > 0.25 * cells;
  if (f.use_dense) f.g_dense = Matrix(f.g);
  return f;
}

// h (lower triangle) += G^T diag(d) G.
void addNormalMatrix(const StandardForm& f, const Vector& d, Matrix& h, Matrix& work) {
  if (f.use_dense) {
    work = d.cwiseSqrt().asDiagonal() * f.g_dense;
    h.selfadjointView<Eigen::Lower>().rankUpdate(work.transpose());
    return;
  }
  for (Index r = 0; r < f.g.rows(); ++r) {
    const double dr = d[r];
    for (RowSparse::InnerIterator a(f.g, r); a; ++a) {
      const double va = dr * a.value();
      for (RowSparse::InnerIterator b(f.g, r); b && b.col() <= a.col(); ++b) {
        h(a.col(), b.col()) += va * b.value();
      }
    }
  }
}

struct Iterate {
  Vector z, s, lambda, nu;
};

}  // namespace

VariableBlock addSymmetricMatrix(LinearProgram& lp, Index n) {
  require(n >= 1, "addSymmetricMatrix: order n must be >= 1");
  return lp.addVariables(n * (n + 1) / 2);
}

Matrix symmetricFromVariables(const Eigen::Ref<const Vector>& z, VariableBlock block, Index n) {
  require(n >= 1 && block.size == n * (n + 1) / 2,
          "symmetricFromVariables: block size must be n(n+1)/2");
  require(block.start >= 0 && block.start + block.size <= z.size(),
          "symmetricFromVariables: block outside the vector");
  Matrix b(n, n);
  for (Index j = 0; j < n; ++j) {
    for (Index i = 0; i <= j; ++i) b(i, j) = b(j, i) = z[block.start + symmetricIndex(i, j)];
  }
  return b;
}

MaxDetSolution solveMaxDet(const MaxDetProblem& problem, const MaxDetOptions& options) {
  const LinearProgram& lp = problem.lp;
  const Index n = problem.n;
  const VariableBlock block = problem.sym_matrix;
  require(n >= 1, "MaxDetProblem::n must be >= 1");
  require(block.size == n * (n + 1) / 2, "MaxDetProblem::sym_matrix must hold n(n+1)/2 = " +
                                             std::to_string(n * (n + 1) / 2) + " variables");
  require(block.start >= 0 && block.start + block.size <= lp.numVariables(),
          "MaxDetProblem::sym_matrix lies outside the program's variables");
  require(std::isfinite(options.tolerance) && options.tolerance > 0.0,
          "MaxDetOptions::tolerance must be finite and > 0");
  require(options.max_iterations > 0, "MaxDetOptions::max_iterations must be > 0");
  require(std::isfinite(options.acceptable_tolerance) && options.acceptable_tolerance > 0.0,
          "MaxDetOptions::acceptable_tolerance must be finite and > 0");
  require(std::isfinite(options.residual_tolerance) && options.residual_tolerance > 0.0,
          "MaxDetOptions::residual_tolerance must be finite and > 0");
  require(options.divergence_threshold > 0.0, "MaxDetOptions::divergence_threshold must be > 0");

  const Stopwatch build_start;
  MaxDetSolution sol;
  SolveInfo& info = sol.info;
  info.solver = "maxdet-ipm";
  info.num_variables = lp.numVariables();
  info.num_constraints = lp.numRows();
  info.num_nonzeros = lp.numNonzeros();

  const StandardForm form = standardForm(lp);
  const Index nz = lp.numVariables();
  const Index p = form.g.rows();
  const Index q = form.e.rows();
  const Index offset = block.start;
  const TriangleMap tri(n);
  // The constraints are homogeneous in z up to their right-hand sides, and
  // log det(rho B) = log det B + n log rho, so the program is solved for z' = z / rho with
  // right-hand sides h / rho, e / rho and cost rho c, rho the largest |right-hand side|. This
  // makes the start B = I, s >= 1, lambda = 1 well scaled for data of any magnitude.
  double rho = 0.0;
  if (p > 0) rho = std::max(rho, form.h.lpNorm<Eigen::Infinity>());
  if (q > 0) rho = std::max(rho, form.e_rhs.lpNorm<Eigen::Infinity>());
  rho = rho > 0.0 ? std::clamp(rho, 1e-12, 1e12) : 1.0;
  const Vector h = form.h / rho;
  const Vector e_rhs = form.e_rhs / rho;
  const Vector cost = rho * Eigen::Map<const Vector>(lp.cost().data(), nz);
  const double log_rho_n = static_cast<double>(n) * std::log(rho);
  const double primal_scale = 1.0 + std::max(p ? h.lpNorm<Eigen::Infinity>() : 0.0,
                                             q ? e_rhs.lpNorm<Eigen::Infinity>() : 0.0);
  const double dual_scale = 1.0 + cost.lpNorm<Eigen::Infinity>();
  const RowSparse gt = form.g.transpose();
  const RowSparse et = form.e.transpose();

  // Infeasible start: B = I, other variables 0, slacks at least 1, unit multipliers.
  Iterate it;
  it.z = Vector::Zero(nz);
  for (Index i = 0; i < n; ++i) it.z[offset + symmetricIndex(i, i)] = 1.0;
  it.s = (h - form.g * it.z).cwiseMax(1.0);
  it.lambda = Vector::Ones(p);
  it.nu = Vector::Zero(q);

  // Workspaces, allocated once (docs/numerics.md §6.4: allocation in hot loops is slow).
  Matrix b(n, n), w(n, n), kkt(nz + q, nz + q), hess(nz, nz), work;
  Vector residual(nz + q), grad(nz), r_d(nz), r_pi(p), r_pe(q), r_c(p), rhs(nz + q),
      sol_vec(nz + q);
  Vector dz(nz), ds(p), dl(p), dnu(q), ds_aff(p), dl_aff(p), d(p);
  Eigen::LLT<Matrix> llt(n);
  Eigen::PartialPivLU<Matrix> lu(nz + q);
  info.build_seconds = build_start.seconds();

  const Stopwatch solve_start;
  assembleB(it.z, offset, tri, b);
  llt.compute(b);
  SolveStatus status = SolveStatus::IterationLimit;
  std::string message = "iteration limit";
  double log_det = 0.0, primal_res = kInf, dual_res = kInf, gap = kInf;
  int iteration = 0;
  double best_worst = kInf;
  int best_iteration = 0;
  // Best iterate that is primal feasible and complementary within tolerance: near the optimum
  // the dual residual can hit a rounding floor (lambda / s ~ 1 / mu makes the KKT system
  // ill-conditioned), and such a point is returned if it meets acceptable_tolerance.
  Iterate acceptable;
  double acceptable_dual = kInf, acceptable_log_det = 0.0, acceptable_gap = 0.0;
  for (;; ++iteration) {
    w = llt.solve(Matrix::Identity(n, n));
    log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    grad = -cost;
    for (std::size_t k = 0; k < tri.size(); ++k) {
      grad[offset + static_cast<Index>(k)] -= 2.0 * tri.alpha[k] * w(tri.row[k], tri.col[k]);
    }
    r_d = grad + gt * it.lambda + et * it.nu;
    r_pi = form.g * it.z + it.s - h;
    r_pe = form.e * it.z - e_rhs;
    const double mu = p > 0 ? it.s.dot(it.lambda) / static_cast<double>(p) : 0.0;
    const double objective = log_det + log_rho_n + cost.dot(it.z) + lp.objectiveOffset();
    primal_res = std::max(p ? r_pi.lpNorm<Eigen::Infinity>() : 0.0,
                          q ? r_pe.lpNorm<Eigen::Infinity>() : 0.0) /
                 primal_scale;
    dual_res = r_d.lpNorm<Eigen::Infinity>() / dual_scale;
    gap = (p > 0 ? it.s.dot(it.lambda) : 0.0) / (1.0 + std::abs(objective));
    if (it.z.lpNorm<Eigen::Infinity>() > options.divergence_threshold) {
      status = SolveStatus::Unbounded;
      message = "iterates diverge (|z| > divergence_threshold)";
      break;
    }
    if (primal_res <= options.tolerance && dual_res <= options.tolerance &&
        gap <= options.tolerance) {
      status = SolveStatus::Optimal;
      message = "converged";
      break;
    }
    if (primal_res <= options.tolerance && gap <= options.tolerance && dual_res < acceptable_dual) {
      acceptable = it;
      acceptable_dual = dual_res;
      acceptable_gap = gap;
      acceptable_log_det = log_det;
    }
    if (iteration >= options.max_iterations) break;
    // Stall guard: no tenfold progress of the worst measure within 25 iterations (5 once an
    // acceptable point is at hand).
    const double worst = std::max({primal_res, dual_res, gap});
    if (worst < 0.1 * best_worst) {
      best_worst = worst;
      best_iteration = iteration;
    } else if (iteration - best_iteration >= (acceptable_dual < kInf ? 5 : 25)) {
      status = SolveStatus::NumericalFailure;
      message = "stalled (relative residuals: primal " + detail::formatNumber(primal_res) +
                ", dual " + detail::formatNumber(dual_res) + ", gap " + detail::formatNumber(gap) +
                ")";
      break;
    }

    // Reduced KKT matrix; a tiny regularisation keeps it nonsingular when some variable
    // enters neither the log det nor an inequality, or E has dependent rows.
    d = it.lambda.cwiseQuotient(it.s);
    hess.setZero();
    hessianLogDet(w, tri, offset, hess);
    // The regularisation is scaled by the log det curvature only: scaling it with the
    // multiplier ratios lambda/s (which grow like 1/mu) would blur the direction near the
    // optimum and stall the dual residual. Iterative refinement below removes its effect.
    const double reg = 1e-12 * hess.diagonal().cwiseAbs().maxCoeff();  // > 0: W_ii^2 terms
    addNormalMatrix(form, d, hess, work);

    kkt.setZero();
    hess.triangularView<Eigen::StrictlyUpper>() = hess.transpose();
    kkt.topLeftCorner(nz, nz) = hess;
    kkt.topLeftCorner(nz, nz).diagonal().array() += reg;
    if (q > 0) {
      kkt.bottomLeftCorner(q, nz) = Matrix(form.e);
      kkt.topRightCorner(nz, q) = kkt.bottomLeftCorner(q, nz).transpose();
      kkt.bottomRightCorner(q, q).diagonal().setConstant(-reg);
    }
    lu.compute(kkt);

    auto solveDirection = [&] {
      rhs.head(nz) = -r_d - gt * (it.lambda.cwiseProduct(r_pi) - r_c).cwiseQuotient(it.s);
      rhs.tail(q) = -r_pe;
      sol_vec = lu.solve(rhs);
      for (int refine = 0; refine < 2; ++refine) {  // against the unregularised matrix
        residual = rhs - kkt * sol_vec;
        residual.head(nz) += reg * sol_vec.head(nz);
        residual.tail(q) -= reg * sol_vec.tail(q);
        sol_vec += lu.solve(residual);
      }
      dz = sol_vec.head(nz);
      dnu = sol_vec.tail(q);
      ds = -r_pi - form.g * dz;
      dl = (-r_c - it.lambda.cwiseProduct(ds)).cwiseQuotient(it.s);
    };
    // Predictor (affine scaling), then Mehrotra's centring and second-order correction.
    r_c = it.s.cwiseProduct(it.lambda);
    solveDirection();
    double sigma = 0.0;
    if (p > 0) {
      const double step_aff = std::min(maxStep(it.s, ds), maxStep(it.lambda, dl));
      const double mu_aff =
          (it.s + step_aff * ds).dot(it.lambda + step_aff * dl) / static_cast<double>(p);
      sigma = std::clamp(std::pow(mu_aff / mu, 3.0), 0.0, 1.0);
      // Do not drive the complementarity far below the tolerance: it only worsens the
      // conditioning while the residuals catch up.
      const double mu_floor =
          0.1 * options.tolerance * (1.0 + std::abs(objective)) / static_cast<double>(p);
      sigma = std::max(sigma, std::min(1.0, mu_floor / mu));
      ds_aff = ds;
      dl_aff = dl;
      r_c = it.s.cwiseProduct(it.lambda) + ds_aff.cwiseProduct(dl_aff) -
            Vector::Constant(p, sigma * mu);
      solveDirection();
    }
    if (!dz.allFinite()) {
      status = SolveStatus::NumericalFailure;
      message = "KKT system singular";
      break;
    }
    double step = 1.0;
    if (p > 0) step = std::min(1.0, 0.99 * std::min(maxStep(it.s, ds), maxStep(it.lambda, dl)));
    // Keep B positive definite.
    bool positive = false;
    for (int backtrack = 0; backtrack < 60; ++backtrack, step *= 0.5) {
      assembleB(it.z + step * dz, offset, tri, b);
      llt.compute(b);
      if (llt.info() == Eigen::Success && llt.matrixLLT().diagonal().minCoeff() > 0.0) {
        positive = true;
        break;
      }
    }
    if (!positive) {
      status = SolveStatus::NumericalFailure;
      message = "no step keeps B positive definite";
      assembleB(it.z, offset, tri, b);
      llt.compute(b);
      break;
    }
    it.z += step * dz;
    it.s += step * ds;
    it.lambda += step * dl;
    it.nu += step * dnu;
  }
  if (status != SolveStatus::Optimal && status != SolveStatus::Unbounded &&
      acceptable_dual <= options.acceptable_tolerance) {
    message = "converged to the acceptable level (relative dual residual " +
              detail::formatNumber(acceptable_dual) + "; " + message + ")";
    status = SolveStatus::Optimal;
    it = acceptable;
    log_det = acceptable_log_det;
    dual_res = acceptable_dual;
    gap = acceptable_gap;
  }
  info.solve_seconds = solve_start.seconds();
  info.iterations = iteration;
  info.max_dual_residual = dual_res * dual_scale / rho;  // gradient in the original z
  info.relative_gap = gap;

  if (status != SolveStatus::Optimal && status != SolveStatus::Unbounded) {
    // A cheap certificate for the common failure: the linear constraints alone are empty.
    // Without presolve: CoinUtils' presolve leaks memory on infeasible programs (LeakSanitizer).
    LpOptions no_presolve;
    no_presolve.presolve = false;
    const LpSolution feasibility = solveLp(lp, no_presolve);
    if (feasibility.info.status == SolveStatus::Infeasible) {
      status = SolveStatus::Infeasible;
      message += "; the linear constraints are infeasible (Clp)";
    }
  }
  info.status = status;
  info.message = message;
  if (status == SolveStatus::Infeasible || status == SolveStatus::Unbounded) return sol;

  sol.x = rho * it.z;
  sol.b = symmetricFromVariables(sol.x, block, n);
  const detail::ResidualCheck check = detail::checkResidual(
      lp, lp.constraintMatrix(), sol.x, options.residual_tolerance, sol.row_activity);
  info.max_primal_residual = check.max_abs;
  info.objective = log_det + log_rho_n + cost.dot(it.z) + lp.objectiveOffset();
  if (status == SolveStatus::Optimal && !check.accepted) {
    info.status = SolveStatus::NumericalFailure;
    info.message += "; recomputed residual " + detail::formatNumber(check.max_abs) + " rejected";
  }
  return sol;
}

}  // namespace safeset
