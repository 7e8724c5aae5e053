// nlohmann::json <-> Python objects through Python's json module: exactly the mapping of the
// CLI's result files (json.load of a file and the dict returned here compare equal).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "safeset/formats/json_format.hpp"

namespace safeset::python {

std::string toJsonText(const py::handle& object) {
  // numpy arrays and numpy scalars have tolist()/item(); anything else stays a TypeError.
  const py::cpp_function to_list([](const py::object& o) -> py::object {
    if (py::hasattr(o, "tolist")) return o.attr("tolist")();
    throw py::type_error("Object of type " + std::string(py::str(py::type::of(o).attr("__name__"))) +
                         " is not JSON serializable");
  });
  return py::module_::import("json").attr("dumps")(object, py::arg("default") = to_list).cast<std::string>();
}

nlohmann::json toJson(const py::handle& object, const std::string& source) {
  return parseJson(toJsonText(object), source);
}

py::object fromJson(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

}  // namespace safeset::python
