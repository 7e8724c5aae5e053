#pragma once
/// Output-feedback plants shared by the mpc tests: the platoon of Sec. 4.5.1 (Table 4.1) and a
/// small random detectable DT plant.
#include <Eigen/Eigenvalues>
#include <random>

#include "safeset/mpc/observer.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset::test {

/// A sampled plant with its output model, E(t_0), X, U and the feedback gain K of (4.5).
struct OutputFeedbackPlant {
  SampledModel model;
  OutputModel output;
  Zonotope initial_error;  ///< E(t_0)
  HPolytope state_constraints;
  HPolytope input_constraints;
  Matrix K;
};

/// Vehicle platoon of Sec. 4.5.1 (model (3.24)/(3.25) with T_i = 0.5 s, i.e. 1/T_i = 2), dt =
/// 0.15 s, a^(0) ∈ [-1, 1] on ė_1, K of (3.26) (u = +K x̂), C_D selecting e_i and ė_i,
/// V_D = [-0.05, 0.05]^6, E(t_0) = [-0.5, 0.5]^9, Table 4.1's X and U.
inline OutputFeedbackPlant platoon() {
  LinearSystem s;
  s.A = Matrix::Zero(9, 9);
  s.B = Matrix::Zero(9, 3);
  for (Index i = 0; i < 3; ++i) {
    const Index e = 3 * i;
    s.A(e, e + 1) = 1.0;        // ė_i
    s.A(e + 1, e + 2) = -1.0;   // −a_i
    if (i > 0) s.A(e + 1, e - 1) = 1.0;  // +a_{i−1}
    s.A(e + 2, e + 2) = -2.0;   // −a_i / T_i
    s.B(e + 2, i) = 2.0;        // u_i / T_i
  }
  s.E = Matrix::Zero(9, 1);
  s.E(1, 0) = 1.0;  // the leader's acceleration a^(0)
  s.dt = 0.15;
  OutputFeedbackPlant p;
  p.model = discretize(s, Zonotope(Vector::Zero(1), Matrix{{1.0}}));
  p.output.C_D = Matrix::Zero(6, 9);
  for (Index i = 0; i < 3; ++i) {
    p.output.C_D(2 * i, 3 * i) = 1.0;
    p.output.C_D(2 * i + 1, 3 * i + 1) = 1.0;
  }
  p.output.V_D = Interval::symmetric(Vector::Constant(6, 0.05)).toZonotope();
  p.initial_error = Interval::symmetric(Vector::Constant(9, 0.5)).toZonotope();
  Vector x_bound(9);
  x_bound << 10, 5, 8, 10, 5, 8, 10, 5, 8;
  p.state_constraints = Interval::symmetric(x_bound).toPolytope();
  p.input_constraints = Interval::symmetric(Vector::Constant(3, 8.0)).toPolytope();
  p.K = Matrix{{0.8025, 2.4340, -0.7877, -0.4099, 0.2135, -0.0225, -0.0971, 0.1813, -0.0473},
               {0.4359, 1.9070, -0.0377, 0.5968, 1.8129, -0.6198, -0.2975, 0.0647, -0.0398},
               {0.3566, 1.7865, -0.0482, 0.4236, 1.6284, -0.0438, 0.6363, 1.5360, -0.5678}};
  return p;
}

