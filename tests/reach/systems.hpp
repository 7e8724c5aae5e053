#pragma once
/// Plants shared by the reach tests.
#include "safeset/reach/linear_system.hpp"

namespace safeset::test {

/// CT double integrator x'' = u + w, E = I (dissertation Section 3.6.1).
inline LinearSystem doubleIntegratorCT(double dt = 0.1) {
  LinearSystem s;
  s.A = Matrix{{0.0, 1.0}, {0.0, 0.0}};
  s.B = Matrix{{0.0}, {1.0}};
  s.E = Matrix::Identity(2, 2);
  s.dt = dt;
  return s;
}

}  // namespace safeset::test
