#pragma once
/// The offline-separated constraints of the online MPC problem (4.13) (Sec. 4.4.4), as linear
/// rows in p = [x̂(t_k); c_u(t_0|t_k); ...; c_u(t_{N−1}|t_k)] (mpc/output_feedback_reach.hpp):
///
/// State and input constraints (4.13d, e) by Prop. 4.5: for each start index k ∈ {0..N} and
/// step i ∈ {0..N−1} the controllable interval part must lie in X × U tightened by the
/// uncontrollable interval part Z3 = R~_unc([t_i, t_{i+1})) of start k,
///   <H, h − (H c3 + |H G3| 1)>_P  (exact, (2.14); reach/affine_reach.hpp tightenByDisturbance),
/// and further by the offline box |H| R_F r of the controllable part (|a_i| <= r imposed as rows;
/// output_feedback_reach.hpp). The segment generator S a_i is exact through both ends:
///   H (P_c ± S) a_i <= h − (H c3 + |H G3| 1) − |H| R_F r,   −r <= a_i <= r.
/// The coefficient rows do not depend on k (only the right-hand sides do).
///
/// Terminal constraint (4.13c) by Prop. 4.4: with Γ*_{k+N} from the LP (4.16)/(4.18)
///   min ||Γ||_∞  s.t.  G_{R,k} = G_{Z*} Γ,  |Γ| 1 <= 1   (G_{R,k} = Π_x R~_unc(t_N) of start k)
/// every γ with (4.19a) c_{Z*} − (c_{R,k} + x̄(t_N)) = G_{Z*} γ and (4.19b) |γ_j| <= 1 − Σ_l |Γ*_jl|
/// gives Π_x R~(t_N) = {x̄(t_N)} ⊕ <c_{R,k}, G_{R,k}> ⊆ Z*. Γ* is repaired and bounded
/// rigorously (sets/containment.hpp verifyContainmentWitness); the box subtracts the bound of
/// the exact correction, so (4.19) with these numbers is a proof for an exact γ.
#include <vector>

#include "safeset/mpc/output_feedback_reach.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/sets/hpolytope.hpp"

namespace safeset {

/// Rows A_i p <= b_{k,i} for i = 0..N−1.
struct TightenedConstraints {
  int horizon = 0;
  /// r: the bound of |a_i| (the largest |lower|, |upper| of the box enclosures of X and U).
  Vector center_bound;
  /// coefficients[i]: the rows over p, in the order [H (P_c + S) M_i; H (P_c − S) M_i; M_i; −M_i]
  /// with H = blkdiag(H_X, H_U) and a_i = M_i p (2 faces(X × U) + 2 n~ rows).
  std::vector<Matrix> coefficients;
  /// upper[k][i]: the right-hand sides for start k ∈ {0..N} (same row order).
  std::vector<std::vector<Vector>> upper;
  /// Largest violation max(A_i p − b_{k,i}) (<= 0: feasible). Precondition: k, i in range.
  [[nodiscard]] double violation(int k, int i, const Vector& parameters) const;
};

/// The coefficient rows and r of every step (`upper` left empty): they depend only on the maps,
/// X and U (used by tightenConstraints and to rebuild a saved design). Throws InvalidInput on
/// dimension mismatches or an unbounded/empty X or U.
[[nodiscard]] TightenedConstraints tightenedRows(const ControllableMaps& maps, const HPolytope& X,
                                                 const HPolytope& U);

/// Throws InvalidInput on dimension mismatches, a tube list that is not k = 0..N with N steps
/// each, or an unbounded/empty X or U (InvalidInput of HPolytope::boxEnclosure).
[[nodiscard]] TightenedConstraints tightenConstraints(const ControllableMaps& maps,
                                                      const std::vector<UncontrollableTube>& tubes,
                                                      const HPolytope& X, const HPolytope& U);

/// (4.16)/(4.19) for every start index k.
struct TerminalConstraint {
  Zonotope terminal_set;                      ///< Z*(t_N) (used for every t_{k+N}, Sec. 4.4.4)
  std::vector<Vector> uncontrollable_center;  ///< c_{R,k}, k = 0..N
  std::vector<Matrix> gamma;                  ///< Γ*_k (repaired), gen(Z*) × gen(G_{R,k})
  /// |γ_j| <= gamma_bound[k](j) = 1 − Σ_l |Γ*_jl| − (correction bound), rounded down, >= 0.
  std::vector<Vector> gamma_bound;
  std::vector<double> gamma_norm;             ///< ||Γ*_k||_∞ (the LP's cost, upper bound)
};

/// Throws InvalidInput on dimension mismatches or an empty tube list; Infeasible if for some k
/// the uncontrollable part does not fit into Z* ((4.16) infeasible, or its witness does not
/// certify with a nonnegative box); SolverFailure if the LP fails.
[[nodiscard]] TerminalConstraint terminalConstraint(const std::vector<UncontrollableTube>& tubes,
                                                    const Zonotope& terminal_set, const LpOptions& lp = {});

}  // namespace safeset
