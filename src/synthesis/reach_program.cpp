#include "safeset/synthesis/reach_program.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/sets/reduce.hpp"

namespace safeset {
namespace {

using Kind = InitialSetParameterization::Kind;

/// Every row h_i of P tightened by backoff · (1 + |h_i|) (SynthesisTolerances).
HPolytope backedOff(const HPolytope& polytope, double backoff) {
  const Vector& h = polytope.h();
  return HPolytope(polytope.H(), h - backoff * (Vector::Ones(h.size()) + h.cwiseAbs()));
}

void fixToValues(LinearProgram& lp, const VariableMatrix& vars, const Matrix& values) {
  for (Index j = 0; j < vars.cols; ++j)
    for (Index i = 0; i < vars.rows; ++i) lp.setBounds(vars(i, j), values(i, j), values(i, j));
}

void requireBackoff(double backoff, const char* what) {
  require(std::isfinite(backoff) && backoff >= 0.0 && backoff < 1.0,
          std::string(what) + ": backoff must be in [0, 1)");
}

}  // namespace

struct ReachProgram::Impl {
  LinearProgram* lp = nullptr;
  SampledModel model;
  InitialSetParameterization initial;
  ReachProgramOptions options;
  Index nx = 0, nu = 0, n = 0, m = 0, gw = 0;
  VariableMatrix init_center, init_scaling, init_generators;
  std::vector<VariableMatrix> centers, generators;            // augmented, k = 0..N
  std::vector<VariableMatrix> corr_centers, corr_generators;  // StateFeedback, k = 0..N-1
  std::vector<std::optional<VariableMatrix>> abs_sums;        // time-interval epigraphs, k < N
  std::vector<Zonotope> const_points, const_intervals;
  Zonotope disturbance;  // W~ as used, augmented
  DisturbanceReachOptions reach_options;  // StateFeedback: of the constant parts
  /// The rows whose right-hand sides hold a constant part (constrainIntervals,
  /// constrainInputPoints), for setDisturbance: face rows first.. of `polytope` tightened by the
  /// constant part of step k (time interval or point), backed off, minus the affine zonotope's
  /// constant terms (its centre offset and constant generators, as addContainmentRows).
  struct TightenedRows {
    Index first = 0;
    HPolytope polytope;
    int step = 0;
    bool interval = false;
    double backoff = 0.0;
    Vector center_offset;
    Matrix constant_generators;
  };
  std::vector<TightenedRows> tightened;
  /// A row whose matrix holds the constant part (the (2.15) rows of addTerminalInZonotope /
  /// addTerminalInInitialSet carry its generators as columns): setDisturbance refuses.
  bool constant_part_in_matrix = false;

  void addTightenedRows(const AffineZonotope& z, const HPolytope& polytope, int k, bool interval, double backoff) {
    const Zonotope& constant = interval ? const_intervals[static_cast<size_t>(k)] : const_points[static_cast<size_t>(k)];
    const Index first = addContainmentRows(*lp, z, backedOff(tightenByDisturbance(polytope, constant), backoff));
    tightened.push_back({first, polytope, k, interval, backoff, z.center_offset, z.constant_generators});
  }

  [[nodiscard]] bool intervalsAsPoints() const { return options.sampling_times_only || !model.continuous(); }

  void requireStep(int k, int last, const char* what) const {
    require(k >= 0 && k <= last, std::string(what) + ": step " + std::to_string(k) + " outside 0.." +
                                     std::to_string(last));
  }

  /// Π_x R~(t_N) = state rows of the variable part ⊕ Π_x of the constant part.
  [[nodiscard]] AffineZonotope terminalStateSet() const {
    const size_t last = static_cast<size_t>(options.steps);
    return affineZonotope(centers[last], generators[last]).project(0, nx) +
           const_points[last].project(0, nx).withoutZeroGenerators();
  }

