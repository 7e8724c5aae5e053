#pragma once
/// The `safeset mpc` job: the offline design of the robust output-feedback MPC (Chapter 4,
/// mpc/mpc_design.hpp) from the spec's `mpc:` section, or a saved controller file, then R
/// closed-loop runs of the true plant under the online controller (mpc/mpc_simulation.hpp):
/// run r starts at the spec's x(t_0) with x̂(t_0) random in x(t_0) ⊕ (−E(t_0)), seed = seed + r,
/// disturbance, noise and initial error random uniform (r even) or bang-bang (r odd).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "safeset/core/progress.hpp"
#include "safeset/formats/mpc_result.hpp"
#include "safeset/formats/spec.hpp"

namespace safeset {

struct MpcJobOptions {
  int runs = 10;      ///< R >= 0
  int steps = 0;      ///< T per run, >= 1; 0: ceil(20 s / dt) (the 20 s of Fig. 4.5)
  int substeps = 5;   ///< exact sub-steps per period, >= 1
  std::uint64_t seed = 1;
  /// The QP budget per step, > 0 (overrides the spec's deadline_ms).
  std::optional<double> deadline_seconds;
  /// Steps of every run whose QP gets an expired deadline (forced fallbacks).
  std::vector<int> overrun_steps;
  std::string controller_path;  ///< a controller file to use instead of designing
  int keep_runs = 0;            ///< record the first K runs (states, estimates, inputs)
  ProgressSink progress;
};

/// Throws InvalidInput (bad options, the spec's mpc section, a controller file that does not
/// match the spec, a deadline <= 0), IoError (the controller file cannot be read), and what
/// designMpc and MpcController::reset throw (Infeasible: no feasible initial plan for x̂(t_0)).
[[nodiscard]] MpcJobResult runMpcJob(const ProblemSpec& spec, const MpcJobOptions& options);

}  // namespace safeset
