#pragma once
/// Closed-loop runs of the true plant under the online controller (mpc/mpc_controller.hpp):
/// the CT plant with exact sub-steps (reach/simulation.hpp), measurements y = C_D x + v_D with
/// v_D ∈ V_D, and x̂(t_0) drawn in x(t_0) ⊕ (−E(t_0)). Every run is checked against the
/// guarantee of Chapter 4: every sub-state in X, every input in U, and x(t_k) − x̂(t_k) ∈ E(t_k)
/// at every step (by the LP (2.1)). The tests and `safeset mpc` use it.
#include <cstdint>
#include <vector>

#include "safeset/mpc/mpc_controller.hpp"
#include "safeset/reach/simulation.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {

struct MpcRunOptions {
  int steps = 100;   ///< sampling periods, >= 1
  int substeps = 5;  ///< exact sub-steps per period (CT plants), >= 1
  /// The disturbance w and the noise v_D and the initial error: RandomUniform (λ uniform) or
  /// BangBang (λ = ±1, the disturbance piecewise constant as in reach/simulation.hpp).
  DisturbanceProfile profile = DisturbanceProfile::RandomUniform;
  std::uint64_t seed = 1;
  /// Steps whose QP gets an expired deadline (a forced overrun: the fallback (4.9)).
  std::vector<int> overrun_steps;
  /// x̂(t_0) (n_x entries, x(t_0) − x̂(t_0) ∈ E(t_0) is the caller's promise, checked at t_0 like
  /// every step); empty: drawn in x(t_0) ⊕ (−E(t_0)) with the run's profile.
  Vector initial_estimate;
  /// Check x(t_k) − x̂(t_k) ∈ E(t_k) at every step (one LP per step).
  bool check_estimation_error = true;
  /// Keep the states, sub-states, estimates and inputs (for plots).
  bool record = false;
};

/// The initial plan's prediction (Fig. 4.4): for i = 0..N the undisturbed x̄(t_i) of the plan of
/// reset() and the box [x̄ + c − r, x̄ + c + r] with c, r the centre and radius of the uncontrollable
/// part Π_x R~_unc(t_i) of start index 0 (MpcDesign::radii), i.e. the interval hull of the
/// reachable set Π_x R~(t_i|t_0) of the true state (rounded to nearest: for drawing).
struct InitialPlanReach {
  std::vector<Vector> nominal;
  std::vector<Interval> sets;
};

/// The initial plan's prediction of `controller` right after reset() (InvalidInput otherwise).
[[nodiscard]] InitialPlanReach initialPlanReach(const MpcController& controller);

struct MpcRunResult {
  int switch_step = -1;  ///< first step of mode 2, -1 if never
  int state_violations = 0;   ///< sub-states outside X
  int input_violations = 0;   ///< inputs outside U
  int error_violations = 0;   ///< steps with x − x̂ ∉ E(t_k)
  /// Steps per MpcPlanSource (indexed by the enum's value).
  std::vector<int> sources = std::vector<int>(6, 0);
  std::vector<MpcStepInfo> steps;  ///< every step's record (without input/estimate unless record)
  Trajectory trajectory;           ///< if record
  std::vector<Vector> estimates;   ///< x̂(t_k), if record
  InitialPlanReach initial_plan;   ///< if record

  [[nodiscard]] int violations() const { return state_violations + input_violations + error_violations; }
};

/// One run from x(t_0) (x̂(t_0) random in x(t_0) ⊕ (−E(t_0))). Throws as
/// MpcController::reset (Infeasible: no initial plan for this x̂(t_0)) and InvalidInput on bad
/// options or an x0 of the wrong size. Constraints are checked by h_i − H_i x >= −1e-9 (1 + |h_i|)
/// (the test of `safeset simulate`), the error sets by the LP (2.1).
[[nodiscard]] MpcRunResult simulateMpcRun(MpcController& controller, const Vector& x0, const MpcRunOptions& options);

}  // namespace safeset