  [[nodiscard]] ScaledZonotopeVariables initialOuter() const {
    require(initial.kind != Kind::FreeGenerators,
            "ReachProgram: Z_x(t_0) with free generators cannot be the outer set of (2.15)");
    ScaledZonotopeVariables outer;
    outer.center_offset = initial.fixed_center ? *initial.fixed_center : Vector::Zero(nx);
    outer.center = init_center;
    outer.generators = initial.fixed_generators;
    outer.scaling = init_scaling;
    return outer;
  }
};

ReachProgram::ReachProgram(LinearProgram& lp, const SampledModel& model, const InitialSetParameterization& initial,
                           const ReachProgramOptions& options)
    : impl_(std::make_shared<Impl>()) {
  Impl& p = *impl_;
  p.lp = &lp;
  p.model = model;
  p.initial = initial;
  p.options = options;
  p.nx = model.nx();
  p.nu = model.nu();
  p.n = model.naug();
  const Index nx = p.nx, nu = p.nu, n = p.n;
  const int N = options.steps;
  require(N >= 1, "ReachProgram: steps must be >= 1, got " + std::to_string(N));
  require(model.exp_A_aug.rows() == n && model.exp_A_aug.cols() == n, "ReachProgram: model is not discretized");
  const bool state_feedback = options.controller == ControllerKind::StateFeedback;
  if (state_feedback) {
    require(options.K.rows() == nu && options.K.cols() == nx,
            "ReachProgram: K must be " + std::to_string(nu) + "x" + std::to_string(nx) + " for state feedback");
    requireFinite(options.K, "ReachProgram: K");
    require(options.max_disturbance_generators == 0 || options.max_disturbance_generators >= nx,
            "ReachProgram: max_disturbance_generators must be 0 or >= n_x");
  }
  require(options.disturbance_order >= 0, "ReachProgram: disturbance_order must be >= 0");
  require(options.estimation_error.dim() == 0 || state_feedback,
          "ReachProgram: an estimation error (output feedback) needs the state feedback controller");

  // ---- Z_x(t_0) parameterization.
  if (initial.fixed_center) {
    require(initial.fixed_center->size() == nx, "ReachProgram: fixed_center must have n_x entries");
    requireFinite(*initial.fixed_center, "ReachProgram: fixed_center");
  }
  switch (initial.kind) {
    case Kind::GeneratorScaled:
      require(initial.fixed_generators.rows() == nx && initial.fixed_generators.cols() >= 1,
              "ReachProgram: fixed_generators must be n_x x m with m >= 1");
      require(std::isfinite(initial.min_scaling) && initial.min_scaling >= 0.0,
              "ReachProgram: min_scaling must be finite and >= 0");
      p.m = initial.fixed_generators.cols();
      break;
    case Kind::FreeGenerators:
      require(initial.free_generator_count >= 1, "ReachProgram: free_generator_count must be >= 1");
      p.m = initial.free_generator_count;
      break;
    case Kind::Fixed:
      require(initial.fixed_center.has_value(), "ReachProgram: a Fixed initial set needs fixed_center");
      require(initial.fixed_generators.rows() == nx, "ReachProgram: fixed_generators must have n_x rows");
      p.m = initial.fixed_generators.cols();
      break;
  }
  if (initial.kind != Kind::FreeGenerators) requireFinite(initial.fixed_generators, "ReachProgram: fixed_generators");
  const Index m = p.m;

  // ---- Constant parts (Theorem 3.6) or the disturbance carried in the variables (3.11).
  const size_t steps = static_cast<size_t>(N);
  Vector disturbance_center_x = Vector::Zero(nx);
  Matrix disturbance_generators_x(nx, 0);
  if (state_feedback) {
    DisturbanceReachOptions reach_options;
    reach_options.max_generators = options.max_disturbance_generators;
    // Output feedback (Sec. 4.3.3): the controller (4.5) u(t_k) = K x̂(t_k) + c_u(t_k) + G_u(t_k) λ
    // acts on the estimate x̂ = x − e, e(t_k) ∈ E, and λ is the parameter of x̂(t_0) in the program's
    // Z_x(t_0) (a set of estimates). The homogeneous part is (3.5) of Z_x(t_0) unchanged — its
    // state rows are the estimate at t_0, its input rows K x̂ + Z_u exactly. By Prop. 4.2 the
    // rest is the constant part R~(t_k, {0}, {0}, E):
    //   t_0:  [E; {0}]                        x(t_0) = x̂(t_0) + e(t_0)              (4.6a)
    //   t_k:  [X_k; K X_k] ⊕ [{0}; −K E],  X_k = Π_x R(dt, R~(t_{k−1})) ⊕ W_D        (4.6b, c)
    // (e(t_k), k >= 1, an independent term in the input rows: u = K x − K e). So the state rows
    // of every set are those of state feedback plus the propagated e(t_0), the input rows add
    // −K E; the time intervals follow by (4.7) = (2.22b). Containment in X × U and in the
    // terminal set (3.22c) then bound the true state x, and the safe set is Z_x(t_0) of x̂:
    // x̂(t_0) ∈ Z_x(t_0) guarantees the constraints (for x(t_0) ∈ Z, x̂ ∈ Z ⊕ (−E), (4.4b)).
    if (options.estimation_error.dim() > 0) {
      require(options.estimation_error.dim() == nx, "ReachProgram: estimation_error must have dimension n_x");
      reach_options.estimation_error = options.estimation_error.withoutZeroGenerators();
      reach_options.initial_set_of = InitialSetOf::Estimates;
    }
    p.reach_options = reach_options;
    ReachSequence seq = disturbanceReach(model, options.K, N, reach_options);
    p.const_points = std::move(seq.time_point);
    p.const_intervals = std::move(seq.time_interval);
    p.disturbance = model.W_aug;
  } else {
    Zonotope w_x = model.W_D().withoutZeroGenerators();
    if (options.disturbance_order > 0)
      w_x = reduce(w_x, static_cast<double>(options.disturbance_order), ReductionMethod::Girard);
    disturbance_center_x = w_x.center();
    disturbance_generators_x = w_x.generators();
    p.gw = w_x.numGenerators();
    p.disturbance = w_x.stack(Zonotope(Vector::Zero(nu), Matrix::Zero(nu, p.gw)));
    p.const_points.assign(steps + 1, Zonotope::origin(n));
    // (2.22b) adds W~ once to the interval set of the whole R~(t_k); DT: the time point itself.
    p.const_intervals.assign(steps, model.continuous() ? p.disturbance : Zonotope::origin(n));
  }

  // ---- Variables of steps 0..N, linked by equality rows (sparse, not condensed).
  for (size_t k = 0; k <= steps; ++k) {
    const Index cols = state_feedback ? m : m + static_cast<Index>(k) * p.gw;
    p.centers.push_back(addVariableMatrix(lp, n, 1));
    p.generators.push_back(addVariableMatrix(lp, n, cols));
  }
  const VariableMatrix c0 = p.centers[0].middleRows(0, nx), g0 = p.generators[0].middleRows(0, nx);
  if (initial.fixed_center) {
    fixToValues(lp, c0, *initial.fixed_center);
    p.init_center = {0, 0, 1, 0};
  } else {
    p.init_center = c0;
  }
  p.init_generators = g0;
  p.init_scaling = {0, 0, 1, 0};
  if (initial.kind == Kind::GeneratorScaled) {
    // (3.16c), (3.20b): G_x(t_0) = G_fixed diag(s).
    p.init_scaling = addVariableMatrix(lp, m, 1, initial.min_scaling, kInf);
    for (Index j = 0; j < m; ++j)
      for (Index i = 0; i < nx; ++i) {
        const double gij = initial.fixed_generators(i, j);
        if (gij == 0.0)
          lp.setBounds(g0(i, j), 0.0, 0.0);
        else
          lp.addRow({{g0(i, j), 1.0}, {p.init_scaling(j, 0), -gij}}, 0.0, 0.0);
      }
  } else if (initial.kind == Kind::Fixed) {
    fixToValues(lp, g0, initial.fixed_generators);
  }

  p.abs_sums.assign(steps, std::nullopt);
  for (size_t k = 0; k <= steps; ++k) {
    const VariableMatrix& a = p.centers[k];
    const VariableMatrix& h = p.generators[k];
    if (state_feedback) {
      // (3.5a): input rows = K · state rows + correction (none at t_N: u = K x there).
      if (k < steps) {
        p.corr_centers.push_back(addVariableMatrix(lp, nu, 1));
        p.corr_generators.push_back(addVariableMatrix(lp, nu, m));
        addFeedbackRows(lp, options.K, a.middleRows(0, nx), a.middleRows(nx, nu), &p.corr_centers.back());
        addFeedbackRows(lp, options.K, h.middleRows(0, nx), h.middleRows(nx, nu), &p.corr_generators.back());
      } else {
        addFeedbackRows(lp, options.K, a.middleRows(0, nx), a.middleRows(nx, nu));
        addFeedbackRows(lp, options.K, h.middleRows(0, nx), h.middleRows(nx, nu));
      }
    }
    if (k == steps) break;
    const VariableMatrix next_center = p.centers[k + 1].middleRows(0, nx);
    const VariableMatrix next_generators = p.generators[k + 1].middleRows(0, nx);
    if (state_feedback) {
      addTimePointRows(lp, model, a, h, next_center, next_generators);  // (3.5b), homogeneous
    } else {
      // (3.11b): [A_D B_D] R~(t_k) ⊕ Π_x W~: the old columns map, the new ones are Π_x G_W~.
      addTimePointRows(lp, model, a, h, next_center, next_generators.middleCols(0, h.cols), disturbance_center_x);
      fixToValues(lp, next_generators.middleCols(h.cols, p.gw), disturbance_generators_x);
    }
  }
}

int ReachProgram::steps() const { return impl_->options.steps; }
ControllerKind ReachProgram::controller() const { return impl_->options.controller; }
Index ReachProgram::initialGeneratorCount() const { return impl_->m; }
const VariableMatrix& ReachProgram::initialCenter() const { return impl_->init_center; }
const VariableMatrix& ReachProgram::initialScaling() const { return impl_->init_scaling; }
const VariableMatrix& ReachProgram::initialGenerators() const { return impl_->init_generators; }
ScaledZonotopeVariables ReachProgram::initialSetAsOuter() const { return impl_->initialOuter(); }

const VariableMatrix& ReachProgram::center(int k) const {
  impl_->requireStep(k, steps(), "ReachProgram::center");
  return impl_->centers[static_cast<size_t>(k)];
}

const VariableMatrix& ReachProgram::generators(int k) const {
  impl_->requireStep(k, steps(), "ReachProgram::generators");
  return impl_->generators[static_cast<size_t>(k)];
}

AffineZonotope ReachProgram::timePoint(int k) const {
  impl_->requireStep(k, steps(), "ReachProgram::timePoint");
  const size_t kk = static_cast<size_t>(k);
  return affineZonotope(impl_->centers[kk], impl_->generators[kk]);
}

AffineZonotope ReachProgram::timeInterval(int k) {
  Impl& p = *impl_;
  p.requireStep(k, steps() - 1, "ReachProgram::timeInterval");
  const size_t kk = static_cast<size_t>(k);
  if (!p.model.continuous()) return affineZonotope(p.centers[kk], p.generators[kk]);
  if (!p.abs_sums[kk]) p.abs_sums[kk] = addAbsRowSumBound(*p.lp, p.centers[kk], p.generators[kk]);
  return timeIntervalHomogeneous(p.model, p.centers[kk], p.generators[kk], *p.abs_sums[kk]);  // (2.22b)
}

const Zonotope& ReachProgram::constantPoint(int k) const {
  impl_->requireStep(k, steps(), "ReachProgram::constantPoint");
  return impl_->const_points[static_cast<size_t>(k)];
}

const Zonotope& ReachProgram::constantInterval(int k) const {
  impl_->requireStep(k, steps() - 1, "ReachProgram::constantInterval");
  return impl_->const_intervals[static_cast<size_t>(k)];
}

const Zonotope& ReachProgram::disturbanceSet() const { return impl_->disturbance; }

void ReachProgram::constrainIntervals(const HPolytope& X, const HPolytope& U, double backoff) {
  Impl& p = *impl_;
  require(X.dim() == p.nx, "ReachProgram::constrainIntervals: X must have dimension n_x");
  require(U.dim() == p.nu, "ReachProgram::constrainIntervals: U must have dimension n_u");
  requireBackoff(backoff, "ReachProgram::constrainIntervals");
  // X × U as one augmented polytope, (2.19).
  const Index rx = X.numHalfspaces(), ru = U.numHalfspaces();
  Matrix H = Matrix::Zero(rx + ru, p.n);
  H.topLeftCorner(rx, p.nx) = X.H();
  H.bottomRightCorner(ru, p.nu) = U.H();
  Vector h(rx + ru);
  h << X.h(), U.h();
  const HPolytope XU(std::move(H), std::move(h));
  for (int k = 0; k < steps(); ++k) {
    const bool point = p.intervalsAsPoints();
    p.addTightenedRows(point ? timePoint(k) : timeInterval(k), XU, k, !point, backoff);
  }
}

void ReachProgram::constrainInputPoints(const HPolytope& U, int first, int last, double backoff) {
  Impl& p = *impl_;
  require(U.dim() == p.nu, "ReachProgram::constrainInputPoints: U must have dimension n_u");
  require(first >= 0 && first <= last && last <= steps(),
          "ReachProgram::constrainInputPoints: need 0 <= first <= last <= steps");
  requireBackoff(backoff, "ReachProgram::constrainInputPoints");
  Matrix H = Matrix::Zero(U.numHalfspaces(), p.n);
  H.rightCols(p.nu) = U.H();
  const HPolytope lifted(std::move(H), U.h());  // <H_U Π_u, h_U>
  for (int k = first; k <= last; ++k) p.addTightenedRows(timePoint(k), lifted, k, false, backoff);
}

void ReachProgram::addZeroTerminal() {
  Impl& p = *impl_;
  require(p.options.controller == ControllerKind::StateFeedback,
          "ReachProgram::addZeroTerminal: the zero terminal constraint (3.20c) needs state feedback");
  const size_t last = static_cast<size_t>(steps());
  const VariableMatrix c = p.centers[last].middleRows(0, p.nx), g = p.generators[last].middleRows(0, p.nx);
  fixToValues(*p.lp, c, Matrix::Zero(c.rows, c.cols));  // (3.20c)
  fixToValues(*p.lp, g, Matrix::Zero(g.rows, g.cols));
}

void ReachProgram::addTerminalInZonotope(const Zonotope& terminal_set, double backoff) {
  Impl& p = *impl_;
  require(terminal_set.dim() == p.nx, "ReachProgram::addTerminalInZonotope: terminal set must have dimension n_x");
  require(terminal_set.numGenerators() >= 1, "ReachProgram::addTerminalInZonotope: terminal set needs generators");
  requireBackoff(backoff, "ReachProgram::addTerminalInZonotope");
  ScaledZonotopeVariables outer;
  outer.center_offset = terminal_set.center();
  outer.generators = terminal_set.generators();
  p.constant_part_in_matrix = true;
  (void)addZonotopeContainmentRows(*p.lp, p.terminalStateSet(), outer, backoff);  // (3.22c)
}

void ReachProgram::addTerminalInInitialSet(double backoff) {
  Impl& p = *impl_;
  requireBackoff(backoff, "ReachProgram::addTerminalInInitialSet");
  require(p.m >= 1, "ReachProgram::addTerminalInInitialSet: Z_x(t_0) needs generators");
  p.constant_part_in_matrix = true;
  (void)addZonotopeContainmentRows(*p.lp, p.terminalStateSet(), p.initialOuter(), backoff);  // (3.16d), (3.23c)
}

void ReachProgram::setDisturbance(const SampledModel& model) {
  Impl& p = *impl_;
  const char* what = "ReachProgram::setDisturbance";
  require(p.options.controller == ControllerKind::StateFeedback,
          std::string(what) + ": disturbance feedback carries W~ in the matrix of the program");
  require(!p.constant_part_in_matrix,
          std::string(what) + ": the (2.15) terminal rows carry the constant part in the matrix of the program");
  const SampledModel& old = p.model;
  const bool same_dynamics =
      model.nx() == old.nx() && model.nu() == old.nu() && model.continuous() == old.continuous() &&
      model.exp_A_aug.rows() == old.exp_A_aug.rows() && model.exp_A_aug.cols() == old.exp_A_aug.cols() &&
      model.exp_A_aug == old.exp_A_aug && model.W_aug.dim() == old.W_aug.dim() &&
      (!model.continuous() || (model.F.center() == old.F.center() && model.F.radius() == old.F.radius()));
  require(same_dynamics, std::string(what) + ": the model differs from the program's in more than its disturbance set");
  // The constant parts for the new W~ (Theorem 3.6), then the right-hand sides of the rows that
  // hold them, computed as a fresh construction computes them (same operations, same values).
  ReachSequence seq = disturbanceReach(model, p.options.K, p.options.steps, p.reach_options);
  p.model = model;
  p.const_points = std::move(seq.time_point);
  p.const_intervals = std::move(seq.time_interval);
  p.disturbance = model.W_aug;
  for (const Impl::TightenedRows& rows : p.tightened) {
    const size_t k = static_cast<size_t>(rows.step);
    const Zonotope& constant = rows.interval ? p.const_intervals[k] : p.const_points[k];
    const HPolytope tightened = backedOff(tightenByDisturbance(rows.polytope, constant), rows.backoff);
    const Matrix& H = tightened.H();
    const Vector& h = tightened.h();
    const Vector constant_part = (H * rows.constant_generators).cwiseAbs().rowwise().sum();
    for (Index i = 0; i < H.rows(); ++i)
      p.lp->setRowBounds(rows.first + i, -kInf, h(i) - H.row(i).dot(rows.center_offset) - constant_part(i));
  }
}

Zonotope ReachProgram::initialSetAt(const Eigen::Ref<const Vector>& x) const {
  const Impl& p = *impl_;
  const Vector c = p.initial.fixed_center ? *p.initial.fixed_center : Vector(p.init_center.valueIn(x).col(0));
  switch (p.initial.kind) {
    case Kind::GeneratorScaled:
      return Zonotope(c, p.initial.fixed_generators * p.init_scaling.valueIn(x).col(0).asDiagonal());
    case Kind::FreeGenerators:
      return Zonotope(c, p.init_generators.valueIn(x));
    case Kind::Fixed:
      break;
  }
  return Zonotope(c, p.initial.fixed_generators);
}

SafeSetController ReachProgram::controllerAt(const Eigen::Ref<const Vector>& x) const {
  const Impl& p = *impl_;
  SafeSetController controller;
  controller.kind = p.options.controller;
  const size_t steps = static_cast<size_t>(p.options.steps);
  if (controller.kind == ControllerKind::StateFeedback) {
    controller.K = p.options.K;
    for (size_t k = 0; k < steps; ++k)
      controller.correction.emplace_back(p.corr_centers[k].valueIn(x).col(0), p.corr_generators[k].valueIn(x));
  } else {
    controller.K = Matrix::Zero(p.nu, p.nx);
    for (size_t k = 0; k < steps; ++k)  // (3.10): the input rows are the correction itself
      controller.correction.emplace_back(p.centers[k].middleRows(p.nx, p.nu).valueIn(x).col(0),
                                         p.generators[k].middleRows(p.nx, p.nu).valueIn(x));
  }
  return controller;
}

}  // namespace safeset
