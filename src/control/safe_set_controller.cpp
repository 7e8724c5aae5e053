#include "safeset/control/safe_set_controller.hpp"

#include <utility>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/sets/parameter_fit.hpp"

namespace safeset {

namespace {

std::string dims(Index rows, Index cols) { return std::to_string(rows) + "x" + std::to_string(cols); }

/// One safe set of the chain (the result itself, its terminal, ...) with its running state.
struct Stage {
  const SafeSetResult* result = nullptr;
  Vector lambda_x0;                  ///< λ_{x,0} of the current sequence
  std::vector<Vector> lambda_w;      ///< λ_{w,0..k-1} (DisturbanceFeedback)
  int step = 0;                      ///< k since the last (re)start
  Vector last_state, last_input;     ///< x(t_{k-1}), u(t_{k-1})
};

void validateResult(const SampledModel& model, const SafeSetResult& result, int depth) {
  const std::string where = depth == 0 ? std::string("controller") : "controller (terminal " + std::to_string(depth) + ")";
  const Index nx = model.nx(), nu = model.nu();
  const SafeSetController& c = result.controller;
  require(result.safe_set.dim() == nx,
          where + ": safe set has dimension " + std::to_string(result.safe_set.dim()) + ", expected n_x = " +
              std::to_string(nx));
  const bool needs_K = c.kind == ControllerKind::StateFeedback || c.after == AfterSequence::StateFeedback;
  if (needs_K) {
    require(c.K.rows() == nu && c.K.cols() == nx,
            where + ": K is " + dims(c.K.rows(), c.K.cols()) + ", expected " + dims(nu, nx));
    requireFinite(c.K, where + ": K");
  }
  const Index m = result.safe_set.numGenerators();
  const bool df = c.kind == ControllerKind::DisturbanceFeedback;
  Index gw = 0;
  if (df && !c.correction.empty()) {
    require(result.disturbance_set.dim() == model.naug(),
            where + ": disturbance feedback needs the augmented W~ of dimension n_x + n_u = " +
                std::to_string(model.naug()) + ", got " + std::to_string(result.disturbance_set.dim()));
    gw = result.disturbance_set.numGenerators();
  }
  for (std::size_t k = 0; k < c.correction.size(); ++k) {
    const Zonotope& z = c.correction[k];
    const Index expected = df ? m + static_cast<Index>(k) * gw : m;
    require(z.dim() == nu && z.numGenerators() == expected,
            where + ": correction[" + std::to_string(k) + "] is " + dims(z.dim(), z.numGenerators()) + ", expected " +
                dims(nu, expected) + (df ? " (gen(safe set) + k gen(W~))" : " (gen(safe set))"));
  }
  if (c.after == AfterSequence::Restart) {
    require(!c.correction.empty(), where + ": after = restart needs a non-empty correction sequence");
  }
  if (c.after == AfterSequence::Terminal) {
    require(c.terminal != nullptr, where + ": after = terminal but no terminal safe set is given");
    validateResult(model, *c.terminal, depth + 1);
  }
}

}  // namespace

struct SafeSetControllerRuntime::State {
  const SampledModel* model = nullptr;
  const SafeSetResult* root = nullptr;
  std::vector<Stage> stages;  ///< stages[0..active]; the active one is the last
  bool started = false;
  /// The sets λ is fitted in (safe sets, Π_x W~), prepared on first use and keyed by the
  /// address of the set in the result, which outlives the runtime.
  mutable std::map<const Zonotope*, std::shared_ptr<const ZonotopeParameterFitter>> fitters;

  const ZonotopeParameterFitter& fitterFor(const Zonotope* key, const Zonotope& set) const {
    auto it = fitters.find(key);
    if (it == fitters.end()) it = fitters.emplace(key, std::make_shared<const ZonotopeParameterFitter>(set)).first;
    return *it->second;
  }

