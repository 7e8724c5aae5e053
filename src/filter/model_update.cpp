#include "safeset/filter/model_update.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {

DisturbanceBox disturbanceBoxOf(const Zonotope& W) {
  const Interval hull = W.intervalHull();
  return DisturbanceBox{hull.lower(), hull.upper()};
}

Zonotope boxZonotope(const DisturbanceBox& box) {
  require(box.lower.size() == box.upper.size(), "disturbance box: lower and upper differ in size");
  const Index n = box.lower.size();
  const Vector center = 0.5 * (box.lower + box.upper);
  Vector radius(n);
  for (Index i = 0; i < n; ++i) {
    require(box.lower[i] <= box.upper[i], "disturbance box: lower > upper in entry " + std::to_string(i));
    double r = std::max(box.upper[i] - center[i], center[i] - box.lower[i]);
    // Round up until c ± r, as computed, covers both bounds.
    while (center[i] + r < box.upper[i] || center[i] - r > box.lower[i]) r = std::nextafter(r, kInf);
    radius[i] = r;
  }
  return Zonotope(center, radius.asDiagonal().toDenseMatrix());
}

bool boxContains(const DisturbanceBox& box, const Vector& residual, double tolerance) {
  require(residual.size() == box.lower.size(), "disturbance box: the residual has the wrong size");
  const Zonotope z = boxZonotope(box);
  for (Index i = 0; i < residual.size(); ++i) {
    if (!(std::abs(residual[i] - z.center()[i]) <= z.generators()(i, i) * (1.0 + tolerance))) return false;
  }
  return true;
}

bool enlargeBox(DisturbanceBox& box, const Vector& residual) {
  require(residual.size() == box.lower.size() && residual.size() == box.upper.size(),
          "disturbance box: the residual has the wrong size");
  requireFinite(residual, "disturbance box: the residual");
  bool moved = false;
  for (Index i = 0; i < residual.size(); ++i) {  // Sec. 5.4.4: the bound becomes ŵ^{(i)}
    if (residual[i] < box.lower[i]) {
      box.lower[i] = residual[i];
      moved = true;
    }
    if (residual[i] > box.upper[i]) {
      box.upper[i] = residual[i];
      moved = true;
    }
  }
  return moved;
}

FilterModel updateFilterModel(const FilterModel& current, const DisturbanceBox& box, const FilterDesignOptions& options) {
  const LinearSystem& system = current.problem.model.system;
  require(system.E.rows() == system.E.cols() && system.E.isIdentity(0.0),
          "model update: the identified model must have E = I (Sec. 5.4.4 updates the box W_D itself)");
  require(box.lower.size() == system.nx(), "model update: the box has " + std::to_string(box.lower.size()) +
                                               " entries, expected n_x = " + std::to_string(system.nx()));
  FilterModel updated{current.problem, FilterDesign{}};
  updated.problem.model = discretize(system, boxZonotope(box));
  updated.design = redesignSafetyFilter(updated.problem, current.design, options);
  return updated;
}

}  // namespace safeset
