#pragma once
/// Alg. 5.1 with the online model updates of Sec. 5.4.4 (box or scaled, UpdateRule): a
/// SafetyFilter whose model is enlarged whenever a new sample is not conformant.
///
/// At step k, with the measured x(t_k) and the desired ũ(t_{k+1}):
///   1. the sample (x(t_{k−1}), u(t_{k−1}), x(t_k)) is checked against the *requested* box (the
///      current Ŵ_D enlarged by every violation so far); a violation enlarges it (Sec. 5.4.4)
///      and, if no update is running, starts one on a worker thread (std::async) from the
///      latest model; a violation during an update is merged and the update restarts when the
///      running one is done (CH4_CH5.md §5 item 17);
///   2. while an update runs there is no conformant model: ū*(t_k) = ∅, the filter in charge
///      runs its backup (SafetyFilter::stepBackup, Sec. 5.4.4), starting it at the step the
///      violation is detected;
///   3. an update becomes available by the *simulated clock* (below); the new model's filter
///      takes over at the first step where its (5.9) is feasible for x(t_k) and the u(t_k) the old
///      backup applied (SafetyFilter::adopt); until then the old backup keeps running (item 22);
///   4. an update that fails (Alg. 3.1 finds no S_Kx, (3.20) infeasible or not certified) keeps
///      the old backup running with the old model, is recorded with its message
///      (UpdateRecord::succeeded = false, UpdatingFilterCounts::failed_updates), and the next
///      violation retries with the box enlarged further.
///
/// Simulated clock (reproducible runs): the update started at step s is installed at step
/// s + n, n >= 1 sampling periods, where n = UpdateOptions::periods (UpdateClock::Fixed, the
/// default: the result does not depend on the machine) or n = max(1, ceil(measured seconds /
/// dt)) (UpdateClock::Measured: charges the update's wall-clock time). At step s + n the
/// filter waits for the worker if it is not done yet, so a run's inputs never depend on
/// thread scheduling, only (Measured) on the measured duration. Updates whose measured time
/// exceeds the n periods charged are counted (UpdatingFilterCounts::late_updates).
///
/// Â_D and B̂_D are never changed, so every model has the same residuals; E = I is required.
/// One filter per plant; not thread-safe (the worker touches only its own copies).
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "safeset/filter/model_update.hpp"
#include "safeset/filter/safety_filter.hpp"

namespace safeset {

enum class UpdateClock { Fixed, Measured };

/// How an update re-designs the filter for the enlarged box: Box re-solves (3.20)
/// (updateFilterModel); Scaled keeps the centres of the *initial* design and scales generator j
/// of Z_x*(t_0) and column j of every G_u(t_k) by one s_j (the simplified update of the 6-D/12-D
/// examples, Fig. 5.8; scaled_update.hpp).
enum class UpdateRule { Box, Scaled };

struct UpdateOptions {
  UpdateRule rule = UpdateRule::Box;
  UpdateClock clock = UpdateClock::Fixed;
  /// Fixed: sampling periods from an update's start to its installation, >= 1 (1: the
  /// dissertation's 57 ms of Sec. 5.5.2 fit in one period of 0.1 s).
  int periods = 1;
  /// The conformance test of step 1: |ŵ_i − c_i| <= r_i (1 + this), as SafetyFilter's. >= 0.
  double conformance_tolerance = 1e-9;
  FilterDesignOptions design;    ///< Alg. 3.1 and (3.20) options of the re-design
  SafetyFilterOptions filter;    ///< the options of every model's SafetyFilter
};

/// One model update.
struct UpdateRecord {
  int start_step = 0;        ///< k of the violation that started it
  int installed_step = -1;   ///< s + n of the simulated clock (-1: still running at the end)
  int periods = 0;           ///< n
  double seconds = 0.0;      ///< measured wall clock of the re-design on the worker
  /// CPU time of the worker thread for the re-design (without the time it was preempted; on a
  /// loaded machine the wall clock `seconds` is larger)
  double cpu_seconds = 0.0;
  bool succeeded = false;
  std::string message;       ///< why it failed ("" on success)
  DisturbanceBox box;        ///< the requested Ŵ_D bounds
  int violations = 0;        ///< non-conformant samples merged into this update
  int adopted_step = -1;     ///< k at which its filter took over (-1: never, e.g. superseded)
};

struct UpdatingFilterCounts {
  int steps = 0;
  int interventions = 0;       ///< u(t_k) ≠ ũ(t_k)
  int backup_steps = 0;        ///< u(t_k) from a backup (also while updates run)
  int backup_starts = 0;
  int backup_fits = 0;         ///< backup starts by (2.1) instead of (5.10)
  int update_backup_steps = 0; ///< backup steps because an update was running or failed
  int infeasible = 0;          ///< (5.9) infeasible in normal operation
  int conformance_violations = 0;
  int updates = 0;             ///< started
  int failed_updates = 0;
  int late_updates = 0;        ///< measured time > periods charged
};

/// What one step did.
struct UpdatingFilterStep {
  Vector input;              ///< u(t_k)
  bool backup = false;
  bool backup_start = false;
  bool intervened = false;
  bool conformant = true;    ///< the sample ending at x(t_k) is in the requested box
  bool updating = false;     ///< ū*(t_k) = ∅ because of an update (running, failed or not adopted)
  bool update_started = false;
  bool update_installed = false;
  bool adopted = false;      ///< a new model's filter took over at this step
  /// Wall clock spent waiting for the worker at the due step (simulated clock only; a
  /// real-time filter would not wait but install later): not part of the filter's step time.
  double waited_seconds = 0.0;
};

class UpdatingSafetyFilter {
 public:
  /// `initial` is the identified model with its design (FilterModel, E = I). Throws what
  /// SafetyFilter's constructor throws, InvalidInput on bad options.
  UpdatingSafetyFilter(FilterModel initial, const UpdateOptions& options = {});
  ~UpdatingSafetyFilter();
  UpdatingSafetyFilter(const UpdatingSafetyFilter&) = delete;
  UpdatingSafetyFilter& operator=(const UpdatingSafetyFilter&) = delete;

