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
#include "safeset/opt/lp_solver.hpp"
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

/// An interior-point optimum of a degenerate LP is the centre of its optimal face. Where the
/// safe set is flat (a check holds only within the containment tolerance), that centre leaves
/// the flat directions ~1e-11 wide instead of 0, and a controller without u = K x to pull the
/// state back lets rounding drift out of the affine hull of the set: the platoon (3.15) set
/// from the structured method lost 20 of 200 runs of 300 steps after ~250 steps, the one from
/// Clp (a vertex, flat to rounding) none (docs/numerics.md §5.7). True when `result` is such
/// an answer of the structured method under LpAlgorithm::Automatic; the caller re-solves with
/// vertexSolutionOptions.
inline bool needsVertexResolve(const SafeSetResult& result, const LpOptions& lp) {
  return lp.algorithm == LpAlgorithm::Automatic && result.certificate.holds &&
         result.certificate.anyWithinTolerance() && answeredByStructuredBarrier(result.solver.last);
}

/// If needsVertexResolve: `resolve(vertexSolutionOptions(lp))` re-solves the program and, if
/// it is solved, adopts the answer into `result` and returns true; the answer is certified
/// again and kept if it holds, else the interior one stays (the time spent counts either way).
template <class Resolve>
void resolveAtVertexIfFlat(const SafeSetProblem& problem, SafeSetResult& result, const LpOptions& lp,
                           const CertifyOptions& options, const ProgressSink& progress, const std::string& method,
                           Resolve resolve) {
  if (!needsVertexResolve(result, lp)) return;
  reportProgress(progress, method + ": the set is flat and the structured method's optimum interior; "
                                    "re-solving with Clp for a vertex");
  SafeSetResult interior = result;
  if (resolve(vertexSolutionOptions(lp))) certifyCatchingSolverFailure(problem, result, nullptr, options);
  if (result.certificate.holds && !answeredByStructuredBarrier(result.solver.last)) return;
  const SynthesisTiming timing = result.timing;
  const int programs = result.solver.programs, iterations = result.solver.iterations;
  result = std::move(interior);
  result.timing = timing;
  result.solver.programs = programs;
  result.solver.iterations = iterations;
}

}  // namespace safeset::detail
