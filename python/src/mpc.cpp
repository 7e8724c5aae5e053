// safeset.mpc (the `safeset mpc` job) and safeset.MpcController (the online controller of
// Alg. 4.1 built, saved, loaded and stepped from Python).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/mpc_result.hpp"
#include "safeset/formats/mpc_spec.hpp"
#include "safeset/jobs/mpc_job.hpp"

namespace safeset::python {
namespace {

py::object mpc(const py::object& spec_object, int runs, int steps, int substeps, std::uint64_t seed,
               std::optional<double> deadline_ms, const py::object& controller, const py::object& controller_out,
               int trajectories, bool check) {
  const SpecPtr spec = toSpec(spec_object);
  MpcJobOptions options;
  options.runs = runs;
  options.steps = steps;
  options.substeps = substeps;
  options.seed = seed;
  if (deadline_ms) {
    require(*deadline_ms > 0.0 && !std::isnan(*deadline_ms), "deadline_ms: must be > 0");
    options.deadline_seconds = *deadline_ms * 1e-3;
  }
  if (!controller.is_none()) options.controller_path = fsPath(controller);
  options.keep_runs = trajectories;
  MpcJobResult result;
  nlohmann::json j;
  {
    const py::gil_scoped_release release;
    result = runMpcJob(*spec, options);
    j = mpcResultToJson(*spec, result);
    if (!controller_out.is_none()) {
      const py::gil_scoped_acquire gil;
      const std::string path = fsPath(controller_out);
      const py::gil_scoped_release again;
      writeJsonFile(mpcControllerToJson(result.design, result.controller), path, -1);
    }
  }
  py::object report = fromJson(j);
  if (check && result.totalViolations() > 0) {
    const py::object cls = py::module_::import("safeset.errors").attr("NotCertifiedError");
    const py::object error = cls(std::to_string(result.runsWithViolation()) + " of " +
                                 std::to_string(result.runs.size()) + " runs violate the guarantee");
    error.attr("report") = report;
    PyErr_SetObject(cls.ptr(), error.ptr());
    throw py::error_already_set();
  }
  return report;
}

/// The controller with the spec it was made for (loading a file checks it against the spec).
struct PyMpcController {
  MpcController controller;
  MpcSpec spec;
};

py::dict stepInfo(const MpcStepInfo& s) {
  py::dict d;
  d["k"] = s.k;
  d["terminal_mode"] = s.terminal_mode;
  d["source"] = toString(s.source);
  d["qp_iterations"] = s.qp_iterations;
  d["cost_sum"] = s.cost_sum;
  d["observer_s"] = s.observer_seconds;
  d["qp_s"] = s.qp_seconds;
  d["bookkeeping_s"] = s.bookkeeping_seconds;
  return d;
}

}  // namespace

void bindMpc(py::module_& m) {
  m.def("mpc", &mpc, py::arg("spec"), py::arg("runs") = 10, py::arg("steps") = 0, py::arg("substeps") = 5,
        py::arg("seed") = 1, py::arg("deadline_ms") = py::none(), py::arg("controller") = py::none(),
        py::arg("controller_out") = py::none(), py::arg("trajectories") = 0, py::arg("check") = true,
        "Robust output-feedback MPC (`safeset mpc`): the offline design of the spec's mpc section (or the "
        "controller file `controller`), then `runs` closed-loop runs; returns the result dict. controller_out: "
        "also write the controller file. check: raise NotCertifiedError (the report as .report) on a violation.");
  py::class_<PyMpcController>(m, "MpcController", R"doc(
The online controller of Alg. 4.1 (mpc/mpc_controller.hpp). Create it with MpcController.build(spec)
(the offline design) or MpcController.load(spec, path); then reset(x_hat_0) and u = step(y) once per
sampling time.)doc")
      .def_static(
          "build",
          [](const py::object& spec_object) {
            const SpecPtr spec = toSpec(spec_object);
            MpcSpec s = parseMpcSpec(*spec);
            const py::gil_scoped_release release;
            MpcDesign design = designMpc(s.problem, s.design);
            return PyMpcController{MpcController(std::move(design), s.controller), std::move(s)};
          },
          py::arg("spec"), "The offline design of the spec's mpc section (designMpc).")
      .def_static(
          "load",
          [](const py::object& spec_object, const py::object& path) {
            const SpecPtr spec = toSpec(spec_object);
            MpcSpec s = parseMpcSpec(*spec);
            const std::string file = fsPath(path);
            MpcControllerOptions options;
            MpcDesign design = mpcControllerFromJson(readJsonFile(file), file, s, options);
            return PyMpcController{MpcController(std::move(design), options), std::move(s)};
          },
          py::arg("spec"), py::arg("path"), "A controller file written by save() or `safeset mpc --controller-out`.")
      .def(
          "save",
          [](const PyMpcController& c, const py::object& path) {
            writeJsonFile(mpcControllerToJson(c.controller.design(), c.controller.options()), fsPath(path), -1);
          },
          py::arg("path"))
      .def(
          "reset", [](PyMpcController& c, const Vector& estimate) { c.controller.reset(estimate); },
          py::arg("x_hat_0"), "Starts at t_0 with the estimate x^(t_0); raises InfeasibleError without a feasible plan.")
      .def(
          "step",
          [](PyMpcController& c, const Vector& y, std::optional<double> deadline_ms) {
            if (!deadline_ms) return c.controller.step(y);
            require(*deadline_ms > 0.0 && !std::isnan(*deadline_ms), "deadline_ms: must be > 0");
            const auto deadline = std::chrono::steady_clock::now() +
                                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double, std::milli>(*deadline_ms));
            return c.controller.step(y, deadline);
          },
          py::arg("y"), py::arg("deadline_ms") = py::none(),
          "u(t_k) for the measurement y(t_k) (then the QP of this step and the observer update).")
      .def_property_readonly("estimate", [](const PyMpcController& c) -> Vector { return c.controller.estimate(); })
      .def_property_readonly("time", [](const PyMpcController& c) { return c.controller.time(); })
      .def_property_readonly("terminal_mode", [](const PyMpcController& c) { return c.controller.terminalMode(); })
      .def_property_readonly("switch_step", [](const PyMpcController& c) { return c.controller.switchStep(); })
      .def_property_readonly("initial_state", [](const PyMpcController& c) -> Vector { return c.spec.initial_state; })
      .def_property_readonly("last_step", [](const PyMpcController& c) { return stepInfo(c.controller.lastStep()); });
}

}  // namespace safeset::python