  /// SafetyFilter::reset on the initial model (a running update is waited for and dropped).
  void reset(const Vector& u0);
  /// One step at k (see above). Throws what SafetyFilter::step throws (InvalidInput,
  /// NotCertified when a backup must start outside the safe set of the model in charge).
  UpdatingFilterStep step(const Vector& x, const Vector& desired_next);

  [[nodiscard]] const UpdatingFilterCounts& counts() const { return counts_; }
  [[nodiscard]] const std::vector<UpdateRecord>& updates() const { return updates_; }
  /// The model whose filter decides the inputs.
  [[nodiscard]] const FilterModel& activeModel() const { return active_->model; }
  /// The latest successfully updated model (activeModel() once it is adopted).
  [[nodiscard]] const FilterModel& latestModel() const { return latest_->model; }
  /// The requested Ŵ_D bounds (latest model's box enlarged by every violation since).
  [[nodiscard]] const DisturbanceBox& requestedBox() const { return box_; }
  /// Whether an update is running on the worker.
  [[nodiscard]] bool updating() const { return worker_.valid() || ready_.has_value(); }

 private:
  /// A model and the filter on it (the filter points into the model: never moved).
  struct Stage {
    FilterModel model;
    DisturbanceBox box;  ///< the requested bounds this model was made for
    SafetyFilter filter;
    Stage(FilterModel m, DisturbanceBox b, const SafetyFilterOptions& options);
  };
  struct Outcome {
    std::shared_ptr<Stage> stage;  ///< null on failure
    std::string message;
    double seconds = 0.0;
    double cpu_seconds = 0.0;
  };

  void startUpdate();
  /// The step at which the running update is installed (Measured: start + 1 until it is done).
  [[nodiscard]] int dueStep();
  void installUpdate(UpdatingFilterStep& result);
  void addCounts(const SafetyFilterStep& s, bool updating);

  UpdateOptions options_;
  std::shared_ptr<Stage> initial_;
  std::shared_ptr<Stage> active_;
  std::shared_ptr<Stage> latest_;
  DisturbanceBox box_;
  std::future<Outcome> worker_;
  std::optional<Outcome> ready_;  ///< a finished update not yet due (Measured clock)
  bool box_grew_during_update_ = false;
  int pending_violations_ = 0;
  int k_ = 0;
  bool started_ = false;
  Vector last_state_, last_input_;
  UpdatingFilterCounts counts_;
  std::vector<UpdateRecord> updates_;
};

}  // namespace safeset
