#pragma once
/// Test-only application of a DisturbanceFeedback controller with `after == Restart`
/// (safe_set_result.hpp semantics) to the true plant, for Monte-Carlo checks of the synthesis
/// results independent of control/ (which has its own runtime).
#include <cstdint>
#include <random>
#include <vector>

#include "safeset/reach/simulation.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset::test {

struct MonteCarloCount {
  int state_violations = 0;   ///< substates outside X (slack 1e-12)
  int input_violations = 0;   ///< inputs outside U (slack 1e-12)
  int missed_returns = 0;     ///< restart states outside the safe set
  int restarts = 0;
};

/// Runs `runs` trajectories of `steps` sampling periods from random points of the safe set
/// under (3.10): λ_{x,0} by (2.1) with the ∞-norm cost at every restart (every return_step
/// steps), λ_{w,i} from x(t_{i+1}) - A_D x(t_i) - B_D u(t_i) ∈ Π_x W~ (2.24).
inline MonteCarloCount runDisturbanceFeedback(const SafeSetProblem& problem, const SafeSetResult& result, int runs,
                                              int steps, DisturbanceProfile profile) {
  const SampledModel& model = problem.model;
  const Index nx = model.nx();
  const Zonotope w_x = result.disturbance_set.project(0, nx);
  const int period = result.return_step;
  MonteCarloCount count;
  for (int run = 0; run < runs; ++run) {
    Vector lambda_x;
    std::vector<Vector> lambda_w;
    Vector last_x, last_u;
    const Controller controller = [&](Index k, const Vector& x) -> Vector {
      if (k > 0) lambda_w.push_back(parameterVector(w_x, x - model.A_D * last_x - model.B_D * last_u));
      const int j = static_cast<int>(k % period);
      if (j == 0) {
        ++count.restarts;
        if (!containsPoint(result.safe_set, x)) {
          ++count.missed_returns;
          lambda_x = Vector::Zero(result.safe_set.numGenerators());
        } else {
          lambda_x = parameterVector(result.safe_set, x);
        }
        lambda_w.clear();
      }
      const Zonotope& correction = result.controller.correction[static_cast<size_t>(j)];
      Vector lambda(correction.numGenerators());
      lambda.head(lambda_x.size()) = lambda_x;
      Index offset = lambda_x.size();
      for (const Vector& l : lambda_w) {
        lambda.segment(offset, l.size()) = l;
        offset += l.size();
      }
      const Vector u = correction.pointAt(lambda);
      if (!problem.input_constraints.contains(u, 1e-12)) ++count.input_violations;
      last_x = x;
      last_u = u;
      return u;
    };
    // A random start in the safe set: c + G λ with λ uniform in [-1, 1]^m.
    std::mt19937_64 rng(1000 + static_cast<std::uint64_t>(run));
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Vector lambda0(result.safe_set.numGenerators());
    for (Index i = 0; i < lambda0.size(); ++i) lambda0(i) = unit(rng);
    SimulationOptions options;
    options.steps = steps;
    options.disturbance = profile;
    options.seed = 7 + static_cast<std::uint64_t>(run);
    const Trajectory t =
        simulate(model.system, model.disturbance, result.safe_set.pointAt(lambda0), controller, options);
    for (const Vector& x : t.substates)
      if (!problem.state_constraints.contains(x, 1e-12)) ++count.state_violations;
  }
  return count;
}

}  // namespace safeset::test