  /// λ by (2.1) with J = ||λ||_∞ for x in `set` (identified by `key`); throws `code` with a
  /// message naming the distance if x is outside.
  Vector parameters(const Zonotope* key, const Zonotope& set, const Vector& x, double tolerance, ErrorCode code,
                    const std::string& what) const {
    const ParameterFit fit = fitterFor(key, set).fit(x);
    if (!fit.found) {
      throw Error(code, what + " is not in the safe set (not even in the affine hull of its generators)");
    }
    if (fit.scaling > 1.0 + tolerance) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.6g", fit.scaling - 1.0);
      char accepted[32];
      std::snprintf(accepted, sizeof accepted, "%.3g", tolerance);
      throw Error(code, what + " is not in the safe set: its smallest parameter vector (2.1) has ||lambda||_inf = 1 + " +
                            buffer + " (accepted: 1 + " + accepted + ")");
    }
    // Clip the rounding excess so that |λ| <= 1 holds exactly, as the guarantee assumes.
    return fit.lambda.cwiseMax(-1.0).cwiseMin(1.0);
  }

  void startSequence(Stage& stage, const Vector& x, double tolerance, ErrorCode code, const std::string& what) const {
    stage.lambda_x0 = parameters(&stage.result->safe_set, stage.result->safe_set, x, tolerance, code, what);
    stage.lambda_w.clear();
    stage.step = 0;
  }

  /// (2.24): λ_{w,k-1} with [x(t_k); u(t_{k-1})] - e^{Ã dt} [x(t_{k-1}); u(t_{k-1})] = c_W~ + G_W~ λ.
  Vector disturbanceParameters(const Stage& stage, const Vector& x, double tolerance) const {
    const Zonotope& w = stage.result->disturbance_set;
    const Index nx = model->nx(), nu = model->nu();
    Vector residual = Vector::Zero(nx + nu);
    residual.head(nx) = x - model->A_D * stage.last_state - model->B_D * stage.last_input;
    // The input rows of W~ are zero (u is held), so the x rows decide; keep the full set only
    // if a reduction gave them nonzero entries.
    const bool input_rows_zero =
        w.numGenerators() == 0 || (w.generators().bottomRows(nu).cwiseAbs().maxCoeff() == 0.0 &&
                                   w.center().tail(nu).cwiseAbs().maxCoeff() == 0.0);
    const std::string what = "the disturbance over step " + std::to_string(stage.step - 1) + " (2.24)";
    if (input_rows_zero) {
      return parameters(&w, w.project(0, nx), residual.head(nx), tolerance, ErrorCode::NotCertified, what);
    }
    return parameters(&w, w, residual, tolerance, ErrorCode::NotCertified, what);
  }
};

SafeSetControllerRuntime::SafeSetControllerRuntime(const SampledModel& model, const SafeSetResult& result)
    : state_(std::make_shared<State>()) {
  validateResult(model, result, 0);
  state_->model = &model;
  state_->root = &result;
}

SafeSetControllerRuntime::SafeSetControllerRuntime(const SafeSetControllerRuntime& other)
    : tolerance(other.tolerance), state_(std::make_shared<State>(*other.state_)) {}

SafeSetControllerRuntime& SafeSetControllerRuntime::operator=(const SafeSetControllerRuntime& other) {
  if (this != &other) {
    tolerance = other.tolerance;
    state_ = std::make_shared<State>(*other.state_);
  }
  return *this;
}

void SafeSetControllerRuntime::reset(const Vector& x0) {
  State& s = *state_;
  require(x0.size() == s.model->nx(),
          "controller: x(t_0) has " + std::to_string(x0.size()) + " entries, expected n_x = " +
              std::to_string(s.model->nx()));
  requireFinite(x0, "controller: x(t_0)");
  s.stages.clear();
  Stage stage;
  stage.result = s.root;
  s.startSequence(stage, x0, tolerance, ErrorCode::InvalidInput, "controller: x(t_0)");
  s.stages.push_back(std::move(stage));
  s.started = true;
}

