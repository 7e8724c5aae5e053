#include "safeset/mpc/terminal_controller.hpp"

#include "safeset/core/error.hpp"

namespace safeset {

TerminalModeController::TerminalModeController(const SampledModel& model, const SafeSetResult& terminal)
    : model_(std::make_shared<const SampledModel>(model)), K_(terminal.controller.K) {
  const SafeSetController& c = terminal.controller;
  require(c.kind == ControllerKind::StateFeedback && c.K.rows() == model.nu() && c.K.cols() == model.nx(),
          "mpc terminal controller: the terminal set needs a state feedback controller u = K x^ + c_u + G_u lambda");
  if (terminal.safe_set_of == InitialSetOf::States) {
    require(c.correction.empty(), "mpc terminal controller: a terminal set of states has no corrections (u = K x^)");
    return;
  }
  // (3.22): the correction sequence, then u = K x̂ of S_safe (its K is the design's K, checked).
  require(c.after != AfterSequence::Terminal || (c.terminal && c.terminal->controller.K.rows() == c.K.rows() &&
                                                 c.terminal->controller.K.cols() == c.K.cols() &&
                                                 (c.terminal->controller.K - c.K).cwiseAbs().maxCoeff() == 0.0),
          "mpc terminal controller: the (3.22) set and its terminal set must use the same K");
  SafeSetResult sequence = terminal;
  sequence.controller.after = AfterSequence::StateFeedback;
  sequence.controller.terminal.reset();
  sequence_ = std::make_shared<const SafeSetResult>(std::move(sequence));
  const Zonotope& z = sequence_->safe_set;
  const Index p = z.numGenerators();
  if (p == 0) return;
  DenseQp matrices;
  matrices.hessian = Matrix::Identity(p, p);
  matrices.eq_matrix = z.generators();
  fit_.setup(matrices);
  has_fit_ = true;
  fit_qp_.gradient = Vector::Zero(p);
  fit_qp_.eq_rhs = Vector::Zero(z.dim());
  fit_qp_.lower = Vector::Constant(p, -(1.0 - 1e-9));
  fit_qp_.upper = Vector::Constant(p, 1.0 - 1e-9);
}

void TerminalModeController::start(const Vector& xhat) {
  if (sequence_) {
    runtime_.emplace(*model_, *sequence_);
    try {
      bool fitted = false;
      if (has_fit_ && xhat.size() == fit_qp_.eq_rhs.size() && xhat.allFinite()) {
        fit_qp_.eq_rhs = xhat - sequence_->safe_set.center();
        const DenseQpSolution fit = fit_.solve(fit_qp_);
        if (fit.info.status == SolveStatus::Optimal) {
          try {
            runtime_->reset(xhat, fit.x);  // checks G λ = x̂ − c to 1e-10 and |λ|_∞ <= 1 itself
            fitted = true;
          } catch (const Error&) {
            fitted = false;  // the LP below decides
          }
        }
      }
      if (!fitted) runtime_->reset(xhat);
    } catch (const Error& e) {
      throw Error(ErrorCode::NotCertified, std::string("mpc terminal controller: x^ at the switch: ") + e.what());
    }
  }
  started_ = true;
}

Vector TerminalModeController::input(const Vector& xhat) {
  require(started_, "mpc terminal controller: input() before start()");
  if (runtime_) return runtime_->input(xhat);  // (3.4) on x̂, then u = K x̂
  return K_ * xhat;
}

}  // namespace safeset
