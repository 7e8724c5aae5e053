// Sum-of-logs back-end: Ipopt 3.11 with MUMPS (docs/numerics.md §5.3, §6.3).
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>


#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "ipopt_backend.hpp"
#include "ipopt_mutex.hpp"
#include "residual.hpp"
#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/opt/log_sum.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/opt/maxdet.hpp"

namespace safeset {

namespace detail {

std::mutex& ipoptMutex() {
  // The one piece of process-wide state in safeset: Ipopt/MUMPS (Debian build) is not
  // re-entrant, so all Ipopt solves are serialised through this mutex.
  static std::mutex mutex;
  return mutex;
}

}  // namespace detail

namespace {

using IpIndex = Ipopt::Index;
using Ipopt::Number;

// Ipopt treats |bound| >= 1e19 (nlp_upper_bound_inf) as infinite.
constexpr double kIpoptInf = 1e20;

double toIpopt(double b) { return b == kInf ? kIpoptInf : (b == -kInf ? -kIpoptInf : b); }

// minimize f(x) = -(sum_k w_k log x_k + c^T x)  s.t.  l <= A x <= u, bounds.
class LogSumNlp : public Ipopt::TNLP {
 public:
  LogSumNlp(const LinearProgram& lp, std::vector<std::pair<int, double>> logs, const LogDetTerm* det,
            std::vector<double> col_lower, Vector start)
      : lp_(lp),
        logs_(std::move(logs)),
        det_(det != nullptr ? *det : LogDetTerm{}),
        col_lower_(std::move(col_lower)),
        start_(std::move(start)) {
    const SparseMatrix a = lp.constraintMatrix();
    rows_ = Eigen::SparseMatrix<double, Eigen::RowMajor, int>(a);
    rows_.makeCompressed();
    for (Index j = 0; j < det_.n; ++j) {
      for (Index i = 0; i <= j; ++i) entries_.emplace_back(i, j);  // position symmetricIndex(i, j)
    }
  }

