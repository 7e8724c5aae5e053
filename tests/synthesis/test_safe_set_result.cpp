// requireProblemShape: the shape checks of every method, and the output-feedback estimation
// error that only alg3.1, alg3.3 and the certificate accept.
#include "safeset/synthesis/safe_set_result.hpp"

#include <gtest/gtest.h>

#include "safeset/core/error.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/synthesis/invariant_baselines.hpp"
#include "safeset/synthesis/small_disturbance_feedback.hpp"
#include "synthesis/msd_chain.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

using test::invalidInputMessage;

SafeSetProblem withEstimationError(const Zonotope& error) {
  SafeSetProblem p = test::safeSetProblem(test::doubleIntegratorPlant());
  p.estimation_error = error;
  return p;
}

TEST(ProblemShape, EstimationErrorOnlyWhereSupported) {
  const SafeSetProblem p = withEstimationError(Interval::symmetric(Vector::Constant(2, 0.01)).toZonotope());
  EXPECT_NE(invalidInputMessage([&] { requireProblemShape(p, "cop3.20", true); }).find("not supported"),
            std::string::npos);
  EXPECT_NO_THROW(requireProblemShape(p, "alg3.1", true, true));
  // The methods without output feedback reject it before doing any work.
  EXPECT_NE(invalidInputMessage([&] { (void)rpiOuter(p); }).find("output feedback"), std::string::npos);
  EXPECT_NE(invalidInputMessage([&] { (void)smallDisturbanceFeedback(p); }).find("output feedback"),
            std::string::npos);
}

TEST(ProblemShape, EstimationErrorMustFitAndContainTheOrigin) {
  const SafeSetProblem wrong_dim = withEstimationError(Interval::symmetric(Vector::Constant(3, 0.01)).toZonotope());
  EXPECT_NE(invalidInputMessage([&] { requireProblemShape(wrong_dim, "alg3.1", true, true); }).find("dimension"),
            std::string::npos);
  const SafeSetProblem shifted =
      withEstimationError(Zonotope(Vector::Constant(2, 1.0), 0.1 * Matrix::Identity(2, 2)));
  EXPECT_NE(invalidInputMessage([&] { requireProblemShape(shifted, "alg3.1", true, true); }).find("origin"),
            std::string::npos);
  // Dimension 0 is state feedback: accepted everywhere.
  EXPECT_NO_THROW(requireProblemShape(withEstimationError(Zonotope()), "cop3.20", true));
}

}  // namespace
}  // namespace safeset
