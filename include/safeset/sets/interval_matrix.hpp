#pragma once
/// Interval matrix [lower, upper] ⊂ R^{n×m}, Definition 2.8, and its product with a zonotope.
#include "safeset/core/linalg.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

class IntervalMatrix {
 public:
  IntervalMatrix() = default;
  /// Precondition: same shape, finite, lower <= upper.
  IntervalMatrix(Matrix lower, Matrix upper);
  /// The degenerate interval matrix [M, M].
  static IntervalMatrix point(const Matrix& m);
  /// center ± radius; precondition radius >= 0.
  static IntervalMatrix fromCenterRadius(const Matrix& center, const Matrix& radius);

  [[nodiscard]] Index rows() const { return lower_.rows(); }
  [[nodiscard]] Index cols() const { return lower_.cols(); }
  [[nodiscard]] const Matrix& lower() const { return lower_; }
  [[nodiscard]] const Matrix& upper() const { return upper_; }
  [[nodiscard]] Matrix center() const { return 0.5 * (upper_ + lower_); }
  [[nodiscard]] Matrix radius() const { return 0.5 * (upper_ - lower_); }

  /// Elementwise interval sum.
  [[nodiscard]] IntervalMatrix operator+(const IntervalMatrix& other) const;
  /// Product with a real matrix on the right, exact in interval arithmetic per entry bound.
  [[nodiscard]] IntervalMatrix operator*(const Matrix& m) const;

 private:
  Matrix lower_;
  Matrix upper_;
};

/// Over-approximative set-based product M ⊗ Z, (2.13):
/// <C c, [C G, diag(R |[c G]| 1)]> with C = center(M), R = radius(M).
/// The box generators with zero length are dropped.
Zonotope multiplyOver(const IntervalMatrix& m, const Zonotope& z);

}  // namespace safeset
