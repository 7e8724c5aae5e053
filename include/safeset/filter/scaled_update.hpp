#pragma once
/// The simplified online update of the 6-D/12-D examples (Sec. 5.4.4, Fig. 5.8): instead of
/// re-solving (3.20), the safe set and its controller are restricted to scaled versions of the
/// *initial* design's: with Z_x*(t_0) = <c, G> and Z_u(t_k) = <c_u(t_k), G_u(t_k)>, k < k_{x,0},
///   Z_x(t_0) = <c, G diag(σ)>,  Z_u(t_k) = <c_u(t_k), G_u(t_k) diag(σ)>,  0 <= σ <= 1,
/// i.e. generator j of Z_x and column j of every G_u are scaled by the same σ_j (CH4_CH5.md §5
/// item 18). Then the controllable part of every reachable set (3.5) has its generator j
/// scaled by σ_j and unchanged centres, and the zero terminal constraint (3.20c) still holds;
/// only the disturbance part grows with Ŵ_D. So the constraints (3.20d,e) for the enlarged
/// Ŵ_D are, row i of X × U at step k,
///   H_i c~_k + Σ_j σ_j |H_i G~_{k,j}| <= h_i − δ_{i,k}(Ŵ_D) − β (1 + |h_i|),
/// (δ the support of the disturbance part, β = SynthesisTolerances' constraint backoff), an LP
/// in σ with the cost Σ_j s*_j σ_j (the (3.20a) cost 1ᵀs of the scaled set). docs/numerics.md
/// §11.6 says why the LP and not one scalar σ (whose closed-form ratio test is
/// `ScaledUpdateVariant::Uniform`, kept for the comparison of bench_filter and the tests).
///
/// Like every set, the result is re-certified a posteriori (certifySafeSet) for the enlarged
/// model with the new S_Kx of Alg. 3.1 (Sec. 5.4.4 (1)); nothing of the LP is trusted.
#include "safeset/filter/model_update.hpp"

namespace safeset {

enum class ScaledUpdateVariant {
  PerGenerator,  ///< σ ∈ [0, 1]^p by the LP above (the default)
  Uniform,       ///< σ = min(1, min_i b_i / a_i) (one scalar, closed-form ratio test)
};

/// The update of `initial` (the offline design, E = I) for the box Ŵ_D = boxZonotope(box): Alg.
/// 3.1 for the enlarged model (with options.small and options.recurrent_margin), σ, the scaled
/// set with its certificate, G_P and G_P⁻¹ of the new ÂŴ ⊕ Ŵ. Throws InvalidInput as
/// updateFilterModel, Infeasible if some constraint is violated even by σ = 0 (no scaled safe
/// set exists), what smallStateFeedback throws (no S_Kx), NotCertified if the certificate fails.
[[nodiscard]] FilterModel scaledFilterModel(const FilterModel& initial, const DisturbanceBox& box,
                                            const FilterDesignOptions& options,
                                            ScaledUpdateVariant variant = ScaledUpdateVariant::PerGenerator);

}  // namespace safeset
