#include "safeset/synthesis/small_safe_set.hpp"

#include <gtest/gtest.h>

#include "safeset/core/error.hpp"
#include "safeset/sets/containment.hpp"
#include "synthesis/msd_chain.hpp"
#include "test_support.hpp"

namespace safeset {
namespace {

struct MsdCase {
  int N;
  double epsilon;
  int k_Kx;
};

class SmallSafeSetMsd : public ::testing::TestWithParam<MsdCase> {};

// Table 3.2 (NOTES §4: the discrete LQR reproduces k_Kx exactly; order 1 for N = 2, 3).
TEST_P(SmallSafeSetMsd, ReproducesTable32) {
  const MsdCase c = GetParam();
  const SafeSetProblem problem = test::safeSetProblem(test::msdChain(c.N));
  SmallSafeSetOptions options;
  options.epsilon = c.epsilon;
  const SafeSetResult r = smallSafeSetStateFeedback(problem, options);
  EXPECT_EQ(r.return_step, c.k_Kx);
  EXPECT_EQ(r.values.at("k_Kx"), c.k_Kx);
  EXPECT_EQ(r.values.at("order"), 1.0);
  EXPECT_EQ(r.safe_set.numGenerators(), 2 * c.N);
  EXPECT_LT(r.cost, c.epsilon);
  EXPECT_TRUE(r.certificate.holds) << r.certificate.summary;
  EXPECT_GE(r.certificate.min_margin, 0.0);
  EXPECT_EQ(r.method, "alg3.1");
  EXPECT_TRUE(r.controller.correction.empty());
  std::cout << "N=" << c.N << " eps=" << c.epsilon << " k_Kx=" << r.return_step
            << " reduction=" << r.notes.at("reduction") << " total " << r.timing.total_seconds
            << " s (certify " << r.timing.certify_seconds << " s) " << r.certificate.summary << "\n";
}

INSTANTIATE_TEST_SUITE_P(Table32, SmallSafeSetMsd,
                         ::testing::Values(MsdCase{2, 1e-1, 42}, MsdCase{2, 1e-2, 60}, MsdCase{3, 1e-1, 42},
                                           MsdCase{3, 1e-2, 60}));

}  // namespace
}  // namespace safeset
