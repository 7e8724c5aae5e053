#pragma once
/// The online part of the robust output-feedback dual-mode MPC of Chapter 4: Alg. 4.1 on an
/// MpcDesign (mpc/mpc_design.hpp), one call per sampling time t_k.
///
/// Timing (4.8), Sec. 4.4.1: the plan c*_u(·|t_k) is optimized during [t_k, t_{k+1}) for the
/// estimate x̂(t_k) with its first correction fixed, c_u(t_0|t_k) = c*_u(t_1|t_{k−1}), which is
/// the one applied on [t_k, t_{k+1}): u(t_k) = K x̂(t_k) + c*_u(t_1|t_{k−1}). A step(y(t_k)) call
/// therefore returns u(t_k) without waiting for any optimization (x̂(t_k) is known one step
/// early from the predictor-form observer), then solves the QP (4.13) for the plan of t_k until
/// the step's deadline, and updates the observer to x̂(t_{k+1}). The plan of t_0 is the initial
/// feasible plan, computed by reset() with c_u(t_0|t_0) = 0 (Sec. 4.5) and no deadline.
///
/// Mode 1 (Alg. 4.1 lines 2–12), per step k >= 1: the QP (4.13) over
///   z = [τ_{N−1}..τ_1; c_u(t_1..t_{N−1}|t_k); γ]   (this order: the rows of step i are a band)
/// with the cost J_MPC of Sec. 4.5 (Σ_{i=1}^{N−1} q |x̄(t_i)|² + r |c_u(t_i)|² + q_N |x̄(t_N)|²,
/// x̄ the undisturbed prediction) plus ε (|γ|² + |τ|²) (the auxiliary variables need a positive
/// definite Hessian; ε changes which feasible plan is chosen, never feasibility), and the rows
///   (4.13d, e)  Prop. 4.5's tightened rows of start index min(k, N), steps i = 1..N−1
///               (i = 0 and every row without a free variable are checks on fixed data);
///   (4.19)      G_Z* γ + x̄(t_N) = c_Z* − c_{R,k},  |γ_j| <= gamma_bound_j;
///   (4.10)      τ_i >= α + |x̄_j(t_i) + c_j(t_i)| + r_j(t_i) for every j (epigraph of d_x);
///   (4.11)      Σ τ_i < Σ_i d_x(t_i | t_{k−1}) − α (absent after reset, where that sum is ∞).
/// It is solved in two stages. First its relaxation without τ, the epigraph rows and (4.11)
/// (variables [c_u; γ], the rows (4.13d, e) and (4.19)): if that is infeasible, so is (4.13);
/// if its answer passes every check below, (4.11) included, it is optimal for (4.13) itself
/// (the thesis' problem, where d_x enters (4.11) directly and τ is our epigraph form: adding a
/// constraint the optimum satisfies keeps it optimal). Only if (4.11) fails is the full QP
/// solved, warm-started from the relaxation's answer (its active set and per step the epigraph
/// row attaining d_x). Along the quadrotor's runs (4.11) binds in a few steps at the end of the
/// optimized phase, which then end infeasible (docs/numerics.md §10.6).
/// The QP rows are tightened by MpcControllerOptions::row_margin, and the answer is accepted
/// only if, evaluated on p = [x̂; c_u(·)] with the design's own numbers, every tightened row
/// holds with no tolerance, Σ d_x satisfies (4.11), and the γ equality (4.19a) has an exact
/// solution within the (4.19b) box: its floating-point residual is bounded (with the rounding
/// of its evaluation) and corrected by a right inverse of G_Z* computed offline, whose row sums
/// must fit into the box's slack (docs/numerics.md §10.6). Otherwise, and on infeasibility or
/// a deadline overrun, the shifted plan (4.9) and the shifted d_x (4.12) are kept.
///
/// Mode 2 (lines 13–18): once d_x(t_1|t_{k−1}) <= α — which happens only through the zeros of
/// (4.12), after N − 1 consecutive shifts, when the last optimized plan has reached its
/// terminal time and so x(t_k) ∈ Z*(t_N) by (4.13c) — the terminal set's controller runs for
/// ever: u = K x̂ (Alg. 3.3's safe set with E = (1 + β*) E_∞, mpc/terminal_set.hpp; no LP (2.1)
/// at the switch is needed since it has no correction generators).
///
/// Not thread-safe (holds the running state and a QP workspace); copies are independent.
#include <chrono>
#include <vector>

#include "safeset/mpc/mpc_design.hpp"
#include "safeset/opt/dense_qp.hpp"

