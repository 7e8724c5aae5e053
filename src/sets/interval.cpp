#include "safeset/sets/interval.hpp"

#include "safeset/core/error.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

Interval::Interval(Vector lower, Vector upper) : lower_(std::move(lower)), upper_(std::move(upper)) {
  require(lower_.size() == upper_.size(), "interval: lower has " + std::to_string(lower_.size()) +
                                              " entries but upper has " +
                                              std::to_string(upper_.size()));
  requireFinite(lower_, "interval lower bound");
  requireFinite(upper_, "interval upper bound");
  require((lower_.array() <= upper_.array()).all(), "interval: lower bound exceeds upper bound");
}

Interval Interval::symmetric(const Vector& radius) { return Interval(-radius, radius); }

bool Interval::contains(const Vector& point, double tol) const {
  require(point.size() == dim(), "interval contains: point has wrong dimension");
  return ((point.array() >= lower_.array() - tol) && (point.array() <= upper_.array() + tol)).all();
}

Zonotope Interval::toZonotope() const {
  return Zonotope(center(), Matrix(radius().asDiagonal()));  // (2.5)
}

HPolytope Interval::toPolytope() const {
  const Index n = dim();
  Matrix H(2 * n, n);  // (2.6)
  H << Matrix::Identity(n, n), -Matrix::Identity(n, n);
  Vector h(2 * n);
  h << upper_, -lower_;
  return HPolytope(std::move(H), std::move(h));
}

Interval Interval::operator+(const Interval& other) const {
  require(dim() == other.dim(), "interval sum: dimensions differ");
  return Interval(lower_ + other.lower_, upper_ + other.upper_);
}

Interval Interval::hull(const Interval& other) const {
  require(dim() == other.dim(), "interval hull: dimensions differ");
  return Interval(lower_.cwiseMin(other.lower_), upper_.cwiseMax(other.upper_));
}

}  // namespace safeset
