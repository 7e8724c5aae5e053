#pragma once
/// The `filter:` section of a spec (the robust safety filter of Chapter 5; docs/spec.md#filter).
/// The spec's system, disturbance, constraints and feedback describe the *true* plant, its
/// W, X, U and K (feedback.lqr: dlqr of the identified pair, not the true one). The true plant
/// is one of:
///   - a DT system (system.time: discrete), x+ = A x + B u + E w, w ∈ W (= W_D);
///   - a CT LTI system (system.time: continuous), sampled exactly with u and w held over each
///     period (reach/simulation.hpp heldInputSampling): x+ = A_D x + B_D u + E_D w, w ∈ W;
///   - a named nonlinear CT plant (filter.plant, filter/nonlinear_plant.hpp), ẋ = f(x, u) + E w
///     with u and w held, integrated by dopri5; system (continuous) must then be its
///     linearisation at (0, 0) (checked: the model the identification approximates), E and dt
///     are taken from it.
///
///   filter:
///     plant: {kind: quadrotor_longitudinal_6d, g: 9.81, ..., tolerance: 1e-10}  # optional
///     training: {samples: 600}          # N uniform samples from X, U, W_D of the true plant
///                                       # (X, U boxes); ignored with --data
///     generators: half_circle:20        # G_fixed of (3.20), jobs/identify_job.hpp's rules
///     generator_scaling: unit           # unit | state_box (rows times the half-widths of X)
///     max_steps: 50                     # k_x0 search limit (Sec. 5.5)
///     erase_below: 0.05                 # erase G_fixed columns with s* below this
///     initial_state: [-0.7, 1]          # x(t_0), in X
///     initial_input: [-0.2]             # u(t_0), in U
///     desired: uniform                  # ũ(t_k) uniform in U (box), or a sum of sines
///     desired: {sines: [{amplitude: [2], frequency: 0.01}, ..]}   # Σ a sin(π f k), in U
///     steps: 200                        # default closed-loop length T (k = 0 .. T-1)
///     update: {rule: box, clock: fixed, periods: 1} | {clock: measured}   # Sec. 5.4.4; rule:
///                                       # box (re-solve (3.20), default) | scaled (Fig. 5.8)
#include <cstdint>
#include <vector>

#include "safeset/filter/filter_design.hpp"
#include "safeset/filter/nonlinear_plant.hpp"
#include "safeset/filter/updating_safety_filter.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {

/// One term a sin(π f k) of the desired input.
struct DesiredSine {
  Vector amplitude;  ///< n_u
  double frequency = 0.0;
};

struct FilterSpec {
  /// The true plant as DT x+ = A x + B u + E w (CT LTI: heldInputSampling; unused when
  /// nonlinear_plant is set, except for its dimensions, dt and E (the CT E of ẋ = f + E w)).
  LinearSystem plant;
  std::optional<NonlinearPlant> nonlinear_plant;  ///< filter.plant
  Zonotope disturbance;          ///< the true W (w held over each period)
  Interval state_box;            ///< X as a box (required: training data and the closed loop)
  Interval input_box;            ///< U
  int training_samples = 0;
  std::string generators;        ///< the G_fixed rule
  /// generator_scaling: state_box: row i of G_fixed is multiplied by the half-width of X in x_i,
  /// so that the directions and the cost 1ᵀs of (3.20a) are in units of X (default unit).
  bool generators_in_state_units = false;
  FilterDesignOptions design;    ///< max_steps, erase_below (fixed_generators set by the job)
  Vector initial_state, initial_input;
  bool uniform_desired = true;
  std::vector<DesiredSine> sines;
  int steps = 200;
  UpdateOptions update;
  /// ũ(t_k) of the sines (uniform_desired = false).
  [[nodiscard]] Vector desiredAt(int k) const;
  /// x(t_{k+1}) of the true plant from x(t_k) = x under u(t_k) = u and w(t_k) = w.
  [[nodiscard]] Vector nextState(const Vector& x, const Vector& u, const Vector& w) const;
};

/// Parses spec.sections["filter"] with the plant of `spec`. InvalidInput naming the field: a
/// missing section, a filter.plant whose system is not its linearisation, X or U missing or not boxes, no feedback, unknown
/// keys, wrong shapes, x(t_0) ∉ X, u(t_0) ∉ U, sines that leave U for some k in [0, steps],
/// fewer than n_x + n_u + 2 samples, periods < 1.
[[nodiscard]] FilterSpec parseFilterSpec(const ProblemSpec& spec);

/// X or U as a box, if the polytope has the (2.6) form of {lower, upper} (rows ±e_i); empty
/// otherwise.
[[nodiscard]] std::optional<Interval> boxOfPolytope(const HPolytope& p);

}  // namespace safeset
