// plot/plot.hpp for Python: result dicts (or files) -> an SVG figure, optionally written to a file.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/plot/plot.hpp"
#include "safeset/plot/svg_canvas.hpp"

namespace safeset::python {
namespace {

Aspect parseAspect(const std::string& name) {
  if (name == "free") return Aspect::Free;
  if (name == "equal") return Aspect::Equal;
  throw Error(ErrorCode::InvalidInput, "aspect: unknown aspect '" + name + "' (accepted: free, equal)");
}

py::object plot(const py::object& results, const std::vector<std::pair<Index, Index>>& dims, const py::object& spec,
                const py::object& out, const std::string& title, int columns, int max_sets, int max_steps,
                int max_trajectories, const std::string& aspect, std::pair<double, double> panel_size,
                int taylor_order, int step, bool series) {
  // One result or a list of them; each a dict or the path of a result file.
  std::vector<py::object> items;
  if (py::isinstance<py::list>(results) || py::isinstance<py::tuple>(results)) {
    for (const py::handle& item : results) items.push_back(py::reinterpret_borrow<py::object>(item));
  } else {
    items.push_back(results);
  }
  std::vector<nlohmann::json> files;
  std::vector<std::string> sources;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (isPathLike(items[i])) {
      sources.push_back(fsPath(items[i]));
      files.push_back(readJsonFile(sources.back()));
    } else {
      sources.push_back(items.size() == 1 ? "result" : "result " + std::to_string(i));
      files.push_back(toJson(items[i], sources.back()));
    }
  }
  const SpecPtr problem = spec.is_none() ? nullptr : toSpec(spec);
  // A traffic result: the lanelets come from the scenario file it names (a warning if not found).
  std::optional<traffic::Scenario> scenario;
  const auto command = files.front().is_object() ? files.front().find("command") : files.front().end();
  if (files.size() == 1 && command != files.front().end() && *command == "traffic") {
    std::vector<std::string> notes;
    scenario = findTrafficScenario(files.front(), sources.front(), notes);
    for (const std::string& note : notes) py::module_::import("warnings").attr("warn")(note);
  }
  PlotOptions options;
  options.dims = dims;
  options.title = title;
  options.columns = columns;
  options.max_sets = max_sets;
  options.max_steps = max_steps;
  options.max_trajectories = max_trajectories;
  options.aspect = parseAspect(aspect);
  options.panel_width = panel_size.first;
  options.panel_height = panel_size.second;
  options.discretization = discretization(taylor_order);
  options.step = step;
  if (series && files.size() != 1)
    throw Error(ErrorCode::InvalidInput, "series: draws one mpc result, got " + std::to_string(files.size()));
  std::string svg;
  {
    const py::gil_scoped_release release;
    svg = series ? plotMpcTimeSeriesSvg(files.front(), problem.get(), options, sources.front())
                 : plotResultsSvg(files, options, problem.get(), sources, scenario ? &*scenario : nullptr);
  }
  if (!out.is_none()) writeSvgFile(svg, fsPath(out));
  return py::str(svg);
}

}  // namespace

void bindPlot(py::module_& m) {
  m.def("plot", &plot, py::arg("results"), py::arg("dims") = std::vector<std::pair<Index, Index>>{},
        py::arg("spec") = py::none(), py::arg("out") = py::none(), py::arg("title") = "", py::arg("columns") = 0,
        py::arg("max_sets") = 30, py::arg("max_steps") = 200, py::arg("max_trajectories") = 1000,
        py::arg("aspect") = "free", py::arg("panel_size") = std::make_pair(480.0, 420.0), py::arg("taylor_order") = 0,
        py::arg("step") = 0, py::arg("series") = false,
        "SVG figure (`safeset plot`) of one result or a list of them, overlaid: dicts returned by reach(), "
        "synthesize() or simulate(..., trajectories=k), or paths of result files. One panel per state pair in "
        "dims (0-based, default [(0, 1)]). With spec: X, the state names and the reachable sets of a "
        "synthesize() result's controller (up to max_steps). aspect 'free' or 'equal'; panel_size in pixels. "
        "A traffic result (`safeset traffic --figure-data all`, alone): step k = step in the road plane, the "
        "lanelets from the scenario file it names. series=True: the time series of one mpc() result's kept runs "
        "(`safeset plot --series`, Fig. 4.5). Returns the SVG text; out: also write it to this file.");
}

}  // namespace safeset::python
