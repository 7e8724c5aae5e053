#pragma once
// Shared pieces of the `_safeset` extension (python/src/*.cpp): one bind function per area,
// and the conversion between nlohmann::json and Python objects.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <string>

#include "safeset/formats/spec.hpp"
#include "safeset/reach/sampled_model.hpp"

namespace safeset::python {

namespace py = pybind11;

/// Error -> safeset.errors.<Class>(what()) with the CLI's message (python/safeset/errors.py).
void bindErrors(py::module_& m);
/// Zonotope, Interval, HPolytope, Ellipsoid, reduction, containment, vertices.
void bindSets(py::module_& m);
/// Spec, reach, synthesize, simulate (the CLI's jobs; results as dicts).
void bindJobs(py::module_& m);
/// mpc (the `safeset mpc` job) and MpcController (the online controller of Alg. 4.1).
void bindMpc(py::module_& m);
/// traffic (the `safeset traffic` job, Chapter 6; the result as a dict).
void bindTraffic(py::module_& m);
/// filter_run (the `safeset filter` job) and SafetyFilter (Alg. 5.1 with online updates).
void bindFilter(py::module_& m);
/// plot (plot/plot.hpp): result dicts -> SVG.
void bindPlot(py::module_& m);

using SpecPtr = std::shared_ptr<ProblemSpec>;
/// A str or an os.PathLike (taken as a file name).
[[nodiscard]] bool isPathLike(const py::handle& object);
[[nodiscard]] std::string fsPath(const py::handle& object);
/// A Spec as is, a dict parsed as a spec (messages prefixed "spec"), or a path loaded.
[[nodiscard]] SpecPtr toSpec(const py::object& spec);
/// The CLI's --taylor-order (0 = adaptive), checked.
[[nodiscard]] DiscretizationOptions discretization(int taylor_order);

/// JSON-compatible Python object (dict/list/str/number/bool/None; numpy arrays and scalars are
/// converted by their tolist()) -> nlohmann::json. Raises TypeError for anything else;
/// `source` names the value in InvalidInput messages (e.g. NaN, which JSON cannot hold).
[[nodiscard]] nlohmann::json toJson(const py::handle& object, const std::string& source);
/// The same text through Python's json module, for dicts handed to YAML parsers.
[[nodiscard]] std::string toJsonText(const py::handle& object);
/// nlohmann::json -> dict/list/float/int/str/bool/None (as json.loads would return it).
[[nodiscard]] py::object fromJson(const nlohmann::json& j);

}  // namespace safeset::python
