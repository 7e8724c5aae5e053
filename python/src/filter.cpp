// safeset.filter_run (the `safeset filter` job) and safeset.SafetyFilter (the robust safety filter of
// Alg. 5.1 with online model updates, built from a spec, saved, loaded and stepped from Python).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "bindings.hpp"
#include "safeset/core/error.hpp"
#include "safeset/filter/updating_safety_filter.hpp"
#include "safeset/formats/filter_design_json.hpp"
#include "safeset/formats/filter_result.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/transition_csv.hpp"
#include "safeset/jobs/filter_job.hpp"

namespace safeset::python {
namespace {

FilterJobOptions jobOptions(int steps, std::uint64_t seed, const py::object& data) {
  FilterJobOptions options;
  options.steps = steps;
  options.seed = seed;
  if (!data.is_none()) {
    const std::string path = fsPath(data);
    options.data = loadTransitionCsv(path);
    options.data_source = path;
  }
  return options;
}

py::object filterRun(const py::object& spec_object, int steps, std::uint64_t seed, const py::object& data,
                     bool trajectory, bool check) {
  const SpecPtr spec = toSpec(spec_object);
  FilterJobOptions options = jobOptions(steps, seed, data);
  options.record = trajectory;
  FilterJobResult result;
  nlohmann::json j;
  {
    const py::gil_scoped_release release;
    result = runFilterJob(*spec, options);
    j = filterResultToJson(*spec, result);
  }
  py::object report = fromJson(j);
  if (check && result.totalViolations() > 0) {
    const py::object cls = py::module_::import("safeset.errors").attr("NotCertifiedError");
    const py::object error = cls(std::to_string(result.totalViolations()) + " constraint violations of the true plant");
    error.attr("report") = report;
    PyErr_SetObject(cls.ptr(), error.ptr());
    throw py::error_already_set();
  }
  return report;
}

/// The filter with the model it was made for (the UpdatingSafetyFilter keeps its own copy).
struct PySafetyFilter {
  FilterModel model;
  UpdateOptions options;
  std::unique_ptr<UpdatingSafetyFilter> filter;
  PySafetyFilter(FilterModel m, const UpdateOptions& o)
      : model(std::move(m)), options(o), filter(std::make_unique<UpdatingSafetyFilter>(model, options)) {}
};

py::dict boxDict(const DisturbanceBox& box) {
  py::dict d;
  d["lower"] = Vector(box.lower);
  d["upper"] = Vector(box.upper);
  return d;
}

py::dict countsDict(const UpdatingFilterCounts& c) {
  py::dict d;
  d["steps"] = c.steps;
  d["interventions"] = c.interventions;
  d["backup_steps"] = c.backup_steps;
  d["backup_starts"] = c.backup_starts;
  d["backup_fits"] = c.backup_fits;
  d["update_backup_steps"] = c.update_backup_steps;
  d["infeasible"] = c.infeasible;
  d["conformance_violations"] = c.conformance_violations;
  d["updates"] = c.updates;
  d["failed_updates"] = c.failed_updates;
  d["late_updates"] = c.late_updates;
  return d;
}

py::dict stepDict(const UpdatingFilterStep& s) {
  py::dict d;
  d["input"] = Vector(s.input);
  d["backup"] = s.backup;
  d["backup_start"] = s.backup_start;
  d["intervened"] = s.intervened;
  d["conformant"] = s.conformant;
  d["updating"] = s.updating;
  d["update_started"] = s.update_started;
  d["update_installed"] = s.update_installed;
  d["adopted"] = s.adopted;
  return d;
}

}  // namespace

void bindFilter(py::module_& m) {
  m.def("filter_run", &filterRun, py::arg("spec"), py::arg("steps") = 0, py::arg("seed") = 1,
        py::arg("data") = py::none(), py::arg("trajectory") = false, py::arg("check") = true,
        "The robust safety filter end to end (`safeset filter`): training data (uniform from X, U, W_D, or the CSV "
        "`data`), identification (5.6), design, and the closed loop of the true plant with online updates; returns "
        "the result dict. trajectory: keep x, desired and applied inputs (result['trajectory']). check: raise "
        "NotCertifiedError (the report as .report) on a constraint violation.");
  py::class_<PySafetyFilter>(m, "SafetyFilter", R"doc(
The robust safety filter of Alg. 5.1 with the online box updates of Sec. 5.4.4
(filter/updating_safety_filter.hpp). Create it with SafetyFilter.build(spec) (training data,
identification, design, as `safeset filter`) or SafetyFilter.load(path); then reset(u0) and
u = filter(x, desired_next) once per sampling time (desired_next is the desired input of the NEXT step).)doc")
      .def_static(
          "build",
          [](const py::object& spec_object, std::uint64_t seed, const py::object& data) {
            const SpecPtr spec = toSpec(spec_object);
            const FilterJobOptions options = jobOptions(0, seed, data);
            FilterJobResult r;
            {
              const py::gil_scoped_release release;
              r = designFilterJob(*spec, options);
            }
            return std::make_unique<PySafetyFilter>(std::move(r.initial), r.update);
          },
          py::arg("spec"), py::arg("seed") = 1, py::arg("data") = py::none(),
          "Identification (5.6) and the filter design for the spec's filter section (designFilterJob).")
      .def_static(
          "load",
          [](const py::object& path) {
            const std::string file = fsPath(path);
            FilterModel model = filterModelFromJson(readJsonFile(file), file);
            UpdateOptions options;
            return std::make_unique<PySafetyFilter>(std::move(model), options);
          },
          py::arg("path"), "A filter file written by save() (the identified model and its design).")
      .def(
          "save", [](const PySafetyFilter& f, const py::object& path) { writeJsonFile(filterModelToJson(f.model), fsPath(path), -1); },
          py::arg("path"), "Writes the identified model and its design (formats/filter_design_json.hpp).")
      .def(
          "reset", [](PySafetyFilter& f, const Vector& u0) { f.filter->reset(u0); }, py::arg("u0"),
          "Alg. 5.1 line 1: u(t_0) (in U), k = 0, the initial model.")
      .def(
          "filter", [](PySafetyFilter& f, const Vector& x, const Vector& desired_next) -> Vector {
            return f.filter->step(x, desired_next).input;
          },
          py::arg("x"), py::arg("desired_next"), "u(t_k) for the measured x(t_k) and the desired input of t_{k+1}.")
      .def(
          "step", [](PySafetyFilter& f, const Vector& x, const Vector& desired_next) {
            return stepDict(f.filter->step(x, desired_next));
          },
          py::arg("x"), py::arg("desired_next"), "As filter(), with what the step did (a dict).")
      .def_property_readonly("counts", [](const PySafetyFilter& f) { return countsDict(f.filter->counts()); })
      .def_property_readonly("updates",
                             [](const PySafetyFilter& f) {
                               py::list list;
                               for (const UpdateRecord& u : f.filter->updates()) {
                                 py::dict d;
                                 d["start_step"] = u.start_step;
                                 d["installed_step"] = u.installed_step;
                                 d["adopted_step"] = u.adopted_step;
                                 d["seconds"] = u.seconds;
                                 d["cpu_seconds"] = u.cpu_seconds;
                                 d["succeeded"] = u.succeeded;
                                 d["message"] = u.message;
                                 d["W_D"] = boxDict(u.box);
                                 list.append(d);
                               }
                               return list;
                             })
      .def_property_readonly("W_D", [](const PySafetyFilter& f) { return boxDict(f.filter->requestedBox()); },
                             "The requested disturbance bounds (the model's box enlarged by every violation).")
      .def_property_readonly("A_D", [](const PySafetyFilter& f) -> Matrix { return f.model.problem.model.A_D; })
      .def_property_readonly("B_D", [](const PySafetyFilter& f) -> Matrix { return f.model.problem.model.B_D; })
      .def_property_readonly("k_x0", [](const PySafetyFilter& f) { return f.model.design.steps; });
}

}  // namespace safeset::python
