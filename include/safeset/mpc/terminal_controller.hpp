#pragma once
/// Mode 2 of Alg. 4.1 (lines 14–16): the safety-preserving controller of the terminal set Z* of
/// an MPC design, run on the estimate x̂(t_k) from the switch step k* on.
///   Alg. 3.1 + 3.3 set (a set of states, no corrections):  u = K x̂                   (Sec. 4.5.2)
///   (3.22) set (a set of estimates, SafeSetResult::safe_set_of, Sec. 4.3.3):
///     line 14  λ of x̂(t_k*) in Z*_x̂, once: min ½|λ|² s.t. G λ = x̂ − c, |λ| <= 1 − 1e-9 by
///              DenseQp (tens of µs), accepted by the runtime's own fit check (residual
///              <= 1e-10 relative, |λ|_∞ <= 1); else (2.1) with J = ||λ||_∞ (an LP, about 1 ms).
///              Every λ in the box is a valid start of the correction sequence;
///     line 16  u = K x̂(t_k) + c_u(t_j) + G_u(t_j) λ,  j = k − k* < k_x0, then u = K x̂ (the
///              terminal set S_safe of (3.22) is a set of states of u = K x̂, Alg. 3.1 + 3.3).
/// Runs the (3.22) result by control/safe_set_controller.hpp with x̂ as the measurement. A value
/// type: copies share the immutable result and carry the running state over.
#include <memory>
#include <optional>

#include "safeset/control/safe_set_controller.hpp"
#include "safeset/opt/dense_qp.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

class TerminalModeController {
 public:
  /// `terminal` is the design's terminal set result (copied). Throws InvalidInput if it is not a
  /// state feedback result, or a set of states with a correction sequence.
  TerminalModeController(const SampledModel& model, const SafeSetResult& terminal);

  /// Line 14 at the switch step. Throws NotCertified if x̂ is not in a set of estimates (the
  /// guarantee of the terminal constraint (4.13c) says it cannot happen).
  void start(const Vector& xhat);
  /// Line 16: the input for x̂(t_k); start() must have been called.
  [[nodiscard]] Vector input(const Vector& xhat);

 private:
  std::shared_ptr<const SampledModel> model_;
  std::shared_ptr<const SafeSetResult> sequence_;  ///< set of estimates, after = StateFeedback
  Matrix K_;
  std::optional<SafeSetControllerRuntime> runtime_;
  DenseQpSolver fit_;  ///< min ½|λ|² s.t. G λ = x̂ − c, |λ| <= 1 − 1e-9 (fixed matrices; copied with the controller)
  bool has_fit_ = false;
  DenseQp fit_qp_;
  bool started_ = false;
};

}  // namespace safeset
