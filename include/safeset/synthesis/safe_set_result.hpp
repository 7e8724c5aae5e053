#pragma once
/// The common result of every safe-set method of Chapter 3 (and the Section 2.4 baselines):
/// the safe set, an executable safety-preserving controller, the a-posteriori certificate and
/// the cost of computing it. Value types; MPC (Ch. 4) and the safety filter (Ch. 5) reuse them.
///
/// Controller semantics (issue 3; run by control/safe_set_controller.hpp):
///   at t_0: λ_{x,0} from x(t_0) ∈ safe_set by (2.1)/(3.3);
///   k < correction.size():
///     StateFeedback        u = K x(t_k) + c_k + G_k λ_{x,0}                       (3.4)
///     DisturbanceFeedback  u = c_k + G_k [λ_{x,0}; λ_{w,0}; ..; λ_{w,k-1}]        (3.10)
///       with λ_{w,i} from the measured x(t_{i+1}) - A_D x(t_i) - B_D u(t_i) ∈ Π_x W~ (2.24),
///       W~ = SafeSetResult::disturbance_set (augmented, the generators the G_k refer to);
///   afterwards (k >= correction.size()):
///     StateFeedback  u = K x(t_k) forever (recurrent sets, (3.13), (3.21));
///     Restart        recompute λ_{x,0} for the current state (it is in safe_set again) and
///                    run the sequence from its start (self-returning sets, (3.16), (3.23));
///     Terminal       hand over to `terminal` (the state is in terminal->safe_set), (3.22).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "safeset/opt/solution.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

enum class ControllerKind { StateFeedback, DisturbanceFeedback };
enum class AfterSequence { StateFeedback, Restart, Terminal };

struct SafeSetResult;

struct SafeSetController {
  ControllerKind kind = ControllerKind::StateFeedback;
  /// n_u × n_x. StateFeedback: the feedback of (3.4); DisturbanceFeedback: zero (unused while
  /// the sequence runs) unless after == StateFeedback.
  Matrix K;
  /// Z_u(t_k) = <c_k, G_k>, k = 0..L-1 (L = correction.size(), may be 0). StateFeedback:
  /// G_k is n_u × gen(safe_set); DisturbanceFeedback: n_u × (gen(safe_set) + k gen(W~)).
  std::vector<Zonotope> correction;
  AfterSequence after = AfterSequence::StateFeedback;
  /// after == Terminal: the safe set (with its own controller) reached at t_L.
  std::shared_ptr<const SafeSetResult> terminal;
};

/// One re-verified containment condition of a method.
struct CertificateCheck {
  std::string condition;  ///< e.g. "(3.14b) k=3", "(3.14a) return at k=60"
  std::string test;       ///< "2.14" (exact, outer set a polytope) or "2.15" (LP, sufficient)
  /// (2.14): min_i h_i - H_i c - |H_i G| 1 (units of the constraint rows);
  /// (2.15): 1 - s* (s* the uniform scaling of the certified containment).
  double margin = 0.0;
  bool holds = false;
  /// (2.15) into a flat outer set, which holds only within ContainmentOptions::tol (sets/
  /// containment.hpp): the set spans (almost) nothing in some direction.
  bool within_tolerance = false;
};

struct Certificate {
  std::vector<CertificateCheck> checks;
  double min_margin = 0.0;  ///< minimum over checks (+inf if there are none)
  bool holds = false;       ///< every check holds
  std::string summary;      ///< one line, e.g. "62 checks hold, min margin 1.2e-3"

  /// Some check holds only within the containment tolerance (a flat outer set).
  [[nodiscard]] bool anyWithinTolerance() const {
    for (const CertificateCheck& c : checks)
      if (c.within_tolerance) return true;
    return false;
  }
};

/// Aggregated solver use of one method run (several programs for iterative methods).
struct SynthesisSolverStats {
  int programs = 0;                 ///< number of optimisation programs solved
  int iterations = 0;               ///< summed solver iterations
  SolveInfo last;                   ///< the program that produced the returned set
  double max_primal_residual = 0.0; ///< over all accepted programs
};

struct SynthesisTiming {
  double model_seconds = 0.0;  ///< building programs (variables, rows) and reachable sets
  double solve_seconds = 0.0;  ///< inside solvers
  double certify_seconds = 0.0;
  double total_seconds = 0.0;
};

