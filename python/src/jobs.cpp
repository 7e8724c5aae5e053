// The CLI's jobs (include/safeset/jobs/*_job.hpp) for Python. A spec is a dict (the YAML/JSON
// structure of a spec file), a path, or a Spec from load_spec; results are the dicts the CLI
// writes as JSON files (json.dump(result) writes the same file). The GIL is released while a
// job runs; progress lines and Ctrl-C are handled whenever the job reports progress.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "bindings.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/spec_node.hpp"
#include "safeset/formats/transition_csv.hpp"
#include "safeset/jobs/identify_job.hpp"
#include "safeset/jobs/reach_job.hpp"
#include "safeset/jobs/simulate_job.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/jobs/synth_job.hpp"

namespace safeset::python {
namespace {

/// Name of dict specs in messages when load_spec is not given one (files use their path).
constexpr const char* kDictSpecSource = "spec";

}  // namespace

bool isPathLike(const py::handle& object) {
  return py::isinstance<py::str>(object) || py::hasattr(object, "__fspath__");
}

std::string fsPath(const py::handle& object) {
  return py::module_::import("os").attr("fspath")(object).cast<std::string>();
}

namespace {

SpecPtr loadSpecObject(const py::object& spec, const std::string& source) {
  if (py::isinstance<ProblemSpec>(spec)) return spec.cast<SpecPtr>();
  if (py::isinstance<py::dict>(spec)) {
    // JSON is YAML flow syntax: the spec parser gives dicts the messages files get.
    return std::make_shared<ProblemSpec>(parseSpec(toJsonText(spec), source));
  }
  if (isPathLike(spec)) return std::make_shared<ProblemSpec>(loadSpec(fsPath(spec)));
  throw py::type_error("spec: expected a dict, a path or a safeset.Spec");
}

}  // namespace

SpecPtr toSpec(const py::object& spec) { return loadSpecObject(spec, kDictSpecSource); }

DiscretizationOptions discretization(int taylor_order) {
  require(taylor_order >= 0 && taylor_order <= 40, "taylor_order: must be between 0 and 40 (0 = adaptive)");
  DiscretizationOptions options;
  options.taylor_order = taylor_order;
  return options;
}

namespace {

/// Forwards progress lines to a Python callable (or drops them) and turns a pending Ctrl-C into
/// KeyboardInterrupt. The callable is held by the caller's argument for the whole job, so the
/// sink keeps a borrowed pointer: copies of the sink made without the GIL touch no refcount.
ProgressSink progressSink(const py::object& progress) {
  PyObject* callable = progress.is_none() ? nullptr : progress.ptr();
  return [callable](const std::string& line) {
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (callable != nullptr) py::handle{callable}(line);
  };
}

py::object reach(const py::object& spec_object, int steps, int taylor_order, int max_generators) {
  const SpecPtr spec = toSpec(spec_object);
  ReachJobOptions options;
  options.steps = steps;
  options.discretization = discretization(taylor_order);
  require(max_generators >= 0, "max_generators: must be >= 0 (0 = exact)");
  options.max_generators = max_generators;
  nlohmann::json j;
  {
    const py::gil_scoped_release release;
    j = runReachJob(*spec, options);
  }
  return fromJson(j);
}

py::object synthesize(const py::object& spec_object, int taylor_order, const py::object& progress) {
  const SpecPtr spec = toSpec(spec_object);
  SynthJobOptions options;
  options.discretization = discretization(taylor_order);
  options.progress = progressSink(progress);
  nlohmann::json j;
  {
    const py::gil_scoped_release release;
    // Throws NotCertified rather than return an uncertified set (as the CLI).
    j = synthResultToJson(*spec, computeSynthJob(*spec, options));
  }
  return fromJson(j);
}

/// The CLI's message for a simulation with violations (apps/simulate_command.cpp).
std::string violationMessage(const SimulateJobReport& report) {
  std::string first;
  if (!report.first_violations.empty()) {
    const RunViolation& v = report.first_violations.front();
    first = " (first: run " + std::to_string(v.run) + ", step " + std::to_string(v.step) + ", " + v.kind +
            (v.kind == "controller" ? ": " + v.message : ", margin " + std::to_string(v.margin)) + ")";
  }
  return std::to_string(report.runs_with_violation) + " of " + std::to_string(report.runs) +
         " runs violate the guarantee" + first;
}

py::object simulate(const py::object& spec_object, const py::object& result_object, int runs, int steps, int substeps,
                    std::uint64_t seed, int taylor_order, int trajectories, bool check) {
  const SpecPtr spec = toSpec(spec_object);
  std::string result_source;
  SynthResultFile result;
  if (py::isinstance<py::dict>(result_object)) {
    result_source = "result";
    result = synthResultFromJson(toJson(result_object, result_source), result_source);
  } else if (isPathLike(result_object)) {
    result_source = fsPath(result_object);
    result = readSynthResultFile(result_source);
  } else {
    throw py::type_error("result: expected the dict returned by synthesize() or the path of a result file");
  }
  SimulateJobOptions options;
  options.runs = runs;
  options.steps = steps;
  options.substeps = substeps;
  options.seed = seed;
  options.discretization = discretization(taylor_order);
  options.keep_trajectories = trajectories;
  SimulateJobReport report;
  nlohmann::json j;
  {
    const py::gil_scoped_release release;
    report = runSimulateJob(*spec, result, options);
    j = simulateReportToJson(*spec, result_source, result, report);
  }
  py::object report_dict = fromJson(j);
  if (check && report.totalViolations() > 0) {
    const py::object cls = py::module_::import("safeset.errors").attr("NotCertifiedError");
    const py::object error = cls(violationMessage(report));
    error.attr("report") = report_dict;
    PyErr_SetObject(cls.ptr(), error.ptr());
    throw py::error_already_set();
  }
  return report_dict;
}

/// Training data: a CSV path, or a dict of arrays with one sample per row.
TransitionData toTransitionData(const py::object& data) {
  if (isPathLike(data)) return loadTransitionCsv(fsPath(data));
  if (!py::isinstance<py::dict>(data)) throw py::type_error("data: expected a CSV path or a dict {'x', 'u', 'x_next'}");
  const py::dict d = data.cast<py::dict>();
  const auto rows = [&](const char* key) -> Matrix {
    require(d.contains(key), std::string("data: missing key '") + key + "' (expected 'x', 'u', 'x_next')");
    return d[key].cast<Matrix>().transpose();
  };
  for (const auto& item : d) {
    const std::string key = py::str(item.first);
    require(key == "x" || key == "u" || key == "x_next", "data: unknown key '" + key + "' (expected 'x', 'u', 'x_next')");
  }
  return TransitionData{rows("x"), rows("u"), rows("x_next")};
}

py::object identify(const py::object& data_object, const std::string& method, const std::string& generators,
                    const py::object& template_object, double dt) {
  const TransitionData data = toTransitionData(data_object);
  IdentifyJobOptions options;
  options.method = identificationMethodFromString(method);
  options.generators = generators;
  options.dt = dt;
  if (py::isinstance<py::dict>(template_object)) {
    options.template_text = toJsonText(template_object);
    options.template_source = "template";
  } else if (isPathLike(template_object)) {
    options.template_source = fsPath(template_object);
    options.template_text = readTextFile(options.template_source);
  } else if (!template_object.is_none()) {
    throw py::type_error("template: expected None, a dict or a path");
  }
  IdentifyJobResult result;
  {
    const py::gil_scoped_release release;
    result = computeIdentifyJob(data, options);
  }
  const IdentifiedModel& m = result.model;
  py::dict out;
  out["method"] = toString(m.method);
  out["A_D"] = m.A_D;
  out["B_D"] = m.B_D;
  out["W"] = m.W;
  out["volume"] = m.volume ? py::cast(*m.volume) : py::none();
  out["state_scaling"] = m.state_scaling ? py::cast(*m.state_scaling) : py::none();
  out["conformance"] = py::dict(py::arg("samples") = m.conformance.samples,
                                py::arg("max_parameter_norm") = m.conformance.max_parameter_norm,
                                py::arg("margin") = m.conformance.margin(), py::arg("tolerance") = m.conformance.tolerance);
  out["seconds"] = m.seconds;
  out["spec_text"] = result.spec.text;
  out["spec"] = std::make_shared<ProblemSpec>(result.spec.spec);
  return out;
}

void bindSpec(py::module_& m) {
  py::class_<ProblemSpec, std::shared_ptr<ProblemSpec>>(m, "Spec", R"doc(
A parsed, validated problem spec (the format of a spec file, docs/spec.md).
Create it with load_spec(); reach(), synthesize() and simulate() also accept the dict or path
directly.)doc")
      .def_property_readonly("source", [](const ProblemSpec& s) { return s.source; })
      .def_property_readonly("name", [](const ProblemSpec& s) { return s.name; })
      .def_property_readonly("time", [](const ProblemSpec& s) {
        return s.system.time == TimeDomain::Continuous ? "continuous" : "discrete";
      })
      .def_property_readonly("dt", [](const ProblemSpec& s) { return s.system.dt; })
      .def_property_readonly("A", [](const ProblemSpec& s) -> Matrix { return s.system.A; })
      .def_property_readonly("B", [](const ProblemSpec& s) -> Matrix { return s.system.B; })
      .def_property_readonly("E", [](const ProblemSpec& s) -> Matrix { return s.system.E; })
      .def_property_readonly("nx", [](const ProblemSpec& s) { return s.system.nx(); })
      .def_property_readonly("nu", [](const ProblemSpec& s) { return s.system.nu(); })
      .def_property_readonly("nw", [](const ProblemSpec& s) { return s.system.nw(); })
      .def_property_readonly("state_constraints", [](const ProblemSpec& s) { return s.state_constraints; },
                             "X as an HPolytope, or None.")
      .def_property_readonly("input_constraints", [](const ProblemSpec& s) { return s.input_constraints; },
                             "U as an HPolytope, or None.")
      .def_property_readonly("disturbance", [](const ProblemSpec& s) { return s.disturbance; }, "W as a Zonotope.")
      .def_property_readonly("initial_set", [](const ProblemSpec& s) { return s.initial_set; },
                             "The initial set as a Zonotope, or None.")
      .def("__repr__", [](const ProblemSpec& s) {
        return "Spec(source='" + s.source + "', nx=" + std::to_string(s.system.nx()) +
               ", nu=" + std::to_string(s.system.nu()) + ")";
      });
}

}  // namespace

void bindJobs(py::module_& m) {
  bindSpec(m);
  m.def(
      "load_spec", [](const py::object& spec, const std::string& source) { return loadSpecObject(spec, source); },
      py::arg("spec"), py::arg("source") = kDictSpecSource,
      "Parses a spec: a dict (the structure of a spec file; `source` prefixes its messages) or a path of a "
      "YAML/JSON file. Raises InvalidInputError naming the field, IoError if the file cannot be read.");
  m.def("reach", &reach, py::arg("spec"), py::arg("steps") = 10, py::arg("taylor_order") = 0,
        py::arg("max_generators") = 0,
        "Closed-loop reachable sets of u = K x(t_k) from the spec's initial_set (`safeset reach`); returns the "
        "result dict (time_point, time_interval, input: lists of {'center', 'generators'}).");
  m.def("synthesize", &synthesize, py::arg("spec"), py::arg("taylor_order") = 0, py::arg("progress") = py::none(),
        "Certified safe set with its controller from the spec's synthesis section (`safeset synth`); returns the "
        "result dict. progress: a callable receiving one line per event (e.g. print).");
  m.def("simulate", &simulate, py::arg("spec"), py::arg("result"), py::arg("runs"), py::arg("steps"),
        py::arg("substeps") = 10, py::arg("seed") = 1, py::arg("taylor_order") = 0, py::arg("trajectories") = 0,
        py::arg("check") = true,
        "Monte-Carlo runs of the plant under a synthesize() result (`safeset simulate`); returns the report dict, "
        "with the first `trajectories` runs under 'trajectories'. check: raise NotCertifiedError (the CLI's "
        "message, the report as .report) if any run violates the guarantee.");
  m.def("identify", &identify, py::arg("data"), py::arg("method") = "box", py::arg("generators") = "",
        py::arg("template") = py::none(), py::arg("dt") = 1.0,
        "Set-membership identification of a conformant DT model (`safeset identify`, Sec. 5.3). data: a CSV path "
        "or a dict {'x': N x n_x, 'u': N x n_u, 'x_next': N x n_x} (one sample per row); method: box | "
        "parallelotope | zonotope | lls; generators: G_fixed rule of zonotope; template: None, dict or path of the "
        "other spec sections. Returns a dict: method, A_D, B_D, W (Zonotope), volume, state_scaling, conformance, "
        "seconds, spec_text (the YAML the CLI writes) and spec (it parsed, a Spec for synthesize()).");
}

}  // namespace safeset::python
