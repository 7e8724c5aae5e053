#pragma once
/// Polytope in half-space representation <H, h>_P = {s : H s <= h}, Definition 2.5.
#include <optional>

#include "safeset/core/linalg.hpp"

namespace safeset {

class Interval;

class HPolytope {
 public:
  HPolytope() = default;
  /// Precondition: H.rows() == h.size(), H.cols() >= 1, finite entries.
  HPolytope(Matrix H, Vector h);

  [[nodiscard]] Index dim() const { return H_.cols(); }
  [[nodiscard]] Index numHalfspaces() const { return H_.rows(); }
  [[nodiscard]] const Matrix& H() const { return H_; }
  [[nodiscard]] const Vector& h() const { return h_; }

  [[nodiscard]] bool contains(const Vector& point, double tol = 0.0) const;
  /// {s} ⊕ P = <H, h + H s>.
  [[nodiscard]] HPolytope translate(const Vector& s) const;
  /// scalePolytope(P, α, s) = <H, α (h - H s) + H s>, Section 2.2.3. Precondition α > 0.
  [[nodiscard]] HPolytope scaled(double alpha, const Vector& s) const;
  /// M P = <H M^{-1}, h> for invertible square M (throws InvalidInput if singular).
  [[nodiscard]] HPolytope linearMap(const Matrix& m) const;
  /// Intersection: rows of both.
  [[nodiscard]] HPolytope intersect(const HPolytope& other) const;
  /// The same polytope with each row scaled to unit Euclidean norm (zero rows kept as is).
  [[nodiscard]] HPolytope normalized() const;

  /// Smallest enclosing box by 2n LPs (Section 2.2.2). Throws InvalidInput if P is empty or
  /// unbounded.
  [[nodiscard]] Interval boxEnclosure() const;
  /// Chebyshev centre and radius, (2.9), by one LP. Throws InvalidInput if P is empty or
  /// unbounded; the radius is 0 for lower-dimensional polytopes.
  struct Ball {
    Vector center;
    double radius = 0.0;
  };
  [[nodiscard]] Ball chebyshevBall() const;
  /// True if {s : H s <= h} has no point (by an LP).
  [[nodiscard]] bool isEmpty() const;
  /// True if the recession cone {d : H d <= 0} is {0} (by one LP: the rows of H positively
  /// span R^n); for a nonempty P this means P is bounded.
  [[nodiscard]] bool hasBoundedRecessionCone() const;

 private:
  Matrix H_;
  Vector h_;
};

}  // namespace safeset