struct SafeSetResult {
  std::string method;           ///< canonical id: "alg3.1", "cop3.20", ...
  /// Descriptive name ("small_state_feedback"), stamped by the method registry
  /// (jobs/synthesis_methods.hpp); empty when a synthesis function is called directly.
  std::string method_name;
  Zonotope safe_set;            ///< S ⊂ R^{n_x}
  /// Output feedback (SafeSetProblem::estimation_error = E): States — S bounds x(t_k)
  /// (Alg. 3.1/3.3, u = K x̂); Estimates — S bounds the estimate x̂(t_0) and λ_{x,0} is fitted to
  /// x̂(t_0) ((3.20)/(3.22) with (4.6a), Sec. 4.3.3: x(t_0) ∈ S ⊕ E, and a state x(t_0) ∈ Z_x is
  /// covered when Z_x ⊕ (−E) ⊆ S). Without an estimation error always States.
  InitialSetOf safe_set_of = InitialSetOf::States;
  SafeSetController controller;
  /// W~ as used by the method (augmented, n~ = n_x + n_u; possibly reduced, which is sound),
  /// the set whose generators λ_{w,k} refer to for DisturbanceFeedback.
  Zonotope disturbance_set;
  /// Steps after which the state is back in safe_set (Restart, recurrent sets: k_Kx, k_{x,0})
  /// or in the terminal set (Terminal, and StateFeedback after a correction sequence).
  int return_step = 0;
  std::optional<double> scaling;  ///< α of Alg. 3.3 (and of alg2.1's 1/(1-α))
  double cost = 0.0;              ///< the method's optimal objective (see its header)
  Certificate certificate;
  SynthesisSolverStats solver;
  SynthesisTiming timing;
  /// Method-specific scalars (e.g. "k_Kx", "order", "generators") and series (e.g. the cost
  /// per k_{x,0} of `steps: auto`), written to the result file under "details".
  std::map<std::string, double> values;
  std::map<std::string, std::vector<double>> series;
  std::map<std::string, std::string> notes;  ///< e.g. "reduction": "pca"
};

/// Inputs shared by all methods. X and U are bounded, nonempty polytopes; K (n_u × n_x) is
/// required by the state-feedback methods (alg3.1, alg3.3, cop3.20, and cop3.22/cop3.23 with
/// ControllerKind::StateFeedback, alg2.1) and must be stabilizing for them.
struct SafeSetProblem {
  SampledModel model;
  HPolytope state_constraints;  ///< X ⊂ R^{n_x}
  HPolytope input_constraints;  ///< U ⊂ R^{n_u}
  Matrix K;                     ///< may be empty (0 × 0) for methods that do not use it
  /// Output feedback (Sec. 4.3.3): the controller sees x̂ with x(t_k) − x̂(t_k) ∈ E at every
  /// sampling time and applies u = K x̂ (E = (1 + β*) E_∞, mpc/error_sets.hpp). Dimension 0 (the
  /// default): state feedback. Supported by alg3.1, alg3.3 (sets of states), cop3.20 and cop3.22
  /// with the state feedback controller (sets of estimates, SafeSetResult::safe_set_of) and the
  /// certificate (the estimation error joins the disturbance part,
  /// DisturbanceReachOptions::estimation_error); the other methods reject it.
  Zonotope estimation_error;
};

/// The shape checks every method (and certifySafeSet) starts with: X has dimension n_x, U
/// dimension n_u and, if `needs_K`, K is a finite n_u × n_x matrix. Violations throw
/// InvalidInput naming `method`, e.g. "alg3.1: state constraints have dimension 3, expected
/// n_x = 2", "alg3.1: K must be given as 1x2, got 0x0", "alg3.1: K: ..." (requireFinite). A
/// problem.estimation_error throws unless `supports_output_feedback`; then it must have
/// dimension n_x and contain the origin (Sec. 4.3.1).
void requireProblemShape(const SafeSetProblem& problem, std::string_view method, bool needs_K,
                         bool supports_output_feedback = false);

/// Numerical safety margins of the synthesis programs (docs/numerics.md §8 "Tolerances").
struct SynthesisTolerances {
  /// Every constraint row of a synthesis program is tightened by backoff · (1 + |rhs|), so a
  /// solver answer that violates rows by up to its feasibility tolerance (~1e-7 relative, see
  /// LpOptions::residual_tolerance) still passes the exact a-posteriori check with margin >= 0.
  double constraint_backoff = 1e-6;
};

}  // namespace safeset
