#pragma once
/// Repeated parameter-vector queries on one zonotope: (2.1) with J = ||λ||_∞ (docs/numerics.md §4.1) but
/// without the bound |λ| <= 1, i.e. λ* and t* = ||λ*||_∞, the smallest scaling of the
/// generators about the centre whose zonotope contains the point (its gauge). The point lies
/// in <c, G> iff t* <= 1. Used by the controllers of safe sets at every (re)start.
///
/// Three exact paths, cheapest first: a parallelotope (square G, condition < 1e10) has the
/// unique λ = G^{-1}(p - c) (2.2); for n <= 3 the facets a_i^T y <= b_i of <0, G> are built
/// once (sets/vertices.hpp) and t* = max_i a_i^T (p - c) / b_i, with λ_j = t* sign(a^T g_j) on
/// the generators not parallel to the maximising facet and the parallel ones solved for (used
/// only when that reconstruction is exact to 1e-10 relative); otherwise an LP (Clp, dual
/// simplex, tolerance 1e-10). On the LP path every answer t* > 1 is re-decided by the LP with
/// |λ| <= 1 as column bounds (met exactly by the simplex) and |G λ - (p - c)| <= 1e-9 (1 +
/// max(|p|, |c|)): points within that ∞-distance of Z count as inside, with the λ of their
/// nearest point (t* <= 1). This is the runtime's membership tolerance: boundary points of
/// ill-conditioned zonotopes are not rejected for the solver's rounding, and a flat set (a
/// platoon RCI set spans 1e-17 in four directions) accepts states that the plant's rounding
/// moved 1e-16 off its subspace. A flat zonotope (rank r < n, singular values below 1e-12 of the
/// largest count as zero) is fitted in the coordinates of its range by the same paths (facets
/// for r <= 3); the part of p - c outside the range must be within the membership slack.
#include <memory>

#include "safeset/sets/zonotope.hpp"

namespace safeset {

struct ParameterFit {
  bool found = false;    ///< false if p - c is not in the range of G (the point is outside)
  Vector lambda;         ///< λ* with c + G λ* = p (up to 1e-10 relative; the membership slack after a re-decision)
  double scaling = 0.0;  ///< t* = ||λ*||_∞ (+inf if !found)
};

class ZonotopeParameterFitter {
 public:
  /// Precondition: finite centre and generators (InvalidInput otherwise).
  explicit ZonotopeParameterFitter(const Zonotope& z);

  /// Precondition: point.size() == dim (InvalidInput otherwise), finite. Throws SolverFailure
  /// if the LP path fails.
  [[nodiscard]] ParameterFit fit(const Vector& point) const;

  [[nodiscard]] const Zonotope& zonotope() const { return z_; }

 private:
  struct Facets;
  struct Parallelotope;
  struct Flat;
  Zonotope z_;
  std::shared_ptr<const Parallelotope> parallelotope_;  ///< null: not a well-conditioned parallelotope
  std::shared_ptr<const Facets> facets_;                ///< null: no facet path
  std::shared_ptr<const Flat> flat_;                    ///< null: G has full row rank
};

}  // namespace safeset
