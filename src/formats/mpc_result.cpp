// The files of `safeset mpc`: the controller file (save/load of the offline design) and the
// result file (format in formats/mpc_result.hpp, docs/results.md#mpc).
#include "safeset/formats/mpc_result.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "json_fields.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/synth_result.hpp"
#include "safeset/formats/version.hpp"

namespace safeset {
namespace {

constexpr const char* kControllerFormat = "safeset-mpc-controller";
constexpr int kControllerVersion = 1;

nlohmann::json zonotopeList(const std::vector<Zonotope>& sets) {
  nlohmann::json list = nlohmann::json::array();
  for (const Zonotope& z : sets) list.push_back(zonotopeToJson(z));
  return list;
}

nlohmann::json vectorList(const std::vector<Vector>& vectors) {
  nlohmann::json list = nlohmann::json::array();
  for (const Vector& v : vectors) list.push_back(vectorToJson(v));
  return list;
}

const nlohmann::json& arrayOf(const nlohmann::json& j, const std::string& path, size_t expected) {
  if (!j.is_array()) fail(path, std::string("expected a list, got ") + j.type_name());
  if (j.size() != expected)
    fail(path, "expected " + std::to_string(expected) + " entries, got " + std::to_string(j.size()));
  return j;
}

std::vector<Vector> vectorsFromJson(const nlohmann::json& j, const std::string& path, size_t count, Index size) {
  arrayOf(j, path, count);
  std::vector<Vector> out;
  for (size_t i = 0; i < count; ++i) out.push_back(vectorFromJson(j[i], path + "[" + std::to_string(i) + "]", size));
  return out;
}

/// Equal up to 1e-12 of the larger magnitude: the file was made for this matrix.
bool sameMatrix(const Matrix& a, const Matrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  if (a.size() == 0) return true;
  const double scale = std::max({1.0, a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()});
  return (a - b).cwiseAbs().maxCoeff() <= 1e-12 * scale;
}

void requireSame(const std::string& path, const char* what, const Matrix& file, const Matrix& spec) {
  if (!sameMatrix(file, spec)) fail(path, std::string("the controller file does not match the spec: ") + what + " differs");
}

const char* profileName(DisturbanceProfile p) { return p == DisturbanceProfile::BangBang ? "bang_bang" : "uniform"; }

nlohmann::json statsToJson(const TimeStats& s) { return {{"median", s.median}, {"p99", s.p99}, {"max", s.max}}; }

nlohmann::json timesToJson(const TimeStats& step, const TimeStats& observer, const TimeStats& qp,
                           const TimeStats& bookkeeping) {
  return {{"step", statsToJson(step)},
          {"observer", statsToJson(observer)},
          {"qp", statsToJson(qp)},
          {"bookkeeping", statsToJson(bookkeeping)}};
}

nlohmann::json sourcesToJson(const std::vector<int>& sources) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t s = 0; s < sources.size(); ++s) j[toString(static_cast<MpcPlanSource>(s))] = sources[s];
  return j;
}

}  // namespace

