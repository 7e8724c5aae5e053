#pragma once
/// Baselines of Section 2.4 for the DT model (A_D, B_D, W_D = Π_x W~):
///   alg2.1  zonotopic RPI outer approximation of the mRPI set of u = K x (Alg. 2.1),
///   alg2.2  polytopic RCI inner approximation of the MRCI set (Alg. 2.2; polytope operations,
///           exponential in the dimension: supported for n_x + n_u <= 3, InvalidInput beyond).
#include "safeset/core/progress.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

struct RpiOuterOptions {
  double epsilon = 1e-2;     ///< ε of line 5
  int max_iterations = 2000;
  CertifyOptions certify;
  ProgressSink progress;
};

/// Alg. 2.1 on A_D + B_D K and W_D. Result: method "alg2.1", safe_set S_RPI (gen = i gen(W_D)),
/// controller StateFeedback, no correction, after StateFeedback, return_step 1, scaling =
/// 1 / (1 - α), values {"iterations", "alpha", "beta"}. The certificate checks the RPI
/// condition (A_D + B_D K) S ⊕ W_D ⊆ S by (2.15) and R~([0, dt], S) ⊆ X × U by (2.14) (so the
/// set is safe for the sampled-data plant too), NotCertified if either fails.
[[nodiscard]] SafeSetResult rpiOuter(const SafeSetProblem& problem,
                                                  const RpiOuterOptions& options = {});

struct RciInnerOptions {
  double epsilon = 1e-10;
  int max_iterations = 500;
  ProgressSink progress;
};

struct PolytopicRciResult {
  HPolytope safe_set;       ///< S_RCI, irredundant
  int iterations = 0;
  double volume = 0.0;      ///< exact (n_x <= 3)
  /// RCI condition re-checked: every vertex v of S has u ∈ U with A_D v + B_D u ⊕ W_D ⊆ S
  /// (one LP per vertex; exact for polytopes by convexity).
  bool certified = false;
  double seconds = 0.0;
};

/// Alg. 2.2. Throws InvalidInput if n_x + n_u > 3 (its polytope operations stop scaling there).
[[nodiscard]] PolytopicRciResult rciInner(const SafeSetProblem& problem,
                                                       const RciInnerOptions& options = {});

}  // namespace safeset
