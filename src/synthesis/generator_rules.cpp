#include "safeset/synthesis/generator_rules.hpp"

#include <cmath>
#include <numbers>
#include <random>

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

}  // namespace safeset
