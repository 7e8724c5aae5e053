#pragma once
/// (3.15), Prop. 3.10: small sampled-data RCI set <c, G> with free generators G (n_x × m) and
/// the disturbance feedback (3.10) over one step, minimising the expansion s_X about the
/// scaling point x̂; m is increased until the program is feasible (feasibility is monotone in
/// m, Prop. 3.10, so the search doubles m and then bisects).
#include <optional>

#include "safeset/core/progress.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/synthesis/certificate.hpp"
#include "safeset/synthesis/safe_set_result.hpp"

namespace safeset {

struct SmallRciOptions {
  /// 0: search the smallest feasible m in [min_generators, max_generators]; otherwise use
  /// exactly this many generators (Table 3.3's gen = 100 column).
  Index generators = 0;
  Index min_generators = 1;
  Index max_generators = 400;
  std::optional<Vector> scaling_point;  ///< x̂; default the Chebyshev centre of X
  Index disturbance_order = 1;          ///< Π_x W~ reduced to this order (g_w = n_x · order)
  LpOptions lp;
  SynthesisTolerances tolerances;
  CertifyOptions certify;
  ProgressSink progress;
};

/// Result: method "cop3.15", controller DisturbanceFeedback with one correction, after
/// Restart, return_step 1, cost = s_X*, values {"generators", "s_X", "backoff"}. (3.15e) is
/// imposed with the copied columns contracted by (1 - backoff), so the return into the set
/// has a margin the a-posteriori (2.15) check can confirm. If the certificate fails, the
/// program is re-solved with a 10x and a 100x larger backoff ("backoff" is the one used).
/// Throws Infeasible if no m up to max_generators is feasible, NotCertified if the
/// certificate still fails.
[[nodiscard]] SafeSetResult smallRci(const SafeSetProblem& problem, const SmallRciOptions& options = {});

}  // namespace safeset
