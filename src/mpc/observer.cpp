#include "safeset/mpc/observer.hpp"

#include <string>
#include <utility>

#include "safeset/core/error.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/sets/containment.hpp"

namespace safeset {

void OutputModel::validate(Index nx) const {
  require(C_D.rows() > 0 && C_D.cols() > 0, "output model: C_D must be non-empty");
  require(C_D.cols() == nx, "output model: C_D has " + std::to_string(C_D.cols()) + " columns, the state has " +
                                std::to_string(nx) + " components");
  requireFinite(C_D, "output model: C_D");
  require(V_D.dim() == C_D.rows(), "output model: V_D has dimension " + std::to_string(V_D.dim()) + ", C_D has " +
                                       std::to_string(C_D.rows()) + " rows");
  require(containsPoint(V_D, Vector::Zero(V_D.dim())), "output model: V_D must contain the origin (Sec. 4.2)");
}

bool isDetectable(const Matrix& A, const Matrix& C, double tol) {
  require(A.rows() == A.cols() && A.rows() > 0, "isDetectable: A must be square, non-empty");
  require(C.cols() == A.rows(), "isDetectable: C must have as many columns as A");
  return isStabilizable(A.transpose(), C.transpose(), tol);
}

Matrix observerGain(const Matrix& A_D, const Matrix& C_D, const ObserverWeights& weights) {
  require(A_D.rows() == A_D.cols() && A_D.rows() > 0, "observer: A_D must be a non-empty square matrix");
  require(C_D.rows() > 0 && C_D.cols() == A_D.rows(), "observer: C_D must be n_y x n_x with n_y > 0");
  requireFinite(A_D, "observer: A_D");
  requireFinite(C_D, "observer: C_D");
  require(isDetectable(A_D, C_D),
          "observer: (A_D, C_D) is not detectable (PBH test: an eigenvalue |lambda| >= 1 of A_D is unobservable), "
          "no gain L makes A_D - L C_D Schur");
  const Index nx = A_D.rows();
  const Index ny = C_D.rows();
  const Matrix Q = weights.Q.size() == 0 ? Matrix::Identity(nx, nx) : weights.Q;
  const Matrix R = weights.R.size() == 0 ? Matrix::Identity(ny, ny) : weights.R;
  require(Q.rows() == nx && Q.cols() == nx, "observer: weight Q must be n_x x n_x");
  require(R.rows() == ny && R.cols() == ny, "observer: weight R must be n_y x n_y");
  // Duality: u = K x stabilizes x+ = A_Dᵀ x + C_Dᵀ u, so A_Dᵀ + C_Dᵀ K = (A_D − L C_D)ᵀ with L = −Kᵀ.
  return -dlqr(A_D.transpose(), C_D.transpose(), Q, R).transpose();
}

LuenbergerObserver::LuenbergerObserver(const SampledModel& model, OutputModel output, const ObserverWeights& weights)
    : output_(std::move(output)) {
  output_.validate(model.nx());
  L_ = observerGain(model.A_D, output_.C_D, weights);
  initialize(model);
}

LuenbergerObserver::LuenbergerObserver(const SampledModel& model, OutputModel output, Matrix L)
    : output_(std::move(output)), L_(std::move(L)) {
  output_.validate(model.nx());
  require(L_.rows() == model.nx() && L_.cols() == output_.ny(),
          "observer: L must be n_x x n_y (" + std::to_string(model.nx()) + " x " + std::to_string(output_.ny()) +
              "), got " + std::to_string(L_.rows()) + " x " + std::to_string(L_.cols()));
  requireFinite(L_, "observer: L");
  initialize(model);
}

void LuenbergerObserver::initialize(const SampledModel& model) {
  A_D_ = model.A_D;
  B_D_ = model.B_D;
  error_dynamics_ = A_D_ - L_ * output_.C_D;  // (4.3a)
  spectral_radius_ = safeset::spectralRadius(error_dynamics_);
  require(spectral_radius_ < 1.0, "observer: A_D - L C_D is not Schur (spectral radius " +
                                      std::to_string(spectral_radius_) + " >= 1), the estimation error diverges");
  error_disturbance_ = model.W_D() + Matrix(-L_) * output_.V_D;  // W_D ⊕ (−L V_D), (4.3b)
}

Vector LuenbergerObserver::update(const Vector& xhat, const Vector& u, const Vector& y) const {
  require(xhat.size() == nx(), "observer update: xhat must have n_x = " + std::to_string(nx()) + " entries");
  require(u.size() == nu(), "observer update: u must have n_u = " + std::to_string(nu()) + " entries");
  require(y.size() == ny(), "observer update: y must have n_y = " + std::to_string(ny()) + " entries");
  requireFinite(xhat, "observer update: xhat");
  requireFinite(u, "observer update: u");
  requireFinite(y, "observer update: y");
  // Evaluated term by term into one vector: the single fused expression trips GCC's
  // -Wnull-dereference inside Eigen (a false positive, but warnings are errors).
  const Vector innovation = y - output_.C_D * xhat;
  Vector next = A_D_ * xhat;
  next.noalias() += B_D_ * u;
  next.noalias() += L_ * innovation;
  return next;
}

}  // namespace safeset