/// Quadrotor of Sec. 4.5.2 linearized around hover (CH4_CH5.md §2.3, CORA's model facts):
/// dt = 0.15 s, wind [-0.01, 0.01]^3 on the velocities, C_D = I, V_D = [-0.003, 0.003]^12,
/// E(t_0) = [-0.03, 0.03]^12, the Table of Sec. 4.5.2 for X and U, K = dlqr(A_D, B_D, I, 100 I)
/// (the thesis does not say whether the LQR is CT or DT).
inline OutputFeedbackPlant quadrotor() {
  constexpr double g = 9.81;
  constexpr double pi = 3.14159265358979323846;
  LinearSystem s;
  s.A = Matrix::Zero(12, 12);
  for (Index i = 0; i < 3; ++i) {
    s.A(i, i + 3) = 1.0;  // position' = velocity
    s.A(i + 6, i + 9) = 1.0;  // angle' = angular velocity
  }
  s.A(3, 7) = -g;
  s.A(4, 6) = g;
  s.B = Matrix::Zero(12, 4);
  s.B(5, 0) = 1.0;
  s.B(9, 1) = 1.0;
  s.B(10, 2) = 1.0;
  s.B(11, 3) = 1.0;
  s.E = Matrix::Zero(12, 3);
  s.E(3, 0) = s.E(4, 1) = s.E(5, 2) = 1.0;
  s.dt = 0.15;
  OutputFeedbackPlant p;
  p.model = discretize(s, Interval::symmetric(Vector::Constant(3, 0.01)).toZonotope());
  p.output.C_D = Matrix::Identity(12, 12);
  p.output.V_D = Interval::symmetric(Vector::Constant(12, 0.003)).toZonotope();
  p.initial_error = Interval::symmetric(Vector::Constant(12, 0.03)).toZonotope();
  Vector x_bound = Vector::Constant(12, 3.0);
  x_bound(6) = x_bound(7) = pi / 4.0;
  x_bound(8) = pi;
  p.state_constraints = Interval::symmetric(x_bound).toPolytope();
  Vector u_lower(4), u_upper(4);
  u_lower << -9.81, -0.5, -0.5, -0.5;
  u_upper << 2.38, 0.5, 0.5, 0.5;
  p.input_constraints = Interval(u_lower, u_upper).toPolytope();
  p.K = dlqr(p.model.A_D, p.model.B_D, Matrix::Identity(12, 12), 100.0 * Matrix::Identity(4, 4));
  return p;
}

/// A random DT plant with n_x = 3, n_u = 1, n_y = 1 (generic, hence observable), ρ(A) about
/// 1.1, W = [-0.01, 0.01]^3, V_D = [-0.01, 0.01], E(t_0) = [-0.1, 0.1]^3, X = [-5, 5]^3,
/// U = [-5, 5] and K = dlqr(A, B, I, I).
inline OutputFeedbackPlant randomDetectablePlant(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto random = [&](Index rows, Index cols) {
    Matrix m(rows, cols);
    for (Index j = 0; j < cols; ++j)
      for (Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
    return m;
  };
  LinearSystem s;
  s.time = TimeDomain::Discrete;
  s.A = random(3, 3);
  s.A *= 1.1 / Eigen::EigenSolver<Matrix>(s.A).eigenvalues().cwiseAbs().maxCoeff();
  s.B = random(3, 1);
  s.E = Matrix::Identity(3, 3);
  s.dt = 1.0;
  OutputFeedbackPlant p;
  p.model = discretize(s, Interval::symmetric(Vector::Constant(3, 0.01)).toZonotope());
  p.output.C_D = random(1, 3);
  p.output.V_D = Interval::symmetric(Vector::Constant(1, 0.01)).toZonotope();
  p.initial_error = Interval::symmetric(Vector::Constant(3, 0.1)).toZonotope();
  p.state_constraints = Interval::symmetric(Vector::Constant(3, 5.0)).toPolytope();
  p.input_constraints = Interval::symmetric(Vector::Constant(1, 5.0)).toPolytope();
  p.K = dlqr(s.A, s.B, Matrix::Identity(3, 3), Matrix::Identity(1, 1));
  return p;
}

/// A point c + G λ of z with λ uniform in [-1, 1]^gen, or bang-bang (λ_j = ±1) if `extreme`.
inline Vector randomPoint(const Zonotope& z, std::mt19937& rng, bool extreme) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Vector lambda(z.numGenerators());
  for (Index j = 0; j < lambda.size(); ++j) {
    const double u = uniform(rng);
    lambda(j) = extreme ? (u < 0.0 ? -1.0 : 1.0) : u;
  }
  return z.center() + z.generators() * lambda;
}

}  // namespace safeset::test
