#pragma once
/// Fixed generator matrices G_fixed for the generator-scaling methods (3.16), (3.20), (3.22),
/// (3.23) (Subsection 3.5.4): columns are generator directions, the programs scale them.
#include <cstdint>
#include <utility>
#include <vector>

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

/// The unit vectors e_1..e_n, then for each coupled state pair (a, b) (0-based, a != b) the
/// directions cos θ e_a + sin θ e_b of halfCircleGenerators(per_pair) other than the two axes
/// (θ = π i / per_pair, i = 1..per_pair-1, θ != π/2): G_fixed "from the sparsity of the system
/// matrix" (Sec. 5.5.3/5.5.4 after [143]; CH4_CH5.md §5 item 4), a pair being two states that
/// the dynamics couple. n × (n + Σ (per_pair − 1 − [per_pair even])). InvalidInput on an index
/// out of range, a = b, or per_pair < 2.
[[nodiscard]] Matrix coupledPairGenerators(Index n, const std::vector<std::pair<Index, Index>>& pairs, Index per_pair);

}  // namespace safeset
