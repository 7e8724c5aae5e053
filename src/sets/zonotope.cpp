#include "safeset/sets/zonotope.hpp"

#include "safeset/core/error.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {

Zonotope::Zonotope(Vector center, Matrix generators)
    : center_(std::move(center)), generators_(std::move(generators)) {
  if (generators_.cols() == 0) generators_.resize(center_.size(), 0);
  require(generators_.rows() == center_.size(),
          "zonotope: generator matrix has " + std::to_string(generators_.rows()) +
              " rows but the center has " + std::to_string(center_.size()) + " entries");
  requireFinite(center_, "zonotope center");
  requireFinite(generators_, "zonotope generators");
}

Zonotope Zonotope::point(const Vector& c) { return Zonotope(c, Matrix(c.size(), 0)); }

Zonotope Zonotope::origin(Index n) { return point(Vector::Zero(n)); }

double Zonotope::order() const {
  return dim() == 0 ? 0.0 : static_cast<double>(numGenerators()) / static_cast<double>(dim());
}

Zonotope operator*(const Matrix& m, const Zonotope& z) {
  require(m.cols() == z.dim(), "linear map: matrix has " + std::to_string(m.cols()) +
                                   " columns but the zonotope has dimension " +
                                   std::to_string(z.dim()));
  return Zonotope(m * z.center_, m * z.generators_);  // (2.10b)
}

Zonotope operator*(double a, const Zonotope& z) {
  return Zonotope(a * z.center_, a * z.generators_);
}

Zonotope Zonotope::operator+(const Zonotope& other) const {
  require(dim() == other.dim(), "Minkowski sum: dimensions " + std::to_string(dim()) + " and " +
                                    std::to_string(other.dim()) + " differ");
  Matrix g(dim(), numGenerators() + other.numGenerators());  // (2.10a)
  g << generators_, other.generators_;
  return Zonotope(center_ + other.center_, std::move(g));
}

Zonotope Zonotope::operator+(const Vector& v) const {
  require(dim() == v.size(), "translation: vector length differs from zonotope dimension");
  return Zonotope(center_ + v, generators_);
}

Zonotope Zonotope::cartesianProduct(const Zonotope& other) const {
  const Index n1 = dim(), n2 = other.dim();
  Vector c(n1 + n2);
  c << center_, other.center_;
  Matrix g = Matrix::Zero(n1 + n2, numGenerators() + other.numGenerators());
  g.topLeftCorner(n1, numGenerators()) = generators_;
  g.bottomRightCorner(n2, other.numGenerators()) = other.generators_;
  return Zonotope(std::move(c), std::move(g));
}

Zonotope Zonotope::stack(const Zonotope& lower) const {
  require(numGenerators() == lower.numGenerators(),
          "stack (2.11): generator counts " + std::to_string(numGenerators()) + " and " +
              std::to_string(lower.numGenerators()) + " differ");
  Vector c(dim() + lower.dim());
  c << center_, lower.center_;
  Matrix g(dim() + lower.dim(), numGenerators());
  g << generators_, lower.generators_;
  return Zonotope(std::move(c), std::move(g));
}

Zonotope Zonotope::project(Index first, Index count) const {
  require(first >= 0 && count >= 0 && first + count <= dim(), "project: row range out of bounds");
  return Zonotope(center_.segment(first, count), generators_.middleRows(first, count));
}

Interval Zonotope::intervalHull() const {
  const Vector r = generators_.cwiseAbs().rowwise().sum();  // (2.7)
  return Interval(center_ - r, center_ + r);
}

double Zonotope::support(const Vector& direction) const {
  require(direction.size() == dim(), "support: direction length differs from dimension");
  return direction.dot(center_) + (generators_.transpose() * direction).cwiseAbs().sum();
}

Zonotope Zonotope::withoutZeroGenerators(double tol) const {
  std::vector<Index> keep;
  for (Index j = 0; j < numGenerators(); ++j)
    if (generators_.col(j).cwiseAbs().maxCoeff() > tol) keep.push_back(j);
  Matrix g(dim(), static_cast<Index>(keep.size()));
  for (Index j = 0; j < g.cols(); ++j) g.col(j) = generators_.col(keep[static_cast<size_t>(j)]);
  return Zonotope(center_, std::move(g));
}

Vector Zonotope::pointAt(const Vector& lambda) const {
  require(lambda.size() == numGenerators(), "pointAt: parameter vector length differs from gen(Z)");
  return center_ + generators_ * lambda;
}

Zonotope convexHullOver(const Zonotope& z1, const Zonotope& z2) {
  require(z1.dim() == z2.dim() && z1.numGenerators() == z2.numGenerators(),
          "conv_over (2.12): zonotopes need equal dimension and generator count");
  const Index m = z1.numGenerators();
  Matrix g(z1.dim(), 2 * m + 1);  // (2.12)
  g << 0.5 * (z1.generators() + z2.generators()), 0.5 * (z1.center() - z2.center()),
      0.5 * (z1.generators() - z2.generators());
  return Zonotope(0.5 * (z1.center() + z2.center()), std::move(g));
}

}  // namespace safeset
