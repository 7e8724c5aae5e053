#include "safeset/filter/nonlinear_plant.hpp"

#include <boost/numeric/odeint.hpp>

#include <cmath>
#include <string>
#include <utility>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

constexpr const char* kQuadrotorLongitudinal = "quadrotor_longitudinal_6d";

// The defaults of (5.13) (Sec. 5.5.3).
std::map<std::string, double> quadrotorDefaults() {
  return {{"g", 9.81}, {"d0", 70.0}, {"d1", 17.0}, {"n0", 55.0}, {"n1", 0.89 / 1.4}};
}

std::string joined(const std::map<std::string, double>& values) {
  std::string out;
  for (const auto& [name, value] : values) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

std::vector<std::string> nonlinearPlantKinds() { return {kQuadrotorLongitudinal}; }

NonlinearPlant::NonlinearPlant(std::string_view kind, const std::map<std::string, double>& parameters, double tolerance)
    : kind_(kind), tolerance_(tolerance) {
  require(kind == kQuadrotorLongitudinal, "nonlinear plant: unknown kind '" + std::string(kind) +
                                              "' (known: " + std::string(kQuadrotorLongitudinal) + ")");
  require(std::isfinite(tolerance) && tolerance > 0.0 && tolerance <= 1e-3,
          "nonlinear plant: the integration tolerance must be in (0, 1e-3]");
  nx_ = 6;
  nu_ = 2;
  parameters_ = quadrotorDefaults();
  for (const auto& [name, value] : parameters) {
    auto entry = parameters_.find(name);
    require(entry != parameters_.end(), "nonlinear plant " + kind_ + ": unknown parameter '" + name + "' (known: " +
                                            joined(parameters_) + ")");
    require(std::isfinite(value), "nonlinear plant " + kind_ + ": parameter '" + name + "' must be finite");
    entry->second = value;
  }
  g_ = parameters_.at("g");
  d0_ = parameters_.at("d0");
  d1_ = parameters_.at("d1");
  n0_ = parameters_.at("n0");
  n1_ = parameters_.at("n1");
  require(n1_ != 0.0, "nonlinear plant " + kind_ + ": n1 must be nonzero (the hover thrust is g/n1)");
}

Vector NonlinearPlant::derivative(const Vector& x, const Vector& u) const {
  require(x.size() == nx_ && u.size() == nu_, "nonlinear plant " + kind_ + ": x must have " + std::to_string(nx_) +
                                                  " and u " + std::to_string(nu_) + " entries");
  const double thrust = n1_ * (u[0] + g_ / n1_);  // u1 is relative to the hover thrust g/n1
  Vector f(6);  // (5.13)
  f << x[2], x[3], thrust * std::sin(x[4]), thrust * std::cos(x[4]) - g_, x[5], -d0_ * x[4] - d1_ * x[5] + n0_ * u[1];
  return f;
}

Vector NonlinearPlant::advance(const Vector& x, const Vector& u, const Vector& d, double h) const {
  require(x.size() == nx_ && u.size() == nu_ && d.size() == nx_,
          "nonlinear plant " + kind_ + ": x, d must have " + std::to_string(nx_) + " and u " + std::to_string(nu_) +
              " entries");
  requireFinite(x, "nonlinear plant: x");
  requireFinite(u, "nonlinear plant: u");
  requireFinite(d, "nonlinear plant: d");
  require(std::isfinite(h) && h > 0.0, "nonlinear plant: the interval must be positive");
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  State state(x.data(), x.data() + x.size());
  Vector xi(nx_);
  const auto rhs = [&](const State& s, State& ds, double /*t*/) {
    for (Index i = 0; i < nx_; ++i) xi[i] = s[static_cast<size_t>(i)];
    const Vector f = derivative(xi, u) + d;
    for (Index i = 0; i < nx_; ++i) ds[static_cast<size_t>(i)] = f[i];
  };
  auto stepper = odeint::make_controlled(tolerance_, tolerance_, odeint::runge_kutta_dopri5<State>());
  odeint::integrate_adaptive(stepper, rhs, state, 0.0, h, h / 10.0);
  Vector out(nx_);
  for (Index i = 0; i < nx_; ++i) out[i] = state[static_cast<size_t>(i)];
  if (!out.allFinite()) throw Error(ErrorCode::SolverFailure, "nonlinear plant " + kind_ + ": the state diverged");
  return out;
}

Matrix NonlinearPlant::linearA() const {
  Matrix A = Matrix::Zero(6, 6);  // ∂f/∂x of (5.13) at hover: n1 (g/n1) cos 0 = g
  A(0, 2) = 1.0;
  A(1, 3) = 1.0;
  A(2, 4) = g_;
  A(4, 5) = 1.0;
  A(5, 4) = -d0_;
  A(5, 5) = -d1_;
  return A;
}

Matrix NonlinearPlant::linearB() const {
  Matrix B = Matrix::Zero(6, 2);  // ∂f/∂u: ∂ẋ4/∂u1 = n1 cos 0, ∂ẋ6/∂u2 = n0
  B(3, 0) = n1_;
  B(5, 1) = n0_;
  return B;
}

}  // namespace safeset
