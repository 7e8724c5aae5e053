#include "safeset/filter/updating_safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <string>
#include <utility>

#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/filter/scaled_update.hpp"

namespace safeset {

namespace {

/// CPU time of the calling thread, seconds.
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

namespace {

// Ŵ_D is a box iff every nonzero generator column has exactly one nonzero entry: then it equals
// its interval hull (the box update of Sec. 5.4.4 needs the box itself, CH4_CH5.md §5 item 16).
bool isBox(const Zonotope& w) {
  const Matrix& G = w.generators();
  for (Index j = 0; j < G.cols(); ++j) {
    Index nonzero = 0;
    for (Index i = 0; i < G.rows(); ++i) nonzero += G(i, j) != 0.0 ? 1 : 0;
    if (nonzero > 1) return false;
  }
  return true;
}

bool sameBox(const DisturbanceBox& a, const DisturbanceBox& b) {
  return a.lower.size() == b.lower.size() && a.lower == b.lower && a.upper == b.upper;
}

}  // namespace

UpdatingSafetyFilter::Stage::Stage(FilterModel m, DisturbanceBox b, const SafetyFilterOptions& options)
    : model(std::move(m)), box(std::move(b)), filter(model.problem, model.design, options) {}

UpdatingSafetyFilter::UpdatingSafetyFilter(FilterModel initial, const UpdateOptions& options) : options_(options) {
  require(options.periods >= 1, "updating safety filter: periods must be >= 1");
  require(std::isfinite(options.conformance_tolerance) && options.conformance_tolerance >= 0.0,
          "updating safety filter: conformance_tolerance must be >= 0");
  const LinearSystem& system = initial.problem.model.system;
  require(system.E.rows() == system.E.cols() && system.E.isIdentity(0.0),
          "updating safety filter: the identified model must have E = I");
  require(isBox(initial.problem.model.disturbance),
          "updating safety filter: the box update of Sec. 5.4.4 needs a box W_D (identify with the box method (5.6))");
  options_.design.progress = nullptr;  // the worker must not report into the caller's sink
  // The box rule re-solves (3.20) of one shape, one update at a time: warm-started simplex.
  if (options_.rule == UpdateRule::Box && options_.design.warm_start == nullptr) {
    options_.design.warm_start = std::make_shared<ZeroTerminalProgramCache>();
  }
  DisturbanceBox box = disturbanceBoxOf(initial.problem.model.disturbance);
  initial_ = std::make_shared<Stage>(std::move(initial), std::move(box), options.filter);
  active_ = initial_;
  latest_ = initial_;
  box_ = initial_->box;
}

UpdatingSafetyFilter::~UpdatingSafetyFilter() {
  if (worker_.valid()) worker_.wait();
}

void UpdatingSafetyFilter::reset(const Vector& u0) {
  if (worker_.valid()) worker_.wait();
  worker_ = std::future<Outcome>();
  ready_.reset();
  initial_->filter.reset(u0);
  active_ = initial_;
  latest_ = initial_;
  box_ = initial_->box;
  box_grew_during_update_ = false;
  pending_violations_ = 0;
  k_ = 0;
  started_ = true;
  last_state_.resize(0);
  last_input_.resize(0);
  counts_ = UpdatingFilterCounts{};
  updates_.clear();
}

void UpdatingSafetyFilter::startUpdate() {
  UpdateRecord record;
  record.start_step = k_;
  record.box = box_;
  record.violations = pending_violations_;
  updates_.push_back(std::move(record));
  ++counts_.updates;
  pending_violations_ = 0;
  box_grew_during_update_ = false;
  // The box rule re-solves (3.20) from the latest model; the scaled rule scales the initial
  // (offline) design, Fig. 5.8 (scaled_update.hpp).
  std::shared_ptr<const Stage> from = options_.rule == UpdateRule::Scaled ? initial_ : latest_;
  worker_ = std::async(std::launch::async, [from, box = box_, rule = options_.rule, design = options_.design,
                                            filter = options_.filter] {
    Outcome out;
    const Stopwatch clock;
    const double cpu_start = threadCpuSeconds();
    try {  // Sec. 5.4.4: the enlarged box, Alg. 3.1, (3.20) or the scaling, Z_u, G_P
      out.stage = std::make_shared<Stage>(rule == UpdateRule::Scaled ? scaledFilterModel(from->model, box, design)
                                                                     : updateFilterModel(from->model, box, design),
                                          box, filter);
    } catch (const Error& e) {
      out.stage.reset();
      out.message = e.what();
    }
    out.seconds = clock.seconds();
    out.cpu_seconds = threadCpuSeconds() - cpu_start;
    return out;
  });
}

int UpdatingSafetyFilter::dueStep() {
  const UpdateRecord& record = updates_.back();
  if (options_.clock == UpdateClock::Fixed) return record.start_step + options_.periods;
  if (!ready_) return record.start_step + 1;  // the charge is known once the update is done
  const double dt = latest_->model.problem.model.system.dt;
  return record.start_step + std::max(1, static_cast<int>(std::ceil(ready_->seconds / dt - 1e-12)));
}

void UpdatingSafetyFilter::installUpdate(UpdatingFilterStep& result) {
  Outcome out = std::move(*ready_);
  ready_.reset();
  UpdateRecord& record = updates_.back();
  record.installed_step = k_;
  record.periods = k_ - record.start_step;
  record.seconds = out.seconds;
  record.cpu_seconds = out.cpu_seconds;
  const double dt = latest_->model.problem.model.system.dt;
  if (out.seconds > record.periods * dt) ++counts_.late_updates;
  result.update_installed = true;
  if (out.stage) {
    record.succeeded = true;
    latest_ = std::move(out.stage);
  } else {
    record.succeeded = false;
    record.message = std::move(out.message);
    ++counts_.failed_updates;
  }
  // Violations that arrived meanwhile were merged into box_: restart from the latest model.
  if (box_grew_during_update_) {
    startUpdate();
    result.update_started = true;
  }
}

void UpdatingSafetyFilter::addCounts(const SafetyFilterStep& s, bool updating) {
  ++counts_.steps;
  if (s.intervened) ++counts_.interventions;
  if (s.backup) ++counts_.backup_steps;
  if (s.backup_start) ++counts_.backup_starts;
  if (s.backup_fitted) ++counts_.backup_fits;
  if (updating) {
    ++counts_.update_backup_steps;
  } else if (!s.solved) {
    ++counts_.infeasible;
  }
}

UpdatingFilterStep UpdatingSafetyFilter::step(const Vector& x, const Vector& desired_next) {
  require(started_, "updating safety filter: step() called before reset()");
  const SampledModel& m = initial_->model.problem.model;
  require(x.size() == m.nx(), "updating safety filter: x(t_k) has " + std::to_string(x.size()) +
                                  " entries, expected n_x = " + std::to_string(m.nx()));
  requireFinite(x, "updating safety filter: x(t_k)");
  UpdatingFilterStep result;
  if (k_ > 0) {  // Def. 5.1 against the requested box (Â_D, B̂_D are the same for every model)
    const Vector residual = x - m.A_D * last_state_ - m.B_D * last_input_;
    if (!boxContains(box_, residual, options_.conformance_tolerance)) {
      result.conformant = false;
      ++counts_.conformance_violations;
      ++pending_violations_;
      enlargeBox(box_, residual);  // Sec. 5.4.4
      if (!worker_.valid() && !ready_) {
        startUpdate();
        result.update_started = true;
      } else {
        box_grew_during_update_ = true;
      }
    }
  }
  // The simulated clock: wait for the worker when the update is due (never earlier).
  if ((worker_.valid() || ready_) && k_ >= dueStep()) {
    if (worker_.valid()) {
      const Stopwatch wait;
      ready_ = worker_.get();
      worker_ = std::future<Outcome>();
      result.waited_seconds = wait.seconds();
    }
    if (k_ >= dueStep()) installUpdate(result);
  }

  const bool in_flight = worker_.valid() || ready_.has_value();
  const bool updating = in_flight || !sameBox(latest_->box, box_) || latest_ != active_;
  if (!updating) {
    const SafetyFilterStep s = active_->filter.step(x, desired_next);
    addCounts(s, false);
    result.input = s.input;
    result.backup = s.backup;
    result.backup_start = s.backup_start;
    result.intervened = s.intervened;
  } else {
    const SafetyFilterStep s = active_->filter.stepBackup(x);  // ū*(t_k) = ∅ (Sec. 5.4.4)
    addCounts(s, true);
    result.input = s.input;
    result.backup = true;
    result.backup_start = s.backup_start;
    result.intervened = s.intervened;
    result.updating = true;
    // The updated model's filter takes over once its (5.9) is feasible (item 22).
    if (!in_flight && latest_ != active_ && sameBox(latest_->box, box_) &&
        latest_->filter.adopt(k_, x, s.input, desired_next)) {
      active_ = latest_;
      result.adopted = true;
      for (auto record = updates_.rbegin(); record != updates_.rend(); ++record) {
        if (record->succeeded) {
          record->adopted_step = k_;
          break;
        }
      }
    }
  }
  last_state_ = x;
  last_input_ = result.input;
  ++k_;
  return result;
}

}  // namespace safeset