namespace safeset {

struct MpcControllerOptions {
  double alpha = 1e-3;           ///< α of (4.10)/(4.11), > 0 (Sec. 4.5: 10⁻³)
  double state_weight = 1.0;     ///< q in L_MPC (Sec. 4.5: x̄ᵀx̄), > 0
  double input_weight = 10.0;    ///< r in L_MPC (Sec. 4.5: 10 c_uᵀc_u), > 0
  double terminal_weight = 1.0;  ///< q_N in V_MPC (Sec. 4.5: x̄ᵀx̄), >= 0
  /// ε on γ and τ (see the top of this file), > 0. Relative to the Hessian's scale.
  double auxiliary_weight = 1e-6;
  /// Every QP row a z <= b is imposed as a z <= b − row_margin (|b| + ||a||_2 + 1); with the
  /// QP's feasibility tolerance (qp.tolerance, 1e-9 of the same scale) an accepted answer then
  /// passes the exact a-posteriori checks. In (0, 1e-3].
  double row_margin = 1e-7;
  /// The wall-clock budget of one step's QP, seconds from the start of step(): > 0, kInf for
  /// none. step(y, deadline) overrides it with an absolute deadline.
  double deadline_seconds = kInf;
  /// Warm start of each QP from the shifted active set of the previous plan (its rows moved
  /// one step earlier, those of the now fixed step dropped) — "warm-started from the shifted
  /// plan". false: a cold start (for comparison).
  bool warm_start = true;
  /// Keep the Farkas certificates of the last 8 infeasible QPs and test them on every step's
  /// QP before solving it: one that proves infeasibility for the new right-hand sides (with a
  /// bound of its residual) decides the step without a solve (docs/numerics.md §10.6). The
  /// plan sources are the same either way; false: always solve (for comparison).
  bool certificates = true;
  DenseQpOptions qp;  ///< tolerance and iteration limit (time limits are set per step)
};

/// Why the plan of a step is what it is.
enum class MpcPlanSource {
  Initial,        ///< the initial feasible plan of reset() (k = 0)
  Optimized,      ///< the QP (4.13) of this step, accepted by the a-posteriori checks
  Infeasible,     ///< the QP is infeasible (or a fixed row fails): shifted plan (4.9)
  DeadlineMissed, ///< the QP was aborted at the deadline (or hit its iteration limit): (4.9)
  CheckFailed,    ///< the QP's answer failed an a-posteriori check: (4.9)
  Terminal,       ///< mode 2: no plan, u = K x̂
};
[[nodiscard]] const char* toString(MpcPlanSource source);

/// What one step did.
struct MpcStepInfo {
  int k = 0;                     ///< sampling index of this step
  bool terminal_mode = false;    ///< mode 2 (u = K x̂)
  MpcPlanSource source = MpcPlanSource::Initial;
  Vector input;                  ///< u(t_k)
  Vector estimate;               ///< x̂(t_k) (the estimate the input and the QP used)
  int qp_iterations = 0;
  /// The QP was proven infeasible by a Farkas certificate of an earlier infeasible QP (no
  /// solve; docs/numerics.md §10.6).
  bool certificate = false;
  double cost_sum = 0.0;         ///< Σ_{i=1}^{N−1} d_x(t_i|t_k) after this step ((4.10) / (4.12))
  double observer_seconds = 0.0; ///< the observer update x̂(t_{k+1})
  double qp_seconds = 0.0;       ///< the QP: right-hand sides, solve, a-posteriori checks
  double bookkeeping_seconds = 0.0; ///< input, mode switch, shifts (4.9)/(4.12), warm start
};

/// Sizes of the online QP (constant over the steps).
struct MpcQpSize {
  Index variables = 0;     ///< (N−1) n_u + gen(Z*) + (N−1) (the relaxation has (N−1) n_u + gen(Z*))
  Index equalities = 0;    ///< n_x of (4.19a)
  Index inequalities = 0;  ///< two-sided rows (4.13d, e), the epigraph rows of (4.10), (4.11) (relaxation: (4.13d, e))
  Index fixed_rows = 0;    ///< tightened rows without a free variable, checked per step
};

class MpcController {
 public:
  /// Throws InvalidInput on options out of range, or a design whose terminal controller is not
  /// the plain state feedback of Alg. 3.3 (mode 2 is u = K x̂). Cost: one SVD per start index.
  explicit MpcController(MpcDesign design, const MpcControllerOptions& options = {});
  MpcController(const MpcController& other);
  MpcController& operator=(const MpcController& other);
  MpcController(MpcController&&) noexcept;
  MpcController& operator=(MpcController&&) noexcept;
  ~MpcController();

  /// Starts at t_0 with x̂(t_0) (the true x(t_0) must lie in x̂(t_0) ⊕ E(t_0)): computes the
  /// initial feasible plan (the QP without (4.11), c_u(t_0|t_0) = 0, no deadline). Throws
  /// InvalidInput on a wrong size or NaN, Infeasible if there is no feasible (checked) plan for
  /// this x̂(t_0), SolverFailure if the QP fails otherwise.
  void reset(const Vector& initial_estimate);
  /// Alg. 4.1 for the measurement y(t_k): returns u(t_k) and prepares step k + 1 (see the top
  /// of this file). The QP of this step must end by `deadline` (absolute, steady clock).
  /// Throws InvalidInput before reset() or on a wrong size or NaN in y.
  [[nodiscard]] Vector step(const Vector& measurement, std::chrono::steady_clock::time_point deadline);
  /// The same with the deadline now + options.deadline_seconds.
  [[nodiscard]] Vector step(const Vector& measurement);

  [[nodiscard]] const MpcDesign& design() const;
  [[nodiscard]] const MpcControllerOptions& options() const;
  [[nodiscard]] MpcQpSize qpSize() const;
  /// The index k of the next step (0 after reset()).
  [[nodiscard]] int time() const;
  /// x̂(t_k) for the next step.
  [[nodiscard]] const Vector& estimate() const;
  [[nodiscard]] bool terminalMode() const;
  /// The step at which mode 2 began (-1 while in mode 1).
  [[nodiscard]] int switchStep() const;
  /// The current plan c*_u(t_i|t_j), i = 0.., of the last step j (shorter after shifts; empty in
  /// mode 2), and the matching d_x(t_i|t_j), i = 1..N−1 (zeros written by (4.12)).
  [[nodiscard]] const std::vector<Vector>& plan() const;
  [[nodiscard]] const std::vector<double>& costs() const;
  [[nodiscard]] const MpcStepInfo& lastStep() const;
  /// The QP of the last optimization (reset() or step()), as solved (the relaxation or the full
  /// QP, see the top of this file): for tests and oracles.
  [[nodiscard]] DenseQp lastQp() const;
  [[nodiscard]] const DenseQpSolution& lastQpSolution() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace safeset
