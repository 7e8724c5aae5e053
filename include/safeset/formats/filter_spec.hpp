#pragma once
/// The `filter:` section of a spec (the robust safety filter of Chapter 5; docs/spec.md#filter).
/// The spec's system, disturbance, constraints and feedback describe the *true* DT plant, its
/// W_D, X, U and K (feedback.lqr: dlqr of the identified pair, not the true one):
///
///   filter:
///     training: {samples: 600}          # N uniform samples from X, U, W_D of the true plant
///                                       # (X, U boxes); ignored with --data
///     generators: half_circle:20        # G_fixed of (3.20), jobs/identify_job.hpp's rules
///     max_steps: 50                     # k_x0 search limit (Sec. 5.5)
///     erase_below: 0.05                 # erase G_fixed columns with s* below this
///     initial_state: [-0.7, 1]          # x(t_0), in X
///     initial_input: [-0.2]             # u(t_0), in U
///     desired: uniform                  # ũ(t_k) uniform in U (box), or a sum of sines
///     desired: {sines: [{amplitude: [2], frequency: 0.01}, ..]}   # Σ a sin(π f k), in U
///     steps: 200                        # default closed-loop length T (k = 0 .. T-1)
///     update: {clock: fixed, periods: 1} | {clock: measured}      # Sec. 5.4.4's simulated clock
#include <cstdint>
#include <vector>

#include "safeset/filter/filter_design.hpp"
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
  LinearSystem plant;            ///< the true DT plant (x+ = A x + B u + E w)
  Zonotope disturbance;          ///< the true W_D
  Interval state_box;            ///< X as a box (required: training data and the closed loop)
  Interval input_box;            ///< U
  int training_samples = 0;
  std::string generators;        ///< the G_fixed rule
  FilterDesignOptions design;    ///< max_steps, erase_below (fixed_generators set by the job)
  Vector initial_state, initial_input;
  bool uniform_desired = true;
  std::vector<DesiredSine> sines;
  int steps = 200;
  UpdateOptions update;
  /// ũ(t_k) of the sines (uniform_desired = false).
  [[nodiscard]] Vector desiredAt(int k) const;
};

/// Parses spec.sections["filter"] with the plant of `spec`. InvalidInput naming the field: a
/// missing section, a continuous-time plant, X or U missing or not boxes, no feedback, unknown
/// keys, wrong shapes, x(t_0) ∉ X, u(t_0) ∉ U, sines that leave U for some k in [0, steps],
/// fewer than n_x + n_u + 2 samples, periods < 1.
[[nodiscard]] FilterSpec parseFilterSpec(const ProblemSpec& spec);

/// X or U as a box, if the polytope has the (2.6) form of {lower, upper} (rows ±e_i); empty
/// otherwise.
[[nodiscard]] std::optional<Interval> boxOfPolytope(const HPolytope& p);

}  // namespace safeset
