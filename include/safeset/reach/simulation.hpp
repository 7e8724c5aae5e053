#pragma once
/// Exact simulation of the true plant (not of its set-based enclosure) for Monte-Carlo tests
/// and `safeset simulate`.
///   CT: between sampling times the input is held (2.17) and every sampling period is split
///       into `substeps` sub-steps of length h = dt / substeps with a constant disturbance on
///       each; one sub-step is exact: with e^{[[A, B, E], [0, 0, 0], [0, 0, 0]] h} =
///       [[e^{A h}, Γ_B, Γ_E], [0, I, 0], [0, 0, I]] it is x+ = e^{A h} x + Γ_B u + Γ_E w.
///   DT: x_{k+1} = A x_k + B u_k + E w_k (substeps is ignored).
/// Disturbances are w = c + G λ with λ drawn per DisturbanceProfile; deterministic for a
/// given seed (std::mt19937_64), no shared state (thread-safe).
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "safeset/reach/linear_system.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

enum class DisturbanceProfile {
  /// λ uniform in [-1, 1]^m, drawn anew on every sub-step (CT) or step (DT).
  RandomUniform,
  /// λ a random vertex of [-1, 1]^m; at each sub-step a new vertex is drawn with probability
  /// SimulationOptions::switch_probability (piecewise constant bang-bang disturbance).
  BangBang,
  /// One λ uniform in [-1, 1]^m held over the whole trajectory.
  Constant,
};

struct SimulationOptions {
  int steps = 10;        ///< number of sampling periods N
  int substeps = 10;     ///< sub-steps per sampling period (CT only), >= 1
  DisturbanceProfile disturbance = DisturbanceProfile::RandomUniform;
  double switch_probability = 0.2;  ///< BangBang only, in [0, 1]
  std::uint64_t seed = 1;
};

/// Input at sampling step k for the measured state x(t_k); must return n_u finite entries.
using Controller = std::function<Vector(Index k, const Vector& x)>;

struct Trajectory {
  std::vector<Vector> states;         ///< x(t_k), k = 0..N
  std::vector<Vector> inputs;         ///< u(t_k), k = 0..N-1 (held over [t_k, t_{k+1}))
  /// CT: x(t_k + j h) for k = 0..N-1, j = 0..substeps-1, followed by x(t_N)
  /// (N·substeps + 1 entries; substates[k·substeps] == states[k]). DT: equal to `states`.
  std::vector<Vector> substates;
  /// The disturbance applied on each sub-step (CT) or step (DT), in order.
  std::vector<Vector> disturbances;
  int substeps = 1;                   ///< sub-steps per period actually used (1 for DT)
};

/// The exact sampled plant of a CT system over one interval h with the input and the
/// disturbance both held constant over it: x(t + h) = A_h x(t) + B_h u + E_h w from
/// e^{[[A, B, E], [0, 0, 0], [0, 0, 0]] h} = [[A_h, B_h, E_h], [0, I, 0], [0, 0, I]]
/// (a DT system, dt = h). InvalidInput if `system` is not continuous-time, h <= 0 or the
/// exponential overflows.
[[nodiscard]] LinearSystem heldInputSampling(const LinearSystem& system, double h);

/// Simulates the plant from x0 under `controller`. Throws InvalidInput on inconsistent
/// dimensions (W must have dimension E.cols()), non-finite x0 or controller output, or invalid
/// options.
Trajectory simulate(const LinearSystem& system, const Zonotope& disturbance, const Vector& x0,
                    const Controller& controller, const SimulationOptions& options);

/// Same with the state feedback u = K x(t_k). (A separate name: an Eigen expression such as
/// Matrix::Zero(m, n) is itself callable and would make an overload of simulate ambiguous.)
Trajectory simulateStateFeedback(const LinearSystem& system, const Zonotope& disturbance, const Vector& x0,
                    const Matrix& K, const SimulationOptions& options);

/// Relative tolerance of the constraint checks of simulated runs (`safeset simulate`,
/// `safeset mpc`): row i of H x <= h counts as violated when h_i - H_i x < -1e-9 (1 + |h_i|).
inline constexpr double kSimulationConstraintTolerance = 1e-9;

/// min_i (h_i - H_i x) and whether some row is violated beyond kSimulationConstraintTolerance.
struct RowTest {
  double margin = std::numeric_limits<double>::infinity();
  bool violated = false;
};
[[nodiscard]] RowTest testRows(const HPolytope& p, const Vector& x);

}  // namespace safeset
