#pragma once
/// Runs the controller of a SafeSetResult online (semantics in synthesis/safe_set_result.hpp):
/// λ_{x,0} by (2.1) with J = ||λ||_∞ (docs/numerics.md §4.1) at t_0 and at every restart, λ_{w,k} from the
/// measured states by (2.24), the correction sequence, then the `after` rule. One object per
/// simulated plant; not thread-safe (holds the running state). Copies are independent: a copy
/// carries the running state over and then evolves on its own.
#include <memory>
#include <string>

#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

class SafeSetControllerRuntime {
 public:
  /// `result` must outlive the runtime. `model` gives A_D, B_D for (2.24).
  SafeSetControllerRuntime(const SampledModel& model, const SafeSetResult& result);
  SafeSetControllerRuntime(const SafeSetControllerRuntime& other);
  SafeSetControllerRuntime& operator=(const SafeSetControllerRuntime& other);
  SafeSetControllerRuntime(SafeSetControllerRuntime&&) noexcept = default;
  SafeSetControllerRuntime& operator=(SafeSetControllerRuntime&&) noexcept = default;
  ~SafeSetControllerRuntime() = default;

  /// Starts at t_0 with the measured x(t_0). Throws InvalidInput (message names the distance)
  /// if x(t_0) is not in the safe set (within `tolerance` of the parameter bound |λ| <= 1).
  void reset(const Vector& x0);
  /// Starts at t_0 with a given parameter vector λ_{x,0} of x(t_0) in the safe set instead of
  /// fitting one by (2.1), e.g. the closed form (5.10) of the safety filter. Throws
  /// InvalidInput on a size mismatch or non-finite entries, and if λ_{x,0} is not valid:
  /// ||λ||_∞ > 1 + `tolerance` or ||x(t_0) − c − G λ||_∞ > 1e-10 (1 + ||x(t_0)||_∞ + ||c||_∞ +
  /// ||G||_∞) (the accuracy of the fit (2.1), sets/parameter_fit.hpp). The excess over 1 is clipped.
  void reset(const Vector& x0, const Vector& lambda_x0);
  /// Input for the measured state x(t_k) at the next sampling step (the first call after
  /// reset() is for x(t_0) itself). Throws NotCertified if a required parameter vector does
  /// not exist (the state left a set the guarantee says it cannot leave) — a violation
  /// that simulations count.
  [[nodiscard]] Vector input(const Vector& x);

  /// Steps since the last (re)start, and which controller of the chain is active
  /// (0 = this result, 1 = its terminal, ...).
  [[nodiscard]] int stepInSequence() const;
  [[nodiscard]] int activeStage() const;

  /// Accepted violation of |λ| <= 1 when a measured state is exactly on the boundary
  /// (rounding); default 1e-9.
  double tolerance = 1e-9;

 private:
  struct State;
  std::shared_ptr<State> state_;
};

}  // namespace safeset
