#include <gtest/gtest.h>

#include <cmath>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/reach/simulation.hpp"
#include "safeset/sets/interval.hpp"
#include "reach/systems.hpp"

namespace safeset {
namespace {

LinearSystem doubleIntegrator() { return test::doubleIntegratorCT(0.1); }

// The held-input sampling of the double integrator: A_h = [[1, h], [0, 1]], B_h = [h²/2; h],
// E_h = ∫ e^{Aτ} dτ E over [0, h].
TEST(Simulation, HeldInputSamplingIsExact) {
  const double h = 0.1;
  const LinearSystem s = heldInputSampling(doubleIntegrator(), h);
  EXPECT_EQ(s.time, TimeDomain::Discrete);
  EXPECT_DOUBLE_EQ(s.dt, h);
  EXPECT_LE((s.A - Matrix{{1.0, h}, {0.0, 1.0}}).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((s.B - Matrix{{h * h / 2.0}, {h}}).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((s.E - Matrix{{h, h * h / 2.0}, {0.0, h}}).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_THROW((void)heldInputSampling(s, h), Error);  // already discrete-time
  EXPECT_THROW((void)heldInputSampling(doubleIntegrator(), 0.0), Error);
}

TEST(Simulation, ExactForConstantInputAndDisturbance) {
  // With a constant disturbance the sampled states follow the closed form of the double
  // integrator: x1+ = x1 + dt x2 + dt^2/2 (u + w2) + dt w1, x2+ = x2 + dt (u + w2).
  const LinearSystem s = doubleIntegrator();
  const Zonotope w = Interval::symmetric(Vector::Constant(2, 0.1)).toZonotope();
  SimulationOptions o;
  o.steps = 5;
  o.substeps = 7;
  o.disturbance = DisturbanceProfile::Constant;
  const Trajectory t = simulate(s, w, Vector{{0.3, -0.2}},
                                [](Index, const Vector&) { return Vector::Constant(1, 0.5); }, o);
  ASSERT_EQ(t.states.size(), 6u);
  ASSERT_EQ(t.substates.size(), 36u);
  ASSERT_EQ(t.disturbances.size(), 35u);
  const Vector wc = t.disturbances.front();
  for (const Vector& wi : t.disturbances) EXPECT_TRUE(wi.isApprox(wc, 0.0));
  ASSERT_EQ(wc.size(), 2);
  EXPECT_LE(std::abs(wc(0)), 0.1);
  EXPECT_LE(std::abs(wc(1)), 0.1);
  Vector x{{0.3, -0.2}};
  for (int k = 0; k < 5; ++k) {
    EXPECT_TRUE(t.states[static_cast<size_t>(k)].isApprox(x, 1e-13));
    EXPECT_TRUE(t.substates[static_cast<size_t>(k * 7)].isApprox(x, 1e-13));
    const double dt = s.dt, a = 0.5 + wc(1);
    x = Vector{{x(0) + dt * x(1) + dt * dt / 2.0 * a + dt * wc(0), x(1) + dt * a}};
  }
  EXPECT_TRUE(t.states.back().isApprox(x, 1e-13));
}

TEST(Simulation, DisturbanceProfilesAndSeeds) {
  const LinearSystem s = doubleIntegrator();
  const Zonotope w(Vector{{0.01, 0.0}}, Matrix{{0.1, 0.02}, {0.0, 0.05}});
  SimulationOptions o;
  o.steps = 4;
  o.substeps = 5;
  o.seed = 42;
  const Matrix K{{-1.0, -1.5}};
  o.disturbance = DisturbanceProfile::BangBang;
  const Trajectory a = simulateStateFeedback(s, w, Vector{{0.1, 0.1}}, K, o);
  const Trajectory b = simulateStateFeedback(s, w, Vector{{0.1, 0.1}}, K, o);
  for (size_t i = 0; i < a.substates.size(); ++i) EXPECT_TRUE(a.substates[i].isApprox(b.substates[i], 0.0));
  // Bang-bang values are vertices: w = c + G λ with λ ∈ {±1}^2.
  const Eigen::FullPivLU<Matrix> lu(w.generators());
  for (const Vector& wi : a.disturbances) {
    const Vector lambda = lu.solve(wi - w.center());
    EXPECT_NEAR(lambda.cwiseAbs().minCoeff(), 1.0, 1e-12);
  }
  o.disturbance = DisturbanceProfile::RandomUniform;
  const Trajectory c = simulateStateFeedback(s, w, Vector{{0.1, 0.1}}, K, o);
  for (const Vector& wi : c.disturbances) EXPECT_LE(lu.solve(wi - w.center()).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_FALSE(c.disturbances[0].isApprox(c.disturbances[1], 0.0));
  for (size_t k = 0; k < c.inputs.size(); ++k) EXPECT_TRUE(c.inputs[k].isApprox(K * c.states[k], 1e-15));
}

TEST(Simulation, DiscreteTime) {
  const LinearSystem s = test::doubleIntegratorDT();
  const Zonotope w(Vector::Zero(1), Matrix::Constant(1, 1, 0.1));
  SimulationOptions o;
  o.steps = 3;
  const Trajectory t = simulateStateFeedback(s, w, Vector{{1.0, 0.0}}, Matrix{{-0.2, -0.5}}, o);
  EXPECT_EQ(t.substeps, 1);
  ASSERT_EQ(t.substates.size(), t.states.size());
  for (size_t k = 0; k + 1 < t.states.size(); ++k) {
    const Vector expected = s.A * t.states[k] + s.B * t.inputs[k] + s.E * t.disturbances[k];
    EXPECT_TRUE(t.states[k + 1].isApprox(expected, 1e-15));
  }
}

TEST(Simulation, InvalidInputs) {
  const LinearSystem s = doubleIntegrator();
  const Zonotope w = Interval::symmetric(Vector::Constant(2, 0.1)).toZonotope();
  SimulationOptions o;
  EXPECT_THROW((void)simulateStateFeedback(s, w, Vector::Zero(3), Matrix::Zero(1, 2), o), Error);
  EXPECT_THROW((void)simulateStateFeedback(s, w, Vector::Zero(2), Matrix::Zero(2, 2), o), Error);
  EXPECT_THROW((void)simulateStateFeedback(s, Zonotope::origin(1), Vector::Zero(2), Matrix::Zero(1, 2), o), Error);
  EXPECT_THROW((void)simulate(s, w, Vector::Zero(2),
                              [](Index, const Vector&) { return Vector::Zero(2); }, o),
               Error);
  EXPECT_THROW((void)simulate(s, w, Vector::Zero(2),
                              [](Index, const Vector&) { return Vector::Constant(1, std::nan("")); }, o),
               Error);
  o.substeps = 0;
  EXPECT_THROW((void)simulateStateFeedback(s, w, Vector::Zero(2), Matrix::Zero(1, 2), o), Error);
}

}  // namespace
}  // namespace safeset