void SafeSetControllerRuntime::reset(const Vector& x0, const Vector& lambda_x0) {
  State& s = *state_;
  require(x0.size() == s.model->nx(),
          "controller: x(t_0) has " + std::to_string(x0.size()) + " entries, expected n_x = " +
              std::to_string(s.model->nx()));
  requireFinite(x0, "controller: x(t_0)");
  const Zonotope& z = s.root->safe_set;
  require(lambda_x0.size() == z.numGenerators(), "controller: lambda_x0 has " + std::to_string(lambda_x0.size()) +
                                                     " entries, expected gen(safe set) = " +
                                                     std::to_string(z.numGenerators()));
  requireFinite(lambda_x0, "controller: lambda_x0");
  require(lambda_x0.lpNorm<Eigen::Infinity>() <= 1.0 + tolerance,
          "controller: lambda_x0 has ||lambda||_inf > 1 + tolerance");
  const Vector residual = x0 - z.center() - z.generators() * lambda_x0;
  const double scale = 1.0 + x0.lpNorm<Eigen::Infinity>() + z.center().lpNorm<Eigen::Infinity>() +
                       (z.numGenerators() > 0 ? z.generators().cwiseAbs().maxCoeff() : 0.0);
  // The accuracy of the fit (2.1) (sets/parameter_fit.hpp): 1e-10 relative.
  require(residual.lpNorm<Eigen::Infinity>() <= 1e-10 * scale,
          "controller: lambda_x0 is not a parameter vector of x(t_0) (residual " +
              std::to_string(residual.lpNorm<Eigen::Infinity>()) + ")");
  s.stages.clear();
  Stage stage;
  stage.result = s.root;
  stage.lambda_x0 = lambda_x0.cwiseMax(-1.0).cwiseMin(1.0);
  s.stages.push_back(std::move(stage));
  s.started = true;
}

Vector SafeSetControllerRuntime::input(const Vector& x) {
  State& s = *state_;
  if (!s.started) throw Error(ErrorCode::InvalidInput, "controller: input() called before reset()");
  require(x.size() == s.model->nx(),
          "controller: state has " + std::to_string(x.size()) + " entries, expected n_x = " + std::to_string(s.model->nx()));
  requireFinite(x, "controller: measured state");

  Stage* stage = &s.stages.back();
  // λ_{w,k-1} is needed for u(t_k) while the sequence runs (k < L).
  const bool first_call = stage->last_state.size() == 0;
  if (!first_call && stage->result->controller.kind == ControllerKind::DisturbanceFeedback &&
      stage->step < static_cast<int>(stage->result->controller.correction.size())) {
    stage->lambda_w.push_back(s.disturbanceParameters(*stage, x, tolerance));
  }

  // The after rule applies once the correction sequence is exhausted; Restart and Terminal
  // start a new sequence, whose step 0 is computed below.
  while (stage->step >= static_cast<int>(stage->result->controller.correction.size()) &&
         stage->result->controller.after != AfterSequence::StateFeedback) {
    const SafeSetController& c = stage->result->controller;
    const std::string at = "controller: the state at step " + std::to_string(stage->step);
    if (c.after == AfterSequence::Restart) {
      s.startSequence(*stage, x, tolerance, ErrorCode::NotCertified, at + " (restart)");
      break;
    }
    Stage next;
    next.result = c.terminal.get();
    s.startSequence(next, x, tolerance, ErrorCode::NotCertified, at + " (hand-over to the terminal set)");
    s.stages.push_back(std::move(next));
    stage = &s.stages.back();
  }

  const SafeSetController& c = stage->result->controller;
  const auto k = static_cast<std::size_t>(stage->step);
  Vector u;
  if (k < c.correction.size()) {
    const Zonotope& z = c.correction[k];
    if (c.kind == ControllerKind::StateFeedback) {
      u = c.K * x + z.center() + z.generators() * stage->lambda_x0;  // (3.4)
    } else {
      const Index m = stage->lambda_x0.size();
      Vector lambda(z.numGenerators());
      lambda.head(m) = stage->lambda_x0;
      Index offset = m;
      for (const Vector& lw : stage->lambda_w) {
        lambda.segment(offset, lw.size()) = lw;
        offset += lw.size();
      }
      u = z.center() + z.generators() * lambda;  // (3.10)
    }
  } else {
    u = c.K * x;  // after = StateFeedback: (3.13), (3.21)
  }
  stage->last_state = x;
  stage->last_input = u;
  ++stage->step;
  return u;
}

int SafeSetControllerRuntime::stepInSequence() const { return state_->stages.empty() ? 0 : state_->stages.back().step; }

int SafeSetControllerRuntime::activeStage() const {
  return state_->stages.empty() ? 0 : static_cast<int>(state_->stages.size()) - 1;
}

}  // namespace safeset
