#pragma once
/// Benchmark plants of Section 3.6 as complete safe-set problems, shared by the synthesis
/// tests (and usable by examples and benchmarks).
#include "reach/systems.hpp"
#include "safeset/reach/linear_system.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset::test {

/// A plant with its disturbance set and box constraints, before discretisation.
struct PlantWithSets {
  LinearSystem system;
  Zonotope disturbance;          ///< W
  HPolytope state_constraints;   ///< X
  HPolytope input_constraints;   ///< U
};

/// Chain of N mass-spring-damper systems (Section 3.6.4, docs/numerics.md §4.5; examples/msd_chain_2.yaml):
/// unit masses, k = d = 3 between neighbours, free ends, states interleaved per mass
/// x = [p1, v1, .., pN, vN], one force input per mass, E = I, dt = 0.1 s,
/// W = [-0.1, 0.1]^{2N}, X = [-1, 1]^{2N}, U = [-10, 10]^N.
inline PlantWithSets msdChain(int N) {
  const double k = 3.0;
  const double d = 3.0;
  const Index nx = 2 * N;
  PlantWithSets p;
  p.system.A = Matrix::Zero(nx, nx);
  p.system.B = Matrix::Zero(nx, N);
  for (Index i = 0; i < N; ++i) {
    const Index pos = 2 * i;
    const Index vel = pos + 1;
    p.system.A(pos, vel) = 1.0;
    for (Index j : {i - 1, i + 1}) {
      if (j < 0 || j >= N) continue;
      p.system.A(vel, pos) -= k;
      p.system.A(vel, vel) -= d;
      p.system.A(vel, 2 * j) += k;
      p.system.A(vel, 2 * j + 1) += d;
    }
    p.system.B(vel, i) = 1.0;
  }
  p.system.E = Matrix::Identity(nx, nx);
  p.system.dt = 0.1;
  p.disturbance = Interval::symmetric(Vector::Constant(nx, 0.1)).toZonotope();
  p.state_constraints = Interval::symmetric(Vector::Constant(nx, 1.0)).toPolytope();
  p.input_constraints = Interval::symmetric(Vector::Constant(N, 10.0)).toPolytope();
  return p;
}

/// CT double integrator of Section 3.6.1 (docs/numerics.md §4.3): W = [-0.1, 0.1]^2, X = [-1, 1]^2,
/// U = [-1, 1], dt = 0.1 s.
inline PlantWithSets doubleIntegratorPlant() {
  PlantWithSets p;
  p.system = doubleIntegratorCT(0.1);
  p.disturbance = Interval::symmetric(Vector::Constant(2, 0.1)).toZonotope();
  p.state_constraints = Interval::symmetric(Vector::Constant(2, 1.0)).toPolytope();
  p.input_constraints = Interval::symmetric(Vector::Constant(1, 1.0)).toPolytope();
  return p;
}

/// The safe-set problem of a plant: sampled model (default discretisation) and the discrete
/// LQR K = dlqr(A_D, B_D, I, r I) of the sampled pair (docs/numerics.md §4.2).
inline SafeSetProblem safeSetProblem(const PlantWithSets& plant, double r = 1.0) {
  SafeSetProblem problem;
  problem.model = discretize(plant.system, plant.disturbance);
  problem.state_constraints = plant.state_constraints;
  problem.input_constraints = plant.input_constraints;
  const Index nx = plant.system.nx();
  const Index nu = plant.system.nu();
  problem.K = dlqr(problem.model.A_D, problem.model.B_D, Matrix::Identity(nx, nx), r * Matrix::Identity(nu, nu));
  return problem;
}

}  // namespace safeset::test
