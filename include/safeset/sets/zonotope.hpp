#pragma once
/// Zonotope <c, G>_Z = {c + G λ : |λ| <= 1}, Definition 2.6, and its closed operations
/// (Section 2.2.3). Value type; generators are the columns of G.
#include "safeset/core/linalg.hpp"

namespace safeset {

class Interval;

class Zonotope {
 public:
  Zonotope() = default;
  /// Precondition: G.rows() == c.size(), finite entries (throws InvalidInput otherwise).
  Zonotope(Vector center, Matrix generators);
  /// The point {c} (zero generators).
  static Zonotope point(const Vector& c);
  /// The origin {0} in R^n.
  static Zonotope origin(Index n);

  [[nodiscard]] Index dim() const { return center_.size(); }
  [[nodiscard]] Index numGenerators() const { return generators_.cols(); }
  /// order = gen / n (Definition 2.6).
  [[nodiscard]] double order() const;
  [[nodiscard]] const Vector& center() const { return center_; }
  [[nodiscard]] const Matrix& generators() const { return generators_; }

  /// M Z = <M c, M G>, (2.10b). M may change the dimension.
  friend Zonotope operator*(const Matrix& m, const Zonotope& z);
  /// Scalar multiple about the origin.
  friend Zonotope operator*(double a, const Zonotope& z);
  /// Minkowski sum <c1 + c2, [G1 G2]>, (2.10a).
  [[nodiscard]] Zonotope operator+(const Zonotope& other) const;
  /// Translation {v} ⊕ Z.
  [[nodiscard]] Zonotope operator+(const Vector& v) const;
  /// Cartesian product, block-diagonal generators (Section 2.2.3).
  [[nodiscard]] Zonotope cartesianProduct(const Zonotope& other) const;
  /// Stacking (2.11): <[c1; c2], [G1; G2]>; precondition: equal generator counts.
  [[nodiscard]] Zonotope stack(const Zonotope& lower) const;
  /// Rows `first..first+count-1` of c and G (projection onto coordinates, e.g. Π_x, Π_u (2.19)).
  [[nodiscard]] Zonotope project(Index first, Index count) const;
  /// Smallest enclosing box, (2.7).
  [[nodiscard]] Interval intervalHull() const;
  /// Support function max_{s in Z} d^T s = d^T c + ||G^T d||_1.
  [[nodiscard]] double support(const Vector& direction) const;
  /// Same set without zero (|g|_inf <= tol) generators.
  [[nodiscard]] Zonotope withoutZeroGenerators(double tol = 0.0) const;
  /// A point c + G λ for a parameter vector λ (no bound check).
  [[nodiscard]] Vector pointAt(const Vector& lambda) const;

 private:
  Vector center_;
  Matrix generators_;
};

/// Over-approximation of conv(Z1, Z2), (2.12): 0.5 <c1 + c2, [G1 + G2, c1 - c2, G1 - G2]>.
/// Precondition: equal dimensions and generator counts.
Zonotope convexHullOver(const Zonotope& z1, const Zonotope& z2);

}  // namespace safeset
