#pragma once
/// Named nonlinear continuous-time plants, the "true systems" of the Chapter 5 examples whose
/// training data and closed loop come from integrating an ODE (Sec. 5.5.3):
///   ẋ = f(x, u) + d,  u and d = E w held constant over each sampling period (zero-order hold),
/// integrated by the Runge–Kutta–Dormand–Prince pair (Boost.Odeint runge_kutta_dopri5, the
/// method of MATLAB's ode45 that the dissertation uses) with absolute and relative error
/// tolerance `tolerance` (default 1e-10; the dissertation gives none, CH4_CH5.md §5 item 19).
///
/// The registry has one plant:
///   quadrotor_longitudinal_6d  (5.13), the longitudinal quadrotor of Sec. 5.5.3, in the shifted
///       coordinates of the example: x2 is the height minus 1.15 (f does not depend on x2, so
///       the shift only moves X and x(t_0)) and u1 the thrust minus the hover thrust g/n1, so
///       that 0 ∈ X, U and (x, u) = (0, 0) is an equilibrium:
///         ẋ1 = x3, ẋ2 = x4, ẋ3 = n1 (u1 + g/n1) sin x5, ẋ4 = n1 (u1 + g/n1) cos x5 − g,
///         ẋ5 = x6, ẋ6 = −d0 x5 − d1 x6 + n0 u2;
///       parameters g = 9.81, d0 = 70, d1 = 17, n0 = 55, n1 = 0.89/1.4 (the dissertation's values
///       are the defaults).
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "safeset/core/linalg.hpp"

namespace safeset {

/// The kinds of the registry, for messages and docs.
[[nodiscard]] std::vector<std::string> nonlinearPlantKinds();

class NonlinearPlant {
 public:
  /// `kind` from nonlinearPlantKinds(); `parameters` override the defaults of the kind.
  /// InvalidInput on an unknown kind or parameter name, a non-finite value, or tolerance not in
  /// (0, 1e-3].
  NonlinearPlant(std::string_view kind, const std::map<std::string, double>& parameters = {},
                 double tolerance = 1e-10);

  [[nodiscard]] const std::string& kind() const { return kind_; }
  [[nodiscard]] Index nx() const { return nx_; }
  [[nodiscard]] Index nu() const { return nu_; }
  /// Every parameter with its value (defaults included).
  [[nodiscard]] const std::map<std::string, double>& parameters() const { return parameters_; }

  /// f(x, u). InvalidInput on wrong sizes.
  [[nodiscard]] Vector derivative(const Vector& x, const Vector& u) const;
  /// x(t + h) of ẋ = f(x, u) + d from x(t) = x with u and d (n_x) held; h > 0. InvalidInput on
  /// wrong sizes, non-finite entries or h <= 0; SolverFailure if the integration leaves the finite
  /// range.
  [[nodiscard]] Vector advance(const Vector& x, const Vector& u, const Vector& d, double h) const;
  /// The linearisation at (x, u) = (0, 0): A = ∂f/∂x, B = ∂f/∂u (analytic).
  [[nodiscard]] Matrix linearA() const;
  [[nodiscard]] Matrix linearB() const;

 private:
  std::string kind_;
  Index nx_ = 0, nu_ = 0;
  std::map<std::string, double> parameters_;
  double tolerance_ = 1e-10;
  // (5.13) with its parameters read once.
  double g_ = 0.0, d0_ = 0.0, d1_ = 0.0, n0_ = 0.0, n1_ = 0.0;
};

}  // namespace safeset
