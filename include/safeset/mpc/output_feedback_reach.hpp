#pragma once
/// Output-feedback reachable sets (4.6)/(4.7) under the controller (4.5) with G_u = 0 (the
/// online MPC optimizes only the centres c_u(t_i|t_k), Sec. 4.4.1), separated by Prop. 4.2 into
///   uncontrollable part  R~^M(t_i, {0}, {0}, E(·)) per start index k (a zonotope, offline), and
///   controllable part    R~^{(A,B,{0},CT)}(t_i, {x̂(t_k)}, <c_u(·|t_k), 0>, {0}) (a point, linear in
///                        p = [x̂(t_k); c_u(t_0|t_k); ...; c_u(t_{N-1}|t_k)]).
/// Time points add exactly; time intervals are enclosed by
///   R~([t_i, t_{i+1})) ⊆ R_over^hom([0, dt), a_i) ⊕ R_over([0, dt), R~_unc(t_i))         (4.7)
/// with a_i the controllable point at t_i (Prop. 4.2 and Props. 3.4/3.5: conv_over and F ⊗ are
/// applied to each part separately).
///
/// The controllable time-interval part is not a point. (2.22b) of a point a is (affine_reach.hpp)
///   conv_over(a, e a) ⊕ F ⊗ a = < P_c a, [ S a, diag(R_F |a|) ] >,
///   P_c = ½(I + e) + C_F,  S = ½(I − e),  F = C_F ± R_F,
/// which is linear in a except for the box R_F |a|. It is bounded offline: the online problem
/// also imposes |a_i| <= r, r = max(|lower|, |upper|) of the interval hulls of X and U, and the
/// box is replaced by the larger constant box diag(R_F r) (enlarging a box generator only
/// enlarges the set, so the enclosure stays sound for every a_i that satisfies |a_i| <= r). The
/// rows |a_i| <= r cut off no plan for which the exact (4.13d, e) hold: a_i lies in the time-point
/// set R~(t_i) ⊆ X × U (the uncontrollable part contains 0), so |a_i| <= r anyway. The price is
/// |h_j|^T R_F (r − |a_i|) per face, R_F = O(dt^2 ||Ã||^2) (numerics.md §1.4); the alternative,
/// epigraph variables s >= ±a_i, would be exact but adds n~ variables and 2 n~ rows per step to
/// the online QP. See docs/numerics.md §10.2.
#include <vector>

#include "safeset/mpc/error_sets.hpp"
#include "safeset/reach/reachable_set.hpp"

namespace safeset {

/// R~^M(t_i, {0}, {0}, E(·)) for one start index k (augmented, n~ rows):
///   time_point[0] = [E(t_k); {0}]                                                     (4.6a)
///   time_point[i] ⊇ {[x(t_i); K x̂(t_i)]} of the uncontrollable part               (4.6b, c)
///   time_interval[i] = R_over([0, dt), time_point[i])                                  (4.7)
/// The thesis' (4.6c) adds −K E(t_{k+i}) to the input rows as an independent term (u = K x̂ =
/// K x − K ξ), which forgets that ξ = x − x̂ is part of x. We propagate the joint zonotope of
/// q = [x; ξ] instead: x' = [A_D B_D] [x; K (x − ξ)] + w_D, ξ' = (A_D − L C_D) ξ + w_D − L v_D
/// (2.23a and (4.3a) with the same w_D ∈ W_D, a new v_D ∈ V_D per step), q(t_0) = [ξ; ξ],
/// ξ ∈ E(t_k) (x̂ = 0 in this part). Without reduction its projections are subsets of the sets
/// of (4.6) (the error rows are E(t_{k+i}) of (4.3b) exactly), so every guarantee of the thesis holds with
/// them, and they are much smaller where x − x̂ is large but mostly unmeasured (the platoon's
/// accelerations, docs/numerics.md §10.2, §10.7). `estimate[i]` is x̂(t_i) = x − ξ of the same
/// part; column j of estimate[i] and of time_point[i] belong to the same generator of q (so
/// x̂ and [x; u] are jointly enclosed; the terminal constraint of a set of estimates uses it).
struct UncontrollableTube {
  int start = 0;                         ///< k
  std::vector<Zonotope> time_point;      ///< i = 0..steps
  std::vector<Zonotope> time_interval;   ///< i = 0..steps−1
  std::vector<Zonotope> estimate;        ///< i = 0..steps: x̂(t_i) of the uncontrollable part (n_x rows)
};

/// The tube of (4.6)/(4.7) for start index k and `steps` steps, with the observer (L, C_D,
/// V_D) of the design and E(t_k) = errors.at(k). The joint zonotope q is reduced to
/// max(options.max_generators, 2 n_x) generators as `options` says (sound: encloses). Throws
/// InvalidInput if K is not n_u × n_x or non-finite, the observer is not one of `model`, the
/// error sets do not have dimension n_x, start < 0, steps < 0, or options.estimation_error is
/// given (the tube tracks x − x̂ itself).
[[nodiscard]] UncontrollableTube uncontrollableReach(const SampledModel& model, const Matrix& K,
                                                     const LuenbergerObserver& observer, const ErrorSets& errors,
                                                     int start, int steps,
                                                     const DisturbanceReachOptions& options = {});

/// The controllable points a_i = [x̄(t_i); ū(t_i)] as linear maps of
/// p = [x̂(t_k); c_u(t_0|t_k); ...; c_u(t_{N−1}|t_k)] (n_x + N n_u entries):
///   a_0 = [x̂; K x̂ + c_u(t_0)],  x̄(t_{i+1}) = [A_D B_D] a_i,  a_{i+1} = [x̄; K x̄ + c_u(t_{i+1})]
/// i.e. (4.6) with W = {0}, E = {0}, G_u = 0 (the undisturbed prediction x̄ of J_MPC, Sec. 4.5).
/// The maps do not depend on k.
struct ControllableMaps {
  int horizon = 0;                 ///< N
  std::vector<Matrix> time_point;  ///< a_i = time_point[i] p, i = 0..N−1 (n~ × dim p)
  Matrix terminal_state;           ///< x̄(t_N) = terminal_state p (n_x × dim p)
  /// (2.22b) of a point a (see the top of this file): centre P_c a, one generator S a and the box
  /// diag(box_weights |a|); for DT models P_c = I, S = 0, box_weights = 0.
  Matrix interval_center;          ///< P_c (n~ × n~)
  Matrix interval_segment;         ///< S (n~ × n~)
  Matrix interval_box_weights;     ///< R_F (n~ × n~), >= 0

  [[nodiscard]] Index numParameters() const { return terminal_state.cols(); }
};

/// Throws InvalidInput on a bad K or horizon < 1.
[[nodiscard]] ControllableMaps controllableMaps(const SampledModel& model, const Matrix& K, int horizon);

/// The enclosure (4.7) of the controllable interval part for |a| <= bound: <P_c a, [S a,
/// diag(R_F bound)]> (see the top of this file). Precondition: bound >= |a| (not checked here;
/// the online rows impose it).
[[nodiscard]] Zonotope controllableTimeInterval(const ControllableMaps& maps, const Vector& point,
                                                const Vector& bound);

}  // namespace safeset
