#pragma once
/// The offline design of the robust output-feedback dual-mode MPC of Chapter 4 (Sec. 4.4.4,
/// "Offline (once)" of CH4_CH5.md §1.9) as one value: everything the online controller of
/// Alg. 4.1 needs, computed by designMpc. The terminal set is the simplified one of Sec. 4.5.2
/// (output-feedback Alg. 3.1 + 3.3, mode 2 is u = K x̂) or the (3.22) set of the platoon
/// (Sec. 4.5.1; a set of estimates with a correction sequence in mode 2, mpc/terminal_set.hpp).
#include <vector>

#include "safeset/mpc/error_sets.hpp"
#include "safeset/mpc/observer.hpp"
#include "safeset/mpc/output_feedback_reach.hpp"
#include "safeset/mpc/terminal_set.hpp"
#include "safeset/mpc/tightened_constraints.hpp"

namespace safeset {

/// The plant and the design choices of Sec. 4.5.
struct MpcProblem {
  SampledModel model;           ///< (A_D, B_D, W~, F) of the CT plant (2.26)–(2.28)
  OutputModel output;           ///< C_D and V_D ∋ 0 (4.1)
  Zonotope initial_error;       ///< E(t_0) ∋ 0
  HPolytope state_constraints;  ///< X ∋ 0
  HPolytope input_constraints;  ///< U ∋ 0
  Matrix K;                     ///< n_u × n_x, A_D + B_D K Schur (u = K x̂ + c_u, (4.5))
  int horizon = 20;             ///< N (Sec. 4.5: 20)
  /// A user observer gain (n_x × n_y); empty: the dual DARE of mpc/observer.hpp with `weights`.
  Matrix L;
  ObserverWeights weights;
};

struct MpcDesignOptions {
  ErrorSetOptions errors;                 ///< E_∞ (Alg. 2.1, ε = 0.01) and β* (4.20)
  OutputFeedbackTerminalOptions terminal; ///< Alg. 3.1 + 3.3 (ε of Sec. 4.5: 0.01 / 0.1)
  DisturbanceReachOptions reach;          ///< order reduction of the uncontrollable tubes
  LpOptions lp;                           ///< the Γ* LPs (4.16)
};

/// The uncontrollable part of (4.10) for one start index: centre and radius (row sums of |G|)
/// of Π_x R~_unc(t_i), i = 0..N, so that with the controllable x̄(t_i)
///   d_x(t_i) = α + max_j (|x̄_j(t_i) + center_j(t_i)| + radius_j(t_i))            (4.10), (2.8g)
struct UncontrollableRadii {
  std::vector<Vector> center;
  std::vector<Vector> radius;
};

struct MpcDesign {
  SampledModel model;
  OutputModel output;
  Matrix K;
  Matrix L;                               ///< the observer gain (designed or the user's, checked)
  int horizon = 0;                        ///< N
  ErrorSets errors;                       ///< E(t_0..t_N), E_∞, β*, (1 + β*) E_∞
  OutputFeedbackTerminal terminal;        ///< Z*(t_N) = terminal.set() (Alg. 3.3 or (3.22))
  ControllableMaps maps;                  ///< a_i, x̄(t_N) as maps of p = [x̂; c_u(·)]
  /// Prop. 4.5 rows, k = 0..N; k = N is valid for every k >= N (its tube uses (1 + β*) E_∞
  /// from t_0 on, docs/numerics.md §10.5); the same for the next two members.
  TightenedConstraints constraints;
  TerminalConstraint terminal_constraint; ///< Γ*_k and the (4.19b) boxes, k = 0..N
  std::vector<UncontrollableRadii> radii; ///< (4.10) per start index k = 0..N

  /// The observer of this design (L as stored).
  [[nodiscard]] LuenbergerObserver observer() const { return LuenbergerObserver(model, output, L); }
};

/// Builds the design. Throws safeset::Error:
///  InvalidInput  shapes, NaN/Inf, horizon < 1, X or U or V_D or E(t_0) without the origin,
///                an undetectable (A_D, C_D), a user L with ρ(A_D − L C_D) >= 1, a K that is not
///                stabilizing (from the layers below, each naming the field);
///  Infeasible    X × U tightened by an uncontrollable interval part is empty for some (k, i),
///                or the uncontrollable part at t_{k+N} does not fit into Z*(t_N) ((4.16));
///  NotCertified  E_∞, β* or the terminal set could not be certified;
///  SolverFailure an LP back-end failed.
[[nodiscard]] MpcDesign designMpc(const MpcProblem& problem, const MpcDesignOptions& options = {});

}  // namespace safeset
