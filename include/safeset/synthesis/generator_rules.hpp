#pragma once
/// Fixed generator matrices G_fixed for the generator-scaling methods (3.16), (3.20), (3.22),
/// (3.23) (Subsection 3.5.4): columns are generator directions, the programs scale them.
#include <cstdint>

#include "safeset/core/linalg.hpp"

namespace safeset {

/// `count` unit vectors at angles π i / count, i = 0..count-1, on the upper half of the unit
/// circle (docs/numerics.md §4.3: "10 points uniformly distributed on the upper half unit circle"). 2 × count.
[[nodiscard]] Matrix halfCircleGenerators(Index count);

/// `count` unit vectors of R^n on the half sphere {v : v_1 >= 0} (n = 2: halfCircleGenerators;
/// n >= 3: normalised standard normal samples, sign-flipped into the half sphere, from a
/// std::mt19937_64 seeded with `seed`; the first n columns are the unit vectors e_1..e_n so
/// every axis is spanned). n × count, count >= n.
[[nodiscard]] Matrix halfSphereGenerators(Index n, Index count, std::uint64_t seed = 1);

}  // namespace safeset
