#pragma once
/// verifyContainmentWitness (containment.hpp) for many inner sets in one outer set.
#include <memory>

#include "safeset/sets/containment.hpp"

namespace safeset {

/// The rigorous (2.15) witness check of verifyContainmentWitness for many inner sets in one
/// outer set (the safety filter checks every (5.9) answer against Z_x*(t_0)): what depends on
/// the outer set alone — the dimensions where G2 is nonzero, their power-of-two row scaling and
/// the right inverse Y of all of G2 with its rigorous α and norm (one SVD) — is computed once.
/// verify() gives exactly what verifyContainmentWitness(inner, outer, ...) gives (which is this
/// class made for one call). Immutable after construction; copies share the precomputation.
class ContainmentWitnessChecker {
 public:
  explicit ContainmentWitnessChecker(const Zonotope& outer);
  /// As verifyContainmentWitness(inner, outer(), gamma_matrix, gamma_vector).
  [[nodiscard]] ZonotopeContainment verify(const Zonotope& inner, const Matrix& gamma_matrix,
                                           const Vector& gamma_vector) const;
  [[nodiscard]] const Zonotope& outer() const;

 private:
  struct Outer;
  std::shared_ptr<const Outer> outer_;
};

}  // namespace safeset
