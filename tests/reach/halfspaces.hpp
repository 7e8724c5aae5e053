#pragma once
// Exact point-in-zonotope test for full-dimensional zonotopes in R^1..R^4 (n <= 4) by their half-space
// representation: every facet normal is orthogonal to n-1 generators (generalised cross
// product), so checking d^T (p - c) <= ||G^T d||_1 for the normals of all (n-1)-subsets of the
// generators is necessary and sufficient. Test-only helper (cost grows like C(m, n-1)).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "safeset/core/decompositions.hpp"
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
  /// max over facets of d^T (p - c) / h: the gauge of p - c (<= 1 iff p ∈ Z).
  [[nodiscard]] double gauge(const Vector& p) const {
    const Vector d = p - center_;
    double g = 0.0;
    for (size_t i = 0; i < offsets_.size(); ++i)
      if (offsets_[i] > 0.0) g = std::max(g, normals_[i].dot(d) / offsets_[i]);
    return g;
  }
  [[nodiscard]] size_t size() const { return offsets_.size(); }

 private:
  void enumerate(const Matrix& g, std::vector<Index>& subset, size_t depth, Index first) {
    if (depth == subset.size()) {
      const Vector normal = orthogonalComplement(g, subset);
      double ref = 1.0;
      for (Index j : subset) ref *= g.col(j).norm();
      const double len = normal.norm();
      if (len > 1e-10 * ref && len > 0.0) addNormal(normal / len, g);
      return;
    }
    for (Index j = first; j < g.cols(); ++j) {
      subset[depth] = j;
      enumerate(g, subset, depth + 1, j + 1);
    }
  }
  /// Generalised cross product of the n-1 columns `subset` of g (n = 2, 3, 4).
  static Vector orthogonalComplement(const Matrix& g, const std::vector<Index>& subset) {
    const Index n = g.rows();
    if (n == 2) return Vector{{-g(1, subset[0]), g(0, subset[0])}};
    const Eigen::Vector3d a = g.col(subset[0]).head<3>(), b = g.col(subset[1]).head<3>();
    if (n == 3) return Vector(a.cross(b));
    Eigen::Matrix<double, 4, 3> m;
    for (int k = 0; k < 3; ++k) m.col(k) = g.col(subset[static_cast<size_t>(k)]).head<4>();
    Vector normal(4);
    for (int i = 0; i < 4; ++i) {
      Eigen::Matrix3d minor;
      int r = 0;
      for (int row = 0; row < 4; ++row)
        if (row != i) minor.row(r++) = m.row(row);
      normal(i) = ((i % 2) ? -1.0 : 1.0) * minor.determinant();
    }
    return normal;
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
