#pragma once
/// Internal helpers of the synthesis methods for their a-posteriori certificate: certify and
/// time it (every method), and for the methods whose certificate can be lost to LP residuals
/// (alg3.2, cop3.15, cop3.20/22/23: rows certified by (2.15) on generators scaled by small s,
/// or met only within the solver's tolerance): certify, and while the certificate fails,
/// re-solve the program with a 10x and then 100x larger constraint backoff.
#include <algorithm>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/core/progress.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/synthesis/certificate.hpp"

namespace safeset::detail {

/// result.certificate = certifySafeSet(problem, result, recurrent, options), the time added
/// to result.timing.certify_seconds.
inline void certifyTimed(const SafeSetProblem& problem, SafeSetResult& result, const SafeSetResult* recurrent,
                         const CertifyOptions& options) {
  const Stopwatch certify;
  result.certificate = certifySafeSet(problem, result, recurrent, options);
  result.timing.certify_seconds += certify.seconds();
}

/// certifyTimed, except that a SolverFailure of one of its (2.15) LPs (the back-end cannot
/// solve it accurately) counts as a failed certificate with the error as summary, since the
/// larger margin of a retry makes that LP strictly feasible.
inline void certifyCatchingSolverFailure(const SafeSetProblem& problem, SafeSetResult& result,
                                         const SafeSetResult* recurrent, const CertifyOptions& options) {
  const Stopwatch certify;
  try {
    result.certificate = certifySafeSet(problem, result, recurrent, options);
  } catch (const Error& e) {
    if (e.code() != ErrorCode::SolverFailure) throw;
    result.certificate = Certificate{};
    result.certificate.summary = e.what();
  }
  result.timing.certify_seconds += certify.seconds();
}

/// Certifies `result` (certifyCatchingSolverFailure); while the certificate fails, at most
/// twice: backoff = max(10 backoff, 1e-8), the progress line "<method>: certificate failed
/// (<summary>); <describe_retry(backoff)>", then `resolve(backoff)`, which re-solves the
/// program with that backoff and, if it is solved, adopts the answer into `result` and
/// returns true (it is certified again), else returns false (the retries stop). The last
/// backoff tried is stored in result.values["backoff"].
template <class DescribeRetry, class Resolve>
void certifyWithBackoffRetries(const SafeSetProblem& problem, SafeSetResult& result, const SafeSetResult* recurrent,
                               const CertifyOptions& options, double backoff, const ProgressSink& progress,
                               const std::string& method, DescribeRetry describe_retry, Resolve resolve) {
  certifyCatchingSolverFailure(problem, result, recurrent, options);
  for (int retry = 0; retry < 2 && !result.certificate.holds; ++retry) {
    backoff = std::max(10.0 * backoff, 1e-8);
    reportProgress(progress, method + ": certificate failed (" + result.certificate.summary + "); " +
                                 describe_retry(backoff));
    if (!resolve(backoff)) break;
    certifyCatchingSolverFailure(problem, result, recurrent, options);
  }
  result.values["backoff"] = backoff;
}

}  // namespace safeset::detail
