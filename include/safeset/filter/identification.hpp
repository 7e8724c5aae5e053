#pragma once
/// Set-membership identification of a conformant DT model (Sec. 5.3, Def. 5.1): from training
/// data {x(t_k), u(t_k), x(t_{k+1})}, k = 1..N, find (Â_D, B̂_D, Ŵ_D) with
///   x(t_{k+1}) - Â_D x(t_k) - B̂_D u(t_k) ∈ Ŵ_D   for every k            (5.3)
/// and Ŵ_D of small volume (5.4). Four methods:
/// - Box (5.6), Prop. 5.3: Ŵ_D a box. The LP splits into one Chebyshev (L∞) regression per
///   state row (docs/numerics.md §11.1), each solved by opt/'s LP.
/// - Parallelotope (5.5), Prop. 5.2: Ŵ_D = <G⁻¹c, G⁻¹> with G symmetric positive definite,
///   maximising log det G by opt/'s max-det interior point method.
/// - Zonotope (5.7), Prop. 5.4: Ŵ_D = <c, G_fixed diag(λ_max)> with given directions G_fixed;
///   J_M = Σ_j ‖g_j‖₂ λ_max,j (so that G_fixed = I gives (5.6), as the thesis notes).
/// - LeastSquares: the baseline of Fig. 5.4, least squares for (A, B) and then the (5.5)
///   parallelotope of the residuals with (A, B) fixed ("linear least-squares system
///   identification with subsequent parallelotopic volume minimization").
///
/// Every result is re-checked a posteriori (ConformanceCheck): the residual of each sample is
/// recomputed from the final (Â_D, B̂_D) and must lie in Ŵ_D within `conformance_tolerance`.
/// For box, parallelotope and least squares, Ŵ_D is first re-fitted to those residuals (its
/// generator directions kept, centre and lengths set to the exact extremes), so the solver's
/// tolerance decides only the estimate of (A, B), never whether a sample is inside.
#include <optional>
#include <string>
#include <string_view>

#include "safeset/opt/solution.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset {

/// Training data, one sample per column: x and x_next are n_x × N, u is n_u × N.
struct TransitionData {
  Matrix x;
  Matrix u;
  Matrix x_next;
  [[nodiscard]] Index nx() const { return x.rows(); }
  [[nodiscard]] Index nu() const { return u.rows(); }
  [[nodiscard]] Index numSamples() const { return x.cols(); }
};

enum class IdentificationMethod { Box, Parallelotope, Zonotope, LeastSquares };

/// "box", "parallelotope", "zonotope", "lls".
[[nodiscard]] const char* toString(IdentificationMethod method);
/// Inverse of toString; InvalidInput naming the accepted names otherwise.
[[nodiscard]] IdentificationMethod identificationMethodFromString(std::string_view name);
/// The thesis reference: "(5.6)", "(5.5)", "(5.7)", "LLS + (5.5)".
[[nodiscard]] const char* reference(IdentificationMethod method);

/// Accepted by checkConformance: a sample is inside Ŵ_D if the smallest (2.1) parameter
/// vector of its residual has |λ|∞ <= 1 + tolerance (sets/parameter_fit.hpp, which also
/// counts points within 1e-9 (1 + |r|∞) of a general zonotope as inside).
inline constexpr double kConformanceTolerance = 1e-9;

struct IdentificationOptions {
  IdentificationMethod method = IdentificationMethod::Box;
  /// Zonotope only: G_fixed, n_x × p, p >= n_x, full row rank, nonzero columns.
  Matrix generators;
  /// Zonotope only, optional: X of (5.7d); the result then reports s_X* (the smallest s_X
  /// with Ŵ_D ⊆ s_X X, by (2.14)). The cost J_M does not depend on s_X, so (5.7c, d) never
  /// restrict the model and s_X* is computed in closed form after the LP.
  std::optional<HPolytope> state_constraints;
  double conformance_tolerance = kConformanceTolerance;
};

/// The a-posteriori check of (5.3) over all N samples.
struct ConformanceCheck {
  Index samples = 0;
  /// max_k of the sample's parameter norm |λ_k|∞ (1 = on the boundary of Ŵ_D).
  double max_parameter_norm = 0.0;
  Index worst_sample = 0;            ///< 0-based column of the largest parameter norm
  double tolerance = kConformanceTolerance;
  /// 1 - max_parameter_norm: >= 0 means every sample is inside, >= -tolerance is accepted.
  [[nodiscard]] double margin() const { return 1.0 - max_parameter_norm; }
  [[nodiscard]] bool holds() const {
    return max_parameter_norm <= 1.0 + tolerance;
  }
};

struct IdentifiedModel {
  IdentificationMethod method = IdentificationMethod::Box;
  Matrix A_D;          ///< Â_D, n_x × n_x
  Matrix B_D;          ///< B̂_D, n_x × n_u
  Zonotope W;          ///< Ŵ_D ⊂ R^{n_x} (enters as E = I)
  ConformanceCheck conformance;
  /// Zonotope with state_constraints: s_X* of (5.7d); otherwise empty.
  std::optional<double> state_scaling;
  /// Volume of Ŵ_D for box and parallelotopes (|det G|·2^n_x); empty for general zonotopes.
  std::optional<double> volume;
  SolveInfo solve;     ///< the solver's diagnostics (box: summed over the n_x regressions)
  double seconds = 0.0;  ///< wall clock of identifyModel, checks included
};

/// Identifies a conformant model. Throws Error(InvalidInput) on bad data: dimensions that do
/// not match, fewer than n_x + n_u + 2 samples, NaN/Inf, or regressors [x; u; 1] of rank
/// < n_x + n_u + 1 (too little excitation to determine Â_D, B̂_D); on bad zonotope
/// generators. Error(Infeasible) if the parallelotope has no bounded optimum (the residuals
/// span fewer than n_x dimensions, e.g. noise-free data: use Box), Error(SolverFailure) if a
/// solver fails, Error(NotCertified) if the a-posteriori check fails.
[[nodiscard]] IdentifiedModel identifyModel(const TransitionData& data, const IdentificationOptions& options);

/// s_X* of (5.7c, d): the smallest s >= 0 with W ⊆ s X, by (2.14). InvalidInput if the
/// dimensions differ or 0 is not in the interior of X (some h_i <= 0).
[[nodiscard]] double stateScaling(const Zonotope& W, const HPolytope& X);

/// Residuals r_k = x_next_k - A x_k - B u_k, n_x × N.
[[nodiscard]] Matrix identificationResiduals(const TransitionData& data, const Matrix& A, const Matrix& B);

/// Checks (5.3) for the model (A, B, W) on `data` with sets/parameter_fit.hpp: closed form (2.2)
/// for parallelotopes, facets for n_x <= 3, otherwise one membership LP (2.1) per sample.
[[nodiscard]] ConformanceCheck checkConformance(const TransitionData& data, const Matrix& A, const Matrix& B,
                                                const Zonotope& W, double tolerance = kConformanceTolerance);

/// Validates shapes, finiteness, sample count and excitation (the InvalidInput cases of
/// identifyModel).
void requireIdentifiableData(const TransitionData& data);

}  // namespace safeset
