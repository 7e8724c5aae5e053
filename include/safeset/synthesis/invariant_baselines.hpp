#pragma once
/// Baselines of Section 2.4 for the DT model (A_D, B_D, W_D = Π_x W~):
///   alg2.1  zonotopic RPI outer approximation of the mRPI set of u = K x (Alg. 2.1),
///   alg2.2  polytopic RCI inner approximation of the MRCI set (Alg. 2.2; polytope operations,
///           exponential in the dimension: supported for n_x + n_u <= 3, InvalidInput beyond).
#include "safeset/core/progress.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

struct RpiBoundOptions {
  double epsilon = 1e-2;     ///< ε of line 5
  int max_iterations = 2000;
  /// For line 7 when the centred disturbance generators are not square invertible.
  ContainmentOptions containment;
  ProgressSink progress;
};

struct RpiOuterBound {
  /// S_RPI = scaling · ⊕_{j<i} A^j W (line 11), centre 0; RPI: A S ⊕ W ⊆ S.
  Zonotope set;
  double scaling = 1.0;  ///< 1/(1 - α), enlarged by 1e-9 (relative) for a positive margin
  int iterations = 0;    ///< i at termination
  double alpha = 0.0;    ///< α of line 7
  double beta = 0.0;     ///< β of line 9
};

/// Alg. 2.1 for x+ = A x + w, w ∈ W: the one implementation, used by rpiOuter (A = A_D + B_D K,
/// W = W_D) and by the estimation-error dynamics of Sec. 4.3.1 (mpc/error_sets.hpp). A centre
/// c ≠ 0 of W is enclosed by one more generator ([G c], since c + G λ = [G c] [λ; 1]), so the
/// result is RPI for W. Throws InvalidInput on a non-square, non-finite or non-Schur A, a
/// dimension mismatch, invalid options, or a W that is not full-dimensional after centring
/// (line 7 needs it); NotCertified if max_iterations is reached. The RPI condition is not
/// re-checked here (callers certify it with their own sets).
[[nodiscard]] RpiOuterBound rpiOuterBound(const Matrix& dynamics, const Zonotope& disturbance,
                                          const RpiBoundOptions& options = {});

struct RpiOuterOptions {
  double epsilon = 1e-2;     ///< ε of line 5
  int max_iterations = 2000;
  CertifyOptions certify;
  ProgressSink progress;
};

/// Alg. 2.1 (rpiOuterBound) on A_D + B_D K and W_D. Result: method "alg2.1", safe_set S_RPI (gen = i gen(W_D)),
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
