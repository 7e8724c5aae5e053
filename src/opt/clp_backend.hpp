#pragma once
// The Clp back-end of solveLp (lp_solver_clp.cpp). solveLp (lp_solver.cpp) chooses between it and
// the structured interior point method.
#include "safeset/opt/lp_solver.hpp"

namespace safeset::detail {

/// solveLp with COIN-OR Clp; Automatic and StructuredBarrier mean Clp's own automatic choice.
[[nodiscard]] LpSolution solveLpWithClp(const LinearProgram& lp, const LpOptions& options);

/// InvalidInput for options out of range (every solveLp path checks them first).
void validateLpOptions(const LpOptions& options);

}  // namespace safeset::detail
