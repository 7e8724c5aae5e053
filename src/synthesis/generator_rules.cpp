#include "safeset/synthesis/generator_rules.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "safeset/core/error.hpp"

namespace safeset {

Matrix halfCircleGenerators(Index count) {
  require(count >= 1, "half-circle generators: count must be >= 1");
  Matrix g(2, count);
  for (Index i = 0; i < count; ++i) {
    const double angle = std::numbers::pi * static_cast<double>(i) / static_cast<double>(count);
    g(0, i) = std::cos(angle);
    g(1, i) = std::sin(angle);
  }
  return g;
}

Matrix halfSphereGenerators(Index n, Index count, std::uint64_t seed) {
  require(n >= 1, "half-sphere generators: dimension must be >= 1");
  require(count >= n, "half-sphere generators: count must be >= the dimension");
  if (n == 2) return halfCircleGenerators(count);
  Matrix g = Matrix::Zero(n, count);
  g.leftCols(n).setIdentity();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Index j = n; j < count; ++j) {
    Vector v(n);
    double norm = 0.0;
    // A standard normal vector has a uniformly distributed direction; redraw the (measure
    // zero) tiny ones so the normalisation stays accurate.
    while (norm < 1e-8) {
      for (Index i = 0; i < n; ++i) v(i) = normal(rng);
      norm = v.norm();
    }
    v /= norm;
    if (v(0) < 0.0) v = -v;  // -v spans the same generator direction
    g.col(j) = v;
  }
  return g;
}

Matrix coupledPairGenerators(Index n, const std::vector<std::pair<Index, Index>>& pairs, Index per_pair) {
  require(n >= 1, "coupled-pair generators: dimension must be >= 1");
  require(per_pair >= 2, "coupled-pair generators: per_pair must be >= 2");
  const Matrix circle = halfCircleGenerators(per_pair);
  std::vector<Index> off_axis;  // the axes are the unit vectors, taken once
  for (Index i = 1; i < per_pair; ++i) {
    if (2 * i != per_pair) off_axis.push_back(i);
  }
  Matrix g = Matrix::Zero(n, n + static_cast<Index>(pairs.size() * off_axis.size()));
  g.leftCols(n).setIdentity();
  Index col = n;
  for (const auto& [a, b] : pairs) {
    require(a >= 0 && a < n && b >= 0 && b < n && a != b,
            "coupled-pair generators: the pair (" + std::to_string(a + 1) + ", " + std::to_string(b + 1) +
                ") must be two different states in 1.." + std::to_string(n));
    for (const Index i : off_axis) {
      g(a, col) = circle(0, i);
      g(b, col) = circle(1, i);
      ++col;
    }
  }
  return g;
}

}  // namespace safeset
