// Output model (4.1), detectability, the observer gain of the dual DARE and the Luenberger
// observer in predictor form (Sec. 4.3.1): bad input, user gains, and the update equation.
#include <gtest/gtest.h>

#include <limits>

#include "plants.hpp"
#include "safeset/core/error.hpp"
#include "safeset/mpc/observer.hpp"
#include "safeset/reach/lqr.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::codeOf;
using test::invalidInputMessage;

/// DT plant x+ = A x + B u + w, |w| <= 0.01, E = I.
SampledModel discreteModel(const Matrix& A, const Matrix& B) {
  LinearSystem s;
  s.time = TimeDomain::Discrete;
  s.A = A;
  s.B = B;
  s.E = Matrix::Identity(A.rows(), A.rows());
  s.dt = 1.0;
  return discretize(s, Interval::symmetric(Vector::Constant(A.rows(), 0.01)).toZonotope());
}

OutputModel scalarNoise(const Matrix& C) {
  return {C, Interval::symmetric(Vector::Constant(C.rows(), 0.01)).toZonotope()};
}

TEST(Detectability, UnobservableUnstableModeIsNotDetectable) {
  const Matrix A{{1.2, 0.0}, {0.0, 0.5}};
  EXPECT_FALSE(isDetectable(A, Matrix{{0.0, 1.0}}));  // the unstable mode 1.2 is invisible
  EXPECT_TRUE(isDetectable(A, Matrix{{1.0, 0.0}}));   // only the stable mode 0.5 is invisible
  EXPECT_TRUE(isDetectable(A, Matrix{{1.0, 1.0}}));
}

TEST(Detectability, PlatoonAndRandomPlantAreDetectable) {
  const test::OutputFeedbackPlant platoon = test::platoon();
  EXPECT_TRUE(isDetectable(platoon.model.A_D, platoon.output.C_D));
  const test::OutputFeedbackPlant random = test::randomDetectablePlant(7);
  EXPECT_TRUE(isDetectable(random.model.A_D, random.output.C_D));
}

TEST(ObserverGain, DesignedGainMakesErrorDynamicsSchur) {
  for (const test::OutputFeedbackPlant& p : {test::platoon(), test::randomDetectablePlant(3)}) {
    const LuenbergerObserver observer(p.model, p.output);
    EXPECT_EQ(observer.L().rows(), p.model.nx());
    EXPECT_EQ(observer.L().cols(), p.output.ny());
    EXPECT_LT(observer.spectralRadius(), 1.0);
    EXPECT_DOUBLE_EQ(observer.spectralRadius(), spectralRadius(p.model.A_D - observer.L() * p.output.C_D));
    EXPECT_TRUE(observer.errorDynamics() == Matrix(p.model.A_D - observer.L() * p.output.C_D));
  }
}

TEST(ObserverGain, WeightsChangeTheGain) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(5);
  const Matrix fast = observerGain(p.model.A_D, p.output.C_D, {100.0 * Matrix::Identity(3, 3), Matrix{}});
  const Matrix slow = observerGain(p.model.A_D, p.output.C_D);
  EXPECT_GT((fast - slow).norm(), 1e-6);
  EXPECT_LT(spectralRadius(p.model.A_D - fast * p.output.C_D), 1.0);
}

TEST(ObserverGain, UndetectablePairIsRejected) {
  const SampledModel model = discreteModel(Matrix{{1.2, 0.0}, {0.0, 0.5}}, Matrix{{1.0}, {1.0}});
  const std::string message =
      invalidInputMessage([&] { (void)LuenbergerObserver(model, scalarNoise(Matrix{{0.0, 1.0}})); });
  EXPECT_NE(message.find("not detectable"), std::string::npos) << message;
  // A detectable but unobservable pair is fine: the invisible mode 0.5 decays by itself.
  const LuenbergerObserver ok(model, scalarNoise(Matrix{{1.0, 0.0}}));
  EXPECT_LT(ok.spectralRadius(), 1.0);
}

TEST(ObserverGain, InvalidWeightsAreRejected) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(5);
  EXPECT_EQ(codeOf([&] { (void)observerGain(p.model.A_D, p.output.C_D, {Matrix::Identity(2, 2), Matrix{}}); }),
            ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)observerGain(p.model.A_D, p.output.C_D, {Matrix{}, Matrix{{-1.0}}}); }),
            ErrorCode::InvalidInput);
}

