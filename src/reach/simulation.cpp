#include "safeset/reach/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"

namespace safeset {
namespace {

/// Draws the disturbance parameter λ per profile; one instance per trajectory.
class DisturbanceSampler {
 public:
  DisturbanceSampler(const Zonotope& w, const SimulationOptions& options)
      : w_(w), options_(options), rng_(options.seed), lambda_(Vector::Zero(w.numGenerators())) {
    if (options_.disturbance == DisturbanceProfile::BangBang)
      drawVertex();
    else
      drawUniform();
  }

  /// The disturbance for the next sub-step.
  Vector next() {
    switch (options_.disturbance) {
      case DisturbanceProfile::RandomUniform:
        if (!first_) drawUniform();
        break;
      case DisturbanceProfile::BangBang:
        if (!first_ && unit_(rng_) < options_.switch_probability) drawVertex();
        break;
      case DisturbanceProfile::Constant:
        break;
    }
    first_ = false;
    return w_.pointAt(lambda_);
  }

 private:
  void drawUniform() {
    for (Index i = 0; i < lambda_.size(); ++i) lambda_(i) = 2.0 * unit_(rng_) - 1.0;
  }
  void drawVertex() {
    for (Index i = 0; i < lambda_.size(); ++i) lambda_(i) = unit_(rng_) < 0.5 ? -1.0 : 1.0;
  }

  const Zonotope& w_;
  const SimulationOptions& options_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  Vector lambda_;
  bool first_ = true;
};

}  // namespace

LinearSystem heldInputSampling(const LinearSystem& system, double h) {
  system.validate();
  require(system.time == TimeDomain::Continuous, "held-input sampling: the system must be continuous-time");
  require(std::isfinite(h) && h > 0.0, "held-input sampling: the interval must be positive");
  const Index nx = system.nx(), nu = system.nu(), nw = system.nw();
  Matrix big = Matrix::Zero(nx + nu + nw, nx + nu + nw);
  big.topLeftCorner(nx, nx) = system.A;
  big.block(0, nx, nx, nu) = system.B;
  big.block(0, nx + nu, nx, nw) = system.E;
  const Matrix e = (big * h).exp();
  requireFinite(e, "held-input sampling: the matrix exponential overflows (system.A * dt too large)");
  return LinearSystem{TimeDomain::Discrete, e.topLeftCorner(nx, nx), e.block(0, nx, nx, nu), e.block(0, nx + nu, nx, nw), h};
}

Trajectory simulate(const LinearSystem& system, const Zonotope& disturbance, const Vector& x0,
                    const Controller& controller, const SimulationOptions& options) {
  system.validate();
  require(disturbance.dim() == system.nw(),
          "simulate: disturbance dimension " + std::to_string(disturbance.dim()) +
              " differs from system.E columns " + std::to_string(system.nw()));
  require(x0.size() == system.nx(), "simulate: x0 must have n_x = " +
                                        std::to_string(system.nx()) + " entries");
  requireFinite(x0, "simulate: x0");
  require(options.steps >= 0, "simulate: options.steps must be >= 0");
  require(options.substeps >= 1, "simulate: options.substeps must be >= 1");
  require(options.switch_probability >= 0.0 && options.switch_probability <= 1.0,
          "simulate: options.switch_probability must lie in [0, 1]");
  require(static_cast<bool>(controller), "simulate: controller is empty");

  const Index nu = system.nu();
  const bool continuous = system.time == TimeDomain::Continuous;
  const int substeps = continuous ? options.substeps : 1;

  Matrix step_x = system.A, step_u = system.B, step_w = system.E;
  if (continuous) {
    LinearSystem sub_step = heldInputSampling(system, system.dt / static_cast<double>(substeps));
    step_x = std::move(sub_step.A);
    step_u = std::move(sub_step.B);
    step_w = std::move(sub_step.E);
  }

  DisturbanceSampler sampler(disturbance, options);
  Trajectory traj;
  traj.substeps = substeps;
  const size_t n_steps = static_cast<size_t>(options.steps);
  traj.states.reserve(n_steps + 1);
  traj.inputs.reserve(n_steps);
  traj.substates.reserve(n_steps * static_cast<size_t>(substeps) + 1);
  traj.disturbances.reserve(n_steps * static_cast<size_t>(substeps));

  Vector x = x0;
  for (int k = 0; k < options.steps; ++k) {
    traj.states.push_back(x);
    const Vector u = controller(k, x);
    require(u.size() == nu, "simulate: controller returned " + std::to_string(u.size()) +
                                " inputs, expected n_u = " + std::to_string(nu));
    requireFinite(u, "simulate: controller output");
    traj.inputs.push_back(u);
    const Vector held = step_u * u;
    for (int j = 0; j < substeps; ++j) {
      traj.substates.push_back(x);
      const Vector w = sampler.next();
      traj.disturbances.push_back(w);
      x = step_x * x + held + step_w * w;
    }
    requireFinite(x, "simulate: state (the trajectory diverged)");
  }
  traj.states.push_back(x);
  traj.substates.push_back(x);
  return traj;
}

Trajectory simulateStateFeedback(const LinearSystem& system, const Zonotope& disturbance,
                                 const Vector& x0, const Matrix& K, const SimulationOptions& options) {
  require(K.rows() == system.nu() && K.cols() == system.nx(),
          "simulateStateFeedback: K must be " + std::to_string(system.nu()) + "x" + std::to_string(system.nx()));
  requireFinite(K, "simulateStateFeedback: K");
  return simulate(system, disturbance, x0, [&K](Index, const Vector& x) { return Vector(K * x); },
                  options);
}

RowTest testRows(const HPolytope& p, const Vector& x) {
  RowTest t;
  const Vector slack = p.h() - p.H() * x;
  for (Index i = 0; i < slack.size(); ++i) {
    t.margin = std::min(t.margin, slack(i));
    if (slack(i) < -kSimulationConstraintTolerance * (1.0 + std::abs(p.h()(i)))) t.violated = true;
  }
  return t;
}

}  // namespace safeset
