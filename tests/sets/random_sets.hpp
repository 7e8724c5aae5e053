#pragma once
// Seeded random sets for the property tests of the sets layer.
#include <random>

#include "safeset/sets/zonotope.hpp"

namespace safeset::test {

inline Matrix randomMatrix(std::mt19937& rng, Index rows, Index cols, double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  Matrix m(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
  return m;
}

inline Vector randomVector(std::mt19937& rng, Index n, double scale = 1.0) {
  return randomMatrix(rng, n, 1, scale).col(0);
}

inline Zonotope randomZonotope(std::mt19937& rng, Index n, Index m, double scale = 1.0) {
  return Zonotope(randomVector(rng, n, scale), randomMatrix(rng, n, m, scale));
}

/// Uniform λ in [-1, 1]^m.
inline Vector randomLambda(std::mt19937& rng, Index m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector l(m);
  for (Index j = 0; j < m; ++j) l(j) = u(rng);
  return l;
}

/// Unit direction, uniformly distributed on the sphere.
inline Vector randomDirection(std::mt19937& rng, Index n) {
  Vector d = randomVector(rng, n);
  return d / d.norm();
}

}  // namespace safeset::test
