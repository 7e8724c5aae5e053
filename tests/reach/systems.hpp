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

/// DT double integrator of Section 3.6.2: A = [[1, 1], [0, 1]], B = [0; 1], E = [1; 1].
inline LinearSystem doubleIntegratorDT() {
  LinearSystem s;
  s.time = TimeDomain::Discrete;
  s.A = Matrix{{1.0, 1.0}, {0.0, 1.0}};
  s.B = Matrix{{0.0}, {1.0}};
  s.E = Matrix{{1.0}, {1.0}};
  s.dt = 1.0;
  return s;
}

}  // namespace safeset::test
