#include "safeset/mpc/error_sets.hpp"

#include <cmath>
#include <string>

#include "safeset/core/error.hpp"

namespace safeset {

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
  out.rpi = rpiOuterBound(observer.errorDynamics(), observer.errorDisturbance(), options.rpi);
  out.invariant = out.rpi.set;

  ContainmentOptions check = options.containment;
  check.minimize_scaling = false;
  const Zonotope image = observer.errorDynamics() * out.invariant + observer.errorDisturbance();
  const ZonotopeContainment rpi_check = containedIn(image, out.invariant, check);
  if (!rpi_check.contained || rpi_check.within_tolerance)
    throw Error(ErrorCode::NotCertified, "error sets: the RPI condition of E_inf could not be certified by (2.15)");

  // (4.20): E_∞ = <0, G>, so (1 + β) E_∞ = <0, (1 + β) G> and with Γ' = Γ / (1 + β) the
  // constraints of (2.15) become G1 = G Γ, −c1 = G γ, |[Γ γ]| 1 <= 1 + β — the LP of the
  // minimal uniform scaling s* (containedIn with minimize_scaling). The centre of E_∞ is the
  // origin, so scaling about the centre (2.15) is scaling about the origin (4.20).
  ContainmentOptions lp = options.containment;
  lp.minimize_scaling = true;
  const ZonotopeContainment scaled = containedIn(out.transient.back(), out.invariant, lp);
  if (!std::isfinite(scaled.scaling))
    throw Error(ErrorCode::NotCertified, "error sets: (4.20) found no scaling of E_inf that contains E(t_N)");
  constexpr double kScalingInflation = 1.0 + 1e-9;  // a margin for the re-check below
  out.beta = scaled.scaling <= 1.0 ? 0.0 : scaled.scaling * kScalingInflation - 1.0;
  out.bound = (1.0 + out.beta) * out.invariant;
  const ZonotopeContainment terminal_check = containedIn(out.transient.back(), out.bound, check);
  if (!terminal_check.contained || terminal_check.within_tolerance)
    throw Error(ErrorCode::NotCertified, "error sets: E(t_N) ⊆ (1 + beta*) E_inf could not be certified by (2.15) "
                                         "(beta* = " + std::to_string(out.beta) + ")");
  return out;
}

}  // namespace safeset
