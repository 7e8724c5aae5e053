#include "safeset/mpc/error_sets.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/LU>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

/// D itself if its generators span R^n, else D ⊕ η <0, diag(r)> with r the radius of D's
/// interval hull (its largest entry where an entry is zero): Alg. 2.1's line 7 needs a
/// full-dimensional disturbance, and an RPI set for a larger disturbance set is RPI for D.
Zonotope fullDimensional(const Zonotope& disturbance, double eta) {
  const Index n = disturbance.dim();
  if (disturbance.numGenerators() >= n && Eigen::FullPivLU<Matrix>(disturbance.generators()).rank() == n)
    return disturbance;
  Vector radius = disturbance.intervalHull().radius();
  const double largest = radius.maxCoeff() > 0.0 ? radius.maxCoeff() : 1.0;
  for (Index i = 0; i < n; ++i)
    if (radius(i) == 0.0) radius(i) = largest;
  return disturbance + Zonotope(Vector::Zero(n), Matrix((eta * radius).asDiagonal()));
}

}  // namespace

std::vector<Zonotope> errorSequence(const LuenbergerObserver& observer, const Zonotope& initial_error, int steps) {
  require(steps >= 0, "error sets: the number of steps must be >= 0");
  require(initial_error.dim() == observer.nx(), "error sets: E(t_0) has dimension " +
                                                    std::to_string(initial_error.dim()) + ", expected n_x = " +
                                                    std::to_string(observer.nx()));
  require(containsPoint(initial_error, Vector::Zero(initial_error.dim())),
          "error sets: E(t_0) must contain the origin (Sec. 4.3.1)");
  std::vector<Zonotope> sets;
  sets.reserve(static_cast<size_t>(steps) + 1);
  sets.push_back(initial_error);
  for (int k = 0; k < steps; ++k)
    sets.push_back(observer.errorDynamics() * sets.back() + observer.errorDisturbance());  // (4.3b)
  return sets;
}

const Zonotope& ErrorSets::at(int k) const {
  require(k >= 0, "error sets: time index must be >= 0");
  return k < static_cast<int>(transient.size()) ? transient[static_cast<size_t>(k)] : bound;
}

ErrorSets computeErrorSets(const LuenbergerObserver& observer, const Zonotope& initial_error, int horizon,
                           const ErrorSetOptions& options) {
  require(horizon >= 0, "error sets: the horizon N must be >= 0");
  ErrorSets out;
  out.transient = errorSequence(observer, initial_error, horizon);
  require(std::isfinite(options.box_enlargement) && options.box_enlargement > 0.0,
          "error sets: box_enlargement must be finite and > 0");
  require(std::isfinite(options.invariant_inflation) && options.invariant_inflation >= 0.0,
          "error sets: invariant_inflation must be finite and >= 0");
  out.rpi = rpiOuterBound(observer.errorDynamics(), fullDimensional(observer.errorDisturbance(), options.box_enlargement),
                          options.rpi);
  out.invariant = (1.0 + options.invariant_inflation) * out.rpi.set;

  ContainmentOptions check = options.containment;
  check.minimize_scaling = false;
  const auto rpiCheck = [&](const Zonotope& set) {
    return containedIn(observer.errorDynamics() * set + observer.errorDisturbance(), set, check);
  };
  if (options.invariant_order > 0.0 &&
      static_cast<double>(out.invariant.numGenerators()) > options.invariant_order * static_cast<double>(out.invariant.dim())) {
    const Zonotope reduced = reduce(out.invariant, options.invariant_order, options.reduction);
    const ZonotopeContainment reduced_check = rpiCheck(reduced);
    if (reduced_check.contained && !reduced_check.within_tolerance) {
      out.invariant = reduced;
      out.reduced = true;
    }
  }
  const ZonotopeContainment rpi_check = rpiCheck(out.invariant);
  if (!rpi_check.contained || rpi_check.within_tolerance)
    throw Error(ErrorCode::NotCertified, "error sets: the RPI condition of E_inf could not be certified by (2.15) "
                                         "(scaling " + std::to_string(rpi_check.scaling) + ", correction bound " +
                                         std::to_string(rpi_check.correction_bound) + ")");

  // (4.20): E_∞ = <0, G>, so (1 + β) E_∞ = <0, (1 + β) G> and with Γ' = Γ / (1 + β) the
  // constraints of (2.15) become G1 = G Γ, −c1 = G γ, |[Γ γ]| 1 <= 1 + β — the LP of the
  // minimal uniform scaling s* (containedIn with minimize_scaling). The centre of E_∞ is the
  // origin, so scaling about the centre (2.15) is scaling about the origin (4.20).
  ContainmentOptions lp = options.containment;
  lp.minimize_scaling = true;
  const ZonotopeContainment scaled = containedIn(out.transient.back(), out.invariant, lp);
  if (!std::isfinite(scaled.scaling))
    throw Error(ErrorCode::NotCertified, "error sets: (4.20) found no scaling of E_inf that contains E(t_N)");
  // A relative margin of 1e-6 for the re-check below (the LP's s* is accurate to ~1e-7, the
  // same reason as ErrorSetOptions::invariant_inflation).
  constexpr double kScalingInflation = 1.0 + 1e-6;
  out.beta = std::max(0.0, scaled.scaling * kScalingInflation - 1.0);
  out.bound = (1.0 + out.beta) * out.invariant;
  const ZonotopeContainment terminal_check = containedIn(out.transient.back(), out.bound, check);
  if (!terminal_check.contained || terminal_check.within_tolerance)
    throw Error(ErrorCode::NotCertified, "error sets: E(t_N) ⊆ (1 + beta*) E_inf could not be certified by (2.15) "
                                         "(beta* = " + std::to_string(out.beta) + ")");
  return out;
}

}  // namespace safeset
