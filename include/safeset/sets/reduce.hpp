#pragma once
/// Zonotope order reduction reduce(Z, order), Section 2.2.3: an enclosing zonotope with at most
/// floor(order · n) generators. Every method returns Z_red ⊇ Z (docs/numerics.md §2).
#include <string>
#include <string_view>

#include "safeset/sets/zonotope.hpp"

namespace safeset {

enum class ReductionMethod {
  /// Girard (2005): keep the generators with the largest ||g||_1 - ||g||_inf, replace the rest
  /// by their interval hull (n axis-aligned generators).
  Girard,
  /// Kopetzki, Schürmann, Althoff (2017): the generators picked by Girard's criterion are boxed
  /// in the orientation U of their principal components, U · interval(U^T Z); for order 1 the
  /// result is a parallelotope (used for Example 2.9).
  Pca,
  /// Combastel (2003): keep the generators with the largest ||g||_2, box the rest.
  Combastel,
  /// The interval hull (2.7) of Z: n axis-aligned generators whatever the order.
  Box,
};

/// Lower-case name: "girard", "pca", "combastel", "box".
[[nodiscard]] const char* toString(ReductionMethod method);
/// Inverse of toString; throws InvalidInput naming the accepted names otherwise.
[[nodiscard]] ReductionMethod parseReductionMethod(std::string_view name);

/// reduce(Z, order): Z_red ⊇ Z with gen(Z_red) <= floor(order · dim(Z)).
/// Precondition: order finite and >= 1 (throws InvalidInput). A zonotope that already has at
/// most floor(order · n) generators is returned unchanged (for every method, also Box).
/// Zero-length generators created by boxing are dropped, so degenerate zonotopes may get fewer
/// than floor(order · n) generators.
[[nodiscard]] Zonotope reduce(const Zonotope& z, double order, ReductionMethod method);

}  // namespace safeset
