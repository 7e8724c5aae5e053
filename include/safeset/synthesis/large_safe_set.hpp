#pragma once
/// Large safe sets of Section 3.5 by generator scaling, Z_x(t_0) = <c, G_fixed diag(s)>:
///   cop3.20  (3.20)/(3.21) zero terminal constraint (state feedback (3.4)); hands over to
///            u = K x at t_{k_x0} (Prop. 3.12 via the recurrent set S_Kx of Alg. 3.1)
///   cop3.22  (3.22) into a given safe terminal set (either controller)
///   cop3.23  (3.23) back into Z_x(t_0) itself (either controller; RCI for steps = 1)
/// Cost: VolumeCost (Subsection 3.5.4). `auto_steps` increments k_{x,0} from `steps` until two
/// consecutive optimal costs differ by less than cost_tolerance (Theorem 3.13 makes the (3.20)
/// cost nondecreasing; for (3.22) the absolute difference is used, docs/numerics.md §4.7).
#include <memory>

#include "safeset/core/progress.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/synthesis/safe_set_result.hpp"
#include "safeset/synthesis/volume_cost.hpp"

namespace safeset {

/// A (3.20) program kept between calls of largeZeroTerminal whose problems differ only in the
/// disturbance set W (the safety filter's online model updates, Sec. 5.4.4), with the simplex
/// basis of its last optimal Clp solve. W enters (3.20) only through the constant parts of
/// Theorem 3.6, i.e. the right-hand sides of the (3.20d,e) rows (ReachProgram::setDisturbance),
/// so a call that finds a program built for the same model up to W, X, U, K and options
/// re-poses it for the new W (no modelling) and Clp's dual simplex restarts from the kept
/// basis (LpOptions::basis: the basis stays dual feasible). Anything else builds the program
/// anew and keeps that one. The answer is checked and certified as always; the program a call
/// solves is the one a fresh build would solve (same rows, same numbers; tested). Not for
/// concurrent calls.
class ZeroTerminalProgramCache {
 public:
  ZeroTerminalProgramCache();
  ~ZeroTerminalProgramCache();
  ZeroTerminalProgramCache(const ZeroTerminalProgramCache&) = delete;
  ZeroTerminalProgramCache& operator=(const ZeroTerminalProgramCache&) = delete;

  /// Whether a program is kept.
  [[nodiscard]] bool holdsProgram() const;
  /// Calls that re-posed the kept program / that built one (statistics).
  [[nodiscard]] Index reuses() const;
  [[nodiscard]] Index builds() const;
  /// Drops the program and the basis.
  void clear();

  struct Impl;  ///< large_safe_set.cpp
  [[nodiscard]] Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

struct LargeSafeSetOptions {
  ControllerKind controller = ControllerKind::StateFeedback;  ///< cop3.20: StateFeedback only
  int steps = 1;               ///< k_{x,0} >= 1 (the first value tried if auto_steps)
  bool auto_steps = false;
  double cost_tolerance = 1e-5;
  int max_steps = 200;         ///< auto_steps gives up (returns the last set) beyond this
  VolumeCost cost = VolumeCost::Sum;
  Matrix fixed_generators;     ///< G_fixed, n_x × m, required, nonzero columns
  /// Optional n_x × q generators appended to G_fixed with their scalings fixed to 1 (not in
  /// the cost): output feedback's Z_x̂ = Z_x ⊕ (−E) of Sec. 4.3.3 point 2 with the columns of −E
  /// (or of an enclosure), so that x ∈ Z_x gives x̂ ∈ Z_x̂ by (2.15) with matched columns.
  Matrix unit_generators;
  /// Lower bound of s in (3.23), must be positive (s > 0, needed by (2.15)); (3.20)/(3.22)
  /// always use s >= 0 (Theorem 3.13's feasible point s = 0 needs it). With a cost other than
  /// sum the program scales each column of G_fixed by a power of 2 to |g|_inf in [0.5, 1)
  /// (those costs do not depend on column lengths; it keeps s of order one), and this bounds
  /// the scalings of those normalised columns.
  double min_scaling = 1e-6;
  Index disturbance_order = 1;            ///< DisturbanceFeedback (ReachProgramOptions)
  Index max_disturbance_generators = 0;   ///< StateFeedback disturbance part cap
  bool sampling_times_only = false;       ///< constraints at t_k only (Fig. 3.8)
  /// Fixed steps only: if the solver ends without proving optimality (numerical failure,
  /// iteration or time limit) but returns a point that satisfies every row and bound to
  /// solver.lp.residual_tolerance (re-checked here), use it: the set is feasible for the
  /// program, certified like any other, and notes["optimality"] says "not proven" (the cost is
  /// that of the point). Off: such programs throw SolverFailure.
  bool accept_feasible = false;
  VolumeCostOptions solver;
  /// cop3.20 with fixed steps (auto_steps off): keep the program for the next call
  /// (ZeroTerminalProgramCache); its basis then replaces solver.lp.basis. Ignored by the other
  /// methods and by auto_steps. Null: build every program.
  ZeroTerminalProgramCache* program_cache = nullptr;
  SynthesisTolerances tolerances;
  CertifyOptions certify;
  ProgressSink progress;
};

/// (3.20). `recurrent` is the Alg. 3.1 safe set S_Kx of problem.K used by the certificate
/// (Prop. 3.12); it is returned nested as controller-independent evidence in
/// result.values/notes and must have been computed for the same problem. Result: method
/// "cop3.20", controller StateFeedback with k_{x,0} corrections, after StateFeedback,
/// return_step = k_{x,0}, cost = J*, series {"steps", "cost"} when auto_steps.
[[nodiscard]] SafeSetResult largeZeroTerminal(const SafeSetProblem& problem, const SafeSetResult& recurrent,
                                                     const LargeSafeSetOptions& options);

/// (3.22) into `terminal` (a certified safe set with its controller). Result: method
/// "cop3.22", after Terminal with controller.terminal = terminal, return_step = k_{x,0}.
[[nodiscard]] SafeSetResult largeTerminal(const SafeSetProblem& problem, const SafeSetResult& terminal,
                                                     const LargeSafeSetOptions& options);

/// (3.23). Result: method "cop3.23", after Restart, return_step = k_{x,0}. Infeasible
/// programs throw Infeasible (message: add generators / raise steps, Prop. 3.15).
[[nodiscard]] SafeSetResult largeSelfReturning(const SafeSetProblem& problem,
                                                      const LargeSafeSetOptions& options);

}  // namespace safeset
