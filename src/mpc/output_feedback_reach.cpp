#include "safeset/mpc/output_feedback_reach.hpp"

#include <string>

#include "safeset/core/error.hpp"
#include "safeset/reach/affine_reach.hpp"

namespace safeset {
namespace {

void requireGain(const SampledModel& model, const Matrix& K, const char* what) {
  require(K.rows() == model.nu() && K.cols() == model.nx(),
          std::string(what) + ": K must be " + std::to_string(model.nu()) + "x" + std::to_string(model.nx()) +
              ", got " + std::to_string(K.rows()) + "x" + std::to_string(K.cols()));
  requireFinite(K, std::string(what) + ": K");
}

/// [{0}; −K E]: the estimation error in the input rows of (4.6c).
Zonotope inputError(const Matrix& K, const Zonotope& error) {
  return Zonotope::origin(K.cols()).cartesianProduct(Matrix(-K) * error);
}

}  // namespace

UncontrollableTube uncontrollableReach(const SampledModel& model, const Matrix& K, const ErrorSets& errors,
                                       int start, int steps, const DisturbanceReachOptions& options) {
  requireGain(model, K, "uncontrollable reach");
  require(start >= 0, "uncontrollable reach: the start index k must be >= 0");
  require(steps >= 0, "uncontrollable reach: steps must be >= 0");
  require(options.estimation_error.dim() == 0,
          "uncontrollable reach: options.estimation_error must be empty (the tube adds E(t_{k+i}) itself)");
  require(errors.bound.dim() == model.nx() && errors.horizon() >= 0 &&
              errors.transient.front().dim() == model.nx(),
          "uncontrollable reach: the error sets must have dimension n_x = " + std::to_string(model.nx()));
  UncontrollableTube tube;
  tube.start = start;
  tube.time_point.reserve(static_cast<size_t>(steps) + 1);
  tube.time_interval.reserve(static_cast<size_t>(steps));
  // (4.6a) with Z_x̂ = {0}, c_u = 0: the input at t_k is K x̂(t_k) + c_u, free of the error.
  tube.time_point.push_back(errors.at(start).cartesianProduct(Zonotope::origin(model.nu())));
  for (int i = 0; i < steps; ++i) {
    const Zonotope& current = tube.time_point.back();
    tube.time_interval.push_back(reachTimeInterval(model, current));  // (4.7)
    // (4.6b) then (4.6c): [X; K X] from the reach operator, the error of time k + i + 1 added
    // to the input rows only.
    const Zonotope next = nextClosedLoopTimePoint(model, K, current, true, options);
    tube.time_point.push_back(next + inputError(K, errors.at(start + i + 1)));
  }
  return tube;
}

ControllableMaps controllableMaps(const SampledModel& model, const Matrix& K, int horizon) {
  requireGain(model, K, "controllable maps");
  require(horizon >= 1, "controllable maps: the horizon N must be >= 1");
  const Index nx = model.nx();
  const Index nu = model.nu();
  const Index n = model.naug();
  const Index parameters = nx + static_cast<Index>(horizon) * nu;
  ControllableMaps maps;
  maps.horizon = horizon;
  // a_i is linear in p, so its matrix is propagated as the generator matrix of the zonotope
  // <0, map> by the same closed-loop step as every reachable set (reach/reachable_set.hpp,
  // without disturbance); the correction c_u(t_i) then adds identity columns to the input rows.
  const auto withCorrection = [&](Zonotope augmented, int i) {
    Matrix map = augmented.generators();
    map.block(nx, nx + static_cast<Index>(i) * nu, nu, nu) += Matrix::Identity(nu, nu);
    return Zonotope(Vector::Zero(n), std::move(map));
  };
  Matrix state_map = Matrix::Zero(nx, parameters);
  state_map.leftCols(nx) = Matrix::Identity(nx, nx);
  Zonotope point = withCorrection(augmentWithFeedback(Zonotope(Vector::Zero(nx), state_map), K), 0);
  for (int i = 0; i < horizon; ++i) {
    maps.time_point.push_back(point.generators());
    const Zonotope next = nextClosedLoopTimePoint(model, K, point, false);
    if (i + 1 == horizon) {
      maps.terminal_state = next.generators().topRows(nx);
    } else {
      point = withCorrection(next, i + 1);
    }
  }

  // (2.22b) of a point from its one implementation for affine sets, timeIntervalHomogeneous
  // with the entries of a as variables 0..n−1, no generator columns, and s (>= |a|) as
  // variables n..2n−1; evaluated at unit vectors, the centre gives P_c, the first generator
  // (the only variable one: ½(I − e) a) gives S, the box block R_F.
  const VariableMatrix center{0, n, 1, n};
  const VariableMatrix no_generators{n, n, 0, n};
  const VariableMatrix abs_center{n, n, 1, n};
  const AffineZonotope interval = timeIntervalHomogeneous(model, center, no_generators, abs_center);
  maps.interval_center = Matrix::Zero(n, n);
  maps.interval_segment = Matrix::Zero(n, n);
  for (Index j = 0; j < n; ++j) {
    Vector unit = Vector::Zero(2 * n);
    unit(j) = 1.0;
    const Zonotope at = interval.evaluate(unit);
    maps.interval_center.col(j) = at.center();
    if (model.continuous()) maps.interval_segment.col(j) = at.generators().col(0);
  }
  maps.interval_box_weights =
      interval.box_weights.cols() == n ? interval.box_weights : Matrix(Matrix::Zero(n, n));
  return maps;
}

Zonotope controllableTimeInterval(const ControllableMaps& maps, const Vector& point, const Vector& bound) {
  const Index n = maps.interval_center.rows();
  require(point.size() == n && bound.size() == n,
          "controllable time interval: the point and the bound must have n_x + n_u = " + std::to_string(n) +
              " entries");
  Matrix generators = Matrix::Zero(n, 1 + n);
  generators.col(0) = maps.interval_segment * point;
  generators.rightCols(n) = (maps.interval_box_weights * bound).asDiagonal();
  return Zonotope(maps.interval_center * point, std::move(generators));
}

}  // namespace safeset
