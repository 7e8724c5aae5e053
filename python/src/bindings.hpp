#pragma once
// Shared pieces of the `_safeset` extension (python/src/*.cpp): one bind function per area,
// and the conversion between nlohmann::json and Python objects.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <string>

namespace safeset::python {

namespace py = pybind11;

/// Error -> safeset.errors.<Class>(what()) with the CLI's message (python/safeset/errors.py).
void bindErrors(py::module_& m);
/// Zonotope, Interval, HPolytope, Ellipsoid, reduction, containment, vertices.
void bindSets(py::module_& m);
/// Spec, reach, synthesize, simulate (the CLI's jobs; results as dicts).
void bindJobs(py::module_& m);

/// JSON-compatible Python object (dict/list/str/number/bool/None; numpy arrays and scalars are
/// converted by their tolist()) -> nlohmann::json. Raises TypeError for anything else;
/// `source` names the value in InvalidInput messages (e.g. NaN, which JSON cannot hold).
[[nodiscard]] nlohmann::json toJson(const py::handle& object, const std::string& source);
/// The same text through Python's json module, for dicts handed to YAML parsers.
[[nodiscard]] std::string toJsonText(const py::handle& object);
/// nlohmann::json -> dict/list/float/int/str/bool/None (as json.loads would return it).
[[nodiscard]] py::object fromJson(const nlohmann::json& j);

}  // namespace safeset::python
