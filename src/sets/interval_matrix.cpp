#include "safeset/sets/interval_matrix.hpp"

#include "safeset/core/error.hpp"

namespace safeset {

IntervalMatrix::IntervalMatrix(Matrix lower, Matrix upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  require(lower_.rows() == upper_.rows() && lower_.cols() == upper_.cols(),
          "interval matrix: lower and upper bounds have different shapes");
  requireFinite(lower_, "interval matrix lower bound");
  requireFinite(upper_, "interval matrix upper bound");
  require((lower_.array() <= upper_.array()).all(),
          "interval matrix: lower bound exceeds upper bound");
}

IntervalMatrix IntervalMatrix::point(const Matrix& m) { return IntervalMatrix(m, m); }

IntervalMatrix IntervalMatrix::fromCenterRadius(const Matrix& center, const Matrix& radius) {
  require((radius.array() >= 0).all(), "interval matrix: negative radius");
  return IntervalMatrix(center - radius, center + radius);
}

IntervalMatrix IntervalMatrix::operator+(const IntervalMatrix& other) const {
  require(rows() == other.rows() && cols() == other.cols(), "interval matrix sum: shapes differ");
  return IntervalMatrix(lower_ + other.lower_, upper_ + other.upper_);
}

IntervalMatrix IntervalMatrix::operator*(const Matrix& m) const {
  require(cols() == m.rows(), "interval matrix product: inner dimensions differ");
  // [C ± R] M = C M ± R |M|: exact bounds of the entries of the product.
  const Matrix c = center() * m;
  const Matrix r = radius() * m.cwiseAbs();
  return IntervalMatrix(c - r, c + r);
}

Zonotope multiplyOver(const IntervalMatrix& m, const Zonotope& z) {
  require(m.cols() == z.dim(), "interval matrix times zonotope: matrix has " +
                                   std::to_string(m.cols()) + " columns, zonotope dimension " +
                                   std::to_string(z.dim()));
  const Matrix C = m.center();
  const Matrix R = m.radius();
  // (2.13): |[c G]| 1 summed per row, then weighted by R.
  const Vector absSum = z.center().cwiseAbs() + z.generators().cwiseAbs().rowwise().sum();
  const Vector box = R * absSum;
  Index nonzero = 0;
  for (Index i = 0; i < box.size(); ++i) nonzero += box(i) > 0.0 ? 1 : 0;
  Matrix g(m.rows(), z.numGenerators() + nonzero);
  g.leftCols(z.numGenerators()) = C * z.generators();
  Index col = z.numGenerators();
  for (Index i = 0; i < box.size(); ++i) {
    if (box(i) > 0.0) {
      g.col(col).setZero();
      g(i, col++) = box(i);
    }
  }
  return Zonotope(C * z.center(), std::move(g));
}

}  // namespace safeset
