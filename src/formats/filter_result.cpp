// The result file of `safeset filter` (format in formats/filter_result.hpp, docs/results.md#filter).
#include "safeset/formats/filter_result.hpp"

#include <nlohmann/json.hpp>

#include "safeset/formats/json_format.hpp"
#include "safeset/formats/version.hpp"

namespace safeset {
namespace {

nlohmann::json statsToJson(const TimeStats& s) { return {{"median", s.median}, {"p99", s.p99}, {"max", s.max}}; }

nlohmann::json boxToJson(const DisturbanceBox& box) {
  return {{"lower", vectorToJson(box.lower)}, {"upper", vectorToJson(box.upper)}};
}

nlohmann::json vectorList(const std::vector<Vector>& vectors) {
  nlohmann::json list = nlohmann::json::array();
  for (const Vector& v : vectors) list.push_back(vectorToJson(v));
  return list;
}

}  // namespace

nlohmann::json filterResultToJson(const ProblemSpec& spec, const FilterJobResult& r) {
  nlohmann::json j;
  j["safeset_version"] = safesetVersion();
  j["command"] = "filter";
  j["spec"] = spec.source;
  j["plant"] = r.plant;
  j["training"] = {{"source", r.training_source}, {"samples", r.training_samples}};
  const IdentifiedModel& m = r.model;
  j["identification"] = {{"method", toString(m.method)},
                         {"reference", reference(m.method)},
                         {"A_D", matrixToJson(m.A_D)},
                         {"B_D", matrixToJson(m.B_D)},
                         {"W_D", boxToJson(disturbanceBoxOf(m.W))},
                         {"conformance_margin", m.conformance.margin()},
                         {"seconds", r.identify_seconds}};
  const FilterDesign& d = r.initial.design;
  j["design"] = {{"K", matrixToJson(r.initial.problem.K)},
                 {"k_x0", d.steps},
                 {"generators", d.fixed_generators.cols()},
                 {"erased_generators", d.erased_generators},
                 {"cost", d.safe_set.cost},
                 {"certificate", d.safe_set.certificate.summary},
                 {"safe_set", zonotopeToJson(d.safe_set.safe_set)},
                 {"seconds", r.design_seconds}};
  j["steps"] = r.steps;
  j["seed"] = r.seed;
  j["update_clock"] = {{"clock", r.update.clock == UpdateClock::Measured ? "measured" : "fixed"},
                       {"periods", r.update.clock == UpdateClock::Measured ? nlohmann::json(nullptr)
                                                                           : nlohmann::json(r.update.periods)}};
  j["update_rule"] = r.update.rule == UpdateRule::Scaled ? "scaled" : "box";
  const UpdatingFilterCounts& c = r.counts;
  j["counts"] = {{"steps", c.steps},
                 {"interventions", c.interventions},
                 {"backup_steps", c.backup_steps},
                 {"backup_starts", c.backup_starts},
                 {"backup_fits", c.backup_fits},
                 {"update_backup_steps", c.update_backup_steps},
                 {"infeasible", c.infeasible},
                 {"conformance_violations", c.conformance_violations},
                 {"updates", c.updates},
                 {"failed_updates", c.failed_updates},
                 {"late_updates", c.late_updates}};
  nlohmann::json updates = nlohmann::json::array();
  for (const UpdateRecord& u : r.updates) {
    updates.push_back({{"start_step", u.start_step},
                       {"installed_step", u.installed_step},
                       {"adopted_step", u.adopted_step >= 0 ? nlohmann::json(u.adopted_step) : nlohmann::json(nullptr)},
                       {"periods", u.periods},
                       {"seconds", u.seconds},
                       {"cpu_seconds", u.cpu_seconds},
                       {"succeeded", u.succeeded},
                       {"message", u.message},
                       {"violations", u.violations},
                       {"W_D", boxToJson(u.box)}});
  }
  j["updates"] = std::move(updates);
  j["update_time_s"] = statsToJson(r.update_seconds);
  nlohmann::json periods = nlohmann::json::array();
  for (const BackupPeriod& p : r.backup_periods)
    periods.push_back({{"first", p.first}, {"last", p.last}, {"update", p.updating}});
  j["backup_periods"] = std::move(periods);
  j["violations"] = {{"state", r.state_violations},
                     {"input", r.input_violations},
                     {"total", r.totalViolations()},
                     {"steps", r.violation_steps}};
  j["filter_step_s"] = statsToJson(r.filter_step);
  if (!r.states.empty())
    j["trajectory"] = {{"states", vectorList(r.states)},
                       {"desired", vectorList(r.desired)},
                       {"applied", vectorList(r.applied)}};
  j["total_s"] = r.total_seconds;
  return j;
}

}  // namespace safeset
