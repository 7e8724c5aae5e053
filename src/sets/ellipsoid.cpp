#include "safeset/sets/ellipsoid.hpp"

#include <cmath>
#include <numbers>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {

Ellipsoid::Ellipsoid(Vector center, Matrix shape) : center_(std::move(center)), shape_(std::move(shape)) {
  require(shape_.rows() == shape_.cols(), "ellipsoid: shape matrix is not square");
  require(shape_.rows() == center_.size(), "ellipsoid: shape matrix has " +
                                               std::to_string(shape_.rows()) +
                                               " rows but the center has " +
                                               std::to_string(center_.size()) + " entries");
  require(center_.size() >= 1, "ellipsoid: dimension must be at least 1");
  requireFinite(center_, "ellipsoid center");
  requireFinite(shape_, "ellipsoid shape matrix");
  const double scale = shape_.cwiseAbs().maxCoeff();
  // Symmetric up to rounding (a product M S M^T is symmetric only up to ~1e-16 relative); the
  // stored matrix is the symmetric part so that later factorizations see exact symmetry.
  require((shape_ - shape_.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * scale,
          "ellipsoid: shape matrix is not symmetric");
  shape_ = 0.5 * (shape_ + shape_.transpose()).eval();
  Eigen::LLT<Matrix> llt(shape_);
  require(llt.info() == Eigen::Success && scale > 0.0,
          "ellipsoid: shape matrix is not positive definite");
}

Matrix Ellipsoid::root() const {
  // S = V diag(μ) V^T  =>  S^{1/2} = V diag(sqrt μ) V^T (Definition 2.4).
  Eigen::SelfAdjointEigenSolver<Matrix> eig(shape_);
  const Vector sqrtMu = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * sqrtMu.asDiagonal() * eig.eigenvectors().transpose();
}

Ellipsoid Ellipsoid::linearMap(const Matrix& m) const {
  require(m.cols() == dim(), "ellipsoid linear map: matrix has " + std::to_string(m.cols()) +
                                 " columns but the ellipsoid has dimension " +
                                 std::to_string(dim()));
  requireFinite(m, "ellipsoid linear map matrix");
  // The constructor rejects M S M^T that is not positive definite, i.e. M without full row rank.
  try {
    return Ellipsoid(m * center_, m * shape_ * m.transpose());
  } catch (const Error&) {
    throw Error(ErrorCode::InvalidInput,
                "ellipsoid linear map: matrix does not have full row rank");
  }
}

bool Ellipsoid::contains(const Vector& point, double tol) const {
  require(point.size() == dim(), "ellipsoid contains: point has wrong dimension");
  const Vector d = point - center_;
  const double q = d.dot(shape_.llt().solve(d));
  return q <= 1.0 + tol;
}

double Ellipsoid::support(const Vector& direction) const {
  require(direction.size() == dim(), "ellipsoid support: direction has wrong dimension");
  return direction.dot(center_) + std::sqrt(std::max(0.0, direction.dot(shape_ * direction)));
}

Interval Ellipsoid::intervalHull() const {
  const Vector r = shape_.diagonal().cwiseMax(0.0).cwiseSqrt();
  return Interval(center_ - r, center_ + r);
}

double Ellipsoid::volume() const {
  // vol = π^{n/2} / Γ(n/2 + 1) · sqrt(det S), evaluated in logs to avoid overflow.
  const double n = static_cast<double>(dim());
  const Eigen::LLT<Matrix> llt(shape_);
  const double logDetS = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  return std::exp(0.5 * n * std::log(std::numbers::pi) - std::lgamma(0.5 * n + 1.0) +
                  0.5 * logDetS);
}

}  // namespace safeset
