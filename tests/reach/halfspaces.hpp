#pragma once
// Exact point-in-zonotope test for full-dimensional zonotopes in R^1..R^4 by their half-space
// representation: every facet normal is orthogonal to n-1 generators (generalised cross
// product), so checking d^T (p - c) <= ||G^T d||_1 for the normals of all (n-1)-subsets of the
// generators is necessary and sufficient. Test-only helper (cost grows like C(m, n-1)).
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "safeset/sets/zonotope.hpp"

namespace safeset::test {

class ZonotopeHalfspaces {
 public:
  explicit ZonotopeHalfspaces(const Zonotope& z) : center_(z.center()) {
    const Zonotope compact = z.withoutZeroGenerators(1e-300);
    const Matrix& g = compact.generators();
    const Index n = z.dim();
    scale_ = 1.0 + center_.cwiseAbs().maxCoeff() + g.cwiseAbs().rowwise().sum().maxCoeff();
    if (n == 1) {
      addNormal(Vector::Ones(1), g);
      return;
    }
    std::vector<Index> subset(static_cast<size_t>(n - 1));
    enumerate(g, subset, 0, 0);
  }

  [[nodiscard]] bool contains(const Vector& p, double rel_tol = 1e-9) const {
    const Vector d = p - center_;
    for (size_t i = 0; i < offsets_.size(); ++i)
      if (normals_[i].dot(d) > offsets_[i] + rel_tol * scale_) return false;
    return true;
  }
  [[nodiscard]] size_t size() const { return offsets_.size(); }

 private:
  void enumerate(const Matrix& g, std::vector<Index>& subset, size_t depth, Index first) {
    if (depth == subset.size()) {
      const Index n = g.rows();
      Matrix m(n, n - 1);
      for (size_t k = 0; k < subset.size(); ++k) m.col(static_cast<Index>(k)) = g.col(subset[k]);
      Vector normal(n);
      for (Index i = 0; i < n; ++i) {
        Matrix minor(n - 1, n - 1);
        Index r = 0;
        for (Index row = 0; row < n; ++row)
          if (row != i) minor.row(r++) = m.row(row);
        normal(i) = ((i % 2) ? -1.0 : 1.0) * minor.determinant();
      }
      const double len = normal.norm();
      const double ref = m.colwise().norm().prod();
      if (len > 1e-10 * ref && len > 0.0) addNormal(normal / len, g);
      return;
    }
    for (Index j = first; j < g.cols(); ++j) {
      subset[depth] = j;
      enumerate(g, subset, depth + 1, j + 1);
    }
  }
  void addNormal(const Vector& d, const Matrix& g) {
    const double h = (g.transpose() * d).cwiseAbs().sum();
    normals_.push_back(d);
    offsets_.push_back(h);
    normals_.push_back(-d);
    offsets_.push_back(h);
  }

  Vector center_;
  double scale_ = 1.0;
  std::vector<Vector> normals_;
  std::vector<double> offsets_;
};

}  // namespace safeset::test
