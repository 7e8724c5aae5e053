#pragma once
// Internal to safeset_opt: primal residual of a point on the unscaled data of a LinearProgram,
// shared by every back-end (docs/numerics.md §6.2: never trust a back-end's own feasibility claim).
#include <string>

#include "safeset/opt/linear_program.hpp"

namespace safeset::detail {

struct ResidualCheck {
  double max_abs = 0.0;   ///< absolute max violation of rows and bounds
  bool accepted = true;   ///< every violation within tolerance * (1 + scale), see below
};

/// Computes activity = A x and checks l <= A x <= u and the bounds. A violation counts as
/// accepted if it is <= tolerance * (1 + scale), where scale is max(|violated bound|,
/// sum_j |a_ij x_j|) for a row and |violated bound| for a bound. NaN entries are rejected.
ResidualCheck checkResidual(const LinearProgram& lp, const SparseMatrix& a, const Vector& x,
                            double tolerance, Vector& activity);

/// "1.23e-05": residuals in solver messages (std::to_string would print 0.000000).
std::string formatNumber(double v);

}  // namespace safeset::detail
