// C++ exceptions -> Python: safeset::Error becomes the class of python/safeset/errors.py that
// belongs to its ErrorCode, with what() as the message (the CLI prints "safeset: error: <what>").
// Everything else keeps pybind11's default translation (std::bad_alloc -> MemoryError, ...).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "safeset/core/error.hpp"

namespace safeset::python {
namespace {

const char* errorClassName(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidInput: return "InvalidInputError";
    case ErrorCode::Infeasible: return "InfeasibleError";
    case ErrorCode::SolverFailure: return "SolverError";
    case ErrorCode::NotCertified: return "NotCertifiedError";
    case ErrorCode::IoError: return "IoError";
    case ErrorCode::Internal: return "InternalError";
  }
  return "Error";
}

}  // namespace

void bindErrors(py::module_& m) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      // The classes are plain Python (multiple inheritance from ValueError, OSError, ...).
      const char* name = errorClassName(e.code());
      const py::object cls = py::module_::import("safeset.errors").attr(name);
      // Subclasses carry their code; only the base needs it (OSError would take a 2nd argument as errno).
      const py::object instance = std::string(name) == "Error" ? cls(e.what(), static_cast<int>(e.code())) : cls(e.what());
      PyErr_SetObject(cls.ptr(), instance.ptr());
    }
  });
  m.def("_raise_error", [](int code, const std::string& message) { throw Error(static_cast<ErrorCode>(code), message); },
        "Raises the Python exception of a C++ safeset::Error (for tests of the translation).");
}

}  // namespace safeset::python
