#include "safeset/reach/linear_system.hpp"

#include <cmath>

#include "safeset/core/error.hpp"

namespace safeset {

void LinearSystem::validate() const {
  require(A.rows() > 0 && A.rows() == A.cols(),
          "system.A: must be a non-empty square matrix, got " + std::to_string(A.rows()) + "x" +
              std::to_string(A.cols()));
  require(B.rows() == A.rows() && B.cols() > 0,
          "system.B: must have " + std::to_string(A.rows()) + " rows and at least one column, got " +
              std::to_string(B.rows()) + "x" + std::to_string(B.cols()));
  require(E.rows() == A.rows() && E.cols() > 0,
          "system.E: must have " + std::to_string(A.rows()) + " rows, got " +
              std::to_string(E.rows()) + "x" + std::to_string(E.cols()));
  requireFinite(A, "system.A");
  requireFinite(B, "system.B");
  requireFinite(E, "system.E");
  require(std::isfinite(dt) && dt > 0.0, "system.dt: must be a positive finite number");
}

}  // namespace safeset
