#pragma once
/// Ipopt as an oracle for the dense QP tests (tests/opt random programs, tests/mpc the online
/// QP (4.13)): the DenseQp data as a dense TNLP (exact Hessian, tolerance 1e-10). An independent interior point method, so it shares
/// no code or failure mode with the Goldfarb–Idnani solver. Test use only (Debian's Ipopt is
/// not thread-safe; the tests call it from one thread).
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "safeset/opt/dense_qp.hpp"

namespace safeset::test {

class DenseQpTnlp : public Ipopt::TNLP {
 public:
  explicit DenseQpTnlp(const DenseQp& qp) : qp_(qp) {
    const Index me = qp.eq_matrix.rows();
    for (Index r = 0; r < me + qp.ineq_matrix.rows(); ++r)
      for (Index c = 0; c < qp.gradient.size(); ++c)
        if ((r < me ? qp.eq_matrix(r, c) : qp.ineq_matrix(r - me, c)) != 0.0) nonzeros_.push_back({r, c});
  }
  Vector x;
  double objective = 0.0;
  bool optimal = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Ipopt::Index>(qp_.gradient.size());
    m = static_cast<Ipopt::Index>(qp_.eq_matrix.rows() + qp_.ineq_matrix.rows());
    nnz_jac = static_cast<Ipopt::Index>(nonzeros_.size());
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    const auto big = [](double v) { return std::isinf(v) ? (v > 0 ? 2e19 : -2e19) : v; };
    for (Ipopt::Index i = 0; i < n; ++i) {
      xl[i] = qp_.lower.size() > 0 ? big(qp_.lower[i]) : -2e19;
      xu[i] = qp_.upper.size() > 0 ? big(qp_.upper[i]) : 2e19;
    }
    const Index me = qp_.eq_matrix.rows();
    for (Ipopt::Index r = 0; r < m; ++r) {
      if (r < me) {
        gl[r] = gu[r] = qp_.eq_rhs[r];
      } else {
        gl[r] = big(qp_.ineq_lower[r - me]);
        gu[r] = big(qp_.ineq_upper[r - me]);
      }
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x0, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) x0[i] = 0.0;
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x0, bool, Ipopt::Number& f) override {
    const Eigen::Map<const Vector> v(x0, n);
    f = 0.5 * v.dot(qp_.hessian * v) + qp_.gradient.dot(v);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x0, bool, Ipopt::Number* g) override {
    const Eigen::Map<const Vector> v(x0, n);
    Eigen::Map<Vector>(g, n) = qp_.hessian * v + qp_.gradient;
    return true;
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x0, bool, Ipopt::Index m, Ipopt::Number* g) override {
    const Eigen::Map<const Vector> v(x0, n);
    const Index me = qp_.eq_matrix.rows();
    Vector out(m);
    if (me > 0) out.head(me) = qp_.eq_matrix * v;
    if (m > me) out.tail(m - me) = qp_.ineq_matrix * v;
    Eigen::Map<Vector>(g, m) = out;
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    const Index me = qp_.eq_matrix.rows();
    for (size_t k = 0; k < nonzeros_.size(); ++k) {
      const auto [r, c] = nonzeros_[k];
      if (values == nullptr) {
        rows[k] = static_cast<Ipopt::Index>(r);
        cols[k] = static_cast<Ipopt::Index>(c);
      } else {
        values[k] = r < me ? qp_.eq_matrix(r, c) : qp_.ineq_matrix(r - me, c);
      }
    }
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number sigma, Ipopt::Index, const Ipopt::Number*,
              bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    Ipopt::Index k = 0;
    for (Ipopt::Index r = 0; r < n; ++r)
      for (Ipopt::Index c = 0; c <= r; ++c, ++k) {
        if (values == nullptr) {
          rows[k] = r;
          cols[k] = c;
        } else {
          values[k] = sigma * qp_.hessian(r, c);
        }
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x0, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number f, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    optimal = status == Ipopt::SUCCESS;
    x = Eigen::Map<const Vector>(x0, n);
    objective = f;
  }

 private:
  const DenseQp& qp_;
  std::vector<std::pair<Index, Index>> nonzeros_;  ///< (row, column) of the stacked [A_eq; A_in]
};

/// Ipopt's optimal objective of `qp` (the Hessian must be given), or nothing if it fails.
inline std::optional<double> ipoptObjective(const DenseQp& qp) {
  Ipopt::SmartPtr<DenseQpTnlp> problem = new DenseQpTnlp(qp);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  if (app->Initialize() != Ipopt::Solve_Succeeded) return std::nullopt;
  app->OptimizeTNLP(problem);
  if (!problem->optimal) return std::nullopt;
  return problem->objective;
}

}  // namespace safeset::test
