// The named nonlinear plants (nonlinear_plant.hpp): the ODE integration of (5.13) against known
// solutions and against its linearisation, and bad input.
#include "safeset/filter/nonlinear_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "safeset/core/error.hpp"
#include "safeset/reach/simulation.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;

constexpr double kDt = 0.1;

TEST(NonlinearPlant, HoverIsAnEquilibrium) {
  const NonlinearPlant plant("quadrotor_longitudinal_6d");
  EXPECT_EQ(plant.nx(), 6);
  EXPECT_EQ(plant.nu(), 2);
  const Vector x = plant.advance(Vector::Zero(6), Vector::Zero(2), Vector::Zero(6), kDt);
  EXPECT_LE(x.cwiseAbs().maxCoeff(), 1e-14);
}

// Level flight (x5 = x6 = 0, u2 = 0): ẋ4 = n1 u1 is constant, so x4 and x2 are a line and a
// parabola in t, and ẋ3 = 0.
TEST(NonlinearPlant, LevelFlightMatchesTheClosedFormSolution) {
  const NonlinearPlant plant("quadrotor_longitudinal_6d");
  const double n1 = 0.89 / 1.4, u1 = 1.2;
  const Vector x0{{0.3, -0.2, 0.5, 0.4, 0.0, 0.0}};
  const Vector x = plant.advance(x0, Vector{{u1, 0.0}}, Vector::Zero(6), kDt);
  const double a = n1 * u1;
  const Vector expected{{0.3 + 0.5 * kDt, -0.2 + 0.4 * kDt + 0.5 * a * kDt * kDt, 0.5, 0.4 + a * kDt, 0.0, 0.0}};
  EXPECT_LE((x - expected).cwiseAbs().maxCoeff(), 1e-9) << x.transpose();
}

// Near hover the plant is its linearisation up to second order: (Φ(εz) − 0)/ε → A_D z_x + B_D z_u
// with (A_D, B_D) the exact held-input sampling of (linearA, linearB).
TEST(NonlinearPlant, SmallDeviationsFollowTheLinearisation) {
  const NonlinearPlant plant("quadrotor_longitudinal_6d");
  const LinearSystem linear{TimeDomain::Continuous, plant.linearA(), plant.linearB(), Matrix::Identity(6, 6), kDt};
  const LinearSystem sampled = heldInputSampling(linear, kDt);
  const Vector z{{0.2, -0.1, 0.3, 0.1, 0.05, -0.4}}, v{{0.5, 0.1}};
  double previous_error = 1.0;
  for (const double eps : {1e-2, 1e-3}) {
    const Vector x = plant.advance(eps * z, eps * v, Vector::Zero(6), kDt);
    const Vector predicted = eps * (sampled.A * z + sampled.B * v);
    const double error = (x - predicted).cwiseAbs().maxCoeff() / eps;
    EXPECT_LT(error, 20.0 * eps);  // O(ε)
    EXPECT_LT(error, previous_error);
    previous_error = error;
  }
  // The additive held term d enters like E w: with f = 0 at hover, x(h) ≈ h d for small h.
  const Vector d = Vector::Constant(6, 1e-3);
  const Vector x = plant.advance(Vector::Zero(6), Vector::Zero(2), d, kDt);
  const LinearSystem with_d{TimeDomain::Continuous, plant.linearA(), plant.linearB(), Matrix::Identity(6, 6), kDt};
  EXPECT_LE((x - heldInputSampling(with_d, kDt).E * d).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(NonlinearPlant, ParametersOverrideTheDefaults) {
  const NonlinearPlant plant("quadrotor_longitudinal_6d", {{"d0", 10.0}});
  EXPECT_DOUBLE_EQ(plant.parameters().at("d0"), 10.0);
  EXPECT_DOUBLE_EQ(plant.parameters().at("g"), 9.81);
  EXPECT_DOUBLE_EQ(plant.linearA()(5, 4), -10.0);
}

TEST(NonlinearPlant, BadInputIsInvalidInput) {
  EXPECT_EQ(codeOf([] { (void)NonlinearPlant("pendulum"); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([] { (void)NonlinearPlant("quadrotor_longitudinal_6d", {{"mass", 1.0}}); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([] { (void)NonlinearPlant("quadrotor_longitudinal_6d", {}, 0.0); }), ErrorCode::InvalidInput);
  const NonlinearPlant plant("quadrotor_longitudinal_6d");
  EXPECT_EQ(codeOf([&] { (void)plant.advance(Vector::Zero(5), Vector::Zero(2), Vector::Zero(6), kDt); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)plant.advance(Vector::Zero(6), Vector::Zero(2), Vector::Zero(6), -1.0); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)plant.advance(Vector::Constant(6, std::nan("")), Vector::Zero(2), Vector::Zero(6), kDt); }),
            ErrorCode::InvalidInput);
}

}  // namespace
}  // namespace safeset