nlohmann::json mpcControllerToJson(const MpcDesign& d, const MpcControllerOptions& o) {
  nlohmann::json j;
  j["format"] = kControllerFormat;
  j["version"] = kControllerVersion;
  j["safeset_version"] = safesetVersion();
  j["model"] = {{"time", d.model.system.time == TimeDomain::Continuous ? "continuous" : "discrete"},
                {"dt", d.model.system.dt},
                {"A_D", matrixToJson(d.model.A_D)},
                {"B_D", matrixToJson(d.model.B_D)},
                {"taylor_order", d.model.taylor_order}};
  j["output"] = {{"C_D", matrixToJson(d.output.C_D)}, {"V_D", zonotopeToJson(d.output.V_D)}};
  j["K"] = matrixToJson(d.K);
  j["L"] = matrixToJson(d.L);
  j["horizon"] = d.horizon;
  j["state_constraints"] = polytopeToJson(d.terminal.problem.state_constraints);
  j["input_constraints"] = polytopeToJson(d.terminal.problem.input_constraints);
  j["errors"] = {{"transient", zonotopeList(d.errors.transient)},
                 {"invariant", zonotopeToJson(d.errors.invariant)},
                 {"bound", zonotopeToJson(d.errors.bound)},
                 {"beta", d.errors.beta},
                 {"reduced", d.errors.reduced}};
  j["terminal"] = {{"estimation_error", zonotopeToJson(d.terminal.problem.estimation_error)},
                   {"safe_set", safeSetResultToJson(d.terminal.scaled)}};
  if (d.terminal.large) j["terminal"]["large"] = safeSetResultToJson(*d.terminal.large);  // (3.22)
  nlohmann::json upper = nlohmann::json::array();
  for (const std::vector<Vector>& per_k : d.constraints.upper) upper.push_back(vectorList(per_k));
  j["tightened_upper"] = std::move(upper);
  const TerminalConstraint& tc = d.terminal_constraint;
  j["terminal_constraint"] = {{"uncontrollable_center", vectorList(tc.uncontrollable_center)},
                              {"gamma_bound", vectorList(tc.gamma_bound)},
                              {"gamma_norm", tc.gamma_norm}};
  nlohmann::json radii = nlohmann::json::array();
  for (const UncontrollableRadii& r : d.radii)
    radii.push_back({{"center", vectorList(r.center)}, {"radius", vectorList(r.radius)}});
  j["radii"] = std::move(radii);
  j["controller"] = {{"alpha", o.alpha},
                     {"state_weight", o.state_weight},
                     {"input_weight", o.input_weight},
                     {"terminal_weight", o.terminal_weight},
                     {"auxiliary_weight", o.auxiliary_weight},
                     {"row_margin", o.row_margin}};
  return j;
}

