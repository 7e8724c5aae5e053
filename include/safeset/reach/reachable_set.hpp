#pragma once
/// Reachable sets of the augmented sampled-data system (2.22) and of closed loops under the
/// simplified state feedback u = K x(t_k) (3.13). All sets are augmented ([x; u] ∈ R^{n~});
/// project with Zonotope::project(0, n_x) (Π_x) or project(n_x, n_u) (Π_u), (2.19).
#include <vector>

#include "safeset/reach/sampled_model.hpp"

namespace safeset {

/// R(dt, Z~0) = e^{Ã dt} Z~0 ⊕ W~, (2.22a).
Zonotope reachTimePoint(const SampledModel& model, const Zonotope& augmented_initial);
/// R([0, dt], Z~0) = conv_over(Z~0, e^{Ã dt} Z~0) ⊕ F ⊗ Z~0 ⊕ W~, (2.22b).
/// For DT models constraints hold at sampling times only, so this returns Z~0 itself.
Zonotope reachTimeInterval(const SampledModel& model, const Zonotope& augmented_initial);

/// The augmented set [Z_x; K Z_x] of states and inputs u = K x, (3.5a) with zero correction.
Zonotope augmentWithFeedback(const Zonotope& state_set, const Matrix& K);

struct ReachSequence {
  /// time_point[k] = R~_Kx(t_k) for k = 0..N (augmented).
  std::vector<Zonotope> time_point;
  /// time_interval[k] = R~_Kx([t_k, t_{k+1})) for k = 0..N-1 (augmented), (3.8).
  std::vector<Zonotope> time_interval;
};

/// Closed-loop reachable sets under u = K x(t_k) from the state set Z_x(t_0), N steps, (3.5),
/// (3.8) with Z_u = {0}. Computed by the separation of Theorem 3.6: the homogeneous part is
/// propagated without W and the disturbance-only part R~(t_k, {0}, {0}) is added, so the
/// generator count of each set is gen(Z_x) + (terms of the disturbance part).
ReachSequence reachClosedLoop(const SampledModel& model, const Matrix& K, const Zonotope& initial_state,
                              int steps);

}  // namespace safeset
