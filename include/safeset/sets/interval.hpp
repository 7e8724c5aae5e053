#pragma once
/// Multidimensional interval (axis-aligned box), Definition 2.7.
#include "safeset/core/linalg.hpp"

namespace safeset {

class Zonotope;
class HPolytope;

/// I = [lower, upper] ⊂ R^n. Invariant: lower <= upper elementwise, all entries finite.
class Interval {
 public:
  Interval() = default;
  /// Precondition: same length, finite, lower <= upper (throws InvalidInput otherwise).
  Interval(Vector lower, Vector upper);
  /// The symmetric box [-r, r].
  static Interval symmetric(const Vector& radius);

  [[nodiscard]] Index dim() const { return lower_.size(); }
  [[nodiscard]] const Vector& lower() const { return lower_; }  // (2.3a)
  [[nodiscard]] const Vector& upper() const { return upper_; }  // (2.3b)
  [[nodiscard]] Vector center() const { return 0.5 * (upper_ + lower_); }  // (2.3c)
  [[nodiscard]] Vector radius() const { return 0.5 * (upper_ - lower_); }  // (2.3d)

  [[nodiscard]] bool contains(const Vector& point, double tol = 0.0) const;
  /// Generator representation <center, diag(radius)>, (2.5).
  [[nodiscard]] Zonotope toZonotope() const;
  /// Half-space representation <[I; -I], [upper; -lower]>, (2.6).
  [[nodiscard]] HPolytope toPolytope() const;
  /// Minkowski sum of boxes.
  [[nodiscard]] Interval operator+(const Interval& other) const;
  /// Smallest box containing both.
  [[nodiscard]] Interval hull(const Interval& other) const;

 private:
  Vector lower_;
  Vector upper_;
};

}  // namespace safeset
