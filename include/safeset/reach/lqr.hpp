#pragma once
/// Discrete LQR and stabilisability for the sampled pair (A_D, B_D).
#include "safeset/core/linalg.hpp"

namespace safeset {

/// K of u = K x minimising sum x^T Q x + u^T R u for x+ = A x + B u (note the sign: A + B K is
/// Schur). Preconditions: Q symmetric PSD, R symmetric PD, (A, B) stabilizable; throws
/// InvalidInput naming the violated one, SolverFailure if the Riccati iteration does not converge.
Matrix dlqr(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R);

/// PBH test: rank [A - λI, B] = n for every eigenvalue |λ| >= 1 (DT sense).
bool isStabilizable(const Matrix& A, const Matrix& B, double tol = 1e-9);

/// max |eig(M)|.
double spectralRadius(const Matrix& M);

}  // namespace safeset
