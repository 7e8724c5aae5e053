#pragma once
/// Reachable sets of the augmented sampled-data system (2.22) and of closed loops under the
/// state feedback u = K x(t_k) (3.4) with zero correction (Z_u = {0}). All sets are augmented
/// ([x; u] ∈ R^{n~}); project with Zonotope::project(0, n_x) (Π_x) or project(n_x, n_u) (Π_u),
/// (2.19).
///
/// Time intervals: the sets for [t_k, t_{k+1}) are closed-interval enclosures — they also
/// contain the state at t_{k+1} (F contains the zero matrix and conv_over contains both ends).
/// For DT models constraints hold at sampling times only, so the "time-interval" sets are the
/// time-point sets.
#include <vector>

#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/reduce.hpp"

namespace safeset {

/// R(dt, Z~0) = e^{Ã dt} Z~0 ⊕ W~, (2.22a). Precondition: Z~0.dim() == model.naug().
Zonotope reachTimePoint(const SampledModel& model, const Zonotope& augmented_initial);
/// R([0, dt], Z~0) = conv_over(Z~0, e^{Ã dt} Z~0) ⊕ F ⊗ Z~0 ⊕ W~, (2.22b).
/// For DT models this returns Z~0 itself.
Zonotope reachTimeInterval(const SampledModel& model, const Zonotope& augmented_initial);
/// The part of (2.22b) that depends on Z~0, i.e. (2.22b) for W = {0}:
/// conv_over(Z~0, e^{Ã dt} Z~0) ⊕ F ⊗ Z~0 (Z~0 itself for DT models). Used for the
/// homogeneous part of the separation, Theorem 3.6 with Propositions 3.4 and 3.5.
Zonotope reachTimeIntervalHomogeneous(const SampledModel& model, const Zonotope& augmented_initial);

/// The augmented set [Z_x; K Z_x] of states and inputs u = K x, (3.5a) with zero correction.
/// Preconditions: K is n_u × dim(Z_x), finite.
Zonotope augmentWithFeedback(const Zonotope& state_set, const Matrix& K);

struct ReachSequence {
  /// time_point[k] = R~_Kx(t_k) for k = 0..N (augmented).
  std::vector<Zonotope> time_point;
  /// time_interval[k] = R~_Kx([t_k, t_{k+1})) for k = 0..N-1 (augmented), (3.8).
  std::vector<Zonotope> time_interval;
};

/// Output feedback (Sec. 4.3.3): what an initial (safe) set bounds at t_0, and so where the
/// estimation error E enters at t_0 (at t_1, t_2, ... it is [{0}; −K E] either way, (4.6c)):
///   States     x(t_0) is in the set and u = K x̂ = K x − K e: [{0}; −K E] (Alg. 3.1/3.3);
///   Estimates  x̂(t_0) is in the set (the controller's parameters λ are those of x̂) and
///              x = x̂ + e: [E; {0}], the error in the state rows only, (4.6a) ((3.20)/(3.22)).
enum class InitialSetOf { States, Estimates };

/// Options for the disturbance-driven part of a closed-loop sequence.
struct DisturbanceReachOptions {
  /// 0: exact recursion (gen grows by gen(W~) per step). Otherwise, whenever a time-point set
  /// R~(t_k, {0}, {0}) has more generators than max_generators, its state part is reduced
  /// with `reduction` (sets/reduce.hpp; sound: encloses) to order max_generators / n_x before
  /// the next step. Must be 0 or >= n_x.
  Index max_generators = 0;
  ReductionMethod reduction = ReductionMethod::Girard;
  /// Output feedback (Sec. 4.3.3): the input is u = K x̂(t_k) with x(t_k) − x̂(t_k) ∈ E at every
  /// sampling time (E = (1 + β*) E_∞ of mpc/error_sets.hpp for t >= t_N), i.e. u = K x − K ξ, so
  /// the input rows of every time-point set of the disturbance part, t_0 included, get
  /// ⊕ (−K E) — an independent term, as in (4.6c). Dimension 0 (the default): state feedback,
  /// nothing is added. Otherwise it must have dimension n_x.
  Zonotope estimation_error;
  /// What the initial set bounds, and so where E enters at t_0 (InitialSetOf).
  InitialSetOf initial_set_of = InitialSetOf::States;
};

/// The disturbance part at t_0: {0} (state feedback), [{0}; −K E] (options.estimation_error with
/// InitialSetOf::States) or [E; {0}] (InitialSetOf::Estimates, (4.6a)).
/// Preconditions as nextClosedLoopTimePoint.
Zonotope disturbanceStart(const SampledModel& model, const Matrix& K, const DisturbanceReachOptions& options = {});

/// One sampling step of the closed loop u = K x(t_k) with zero correction: the state part
/// Π_x e^{Ã dt} Z~ = [A_D B_D] Z~ of (3.5b) (⊕ W_D = Π_x W~ if `with_disturbance`, then
/// reduced as DisturbanceReachOptions says), re-augmented with the new input K x (3.5a) (⊕ [{0};
/// −K E] if `with_disturbance` and options.estimation_error is given).
/// The recursion of disturbanceReach (with disturbance) and of the homogeneous part of
/// reachClosedLoop (without); for callers that propagate step by step (Alg. 3.1 line 5).
/// Preconditions: augmented.dim() == n~, K n_u × n_x finite.
Zonotope nextClosedLoopTimePoint(const SampledModel& model, const Matrix& K, const Zonotope& augmented,
                                 bool with_disturbance, const DisturbanceReachOptions& options = {});

/// Disturbance-only sequence R~_Kx(t_k, {0}, {0}) (k = 0..N) and R~_Kx([t_k, t_{k+1}), {0}, {0})
/// (k = 0..N-1) of Theorem 3.6: the part of every closed-loop reachable set that does not
/// depend on Z_x(t_0) or on the correction inputs. Synthesis computes it once and tightens
/// the constraints by it (Prop. 4.5) instead of carrying its generators into programs.
/// time_point[0] = disturbanceStart ({0} without an estimation error).
ReachSequence disturbanceReach(const SampledModel& model, const Matrix& K, int steps,
                               const DisturbanceReachOptions& options = {});

/// Closed-loop reachable sets under u = K x(t_k) from the state set Z_x(t_0), N steps, (3.5),
/// (3.8) with Z_u = {0}. Computed by the separation of Theorem 3.6: the homogeneous part
/// (W = {0}) is propagated from [Z_x(t_0); K Z_x(t_0)] keeping gen(Z_x(t_0)) generators, and
/// the disturbance-only part of disturbanceReach is added. Time points are exact with respect
/// to (3.5); time intervals are the over-approximation of Prop. 3.4/3.5 (homogeneous interval
/// set ⊕ disturbance interval set). After each step both parts are projected to x and
/// re-augmented with K (the input is recomputed at every sampling time).
/// Preconditions: steps >= 0, dimensions consistent, finite K.
ReachSequence reachClosedLoop(const SampledModel& model, const Matrix& K, const Zonotope& initial_state,
                              int steps, const DisturbanceReachOptions& options = {});

}  // namespace safeset
