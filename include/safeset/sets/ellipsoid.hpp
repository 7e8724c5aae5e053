#pragma once
/// Ellipsoid <c, S>_E = {s : (s - c)^T S^{-1} (s - c) <= 1}, Definition 2.4.
#include "safeset/core/linalg.hpp"

namespace safeset {

class Interval;

class Ellipsoid {
 public:
  Ellipsoid() = default;
  /// Precondition: S symmetric positive definite (throws InvalidInput otherwise).
  Ellipsoid(Vector center, Matrix shape);

  [[nodiscard]] Index dim() const { return center_.size(); }
  [[nodiscard]] const Vector& center() const { return center_; }
  [[nodiscard]] const Matrix& shape() const { return shape_; }
  /// The symmetric positive definite root S^{1/2}.
  [[nodiscard]] Matrix root() const;

  /// M <c, S> = <M c, M S M^T> for M with full row rank.
  [[nodiscard]] Ellipsoid linearMap(const Matrix& m) const;
  [[nodiscard]] bool contains(const Vector& point, double tol = 0.0) const;
  /// max_{s in E} d^T s = d^T c + sqrt(d^T S d).
  [[nodiscard]] double support(const Vector& direction) const;
  /// Smallest box: c ± sqrt(diag S).
  [[nodiscard]] Interval intervalHull() const;
  /// Volume of the ellipsoid (unit-ball volume times sqrt(det S)).
  [[nodiscard]] double volume() const;

 private:
  Vector center_;
  Matrix shape_;
};

}  // namespace safeset
