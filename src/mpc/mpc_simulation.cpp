#include "safeset/mpc/mpc_simulation.hpp"

#include <algorithm>
#include <random>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/sets/containment.hpp"

namespace safeset {
namespace {

/// c + G λ with λ uniform in [-1, 1] or a vertex (λ_j = ±1).
Vector drawPoint(const Zonotope& z, std::mt19937_64& rng, bool extreme) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Vector lambda(z.numGenerators());
  for (Index j = 0; j < lambda.size(); ++j) {
    const double u = uniform(rng);
    lambda(j) = extreme ? (u < 0.0 ? -1.0 : 1.0) : u;
  }
  return z.center() + z.generators() * lambda;
}


}  // namespace

InitialPlanReach initialPlanReach(const MpcController& controller) {
  const MpcDesign& d = controller.design();
  const std::vector<Vector>& plan = controller.plan();
  const int N = d.horizon;
  require(controller.time() == 0 && !controller.terminalMode() && static_cast<int>(plan.size()) == N,
          "mpc: the reachable sets of the initial plan need the controller right after reset()");
  const Index nx = d.model.nx();
  Vector p(d.maps.numParameters());
  p.head(nx) = controller.estimate();
  for (int i = 0; i < N; ++i) p.segment(nx + i * d.model.nu(), d.model.nu()) = plan[static_cast<size_t>(i)];
  const UncontrollableRadii& unc = d.radii.front();  // start index 0
  InitialPlanReach out;
  for (int i = 0; i <= N; ++i) {
    const Vector xbar = i < N ? Vector(d.maps.time_point[static_cast<size_t>(i)].topRows(nx) * p)
                              : Vector(d.maps.terminal_state * p);
    const Vector center = xbar + unc.center[static_cast<size_t>(i)];
    const Vector& radius = unc.radius[static_cast<size_t>(i)];
    out.nominal.push_back(xbar);
    out.sets.emplace_back(center - radius, center + radius);
  }
  return out;
}

MpcRunResult simulateMpcRun(MpcController& controller, const Vector& x0, const MpcRunOptions& options) {
  const MpcDesign& d = controller.design();
  require(options.steps >= 1, "mpc run: steps must be >= 1");
  require(options.substeps >= 1, "mpc run: substeps must be >= 1");
  require(options.profile == DisturbanceProfile::RandomUniform || options.profile == DisturbanceProfile::BangBang,
          "mpc run: the profile must be random uniform or bang-bang");
  require(x0.size() == d.model.nx() && x0.allFinite(),
          "mpc run: x(t_0) must have n_x = " + std::to_string(d.model.nx()) + " finite entries");
  const bool extreme = options.profile == DisturbanceProfile::BangBang;
  std::mt19937_64 rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
  require(options.initial_estimate.size() == 0 || options.initial_estimate.size() == x0.size(),
          "mpc run: x^(t_0) must have n_x = " + std::to_string(x0.size()) + " entries");
  const Vector xhat0 =
      options.initial_estimate.size() > 0 ? options.initial_estimate : Vector(x0 - drawPoint(d.errors.at(0), rng, extreme));
  controller.reset(xhat0);
  MpcRunResult out;
  if (options.record) out.initial_plan = initialPlanReach(controller);

  const HPolytope& X = d.terminal.problem.state_constraints;
  const HPolytope& U = d.terminal.problem.input_constraints;
  out.steps.reserve(static_cast<size_t>(options.steps));
  std::vector<Vector> estimates;
  const Controller loop = [&](Index k, const Vector& x) {
    const Vector xhat = controller.estimate();
    if (options.check_estimation_error && !containsPoint(d.errors.at(static_cast<int>(k)), x - xhat))
      ++out.error_violations;
    if (options.record) estimates.push_back(xhat);
    const Vector y = d.output.C_D * x + drawPoint(d.output.V_D, rng, extreme);
    const bool overrun = std::find(options.overrun_steps.begin(), options.overrun_steps.end(), static_cast<int>(k)) !=
                         options.overrun_steps.end();
    const Vector u = overrun ? controller.step(y, std::chrono::steady_clock::time_point::min()) : controller.step(y);
    MpcStepInfo info = controller.lastStep();
    if (!options.record) {
      info.input = Vector();
      info.estimate = Vector();
    }
    ++out.sources[static_cast<size_t>(info.source)];
    out.steps.push_back(std::move(info));
    return u;
  };
  SimulationOptions sim;
  sim.steps = options.steps;
  sim.substeps = options.substeps;
  sim.disturbance = options.profile;
  sim.seed = options.seed;
  Trajectory t = simulate(d.model.system, d.model.disturbance, x0, loop, sim);
  for (const Vector& x : t.substates)
    if (testRows(X, x).violated) ++out.state_violations;
  for (const Vector& u : t.inputs)
    if (testRows(U, u).violated) ++out.input_violations;
  out.switch_step = controller.switchStep();
  if (options.record) {
    out.trajectory = std::move(t);
    out.estimates = std::move(estimates);
  }
  return out;
}

}  // namespace safeset
