#include "safeset/mpc/output_feedback_reach.hpp"

#include <algorithm>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/reach/affine_reach.hpp"
#include "safeset/sets/reduce.hpp"

namespace safeset {
namespace {

void requireGain(const SampledModel& model, const Matrix& K, const char* what) {
  require(K.rows() == model.nu() && K.cols() == model.nx(),
          std::string(what) + ": K must be " + std::to_string(model.nu()) + "x" + std::to_string(model.nx()) +
              ", got " + std::to_string(K.rows()) + "x" + std::to_string(K.cols()));
  requireFinite(K, std::string(what) + ": K");
}

}  // namespace

UncontrollableTube uncontrollableReach(const SampledModel& model, const Matrix& K, const LuenbergerObserver& observer,
                                       const ErrorSets& errors, int start, int steps,
                                       const DisturbanceReachOptions& options) {
  requireGain(model, K, "uncontrollable reach");
  require(start >= 0, "uncontrollable reach: the start index k must be >= 0");
  require(steps >= 0, "uncontrollable reach: steps must be >= 0");
  require(options.estimation_error.dim() == 0,
          "uncontrollable reach: options.estimation_error must be empty (the tube tracks x - x^ itself)");
  require(options.max_generators == 0 || options.max_generators >= model.nx(),
          "uncontrollable reach: options.max_generators must be 0 or >= n_x");
  require(errors.bound.dim() == model.nx() && errors.horizon() >= 0 &&
              errors.transient.front().dim() == model.nx(),
          "uncontrollable reach: the error sets must have dimension n_x = " + std::to_string(model.nx()));
  require(observer.nx() == model.nx() && observer.nu() == model.nu() &&
              observer.A_D().isApprox(model.A_D, 1e-12) && observer.B_D().isApprox(model.B_D, 1e-12),
          "uncontrollable reach: the observer must belong to the sampled model (same A_D, B_D)");
  const Index nx = model.nx();
  const Index nu = model.nu();
  // The joint zonotope of q = [x; ξ] (ξ = x − x̂) of the uncontrollable part, in which x̂ = x − ξ
  // and u = K x̂ share the generators of x and ξ: one step of the plant (2.23a) under u = K x̂
  // and of the error (4.3a) driven by the same w_D:
  //   x' = [A_D B_D] [x; K (x − ξ)] + w_D,   ξ' = (A_D − L C_D) ξ + w_D − L v_D.
  const Matrix to_augmented = (Matrix(nx + nu, 2 * nx) << Matrix::Identity(nx, nx), Matrix::Zero(nx, nx), K, -K)
                                  .finished();  // [x; u] = [x; K x̂]
  const Matrix to_estimate = (Matrix(nx, 2 * nx) << Matrix::Identity(nx, nx), -Matrix::Identity(nx, nx)).finished();
  Matrix transition = Matrix::Zero(2 * nx, 2 * nx);
  transition.topRows(nx) = model.exp_A_aug.topRows(nx) * to_augmented;
  transition.bottomRightCorner(nx, nx) = observer.errorDynamics();
  const Zonotope W = model.W_D();
  const Zonotope joint_disturbance =
      W.stack(W) + Matrix((Matrix(2 * nx, observer.ny()) << Matrix::Zero(nx, observer.ny()), -observer.L()).finished()) *
                       observer.output().V_D;
  const double order = std::max(1.0, static_cast<double>(options.max_generators) / static_cast<double>(2 * nx));

  UncontrollableTube tube;
  tube.start = start;
  tube.time_point.reserve(static_cast<size_t>(steps) + 1);
  tube.time_interval.reserve(static_cast<size_t>(steps));
  tube.estimate.reserve(static_cast<size_t>(steps) + 1);
  // (4.6a) with Z_x̂ = {0}, c_u = 0: x = ξ ∈ E(t_k), x̂ = 0, so the input K x̂ carries no error.
  const Zonotope& initial = errors.at(start);
  Zonotope joint = initial.stack(initial);
  for (int i = 0;; ++i) {
    tube.time_point.push_back(to_augmented * joint);
    tube.estimate.push_back(to_estimate * joint);
    if (i == steps) break;
    tube.time_interval.push_back(reachTimeInterval(model, tube.time_point.back()));  // (4.7)
    joint = transition * joint + joint_disturbance;
    if (options.max_generators > 0 && joint.numGenerators() > options.max_generators)
      joint = reduce(joint, order, options.reduction);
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
