#pragma once
/// Linear time-invariant plant M = (A, B, E, W, CT|DT), Sections 2.3 and 3.2:
///   CT: x'(t) = A x(t) + B u(t) + E w(t),  u piecewise constant over [t_k, t_k + dt)  (2.17)
///   DT: x_{k+1} = A x_k + B u_k + E w_k     (A, B are then already A_D, B_D)
/// The disturbance set W is passed to discretize() and kept in SampledModel (see
/// sampled_model.hpp); this type carries only the matrices and the sampling period.
#include "safeset/core/linalg.hpp"

namespace safeset {

enum class TimeDomain { Continuous, Discrete };

struct LinearSystem {
  TimeDomain time = TimeDomain::Continuous;
  Matrix A;  ///< n_x × n_x
  Matrix B;  ///< n_x × n_u
  Matrix E;  ///< n_x × n_w (identity when the spec omits it)
  double dt = 0.0;  ///< sampling period [s]; for DT models the step length (used for time axes)

  [[nodiscard]] Index nx() const { return A.rows(); }
  [[nodiscard]] Index nu() const { return B.cols(); }
  [[nodiscard]] Index nw() const { return E.cols(); }

  /// Throws InvalidInput naming the field on any shape mismatch, NaN/Inf, or dt <= 0.
  void validate() const;
};

}  // namespace safeset
