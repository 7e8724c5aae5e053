#pragma once
/// Exact vertex and half-space representations of low-dimensional sets, for plotting and for
/// exact checks in tests. The half-space conversion of a zonotope is combinatorial in its
/// order (Section 2.2.2), so these functions are limited to small problems.
#include <vector>

#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

/// Upper limit on the number of (n-1)-subsets of generators toHPolytope enumerates, and on the
/// number of n-subsets of rows vertices(HPolytope) enumerates.
inline constexpr long long kMaxEnumeratedSubsets = 200000;

/// Vertices of a 2-D zonotope in counter-clockwise order, starting at the vertex c - Σ g with
/// all generators flipped to the upper half plane (the lowest one). O(m log m): generators are
/// sorted by angle, parallel ones merged, and the boundary walked edge by edge. Returns 2 points
/// for a segment and 1 for a point. Precondition: dim(z) == 2.
[[nodiscard]] std::vector<Vector> vertices2d(const Zonotope& z);

/// Exact half-space representation (normalized rows, duplicates removed). Every facet normal is
/// the generalized cross product of n-1 generators; h is the support function. Precondition:
/// the generators span R^n (throws InvalidInput for a lower-dimensional zonotope) and
/// C(gen, n-1) <= kMaxEnumeratedSubsets (throws InvalidInput otherwise).
[[nodiscard]] HPolytope toHPolytope(const Zonotope& z);

/// Vertices of a zonotope in R^2 (vertices2d) or R^3 (vertices of every facet, each facet a
/// 2-D zonotope); throws InvalidInput for other dimensions and for lower-dimensional 3-D
/// zonotopes.
[[nodiscard]] std::vector<Vector> vertices(const Zonotope& z);

/// Vertices of a polytope in R^1, R^2 or R^3 by intersecting every n-subset of rows and keeping
/// the feasible points (tolerance 1e-9 relative to the data), duplicates removed; in R^2 they
/// are sorted counter-clockwise. Returns an empty vector for an empty polytope and throws
/// InvalidInput for an unbounded one (checked by an LP), for other dimensions, and if
/// C(rows, n) > kMaxEnumeratedSubsets.
[[nodiscard]] std::vector<Vector> vertices(const HPolytope& p);

}  // namespace safeset
