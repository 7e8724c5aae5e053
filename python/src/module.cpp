// The `_safeset` extension module; the package python/safeset/__init__.py re-exports it.
#include "bindings.hpp"

#include "safeset/formats/version.hpp"

PYBIND11_MODULE(_safeset, m) {
  m.doc() = "safeset: reachable sets and safe sets of linear sampled-data systems (C++ core)";
  m.attr("__version__") = safeset::safesetVersion();
  safeset::python::bindErrors(m);
  safeset::python::bindSets(m);
  safeset::python::bindJobs(m);
  safeset::python::bindMpc(m);
  safeset::python::bindTraffic(m);
  safeset::python::bindFilter(m);
  safeset::python::bindPlot(m);
}