MpcDesign mpcControllerFromJson(const nlohmann::json& j, const std::string& source, const MpcSpec& spec,
                                MpcControllerOptions& options) {
  const std::string root = source + ": ";
  if (!j.is_object()) fail(root, "expected an object (an mpc controller file)");
  const std::string format = stringAt(member(j, root, "format"), sub(root, "format"));
  if (format != kControllerFormat)
    fail(sub(root, "format"), "expected \"" + std::string(kControllerFormat) + "\", got \"" + format + "\"");
  (void)integerAt(member(j, root, "version"), sub(root, "version"), kControllerVersion, kControllerVersion);

  const MpcProblem& p = spec.problem;
  const Index nx = p.model.nx(), nu = p.model.nu(), ny = p.output.ny();
  MpcDesign d;
  d.model = p.model;
  d.output = p.output;
  d.K = p.K;
  const std::string model_path = sub(root, "model");
  const nlohmann::json& model = member(j, root, "model");
  requireSame(sub(model_path, "A_D"), "A_D",
              matrixFromJson(member(model, model_path, "A_D"), sub(model_path, "A_D"), nx, nx), p.model.A_D);
  requireSame(sub(model_path, "B_D"), "B_D",
              matrixFromJson(member(model, model_path, "B_D"), sub(model_path, "B_D"), nx, nu), p.model.B_D);
  const std::string output_path = sub(root, "output");
  const nlohmann::json& output = member(j, root, "output");
  requireSame(sub(output_path, "C_D"), "C_D",
              matrixFromJson(member(output, output_path, "C_D"), sub(output_path, "C_D"), ny, nx), p.output.C_D);
  const Zonotope V = zonotopeFromJson(member(output, output_path, "V_D"), sub(output_path, "V_D"), ny);
  requireSame(sub(output_path, "V_D"), "V_D (centre)", V.center(), p.output.V_D.center());
  requireSame(sub(output_path, "V_D"), "V_D (generators)", V.generators(), p.output.V_D.generators());
  requireSame(sub(root, "K"), "K", matrixFromJson(member(j, root, "K"), sub(root, "K"), nu, nx), p.K);
  d.L = matrixFromJson(member(j, root, "L"), sub(root, "L"), nx, ny);
  if (p.L.size() > 0) requireSame(sub(root, "L"), "the observer gain L", d.L, p.L);
  d.horizon = integerAt(member(j, root, "horizon"), sub(root, "horizon"), 2, 10000);
  if (d.horizon != p.horizon)
    fail(sub(root, "horizon"), "the controller file does not match the spec: N = " + std::to_string(d.horizon) +
                                   ", the spec has " + std::to_string(p.horizon));
  const HPolytope X = polytopeFromJson(member(j, root, "state_constraints"), sub(root, "state_constraints"), nx);
  const HPolytope U = polytopeFromJson(member(j, root, "input_constraints"), sub(root, "input_constraints"), nu);
  requireSame(sub(root, "state_constraints"), "X", X.H(), p.state_constraints.H());
  requireSame(sub(root, "state_constraints"), "X", X.h(), p.state_constraints.h());
  requireSame(sub(root, "input_constraints"), "U", U.H(), p.input_constraints.H());
  requireSame(sub(root, "input_constraints"), "U", U.h(), p.input_constraints.h());
  // The observer gain must still give Schur error dynamics (LuenbergerObserver checks it).
  (void)LuenbergerObserver(d.model, d.output, d.L);

  const int N = d.horizon;
  const std::string errors_path = sub(root, "errors");
  const nlohmann::json& errors = member(j, root, "errors");
  const nlohmann::json& transient = arrayOf(member(errors, errors_path, "transient"), sub(errors_path, "transient"),
                                            static_cast<size_t>(N) + 1);
  for (size_t k = 0; k < transient.size(); ++k)
    d.errors.transient.push_back(
        zonotopeFromJson(transient[k], sub(errors_path, "transient") + "[" + std::to_string(k) + "]", nx));
  d.errors.invariant = zonotopeFromJson(member(errors, errors_path, "invariant"), sub(errors_path, "invariant"), nx);
  d.errors.bound = zonotopeFromJson(member(errors, errors_path, "bound"), sub(errors_path, "bound"), nx);
  d.errors.beta = numberAt(member(errors, errors_path, "beta"), sub(errors_path, "beta"));
  if (const nlohmann::json* reduced = optionalMember(errors, "reduced"); reduced && reduced->is_boolean())
    d.errors.reduced = reduced->get<bool>();

  const std::string terminal_path = sub(root, "terminal");
  const nlohmann::json& terminal = member(j, root, "terminal");
  d.terminal.problem.model = d.model;
  d.terminal.problem.state_constraints = p.state_constraints;
  d.terminal.problem.input_constraints = p.input_constraints;
  d.terminal.problem.K = p.K;
  d.terminal.problem.estimation_error = zonotopeFromJson(member(terminal, terminal_path, "estimation_error"),
                                                         sub(terminal_path, "estimation_error"), nx);
  d.terminal.scaled = safeSetResultFromJson(member(terminal, terminal_path, "safe_set"), sub(terminal_path, "safe_set"),
                                            nx, nu);
  if (!d.terminal.scaled.certificate.holds)
    fail(sub(terminal_path, "safe_set"), "the terminal set's certificate does not hold");
  if (const nlohmann::json* large = optionalMember(terminal, "large")) {
    d.terminal.large = safeSetResultFromJson(*large, sub(terminal_path, "large"), nx, nu);
    if (!d.terminal.large->certificate.holds)
      fail(sub(terminal_path, "large"), "the (3.22) terminal set's certificate does not hold");
    if (d.terminal.large->safe_set_of != InitialSetOf::Estimates)
      fail(sub(terminal_path, "large"), "expected an output-feedback (3.22) set (safe_set_of: estimates)");
  }

  d.maps = controllableMaps(d.model, d.K, N);
  d.constraints = tightenedRows(d.maps, p.state_constraints, p.input_constraints);
  const std::string upper_path = sub(root, "tightened_upper");
  const nlohmann::json& upper = arrayOf(member(j, root, "tightened_upper"), upper_path, static_cast<size_t>(N) + 1);
  const Index rows = d.constraints.coefficients.front().rows();
  for (size_t k = 0; k < upper.size(); ++k)
    d.constraints.upper.push_back(
        vectorsFromJson(upper[k], upper_path + "[" + std::to_string(k) + "]", static_cast<size_t>(N), rows));

  const std::string tc_path = sub(root, "terminal_constraint");
  const nlohmann::json& tc = member(j, root, "terminal_constraint");
  d.terminal_constraint.terminal_set = d.terminal.set().safe_set;
  const Index ng = d.terminal.set().safe_set.numGenerators();
  d.terminal_constraint.uncontrollable_center =
      vectorsFromJson(member(tc, tc_path, "uncontrollable_center"), sub(tc_path, "uncontrollable_center"),
                      static_cast<size_t>(N) + 1, nx);
  d.terminal_constraint.gamma_bound = vectorsFromJson(member(tc, tc_path, "gamma_bound"), sub(tc_path, "gamma_bound"),
                                                      static_cast<size_t>(N) + 1, ng);
  for (size_t k = 0; k < d.terminal_constraint.gamma_bound.size(); ++k) {
    const Vector& b = d.terminal_constraint.gamma_bound[k];
    if (!(b.minCoeff() >= 0.0 && b.maxCoeff() <= 1.0))
      fail(sub(tc_path, "gamma_bound") + "[" + std::to_string(k) + "]", "entries must lie in [0, 1]");
  }
  const nlohmann::json& norms =
      arrayOf(member(tc, tc_path, "gamma_norm"), sub(tc_path, "gamma_norm"), static_cast<size_t>(N) + 1);
  for (size_t k = 0; k < norms.size(); ++k)
    d.terminal_constraint.gamma_norm.push_back(numberAt(norms[k], sub(tc_path, "gamma_norm")));

  const std::string radii_path = sub(root, "radii");
  const nlohmann::json& radii = arrayOf(member(j, root, "radii"), radii_path, static_cast<size_t>(N) + 1);
  for (size_t k = 0; k < radii.size(); ++k) {
    const std::string path = radii_path + "[" + std::to_string(k) + "]";
    UncontrollableRadii r;
    r.center = vectorsFromJson(member(radii[k], path, "center"), sub(path, "center"), static_cast<size_t>(N) + 1, nx);
    r.radius = vectorsFromJson(member(radii[k], path, "radius"), sub(path, "radius"), static_cast<size_t>(N) + 1, nx);
    d.radii.push_back(std::move(r));
  }

  const std::string c_path = sub(root, "controller");
  const nlohmann::json& c = member(j, root, "controller");
  options = spec.controller;
  options.alpha = numberAt(member(c, c_path, "alpha"), sub(c_path, "alpha"));
  options.state_weight = numberAt(member(c, c_path, "state_weight"), sub(c_path, "state_weight"));
  options.input_weight = numberAt(member(c, c_path, "input_weight"), sub(c_path, "input_weight"));
  options.terminal_weight = numberAt(member(c, c_path, "terminal_weight"), sub(c_path, "terminal_weight"));
  options.auxiliary_weight = numberAt(member(c, c_path, "auxiliary_weight"), sub(c_path, "auxiliary_weight"));
  options.row_margin = numberAt(member(c, c_path, "row_margin"), sub(c_path, "row_margin"));
  return d;
}

