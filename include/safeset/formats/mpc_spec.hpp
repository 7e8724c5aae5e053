#pragma once
/// The `mpc:` section of a spec (robust output-feedback MPC, Chapter 4; docs/spec.md#mpc):
///
///   mpc:
///     output:
///       C: [[..], ..]                  # C_D, n_y × n_x (4.1)
///       noise: {lower, upper} | {center, generators}   # V_D ⊂ R^{n_y}, must contain 0
///     initial_error: {lower, upper} | {center, generators}  # E(t_0) ⊂ R^{n_x}, must contain 0
///     initial_state: [..]              # x(t_0) of the closed-loop runs (n_x)
///     horizon: 20                      # N >= 2 (Sec. 4.5: 20)
///     observer: {L: [[..]]} | {Q: [[..]], R: [[..]]}   # optional: a gain (checked Schur) or
///                                      # the weights of the dual DARE (default Q = I, R = I)
///     alpha: 0.001                     # α of (4.10)/(4.11), > 0
///     cost: {state: 1, input: 10, terminal: 1}          # J_MPC of Sec. 4.5 (each optional)
///     terminal: {small_epsilon: 0.01, scaled_epsilon: 0.01, error_order: 0}   # ε of Alg. 3.1
///                                      # and 3.3; E reduced to this order for them (0: not)
///     error_sets: {epsilon: 0.01, box_enlargement: 0.1}      # Alg. 2.1's ε, mpc/error_sets.hpp η
///     max_generators: 0                # order reduction of the uncontrollable tubes (0: none)
///     deadline_ms: 150                 # the QP budget per step, > 0 (default: dt)
///
/// The plant, X, U and W are the spec's; K comes from its `feedback:` section (u = K x̂).
#include "safeset/formats/spec.hpp"
#include "safeset/mpc/mpc_controller.hpp"
#include "safeset/mpc/mpc_design.hpp"

namespace safeset {

struct MpcSpec {
  MpcProblem problem;
  MpcDesignOptions design;
  MpcControllerOptions controller;
  Vector initial_state;  ///< x(t_0)
  /// x̂(t_0) of every run (`initial_estimate`, x(t_0) − x̂(t_0) ∈ E(t_0)); empty: each run draws
  /// x̂(t_0) in x(t_0) ⊕ (−E(t_0)).
  Vector initial_estimate;
};

/// Parses spec.sections["mpc"] with the plant of `spec` (discretised, X, U and K by
/// makeSafeSetProblem). Throws InvalidInput naming the field: a missing section, X, U or
/// feedback, unknown keys, wrong shapes, a horizon < 2, alpha or the deadline <= 0, ε <= 0, a
/// V_D or E(t_0) without the origin, an x(t_0) outside X, an x̂(t_0) with x(t_0) − x̂(t_0) ∉ E(t_0). (Detectability and the user L are
/// checked by designMpc.)
[[nodiscard]] MpcSpec parseMpcSpec(const ProblemSpec& spec);

}  // namespace safeset
