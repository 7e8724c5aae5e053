#pragma once
/// The online model update of Sec. 5.4.4 (the box variant): Â_D, B̂_D stay fixed and Ŵ_D is the
/// box [W_lo, W_hi]; a sample whose residual ŵ lies outside it moves each violated bound onto
/// ŵ^{(i)} (the minimal enlargement). Then (1) Alg. 3.1 must still find S_Kx, (2) (3.20) is
/// re-solved at the offline k_{x,0} with the kept G_fixed, (3) Z_u^{*,o}(·) (3.21) and G_P,
/// G_P⁻¹ follow (redesignSafetyFilter). The identified Ŵ_D must be a box (method (5.6);
/// UpdatingSafetyFilter checks it, CH4_CH5.md §5 item 16).
#include <string>

#include "safeset/filter/filter_design.hpp"

namespace safeset {

/// [lower, upper] ⊂ R^{n_w}, lower <= upper.
struct DisturbanceBox {
  Vector lower;
  Vector upper;
};

/// The interval hull of W (W itself if W is a box).
[[nodiscard]] DisturbanceBox disturbanceBoxOf(const Zonotope& W);

/// <c, diag(r)> with c = (lower + upper)/2 and r rounded up so that c ± r covers [lower, upper]
/// in floating point. Zero-width directions keep a zero generator column.
[[nodiscard]] Zonotope boxZonotope(const DisturbanceBox& box);

/// Whether ŵ = residual conforms: |ŵ_i − c_i| <= r_i (1 + tolerance) for every i (the test of
/// SafetyFilter's conformance check for a box Ŵ_D: ||λ||_∞ <= 1 + tolerance).
[[nodiscard]] bool boxContains(const DisturbanceBox& box, const Vector& residual, double tolerance);

/// Sec. 5.4.4: every bound that ŵ = residual violates is set equal to ŵ^{(i)}. Returns whether a
/// bound moved. InvalidInput on a size mismatch or a non-finite residual.
bool enlargeBox(DisturbanceBox& box, const Vector& residual);

/// A model with its filter design.
struct FilterModel {
  SafeSetProblem problem;
  FilterDesign design;
};

/// Sec. 5.4.4 for the enlarged box: `current` with Ŵ_D = boxZonotope(box) (E = I is required of
/// the identified model) and redesignSafetyFilter. Throws what redesignSafetyFilter throws
/// (NotCertified / Infeasible: no safe set for the enlarged model), InvalidInput if E ≠ I or the
/// box has the wrong size.
[[nodiscard]] FilterModel updateFilterModel(const FilterModel& current, const DisturbanceBox& box,
                                            const FilterDesignOptions& options);

}  // namespace safeset
