#pragma once
/// Output model (4.1) and the Luenberger observer in predictor form of Sec. 4.3.1:
///   y_D(t_k) = C_D x(t_k) + v_D(t_k),  v_D(t_k) ∈ V_D = <c_VD, G_VD>_Z ∋ 0             (4.1)
///   x̂(t_{k+1}) = A_D x̂(t_k) + B_D u(t_k) + L (y_D(t_k) − C_D x̂(t_k))
/// so the estimation error ξ = x − x̂ obeys (4.3a)
///   ξ(t_{k+1}) = (A_D − L C_D) ξ(t_k) + w_D(t_k) − L v_D(t_k),  w_D ∈ W_D = Π_x W~ (2.28).
/// In predictor form x̂(t_{k+1}) is known at t_k, so K x̂(t_{k+1}) needs no computation time.
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

/// (4.1): C_D (n_y × n_x) and the measurement-noise set V_D ⊂ R^{n_y}, which must contain 0
/// (Sec. 4.2's assumption).
struct OutputModel {
  Matrix C_D;
  Zonotope V_D;

  [[nodiscard]] Index ny() const { return C_D.rows(); }
  /// Throws InvalidInput on an empty or non-finite C_D, C_D.cols() != nx, dim(V_D) != n_y, or a
  /// V_D without the origin (checked by the LP (2.1), sets/containment.hpp containsPoint).
  void validate(Index nx) const;
};

/// Detectability of (A, C) by the PBH test on the eigenvalues |λ| >= 1, through the duality
/// (A, C) detectable ⇔ (Aᵀ, Cᵀ) stabilizable (reach/lqr.hpp isStabilizable).
[[nodiscard]] bool isDetectable(const Matrix& A, const Matrix& C, double tol = 1e-9);

/// Weights of the observer DARE on the dual pair (A_Dᵀ, C_Dᵀ). Empty matrices mean the
/// defaults Q = I_{n_x}, R = I_{n_y}: L is then the steady-state Kalman predictor gain for unit
/// process and measurement noise covariances, a scale-free choice that needs no tuning and
/// always gives a Schur A_D − L C_D for a detectable pair (Q = I has no unobservable mode).
/// Scale Q up (R down) for a faster, more noise-sensitive observer.
struct ObserverWeights {
  Matrix Q;  ///< n_x × n_x, symmetric PSD
  Matrix R;  ///< n_y × n_y, symmetric PD
};

/// L = −Kᵀ with K = dlqr(A_Dᵀ, C_Dᵀ, Q, R): A_Dᵀ + C_Dᵀ K Schur ⇔ A_D − L C_D Schur.
/// Throws InvalidInput if (A_D, C_D) is not detectable (naming the test), on shape mismatches
/// or NaN/Inf, or invalid weights; SolverFailure if the Riccati solve fails.
[[nodiscard]] Matrix observerGain(const Matrix& A_D, const Matrix& C_D, const ObserverWeights& weights = {});

/// The observer of Sec. 4.3.1 for a sampled model (A_D, B_D, W_D) and an output model.
class LuenbergerObserver {
 public:
  /// Designs L by observerGain. Throws as observerGain and OutputModel::validate.
  LuenbergerObserver(const SampledModel& model, OutputModel output, const ObserverWeights& weights = {});
  /// A user-given gain L (n_x × n_y). Throws InvalidInput on a shape mismatch, NaN/Inf, or
  /// ρ(A_D − L C_D) >= 1 (the error dynamics (4.3a) would not converge).
  LuenbergerObserver(const SampledModel& model, OutputModel output, Matrix L);

  [[nodiscard]] Index nx() const { return A_D_.rows(); }
  [[nodiscard]] Index nu() const { return B_D_.cols(); }
  [[nodiscard]] Index ny() const { return output_.ny(); }
  [[nodiscard]] const Matrix& A_D() const { return A_D_; }
  [[nodiscard]] const Matrix& B_D() const { return B_D_; }
  [[nodiscard]] const Matrix& L() const { return L_; }
  [[nodiscard]] const OutputModel& output() const { return output_; }
  /// A_D − L C_D of (4.3a).
  [[nodiscard]] const Matrix& errorDynamics() const { return error_dynamics_; }
  /// W_D ⊕ (−L V_D), the disturbance of (4.3a)/(4.3b).
  [[nodiscard]] const Zonotope& errorDisturbance() const { return error_disturbance_; }
  /// ρ(A_D − L C_D) < 1.
  [[nodiscard]] double spectralRadius() const { return spectral_radius_; }

  /// x̂(t_{k+1}) = A_D x̂ + B_D u + L (y − C_D x̂). Throws InvalidInput on wrong sizes or NaN/Inf.
  [[nodiscard]] Vector update(const Vector& xhat, const Vector& u, const Vector& y) const;

 private:
  void initialize(const SampledModel& model);

  Matrix A_D_;
  Matrix B_D_;
  OutputModel output_;
  Matrix L_;
  Matrix error_dynamics_;
  Zonotope error_disturbance_;
  double spectral_radius_ = 0.0;
};

}  // namespace safeset
