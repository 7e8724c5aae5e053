#pragma once
/// Alg. 3.1 results for the MSD chain, computed once per test process (several test files
/// build on the same S_Kx; recomputing it would dominate the test time).
#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "safeset/synthesis/small_state_feedback.hpp"
#include "synthesis/msd_chain.hpp"

namespace safeset::test {

/// The MSD chain problem of size N with K = dlqr(A_D, B_D, I, I).
inline const SafeSetProblem& msdChainProblem(int N) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<SafeSetProblem>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[N];
  if (!slot) slot = std::make_unique<SafeSetProblem>(safeSetProblem(msdChain(N)));
  return *slot;
}

/// smallStateFeedback(msdChainProblem(N)) with default options and this epsilon.
inline const SafeSetResult& msdSmallSafeSet(int N, double epsilon) {
  static std::mutex mutex;
  static std::map<std::pair<int, double>, std::unique_ptr<SafeSetResult>> cache;
  const SafeSetProblem& problem = msdChainProblem(N);
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{N, epsilon}];
  if (!slot) {
    SmallStateFeedbackOptions options;
    options.epsilon = epsilon;
    slot = std::make_unique<SafeSetResult>(smallStateFeedback(problem, options));
  }
  return *slot;
}

}  // namespace safeset::test
