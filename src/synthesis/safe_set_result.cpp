// The problem-shape checks shared by the safe-set methods.
#include "safeset/synthesis/safe_set_result.hpp"

#include "safeset/core/error.hpp"
#include "safeset/core/linalg.hpp"
#include "safeset/sets/containment.hpp"

namespace safeset {

void requireProblemShape(const SafeSetProblem& problem, std::string_view method, bool needs_K,
                         bool supports_output_feedback) {
  const std::string id(method);
  const Index nx = problem.model.nx(), nu = problem.model.nu();
  if (problem.estimation_error.dim() > 0) {
    require(supports_output_feedback, id + ": output feedback (an estimation error set) is not supported");
    require(problem.estimation_error.dim() == nx, id + ": the estimation error set has dimension " +
                                                      std::to_string(problem.estimation_error.dim()) +
                                                      ", expected n_x = " + std::to_string(nx));
    require(containsPoint(problem.estimation_error, Vector::Zero(nx)),
            id + ": the estimation error set must contain the origin");
  }
  require(problem.state_constraints.dim() == nx, id + ": state constraints have dimension " +
                                                     std::to_string(problem.state_constraints.dim()) +
                                                     ", expected n_x = " + std::to_string(nx));
  require(problem.input_constraints.dim() == nu, id + ": input constraints have dimension " +
                                                     std::to_string(problem.input_constraints.dim()) +
                                                     ", expected n_u = " + std::to_string(nu));
  if (!needs_K) return;
  require(problem.K.rows() == nu && problem.K.cols() == nx,
          id + ": K must be given as " + std::to_string(nu) + "x" + std::to_string(nx) + ", got " +
              std::to_string(problem.K.rows()) + "x" + std::to_string(problem.K.cols()));
  requireFinite(problem.K, id + ": K");
}

}  // namespace safeset
