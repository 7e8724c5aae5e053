#pragma once
/// Internal helpers of the synthesis layer for (2.14) margins of reachable sets against the
/// augmented constraint polytope X × U, without materialising Minkowski sums: the (2.14)
/// slack of Z_1 ⊕ Z_2 is h - support(Z_1) - support(Z_2) row by row (Theorem 3.6 separates
/// the reachable sets into such parts).
#include <algorithm>

#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset::detail {

/// X × U as one polytope of the augmented space (block diagonal).
inline HPolytope stateInputPolytope(const HPolytope& X, const HPolytope& U) {
  Matrix H = Matrix::Zero(X.numHalfspaces() + U.numHalfspaces(), X.dim() + U.dim());
  H.topLeftCorner(X.numHalfspaces(), X.dim()) = X.H();
  H.bottomRightCorner(U.numHalfspaces(), U.dim()) = U.H();
  Vector h(X.numHalfspaces() + U.numHalfspaces());
  h << X.h(), U.h();
  return HPolytope(H, h);
}

/// H c + |H G| 1 (the support of Z in every row), in column blocks: the disturbance parts
/// have thousands of generators, and rows × gen(Z) temporaries cost more in page faults than
/// in flops.
inline Vector rowSupport(const HPolytope& polytope, const Zonotope& z) {
  constexpr Index kBlock = 256;
  const Matrix& H = polytope.H();
  const Matrix& G = z.generators();
  Vector support = H * z.center();
  for (Index first = 0; first < G.cols(); first += kBlock) {
    const Index count = std::min(kBlock, G.cols() - first);
    support += (H * G.middleCols(first, count)).cwiseAbs().rowwise().sum();
  }
  return support;
}

/// rowSupport(polytope, reachTimeIntervalHomogeneous(model, z)) (plus the support of W~ if
/// `with_disturbance`, i.e. of reachTimeInterval) without building the set: with e = e^{Ã dt},
/// F = C ± R, the parts of (2.22b) contribute, row by row,
///   conv_over (2.12):  H ½(I+e) c + |H ½(I-e) c| + |H ½(I+e) G| 1 + |H ½(I-e) G| 1,
///   F ⊗ Z (2.13):      H C c + |H C G| 1 + |H| R (|c| + |G| 1).
/// DT models: the support of z itself (⊕ W~).
inline Vector intervalRowSupport(const SampledModel& model, const HPolytope& polytope, const Zonotope& z,
                                 bool with_disturbance) {
  const Matrix& H = polytope.H();
  Vector support;
  if (!model.continuous()) {
    support = rowSupport(polytope, z);
  } else {
    const Index n = model.naug();
    const Matrix& e = model.exp_A_aug;
    const Matrix plus = H * (0.5 * (Matrix::Identity(n, n) + e));
    const Matrix minus = H * (0.5 * (Matrix::Identity(n, n) - e));
    const Matrix center_map = H * model.F.center();
    const Matrix box_map = H.cwiseAbs() * model.F.radius();
    const Vector& c = z.center();
    const Matrix& G = z.generators();
    Vector abs_sum = c.cwiseAbs();
    support = (plus + center_map) * c + (minus * c).cwiseAbs();
    constexpr Index kBlock = 256;
    for (Index first = 0; first < G.cols(); first += kBlock) {
      const Index count = std::min(kBlock, G.cols() - first);
      const auto block = G.middleCols(first, count);
      support += (plus * block).cwiseAbs().rowwise().sum() + (minus * block).cwiseAbs().rowwise().sum() +
                 (center_map * block).cwiseAbs().rowwise().sum();
      abs_sum += block.cwiseAbs().rowwise().sum();
    }
    support += box_map * abs_sum;
  }
  if (with_disturbance && model.continuous()) support += rowSupport(polytope, model.W_aug);
  return support;
}

}  // namespace safeset::detail