  bool get_nlp_info(IpIndex& n, IpIndex& m, IpIndex& nnz_jac_g, IpIndex& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<IpIndex>(lp_.numVariables());
    m = static_cast<IpIndex>(lp_.numRows());
    nnz_jac_g = static_cast<IpIndex>(rows_.nonZeros());
    const auto d = static_cast<IpIndex>(entries_.size());
    nnz_h_lag = static_cast<IpIndex>(logs_.size()) + d * (d + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(IpIndex n, Number* x_l, Number* x_u, IpIndex m, Number* g_l,
                       Number* g_u) override {
    for (IpIndex j = 0; j < n; ++j) {
      x_l[j] = toIpopt(col_lower_[static_cast<std::size_t>(j)]);
      x_u[j] = toIpopt(lp_.colUpper()[static_cast<std::size_t>(j)]);
    }
    for (IpIndex i = 0; i < m; ++i) {
      g_l[i] = toIpopt(lp_.rowLower()[static_cast<std::size_t>(i)]);
      g_u[i] = toIpopt(lp_.rowUpper()[static_cast<std::size_t>(i)]);
    }
    return true;
  }

  bool get_starting_point(IpIndex n, bool init_x, Number* x, bool /*init_z*/, Number* /*z_L*/,
                          Number* /*z_U*/, IpIndex /*m*/, bool /*init_lambda*/,
                          Number* /*lambda*/) override {
    if (init_x) {
      for (IpIndex j = 0; j < n; ++j) x[j] = start_[j];
    }
    return true;
  }

  bool eval_f(IpIndex n, const Number* x, bool /*new_x*/, Number& obj_value) override {
    double f = 0.0;
    for (IpIndex j = 0; j < n; ++j) f -= lp_.cost()[static_cast<std::size_t>(j)] * x[j];
    for (const auto& [j, w] : logs_) {
      if (!(x[j] > 0.0)) return false;  // outside the domain: Ipopt shortens the step
      f -= w * std::log(x[j]);
    }
    if (det_.n > 0) {
      double log_det = 0.0;
      if (!inverse(x, nullptr, &log_det)) return false;
      f -= det_.weight * log_det;
    }
    obj_value = f;
    return true;
  }

  bool eval_grad_f(IpIndex n, const Number* x, bool /*new_x*/, Number* grad_f) override {
    for (IpIndex j = 0; j < n; ++j) grad_f[j] = -lp_.cost()[static_cast<std::size_t>(j)];
    for (const auto& [j, w] : logs_) {
      if (!(x[j] > 0.0)) return false;
      grad_f[j] -= w / x[j];
    }
    if (det_.n > 0) {
      Matrix c;
      if (!inverse(x, &c, nullptr)) return false;
      // d log det B / d B_ij = (B^{-1})_ij; an off-diagonal variable stands for B_ij and B_ji.
      for (std::size_t p = 0; p < entries_.size(); ++p) {
        const auto [i, j] = entries_[p];
        grad_f[det_.sym_matrix.start + static_cast<Index>(p)] -= det_.weight * (i == j ? c(i, i) : 2.0 * c(i, j));
      }
    }
    return true;
  }

  bool eval_g(IpIndex /*n*/, const Number* x, bool /*new_x*/, IpIndex m, Number* g) override {
    for (IpIndex i = 0; i < m; ++i) {
      double gi = 0.0;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor, int>::InnerIterator it(rows_, i); it;
           ++it) {
        gi += it.value() * x[it.col()];
      }
      g[i] = gi;
    }
    return true;
  }

  bool eval_jac_g(IpIndex /*n*/, const Number* /*x*/, bool /*new_x*/, IpIndex m,
                  IpIndex /*nele_jac*/, IpIndex* iRow, IpIndex* jCol, Number* values) override {
    IpIndex k = 0;
    for (IpIndex i = 0; i < m; ++i) {
      for (Eigen::SparseMatrix<double, Eigen::RowMajor, int>::InnerIterator it(rows_, i); it;
           ++it, ++k) {
        if (values == nullptr) {
          iRow[k] = i;
          jCol[k] = it.col();
        } else {
          values[k] = it.value();
        }
      }
    }
    return true;
  }

  // The constraints are linear, so the Lagrangian's Hessian is obj_factor times the Hessian of
  // the objective: diag(w_k / x_k^2) for the logs, and for -w log det B the dense block
  // w tr(C E_a C E_b) (C = B^{-1}, E_a the symmetric unit matrix of variable a). Duplicate
  // (row, column) entries are summed by Ipopt.
  bool eval_h(IpIndex /*n*/, const Number* x, bool /*new_x*/, Number obj_factor, IpIndex /*m*/,
              const Number* /*lambda*/, bool /*new_lambda*/, IpIndex /*nele_hess*/, IpIndex* iRow,
              IpIndex* jCol, Number* values) override {
    std::size_t k = 0;
    for (; k < logs_.size(); ++k) {
      const auto [j, w] = logs_[k];
      if (values == nullptr) {
        iRow[k] = j;
        jCol[k] = j;
      } else {
        if (!(x[j] > 0.0)) return false;
        values[k] = obj_factor * w / (x[j] * x[j]);
      }
    }
    if (det_.n == 0) return true;
    Matrix c;
    if (values != nullptr && !inverse(x, &c, nullptr)) return false;
    const auto start = static_cast<IpIndex>(det_.sym_matrix.start);
    for (std::size_t a = 0; a < entries_.size(); ++a) {
      for (std::size_t b = 0; b <= a; ++b, ++k) {
        if (values == nullptr) {
          iRow[k] = start + static_cast<IpIndex>(a);
          jCol[k] = start + static_cast<IpIndex>(b);
          continue;
        }
        const auto [i, j] = entries_[a];
        const auto [r, t] = entries_[b];
        // Σ over the unit pairs (p, q) of a and (u, v) of b of C_qu C_vp.
        double h = 0.0;
        const Index pa[2][2] = {{i, j}, {j, i}};
        const Index pb[2][2] = {{r, t}, {t, r}};
        const int na = i == j ? 1 : 2;
        const int nb = r == t ? 1 : 2;
        for (int x1 = 0; x1 < na; ++x1) {
          for (int x2 = 0; x2 < nb; ++x2) h += c(pa[x1][1], pb[x2][0]) * c(pb[x2][1], pa[x1][0]);
        }
        values[k] = obj_factor * det_.weight * h;
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, IpIndex n, const Number* x,
                         const Number* /*z_L*/, const Number* /*z_U*/, IpIndex /*m*/,
                         const Number* /*g*/, const Number* /*lambda*/, Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    solution_ = Eigen::Map<const Vector>(x, n);
  }

  [[nodiscard]] const Vector& solution() const { return solution_; }

  // B^{-1} and/or log det B at x; false if B is not positive definite (outside the domain).
  bool inverse(const Number* x, Matrix* c, double* log_det) const {
    Matrix b(det_.n, det_.n);
    for (std::size_t p = 0; p < entries_.size(); ++p) {
      const auto [i, j] = entries_[p];
      b(i, j) = b(j, i) = x[det_.sym_matrix.start + static_cast<Index>(p)];
    }
    const Eigen::LLT<Matrix> llt(b);
    if (llt.info() != Eigen::Success) return false;
    double half_log_det = 0.0;
    for (Index i = 0; i < det_.n; ++i) {
      const double d = llt.matrixLLT()(i, i);
      if (!(d > 0.0)) return false;
      half_log_det += std::log(d);
    }
    if (log_det != nullptr) *log_det = 2.0 * half_log_det;
    if (c != nullptr) *c = llt.solve(Matrix::Identity(det_.n, det_.n));
    return true;
  }

 private:
  const LinearProgram& lp_;
  std::vector<std::pair<int, double>> logs_;
  LogDetTerm det_;
  std::vector<std::pair<Index, Index>> entries_;  // (i, j), i <= j, of each log det variable
  std::vector<double> col_lower_;
  Vector start_;
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> rows_;
  Vector solution_;
};

SolveStatus mapIpoptStatus(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return SolveStatus::Optimal;
    case Ipopt::Infeasible_Problem_Detected:
      return SolveStatus::Infeasible;
    case Ipopt::Diverging_Iterates:
      return SolveStatus::Unbounded;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SolveStatus::IterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolveStatus::TimeLimit;
    default:
      return SolveStatus::NumericalFailure;
  }
}

// Is the objective unbounded above on the (nonempty) feasible set? With f = sum w_k log x_k +
// c^T x it is iff some recession direction d of the feasible set has d_k >= 0 on the log
// variables and either c^T d > 0, or c^T d = 0 and d_k > 0 for a log variable (log grows
// without bound along it). Two LPs over the recession cone, normalised by -1 <= d <= 1,
// decide it. Needed because Ipopt stops at x ~ 1e8 and calls that optimal: the gradient
// w / x is then below its tolerance.
bool unboundedAbove(const LinearProgram& lp, const std::map<int, double>& weights,
                    const std::vector<double>& col_lower) {
  LinearProgram cone;
  const Index n = lp.numVariables();
  const VariableBlock d = cone.addVariables(n, -1.0, 1.0);
  for (Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    cone.setBounds(d[j], col_lower[k] == -kInf ? -1.0 : 0.0, lp.colUpper()[k] == kInf ? 1.0 : 0.0);
  }
  const SparseMatrix a = lp.constraintMatrix();
  const SparseMatrix at = a.transpose();
  std::vector<Term> row;
  for (Index i = 0; i < lp.numRows(); ++i) {
    row.clear();
    for (SparseMatrix::InnerIterator it(at, i); it; ++it) row.push_back({it.row(), it.value()});
    const auto k = static_cast<std::size_t>(i);
    cone.addRow(row, lp.rowLower()[k] == -kInf ? -kInf : 0.0,
                lp.rowUpper()[k] == kInf ? kInf : 0.0);
  }
  row.clear();
  for (Index j = 0; j < n; ++j) {
    const double cj = lp.cost()[static_cast<std::size_t>(j)];
    cone.setCost(d[j], cj);
    if (cj != 0.0) row.push_back({d[j], cj});
  }
  LpOptions max;
  max.maximize = true;
  // A ray counts only if its gain is well above the LP's tolerances and it satisfies the cone's
  // rows to rounding on the recomputed products: Clp's feasibility tolerance (1e-7) admits
  // directions with gains of 1e-8 that are no rays at all (the platoon's (3.22), k_x0 = 10,
  // geometric mean, was once called unbounded while its sum cost is bounded).
  constexpr double kGain = 1e-6;
  constexpr double kRowRounding = 1e-11;
  auto isRay = [&](const LpSolution& sol) {
    if (!sol.info.optimal() || sol.info.objective <= kGain) return false;
    const SparseMatrix cone_a = cone.constraintMatrix();
    const Vector activity = cone_a * sol.x;
    const Vector row_scale = cone_a.cwiseAbs() * Vector::Ones(cone_a.cols());
    for (Index i = 0; i < activity.size(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double scale = 1.0 + row_scale[i];
      if (activity[i] < cone.rowLower()[k] - kRowRounding * scale || activity[i] > cone.rowUpper()[k] + kRowRounding * scale)
        return false;
    }
    return true;
  };
  if (isRay(solveLp(cone, max))) return true;
  cone.addRow(row, 0.0, kInf);
  for (Index j = 0; j < n; ++j) cone.setCost(d[j], weights.count(static_cast<int>(j)) ? 1.0 : 0.0);
  return isRay(solveLp(cone, max));
}

// Final points beyond this magnitude trigger the exact unboundedness test above.
constexpr double kLargeIterate = 1e6;

}  // namespace

namespace {

LogSumSolution solveLogProgram(const LinearProgram& lp, std::span<const Term> log_terms, const LogDetTerm* det,
                               const LogSumOptions& options) {
  require(std::isfinite(options.tolerance) && options.tolerance > 0.0,
          "LogSumOptions::tolerance must be finite and > 0");
  require(std::isfinite(options.constraint_tolerance) && options.constraint_tolerance > 0.0,
          "LogSumOptions::constraint_tolerance must be finite and > 0");
  require(options.max_iterations > 0, "LogSumOptions::max_iterations must be > 0");
  require(options.mumps_pivot_order >= 0 && options.mumps_pivot_order <= 7 &&
              options.mumps_pivot_order != 1,
          "LogSumOptions::mumps_pivot_order must be 0 or 2..7");
  require(options.time_limit_seconds > 0.0, "LogSumOptions::time_limit_seconds must be > 0");
  require(std::isfinite(options.residual_tolerance) && options.residual_tolerance > 0.0,
          "LogSumOptions::residual_tolerance must be finite and > 0");
  const Index n = lp.numVariables();
  require(n > 0, "maximizeLogSum: the program has no variables");
  require(options.initial_point.size() == 0 || options.initial_point.size() == n,
          "LogSumOptions::initial_point must be empty or have one entry per variable");
  require(options.initial_point.allFinite(), "LogSumOptions::initial_point holds NaN or Inf");

  if (det != nullptr) {
    require(det->n >= 1, "maximizeLogDetLogSum: the order of B must be >= 1");
    require(std::isfinite(det->weight) && det->weight > 0.0,
            "maximizeLogDetLogSum: the log det weight must be finite and > 0");
    require(det->sym_matrix.size == det->n * (det->n + 1) / 2 && det->sym_matrix.start >= 0 &&
                det->sym_matrix.start + det->sym_matrix.size <= n,
            "maximizeLogDetLogSum: the symmetric-matrix block does not fit the program");
  }
  const Stopwatch build_start;
  std::map<int, double> weights;  // merges repeated variables
  for (const Term& t : log_terms) {
    require(t.variable >= 0 && t.variable < n,
            "maximizeLogSum: log variable index " + std::to_string(t.variable) + " out of range");
    require(std::isfinite(t.coefficient) && t.coefficient > 0.0,
            "maximizeLogSum: weight of log variable " + std::to_string(t.variable) +
                " must be finite and > 0");
    weights[static_cast<int>(t.variable)] += t.coefficient;
  }
  std::vector<double> col_lower = lp.colLower();  // with the log domains, see below
  for (const auto& [j, w] : weights) {
    const auto k = static_cast<std::size_t>(j);
    require(lp.colUpper()[k] > 0.0, "maximizeLogSum: log variable " + std::to_string(j) +
                                        " has upper bound <= 0 (log undefined)");
    col_lower[k] = std::max(col_lower[k], 0.0);
  }
  Vector start(n);
  for (Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double guess = options.initial_point.size() == n
                             ? options.initial_point[j]
                             : (weights.count(static_cast<int>(j)) != 0 ? 1.0 : 0.0);
    start[j] = std::clamp(guess, col_lower[k], lp.colUpper()[k]);
  }
  if (det != nullptr && options.initial_point.size() != n) {
    for (Index j = 0; j < det->n; ++j) {
      for (Index i = 0; i <= j; ++i) start[det->sym_matrix.start + symmetricIndex(i, j)] = i == j ? 1.0 : 0.0;
    }
  }
  Ipopt::SmartPtr<LogSumNlp> nlp =
      new LogSumNlp(lp, std::vector<std::pair<int, double>>(weights.begin(), weights.end()), det,
                    col_lower, std::move(start));

  LogSumSolution sol;
  SolveInfo& info = sol.info;
  info.solver = "ipopt";
  info.num_variables = n;
  info.num_constraints = lp.numRows();
  info.num_nonzeros = lp.numNonzeros();

  Ipopt::ApplicationReturnStatus status;
  {
    const std::lock_guard<std::mutex> lock(detail::ipoptMutex());
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    Ipopt::OptionsList& o = *app->Options();
    o.SetStringValue("sb", "yes");  // no banner
    o.SetIntegerValue("print_level", 0);
    o.SetStringValue("hessian_approximation", "exact");
    o.SetNumericValue("tol", options.tolerance);
    o.SetNumericValue("constr_viol_tol", options.constraint_tolerance);
    o.SetNumericValue("bound_relax_factor", 0.0);  // docs/numerics.md §5.3: else rows are violated by ~5e-6
    o.SetIntegerValue("mumps_pivot_order", options.mumps_pivot_order);
    o.SetIntegerValue("max_iter", options.max_iterations);
    if (std::isfinite(options.time_limit_seconds)) {
      o.SetNumericValue("max_cpu_time", options.time_limit_seconds);
    }
    if (app->Initialize() != Ipopt::Solve_Succeeded) {
      throw Error(ErrorCode::SolverFailure, "maximizeLogSum: Ipopt failed to initialise");
    }
    info.build_seconds = build_start.seconds();
    const Stopwatch solve_start;
    status = app->OptimizeTNLP(nlp);
    info.solve_seconds = solve_start.seconds();
    if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); IsValid(stats)) {
      info.iterations = stats->IterationCount();
      Number dual_inf = 0.0, constr_viol = 0.0, complementarity = 0.0, kkt = 0.0;
      stats->Infeasibilities(dual_inf, constr_viol, complementarity, kkt);
      info.max_dual_residual = dual_inf;
    }
  }
  info.status = mapIpoptStatus(status);
  info.message = "ipopt status " + std::to_string(static_cast<int>(status));
  if (info.status == SolveStatus::Infeasible) {
    // Ipopt's infeasibility detection is local (a stationary point of the constraint
    // violation), not a proof: report Infeasible only if an LP proves the rows empty.
    LinearProgram rows = lp;
    for (Index j = 0; j < n; ++j) rows.setCost(j, 0.0);
    for (const auto& [j, w] : weights) rows.setBounds(j, col_lower[static_cast<std::size_t>(j)], lp.colUpper()[static_cast<std::size_t>(j)]);
    LpOptions no_presolve;
    no_presolve.presolve = false;
    if (solveLp(rows, no_presolve).info.status != SolveStatus::Infeasible) {
      info.status = SolveStatus::NumericalFailure;
      info.message += " (local infeasibility; the linear constraints are feasible by LP)";
    }
  }
  if (info.status == SolveStatus::Unbounded && (det != nullptr || !unboundedAbove(lp, weights, col_lower))) {
    // Diverging iterates are not a proof: without a recession direction along which the
    // objective grows (checked by LP), they are a failure (e.g. an empty log domain).
    info.status = SolveStatus::NumericalFailure;
    info.message += " (diverging iterates; no recession direction of ascent found by LP)";
  }
  if (info.status == SolveStatus::Infeasible || info.status == SolveStatus::Unbounded ||
      nlp->solution().size() != n) {
    if (nlp->solution().size() != n && info.status == SolveStatus::Optimal) {
      info.status = SolveStatus::NumericalFailure;
    }
    return sol;
  }
  sol.x = nlp->solution();
  const detail::ResidualCheck check = detail::checkResidual(
      lp, lp.constraintMatrix(), sol.x, options.residual_tolerance, sol.row_activity);
  info.max_primal_residual = check.max_abs;
  double objective = lp.objectiveOffset();
  for (Index j = 0; j < n; ++j) objective += lp.cost()[static_cast<std::size_t>(j)] * sol.x[j];
  bool in_domain = true;
  for (const auto& [j, w] : weights) {
    in_domain = in_domain && sol.x[j] > 0.0;
    objective += w * std::log(sol.x[j]);
  }
  if (det != nullptr) {
    double log_det = 0.0;
    in_domain = in_domain && nlp->inverse(sol.x.data(), nullptr, &log_det);
    objective += det->weight * log_det;
  }
  info.objective = objective;
  if (info.status == SolveStatus::Optimal && (!check.accepted || !in_domain)) {
    info.status = SolveStatus::NumericalFailure;
    info.message += "; recomputed residual " + detail::formatNumber(check.max_abs) + " rejected";
  }
  if (det == nullptr && info.status == SolveStatus::Optimal &&
      sol.x.lpNorm<Eigen::Infinity>() > kLargeIterate && unboundedAbove(lp, weights, col_lower)) {
    info.status = SolveStatus::Unbounded;
    info.message += "; objective unbounded along a recession direction (checked by LP)";
    sol.x.resize(0);
    sol.row_activity.resize(0);
  }
  return sol;
}

}  // namespace

LogSumSolution detail::maximizeLogSumWithIpopt(const LinearProgram& lp, std::span<const Term> log_terms,
                                               const LogSumOptions& options) {
  return solveLogProgram(lp, log_terms, nullptr, options);
}

LogSumSolution detail::maximizeLogDetLogSumWithIpopt(const LinearProgram& lp, std::span<const Term> log_terms,
                                                     const LogDetTerm& log_det, const LogSumOptions& options) {
  return solveLogProgram(lp, log_terms, &log_det, options);
}

}  // namespace safeset
