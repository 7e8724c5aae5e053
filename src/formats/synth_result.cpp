// The synth result file: writer and reader (format in formats/synth_result.hpp, docs/results.md).
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/synth_result.hpp"
#include "safeset/formats/version.hpp"
#include "json_fields.hpp"

namespace safeset {

namespace {

/// +inf/NaN are not JSON numbers: written as null.
nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

const char* controllerTypeName(ControllerKind kind) {
  return kind == ControllerKind::StateFeedback ? "state_feedback" : "disturbance_feedback";
}

const char* afterName(AfterSequence after) {
  switch (after) {
    case AfterSequence::StateFeedback:
      return "state_feedback";
    case AfterSequence::Restart:
      return "restart";
    case AfterSequence::Terminal:
      return "terminal";
  }
  return "state_feedback";
}

nlohmann::json solveInfoToJson(const SolveInfo& info) {
  return {{"status", toString(info.status)},
          {"solver", info.solver},
          {"message", info.message},
          {"iterations", info.iterations},
          {"objective", finiteOrNull(info.objective)},
          {"max_primal_residual", finiteOrNull(info.max_primal_residual)},
          {"max_dual_residual", finiteOrNull(info.max_dual_residual)},
          {"relative_gap", finiteOrNull(info.relative_gap)},
          {"variables", info.num_variables},
          {"constraints", info.num_constraints},
          {"nonzeros", info.num_nonzeros},
          {"build_s", info.build_seconds},
          {"solve_s", info.solve_seconds}};
}

nlohmann::json certificateToJson(const Certificate& c) {
  nlohmann::json checks = nlohmann::json::array();
  for (const CertificateCheck& check : c.checks) {
    checks.push_back({{"condition", check.condition},
                      {"test", check.test},
                      {"margin", finiteOrNull(check.margin)},
                      {"holds", check.holds},
                      {"within_tolerance", check.within_tolerance}});
  }
  return {{"holds", c.holds}, {"min_margin", finiteOrNull(c.min_margin)}, {"summary", c.summary},
          {"checks", std::move(checks)}};
}

nlohmann::json controllerToJson(const SafeSetController& c) {
  nlohmann::json j;
  j["type"] = controllerTypeName(c.kind);
  if (c.K.size() > 0) j["K"] = matrixToJson(c.K);
  nlohmann::json correction = nlohmann::json::array();
  for (const Zonotope& z : c.correction) correction.push_back(zonotopeToJson(z));
  j["correction"] = std::move(correction);
  j["after"] = afterName(c.after);
  if (c.after == AfterSequence::Terminal && c.terminal) j["terminal"] = safeSetResultToJson(*c.terminal);
  return j;
}

// ---- reading ------------------------------------------------------------------------------

SafeSetController controllerFromJson(const nlohmann::json& j, const std::string& path, Index nx, Index& nu) {
  if (!j.is_object()) fail(path, "expected an object");
  SafeSetController c;
  const std::string type = stringAt(member(j, path, "type"), sub(path, "type"));
  if (type == "state_feedback") {
    c.kind = ControllerKind::StateFeedback;
  } else if (type == "disturbance_feedback") {
    c.kind = ControllerKind::DisturbanceFeedback;
  } else {
    fail(sub(path, "type"), "expected \"state_feedback\" or \"disturbance_feedback\", got \"" + type + "\"");
  }
  const std::string after = stringAt(member(j, path, "after"), sub(path, "after"));
  if (after == "state_feedback") {
    c.after = AfterSequence::StateFeedback;
  } else if (after == "restart") {
    c.after = AfterSequence::Restart;
  } else if (after == "terminal") {
    c.after = AfterSequence::Terminal;
  } else {
    fail(sub(path, "after"), "expected \"state_feedback\", \"restart\" or \"terminal\", got \"" + after + "\"");
  }
  if (const nlohmann::json* K = optionalMember(j, "K")) {
    c.K = matrixFromJson(*K, sub(path, "K"), nu, nx);
    nu = c.K.rows();
  } else if (c.kind == ControllerKind::StateFeedback || c.after == AfterSequence::StateFeedback) {
    fail(sub(path, "K"), "missing field (needed by " + std::string(c.kind == ControllerKind::StateFeedback
                                                                      ? "the state feedback (3.4)"
                                                                      : "the after rule u = K x") + ")");
  }
  if (const nlohmann::json* corr = optionalMember(j, "correction")) {
    if (!corr->is_array()) fail(sub(path, "correction"), "expected a list of zonotopes");
    for (std::size_t k = 0; k < corr->size(); ++k) {
      c.correction.push_back(
          zonotopeFromJson((*corr)[k], sub(path, "correction[" + std::to_string(k) + "]"), nu));
      nu = c.correction.back().dim();
    }
  }
  if (c.after == AfterSequence::Terminal) {
    c.terminal = std::make_shared<const SafeSetResult>(
        safeSetResultFromJson(member(j, path, "terminal"), sub(path, "terminal"), nx, nu));
  }
  return c;
}

}  // namespace

nlohmann::json safeSetResultToJson(const SafeSetResult& r) {
  nlohmann::json j;
  j["method"] = r.method;
  if (!r.method_name.empty()) j["method_name"] = r.method_name;
  j["safe_set"] = zonotopeToJson(r.safe_set);
  // Output-feedback (3.20)/(3.22): the set bounds the estimate x̂(t_0) (SafeSetResult::safe_set_of).
  if (r.safe_set_of == InitialSetOf::Estimates) j["safe_set_of"] = "estimates";
  j["controller"] = controllerToJson(r.controller);
  if (r.disturbance_set.dim() > 0) j["disturbance_set_dt"] = zonotopeToJson(r.disturbance_set);
  j["return_step"] = r.return_step;
  j["scaling"] = r.scaling ? finiteOrNull(*r.scaling) : nlohmann::json(nullptr);
  j["cost"] = finiteOrNull(r.cost);
  j["certificate"] = certificateToJson(r.certificate);
  j["timing"] = {{"model_s", r.timing.model_seconds},
                 {"solve_s", r.timing.solve_seconds},
                 {"certify_s", r.timing.certify_seconds},
                 {"total_s", r.timing.total_seconds}};
  j["solver"] = {{"programs", r.solver.programs},
                 {"iterations", r.solver.iterations},
                 {"max_primal_residual", finiteOrNull(r.solver.max_primal_residual)},
                 {"last", r.solver.programs > 0 ? solveInfoToJson(r.solver.last) : nlohmann::json(nullptr)}};
  nlohmann::json values = nlohmann::json::object();
  for (const auto& [key, value] : r.values) values[key] = finiteOrNull(value);
  nlohmann::json series = nlohmann::json::object();
  for (const auto& [key, list] : r.series) {
    nlohmann::json entries = nlohmann::json::array();
    for (double v : list) entries.push_back(finiteOrNull(v));
    series[key] = std::move(entries);
  }
  nlohmann::json notes = nlohmann::json::object();
  for (const auto& [key, note] : r.notes) notes[key] = note;
  j["details"] = {{"values", std::move(values)}, {"series", std::move(series)}, {"notes", std::move(notes)}};
  return j;
}

nlohmann::json synthResultToJson(const ProblemSpec& spec, const SynthJobResult& job) {
  const SampledModel& model = job.problem.model;
  nlohmann::json j;
  j["safeset_version"] = safesetVersion();
  j["command"] = "synth";
  j["spec"] = spec.source;
  if (spec.name) j["name"] = *spec.name;
  j["method"] = job.method;
  j["method_name"] = job.method_name;
  j["system"] = {{"time", model.continuous() ? "continuous" : "discrete"},
                 {"dt", model.system.dt},
                 {"A_D", matrixToJson(model.A_D)},
                 {"B_D", matrixToJson(model.B_D)},
                 {"taylor_order", model.taylor_order},
                 {"remainder_norm", model.remainder_norm}};
  if (spec.state_names || spec.input_names) {
    nlohmann::json names = nlohmann::json::object();
    if (spec.state_names) names["states"] = *spec.state_names;
    if (spec.input_names) names["inputs"] = *spec.input_names;
    j["names"] = std::move(names);
  }
  j["feedback"] = job.problem.K.size() == 0 ? "none" : (job.K_from_lqr ? "lqr" : "given");
  // Where X and U are guaranteed: DT models and `constraints_at: sampling` only at t_k.
  j["constraints_at"] = !model.continuous() || job.sampling_times_only ? "sampling" : "continuous";
  if (job.rci) {
    const PolytopicRciResult& rci = *job.rci;
    j["safe_set_polytope"] = polytopeToJson(rci.safe_set);
    j["volume"] = rci.volume;
    j["iterations"] = rci.iterations;
    j["certified"] = rci.certified;
    j["timing"] = {{"discretize_s", job.discretize_seconds}, {"solve_s", rci.seconds}, {"total_s", job.total_seconds}};
    return j;
  }
  if (!job.result) throw Error(ErrorCode::Internal, "synth: job has no result");
  const nlohmann::json core = safeSetResultToJson(*job.result);
  for (auto it = core.begin(); it != core.end(); ++it) {
    if (it.key() != "method" && it.key() != "method_name") j[it.key()] = it.value();
  }
  if (!job.result->disturbance_set.dim()) j["disturbance_set_dt"] = zonotopeToJson(model.W_aug);
  j["disturbance_set_dt_definition"] = "W~ (augmented, n_x + n_u rows) as used by the method";
  j["timing"]["discretize_s"] = job.discretize_seconds;
  j["timing"]["method_s"] = job.result->timing.total_seconds;
  j["timing"]["total_s"] = job.total_seconds;
  if (job.recurrent) j["recurrent"] = safeSetResultToJson(*job.recurrent);
  return j;
}

SafeSetResult safeSetResultFromJson(const nlohmann::json& j, const std::string& path, Index nx, Index nu) {
  if (!j.is_object()) fail(path, "expected an object (a safe-set result)");
  SafeSetResult r;
  r.method = stringAt(member(j, path, "method"), sub(path, "method"));
  if (r.method.empty()) fail(sub(path, "method"), "expected a method id");
  if (const nlohmann::json* name = optionalMember(j, "method_name")) r.method_name = stringAt(*name, sub(path, "method_name"));
  if (j.contains("safe_set_polytope")) {
    fail(path, "an alg2.2 result (a polytope) has no explicit controller");
  }
  r.safe_set = zonotopeFromJson(member(j, path, "safe_set"), sub(path, "safe_set"), nx);
  nx = r.safe_set.dim();
  if (const nlohmann::json* of = optionalMember(j, "safe_set_of")) {
    const std::string value = stringAt(*of, sub(path, "safe_set_of"));
    if (value == "estimates") {
      r.safe_set_of = InitialSetOf::Estimates;
    } else if (value != "states") {
      fail(sub(path, "safe_set_of"), "expected \"states\" or \"estimates\", got \"" + value + "\"");
    }
  }
  if (const nlohmann::json* w = optionalMember(j, "disturbance_set_dt")) {
    r.disturbance_set = zonotopeFromJson(*w, sub(path, "disturbance_set_dt"));
    if (r.disturbance_set.dim() <= nx) {
      fail(sub(path, "disturbance_set_dt"), "expected the augmented W~ of dimension n_x + n_u > " + std::to_string(nx));
    }
    const Index nu_w = r.disturbance_set.dim() - nx;
    if (nu >= 0 && nu_w != nu) {
      fail(sub(path, "disturbance_set_dt"), "has dimension " + std::to_string(r.disturbance_set.dim()) +
                                             ", expected n_x + n_u = " + std::to_string(nx + nu));
    }
    nu = nu_w;
  }
  r.controller = controllerFromJson(member(j, path, "controller"), sub(path, "controller"), nx, nu);
  if (r.controller.kind == ControllerKind::DisturbanceFeedback && !r.controller.correction.empty() &&
      r.disturbance_set.dim() == 0) {
    fail(sub(path, "disturbance_set_dt"), "missing field (the disturbance feedback (3.10) refers to its generators)");
  }
  r.return_step = integerAt(member(j, path, "return_step"), sub(path, "return_step"), 0, 100000000);
  if (const nlohmann::json* a = optionalMember(j, "scaling")) r.scaling = numberAt(*a, sub(path, "scaling"));
  if (const nlohmann::json* c = optionalMember(j, "cost")) r.cost = numberAt(*c, sub(path, "cost"));
  if (const nlohmann::json* cert = optionalMember(j, "certificate")) {
    const std::string cpath = sub(path, "certificate");
    const nlohmann::json& holds = member(*cert, cpath, "holds");
    if (!holds.is_boolean()) fail(sub(cpath, "holds"), "expected true or false");
    r.certificate.holds = holds.get<bool>();
    const nlohmann::json* margin = optionalMember(*cert, "min_margin");
    r.certificate.min_margin = margin ? numberAt(*margin, sub(cpath, "min_margin")) : kInf;
    if (const nlohmann::json* summary = optionalMember(*cert, "summary")) {
      r.certificate.summary = stringAt(*summary, sub(cpath, "summary"));
    }
    if (const nlohmann::json* checks = optionalMember(*cert, "checks")) {
      if (!checks->is_array()) fail(sub(cpath, "checks"), "expected a list");
      for (std::size_t i = 0; i < checks->size(); ++i) {
        const std::string p = sub(cpath, "checks[" + std::to_string(i) + "]");
        const nlohmann::json& c = (*checks)[i];
        CertificateCheck check;
        check.condition = stringAt(member(c, p, "condition"), sub(p, "condition"));
        check.test = stringAt(member(c, p, "test"), sub(p, "test"));
        const nlohmann::json* m = optionalMember(c, "margin");
        check.margin = m ? numberAt(*m, sub(p, "margin")) : kInf;
        const nlohmann::json& h = member(c, p, "holds");
        if (!h.is_boolean()) fail(sub(p, "holds"), "expected true or false");
        check.holds = h.get<bool>();
        if (const nlohmann::json* w = optionalMember(c, "within_tolerance")) {
          if (!w->is_boolean()) fail(sub(p, "within_tolerance"), "expected true or false");
          check.within_tolerance = w->get<bool>();
        }
        r.certificate.checks.push_back(std::move(check));
      }
    }
  }
  if (const nlohmann::json* details = optionalMember(j, "details")) {
    const std::string dpath = sub(path, "details");
    if (const nlohmann::json* values = optionalMember(*details, "values")) {
      if (!values->is_object()) fail(sub(dpath, "values"), "expected an object");
      for (const auto& item : values->items()) {
        if (!item.value().is_null()) r.values[item.key()] = numberAt(item.value(), sub(dpath, "values." + item.key()));
      }
    }
    if (const nlohmann::json* series = optionalMember(*details, "series")) {
      if (!series->is_object()) fail(sub(dpath, "series"), "expected an object");
      for (const auto& item : series->items()) {
        const std::string spath = sub(dpath, "series." + item.key());
        if (!item.value().is_array()) fail(spath, "expected a list of numbers");
        std::vector<double>& list = r.series[item.key()];
        for (std::size_t i = 0; i < item.value().size(); ++i) {
          const nlohmann::json& v = item.value()[i];
          list.push_back(v.is_null() ? kInf : numberAt(v, spath + "[" + std::to_string(i) + "]"));
        }
      }
    }
    if (const nlohmann::json* notes = optionalMember(*details, "notes")) {
      if (!notes->is_object()) fail(sub(dpath, "notes"), "expected an object");
      for (const auto& item : notes->items()) r.notes[item.key()] = stringAt(item.value(), sub(dpath, "notes." + item.key()));
    }
  }
  return r;
}

SynthResultFile synthResultFromJson(const nlohmann::json& j, const std::string& source) {
  const std::string path = source.empty() ? std::string() : source + ": ";
  if (!j.is_object()) fail(path, "expected a JSON object (a synth result)");
  if (const nlohmann::json* command = optionalMember(j, "command")) {
    if (!command->is_string() || command->get<std::string>() != "synth") {
      fail(sub(path, "command"), "expected \"synth\" (this is not a synth result)");
    }
  }
  SynthResultFile out;
  const nlohmann::json& system = member(j, path, "system");
  const std::string time = stringAt(member(system, sub(path, "system"), "time"), sub(path, "system.time"));
  if (time != "continuous" && time != "discrete") fail(sub(path, "system.time"), "expected \"continuous\" or \"discrete\"");
  out.time = time == "continuous" ? TimeDomain::Continuous : TimeDomain::Discrete;
  out.dt = numberAt(member(system, sub(path, "system"), "dt"), sub(path, "system.dt"));
  if (out.dt <= 0.0) fail(sub(path, "system.dt"), "must be positive");
  out.A_D = matrixFromJson(member(system, sub(path, "system"), "A_D"), sub(path, "system.A_D"));
  if (out.A_D.rows() != out.A_D.cols()) fail(sub(path, "system.A_D"), "must be square");
  out.B_D = matrixFromJson(member(system, sub(path, "system"), "B_D"), sub(path, "system.B_D"), out.A_D.rows());
  // Files written before 0.2 have no taylor_order: their users pass --taylor-order as before.
  if (const nlohmann::json* order = optionalMember(system, "taylor_order")) {
    out.taylor_order = integerAt(*order, sub(path, "system.taylor_order"), 0, 1000);
  }
  if (const nlohmann::json* at = optionalMember(j, "constraints_at")) {
    const std::string where = stringAt(*at, sub(path, "constraints_at"));
    if (where != "continuous" && where != "sampling") fail(sub(path, "constraints_at"), "expected \"continuous\" or \"sampling\"");
    out.sampling_times_only = where == "sampling";
  }
  out.result = safeSetResultFromJson(j, path, out.A_D.rows(), out.B_D.cols());
  return out;
}

SynthResultFile readSynthResultFile(const std::string& path) { return synthResultFromJson(readJsonFile(path), path); }

void requireResultOfModel(const SynthResultFile& file, const SampledModel& model, const std::string& what) {
  const auto differs = [](const Matrix& a, const Matrix& b) {
    return a.rows() != b.rows() || a.cols() != b.cols() ||
           (a - b).cwiseAbs().maxCoeff() > kResultModelTolerance * (1.0 + b.cwiseAbs().maxCoeff());
  };
  const bool continuous = model.continuous();
  if ((file.time == TimeDomain::Continuous) != continuous ||
      std::abs(file.dt - model.system.dt) > 1e-12 * model.system.dt || differs(file.A_D, model.A_D) ||
      differs(file.B_D, model.B_D)) {
    throw Error(ErrorCode::InvalidInput, what + " was computed for another system (its system {time, dt, A_D, B_D} "
                                                "differs from this spec's sampled model)");
  }
}

}  // namespace safeset