TimeStats timeStats(std::vector<double> seconds) {
  TimeStats s;
  if (seconds.empty()) return s;
  std::sort(seconds.begin(), seconds.end());
  const size_t n = seconds.size();
  s.median = n % 2 == 1 ? seconds[n / 2] : 0.5 * (seconds[n / 2 - 1] + seconds[n / 2]);
  const size_t rank = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(n)));  // nearest rank
  s.p99 = seconds[std::max<size_t>(rank, 1) - 1];
  s.max = seconds.back();
  return s;
}

int MpcJobResult::totalViolations() const {
  int total = 0;
  for (const MpcRunSummary& r : runs) total += r.state_violations + r.input_violations + r.error_violations;
  return total;
}

int MpcJobResult::runsWithViolation() const {
  int n = 0;
  for (const MpcRunSummary& r : runs) n += r.state_violations + r.input_violations + r.error_violations > 0 ? 1 : 0;
  return n;
}

nlohmann::json mpcResultToJson(const ProblemSpec& spec, const MpcJobResult& r) {
  const MpcDesign& d = r.design;
  nlohmann::json j;
  j["safeset_version"] = safesetVersion();
  j["command"] = "mpc";
  j["spec"] = spec.source;
  j["design"] = {{"loaded_from", r.design_loaded ? nlohmann::json(r.controller_source) : nlohmann::json(nullptr)},
                 {"seconds", r.design_seconds},
                 {"horizon", d.horizon},
                 {"dt", d.model.system.dt},
                 {"L", matrixToJson(d.L)},
                 {"observer_spectral_radius", d.observer().spectralRadius()},
                 {"beta", d.errors.beta},
                 {"invariant_error_generators", d.errors.invariant.numGenerators()},
                 {"terminal_method", d.terminal.large ? "cop3.22" : "alg3.3"},
                 {"terminal_set", zonotopeToJson(d.terminal.set().safe_set)},
                 {"terminal_set_of", d.terminal.set().safe_set_of == InitialSetOf::Estimates ? "estimates" : "states"},
                 {"terminal_certificate", d.terminal.set().certificate.summary},
                 {"terminal_seconds", d.terminal.small.timing.total_seconds + d.terminal.scaled.timing.total_seconds +
                                          (d.terminal.large ? d.terminal.large->timing.total_seconds : 0.0)},
                 {"gamma_norm_max", *std::max_element(d.terminal_constraint.gamma_norm.begin(),
                                                      d.terminal_constraint.gamma_norm.end())}};
  j["qp"] = {{"variables", r.qp_size.variables},
             {"equalities", r.qp_size.equalities},
             {"inequalities", r.qp_size.inequalities},
             {"fixed_rows", r.qp_size.fixed_rows}};
  j["controller"] = {{"alpha", r.controller.alpha},
                     {"deadline_s", std::isfinite(r.controller.deadline_seconds)
                                        ? nlohmann::json(r.controller.deadline_seconds)
                                        : nlohmann::json(nullptr)},
                     {"warm_start", r.controller.warm_start},
                     {"certificates", r.controller.certificates}};
  j["steps"] = r.steps;
  j["substeps"] = r.substeps;
  j["seed"] = r.seed;
  j["overrun_steps"] = r.overrun_steps;
  int state = 0, input = 0, error = 0;
  nlohmann::json runs = nlohmann::json::array();
  for (const MpcRunSummary& s : r.runs) {
    state += s.state_violations;
    input += s.input_violations;
    error += s.error_violations;
    runs.push_back({{"run", s.run},
                    {"seed", s.seed},
                    {"profile", profileName(s.profile)},
                    {"switch_step", s.switch_step >= 0 ? nlohmann::json(s.switch_step) : nlohmann::json(nullptr)},
                    {"violations",
                     {{"state", s.state_violations},
                      {"input", s.input_violations},
                      {"estimation_error", s.error_violations},
                      {"total", s.state_violations + s.input_violations + s.error_violations}}},
                    {"steps_by_source", sourcesToJson(s.sources)},
                    {"qp_iterations_max", s.qp_iterations_max},
                    {"time_s", timesToJson(s.step, s.observer, s.qp, s.bookkeeping)}});
  }
  j["violations"] = {{"state", state}, {"input", input}, {"estimation_error", error}, {"total", state + input + error}};
  j["runs_with_violation"] = r.runsWithViolation();
  j["time_s"] = timesToJson(r.step, r.observer, r.qp, r.bookkeeping);
  j["runs"] = std::move(runs);
  nlohmann::json recorded = nlohmann::json::array();
  for (size_t i = 0; i < r.recorded.size(); ++i) {
    const MpcRunResult& run = r.recorded[i];
    nlohmann::json inputs = nlohmann::json::array();
    for (const MpcStepInfo& s : run.steps) inputs.push_back(vectorToJson(s.input));
    nlohmann::json sets = nlohmann::json::array();
    for (const Interval& box : run.initial_plan.sets) sets.push_back(intervalToJson(box));
    recorded.push_back({{"run", i},
                        {"states", vectorList(run.trajectory.states)},
                        {"estimates", vectorList(run.estimates)},
                        {"inputs", std::move(inputs)},
                        {"initial_plan",
                         {{"nominal_states", vectorList(run.initial_plan.nominal)}, {"reachable_sets", std::move(sets)}}}});
  }
  if (!recorded.empty()) j["trajectories"] = std::move(recorded);
  j["total_s"] = r.total_seconds;
  return j;
}

}  // namespace safeset