TEST(LuenbergerObserver, UserGainIsCheckedForStability) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(11);
  const Matrix designed = observerGain(p.model.A_D, p.output.C_D);
  const LuenbergerObserver user(p.model, p.output, designed);
  EXPECT_TRUE(user.L() == designed);
  // L = 0 leaves A_D, with ρ(A_D) = 1.1: the error diverges.
  const std::string message =
      invalidInputMessage([&] { (void)LuenbergerObserver(p.model, p.output, Matrix(Matrix::Zero(3, 1))); });
  EXPECT_NE(message.find("not Schur"), std::string::npos) << message;
  EXPECT_EQ(codeOf([&] { (void)LuenbergerObserver(p.model, p.output, Matrix(Matrix::Zero(3, 2))); }),
            ErrorCode::InvalidInput);
  const Matrix nan_gain = Matrix::Constant(3, 1, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(codeOf([&] { (void)LuenbergerObserver(p.model, p.output, nan_gain); }), ErrorCode::InvalidInput);
}

TEST(OutputModel, BadOutputModelsAreRejected) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(2);
  OutputModel wrong_columns = p.output;
  wrong_columns.C_D = Matrix::Ones(1, 2);
  EXPECT_EQ(codeOf([&] { (void)LuenbergerObserver(p.model, wrong_columns); }), ErrorCode::InvalidInput);
  OutputModel wrong_noise = p.output;
  wrong_noise.V_D = Interval::symmetric(Vector::Constant(2, 0.01)).toZonotope();
  EXPECT_EQ(codeOf([&] { (void)LuenbergerObserver(p.model, wrong_noise); }), ErrorCode::InvalidInput);
  OutputModel nan_output = p.output;
  nan_output.C_D = Matrix::Constant(1, 3, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(codeOf([&] { (void)LuenbergerObserver(p.model, nan_output); }), ErrorCode::InvalidInput);
  OutputModel empty = p.output;
  empty.C_D = Matrix(0, 3);
  EXPECT_EQ(codeOf([&] { (void)LuenbergerObserver(p.model, empty); }), ErrorCode::InvalidInput);
}

TEST(OutputModel, NoiseSetWithoutOriginIsRejected) {
  const test::OutputFeedbackPlant p = test::platoon();
  OutputModel shifted = p.output;
  shifted.V_D = shifted.V_D + Vector::Constant(6, 0.06);  // [0.01, 0.11]^6
  const std::string message = invalidInputMessage([&] { (void)LuenbergerObserver(p.model, shifted); });
  EXPECT_NE(message.find("origin"), std::string::npos) << message;
  // A non-centred V_D that contains 0 is accepted.
  OutputModel offset = p.output;
  offset.V_D = offset.V_D + Vector::Constant(6, 0.04);
  EXPECT_NO_THROW((void)LuenbergerObserver(p.model, offset));
}

TEST(LuenbergerObserver, UpdateIsThePredictorForm) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(4);
  const LuenbergerObserver observer(p.model, p.output);
  const Vector xhat = Vector::LinSpaced(3, -1.0, 1.0);
  const Vector u = Vector::Constant(1, 0.3);
  const Vector y = Vector::Constant(1, 0.7);
  const Vector innovation = y - p.output.C_D * xhat;
  Vector expected = p.model.A_D * xhat;
  expected += p.model.B_D * u;
  expected += observer.L() * innovation;
  EXPECT_TRUE(observer.update(xhat, u, y).isApprox(expected, 1e-14));
  // (4.3a) without noise: the error contracts by A_D − L C_D.
  const Vector x = Vector::Constant(3, 0.5);
  const Vector error = x - xhat;
  const Vector x_next = p.model.A_D * x + p.model.B_D * u;
  const Vector xhat_next = observer.update(xhat, u, p.output.C_D * x);
  EXPECT_TRUE((x_next - xhat_next).isApprox(observer.errorDynamics() * error, 1e-12));
}

TEST(LuenbergerObserver, UpdateRejectsBadVectors) {
  const test::OutputFeedbackPlant p = test::randomDetectablePlant(4);
  const LuenbergerObserver observer(p.model, p.output);
  const Vector good3 = Vector::Zero(3);
  const Vector good1 = Vector::Zero(1);
  EXPECT_EQ(codeOf([&] { (void)observer.update(Vector::Zero(2), good1, good1); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)observer.update(good3, Vector::Zero(2), good1); }), ErrorCode::InvalidInput);
  EXPECT_EQ(codeOf([&] { (void)observer.update(good3, good1, Vector::Zero(2)); }), ErrorCode::InvalidInput);
  const Vector nan = Vector::Constant(1, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(codeOf([&] { (void)observer.update(good3, good1, nan); }), ErrorCode::InvalidInput);
}

TEST(LuenbergerObserver, ErrorDisturbanceIsWdPlusMinusLVd) {
  const test::OutputFeedbackPlant p = test::platoon();
  const LuenbergerObserver observer(p.model, p.output);
  const Zonotope expected = p.model.W_D() + Matrix(-observer.L()) * p.output.V_D;
  EXPECT_TRUE(observer.errorDisturbance().center() == expected.center());
  EXPECT_TRUE(observer.errorDisturbance().generators() == expected.generators());
}

}  // namespace
}  // namespace safeset
