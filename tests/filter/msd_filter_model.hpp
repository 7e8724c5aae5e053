// The 2-D mass-spring-damper of Sec. 5.5.1 as a filter model for the update tests: the true
// (A, B) with Ŵ_D = [-0.01, 0.01]^2, X, U and K of the example, the design options of the
// tests (20 directions on the upper half circle, k_x0 <= 15) and the initial design, built once.
#pragma once

#include <memory>

#include "safeset/filter/updating_safety_filter.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/generator_rules.hpp"

namespace safeset::test {

inline constexpr double kMsdModelW = 0.01;

inline const Matrix& msdPlantA() {
  static const Matrix A{{1.0, 0.1}, {-0.3, 0.8}};
  return A;
}

inline const Matrix& msdPlantB() {
  static const Matrix B{{0.0}, {0.1}};
  return B;
}

inline FilterDesignOptions msdDesignOptions() {
  FilterDesignOptions options;
  options.fixed_generators = halfCircleGenerators(20);
  options.max_steps = 15;
  return options;
}

inline const FilterModel& msdInitialModel() {
  static const std::unique_ptr<FilterModel> model = [] {
    const Interval X(Vector{{-1.0, -0.4}}, Vector{{1.0, 1.0}});
    const Interval U(Vector{{-2.5}}, Vector{{2.5}});
    const LinearSystem system{TimeDomain::Discrete, msdPlantA(), msdPlantB(), Matrix::Identity(2, 2), 0.1};
    auto out = std::make_unique<FilterModel>();
    out->problem =
        SafeSetProblem{discretize(system, Interval::symmetric(Vector::Constant(2, kMsdModelW)).toZonotope()),
                       X.toPolytope(), U.toPolytope(), Matrix{{-4.12, -5.32}}, Zonotope()};
    out->design = designSafetyFilter(out->problem, msdDesignOptions());
    return out;
  }();
  return *model;
}

}  // namespace safeset::test
