// Set classes of include/safeset/sets/ with numpy arrays: vectors are 1-D arrays, matrices 2-D
// arrays, generators the columns of an n × m array (as in C++ and CORA). Getters return copies.
// The classes pickle (and so copy.deepcopy and multiprocessing work) by their defining arrays.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <string_view>
#include <vector>

#include "bindings.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/ellipsoid.hpp"
#include "safeset/sets/hpolytope.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/sets/vertices.hpp"
#include "safeset/sets/zonotope.hpp"

namespace safeset::python {
namespace {

/// k points of dimension n as a k × n array (one point per row, ready for plotting).
Matrix pointsAsRows(const std::vector<Vector>& points, Index n) {
  Matrix rows(static_cast<Index>(points.size()), n);
  for (std::size_t i = 0; i < points.size(); ++i) rows.row(static_cast<Index>(i)) = points[i].transpose();
  return rows;
}

ParameterCost parseParameterCost(std::string_view name) {
  if (name == "inf_norm") return ParameterCost::InfNorm;
  if (name == "one_norm") return ParameterCost::OneNorm;
  if (name == "feasibility") return ParameterCost::Feasibility;
  throw Error(ErrorCode::InvalidInput,
              "cost: unknown parameter cost '" + std::string(name) + "' (accepted: inf_norm, one_norm, feasibility)");
}

const Vector* optionalWeights(const std::optional<Vector>& weights) { return weights ? &*weights : nullptr; }

void bindZonotope(py::class_<Zonotope>& z) {
  // numpy defers `M @ Z`, `a * Z` and `v + Z` to Zonotope's reflected operators.
  z.attr("__array_ufunc__") = py::none();
  z.def(py::init([](const Vector& center, const std::optional<Matrix>& generators) {
          return Zonotope(center, generators ? *generators : Matrix(center.size(), 0));
        }),
        py::arg("center"), py::arg("generators") = py::none())
      .def_static("point", &Zonotope::point, py::arg("c"), "The point {c} (no generators).")
      .def_static("origin", &Zonotope::origin, py::arg("n"), "The origin {0} of R^n.")
      .def_static(
          "from_dict", [](const py::dict& d) { return zonotopeFromJson(toJson(d, "zonotope"), "zonotope"); },
          py::arg("d"), "From the result-file form {'center': [..], 'generators': [g1, g2, ..]}.")
      .def("to_dict", [](const Zonotope& self) { return fromJson(zonotopeToJson(self)); },
           "The result-file form {'center': [..], 'generators': [g1, g2, ..]} (lists; one list per generator).")
      .def_property_readonly("center", [](const Zonotope& self) -> Vector { return self.center(); })
      .def_property_readonly("generators", [](const Zonotope& self) -> Matrix { return self.generators(); },
                             "n x m array, one generator per column.")
      .def_property_readonly("dim", &Zonotope::dim)
      .def_property_readonly("num_generators", &Zonotope::numGenerators)
      .def_property_readonly("order", &Zonotope::order, "Number of generators / dimension.")
      .def(
          "reduce",
          [](const Zonotope& self, std::string_view method, double order) {
            return reduce(self, order, parseReductionMethod(method));
          },
          py::arg("method") = "girard", py::arg("order") = 1.0,
          "Enclosing zonotope with at most floor(order * n) generators; method 'girard', 'pca', 'combastel' "
          "or 'box' (Section 2.2.3).")
      .def("linear_map", [](const Zonotope& self, const Matrix& M) { return M * self; }, py::arg("M"),
           "M Z = <M c, M G> (2.10b); the same as M @ Z.")
      .def("__rmatmul__", [](const Zonotope& self, const Matrix& M) { return M * self; }, py::is_operator())
      .def("__mul__", [](const Zonotope& self, double a) { return a * self; }, py::is_operator())
      .def("__rmul__", [](const Zonotope& self, double a) { return a * self; }, py::is_operator())
      .def("__add__", [](const Zonotope& self, const Zonotope& other) { return self + other; }, py::is_operator(),
           "Minkowski sum (2.10a).")
      .def("__add__", [](const Zonotope& self, const Vector& v) { return self + v; }, py::is_operator(),
           "Translation by a vector.")
      .def("__radd__", [](const Zonotope& self, const Vector& v) { return self + v; }, py::is_operator())
      .def("cartesian_product", &Zonotope::cartesianProduct, py::arg("other"))
      .def("stack", &Zonotope::stack, py::arg("lower"), "<[c1; c2], [G1; G2]> (2.11); equal generator counts.")
      .def("project", &Zonotope::project, py::arg("first"), py::arg("count"),
           "Coordinates first .. first + count - 1.")
      .def("interval_hull", &Zonotope::intervalHull, "Smallest enclosing box (2.7).")
      .def("support", &Zonotope::support, py::arg("direction"), "max over the set of direction^T x.")
      .def("without_zero_generators", &Zonotope::withoutZeroGenerators, py::arg("tol") = 0.0)
      .def("point_at", &Zonotope::pointAt, py::arg("l"), "c + G l (no bound check on l).")
      .def(
          "contains", [](const Zonotope& self, const Vector& p) { return containsPoint(self, p); }, py::arg("point"),
          "Point membership by the linear program (2.1).")
      .def(
          "parameter_vector",
          [](const Zonotope& self, const Vector& p, std::string_view cost) {
            return parameterVector(self, p, parseParameterCost(cost));
          },
          py::arg("point"), py::arg("cost") = "inf_norm",
          "A l with point = c + G l, |l| <= 1, minimising cost 'inf_norm', 'one_norm' or 'feasibility' (2.1); "
          "raises InfeasibleError if the point is outside.")
      .def(
          "vertices", [](const Zonotope& self) { return pointsAsRows(vertices(self), self.dim()); },
          "Vertices as a k x n array (n = 2: counter-clockwise; n = 2 or 3 only).")
      .def("to_hpolytope", &toHPolytope, "Exact half-space representation (small zonotopes only).")
      .def(py::pickle([](const Zonotope& self) { return py::make_tuple(self.center(), self.generators()); },
                      [](const py::tuple& t) { return Zonotope(t[0].cast<Vector>(), t[1].cast<Matrix>()); }))
      .def("__repr__", [](const Zonotope& self) {
        return "Zonotope(dim=" + std::to_string(self.dim()) + ", generators=" + std::to_string(self.numGenerators()) +
               ")";
      });
}

void bindInterval(py::class_<Interval>& box) {
  box.attr("__array_ufunc__") = py::none();
  box.def(py::init<Vector, Vector>(), py::arg("lower"), py::arg("upper"))
      .def_static("symmetric", &Interval::symmetric, py::arg("radius"), "The box [-radius, radius].")
      .def_static(
          "from_dict", [](const py::dict& d) { return intervalFromJson(toJson(d, "interval"), "interval"); },
          py::arg("d"), "From {'lower': [..], 'upper': [..]}.")
      .def("to_dict", [](const Interval& self) { return fromJson(intervalToJson(self)); })
      .def_property_readonly("lower", [](const Interval& self) -> Vector { return self.lower(); })
      .def_property_readonly("upper", [](const Interval& self) -> Vector { return self.upper(); })
      .def_property_readonly("center", &Interval::center)
      .def_property_readonly("radius", &Interval::radius)
      .def_property_readonly("dim", &Interval::dim)
      .def("contains", &Interval::contains, py::arg("point"), py::arg("tol") = 0.0)
      .def("to_zonotope", &Interval::toZonotope, "<center, diag(radius)> (2.5).")
      .def("to_polytope", &Interval::toPolytope, "<[I; -I], [upper; -lower]> (2.6).")
      .def("__add__", [](const Interval& self, const Interval& other) { return self + other; }, py::is_operator())
      .def("hull", &Interval::hull, py::arg("other"), "Smallest box containing both.")
      .def(py::pickle([](const Interval& self) { return py::make_tuple(self.lower(), self.upper()); },
                      [](const py::tuple& t) { return Interval(t[0].cast<Vector>(), t[1].cast<Vector>()); }))
      .def("__repr__", [](const Interval& self) { return "Interval(dim=" + std::to_string(self.dim()) + ")"; });
}

void bindPolytope(py::class_<HPolytope>& p) {
  p.def(py::init<Matrix, Vector>(), py::arg("H"), py::arg("h"))
      .def_static(
          "from_dict", [](const py::dict& d) { return polytopeFromJson(toJson(d, "polytope"), "polytope"); },
          py::arg("d"), "From {'H': [[..], ..], 'h': [..]}.")
      .def("to_dict", [](const HPolytope& self) { return fromJson(polytopeToJson(self)); })
      .def_property_readonly("H", [](const HPolytope& self) -> Matrix { return self.H(); })
      .def_property_readonly("h", [](const HPolytope& self) -> Vector { return self.h(); })
      .def_property_readonly("dim", &HPolytope::dim)
      .def_property_readonly("num_halfspaces", &HPolytope::numHalfspaces)
      .def("contains", &HPolytope::contains, py::arg("point"), py::arg("tol") = 0.0)
      .def("translate", &HPolytope::translate, py::arg("s"))
      .def("scaled", &HPolytope::scaled, py::arg("alpha"), py::arg("s"), "scalePolytope(P, alpha, s), Section 2.2.3.")
      .def("linear_map", &HPolytope::linearMap, py::arg("M"), "M P for an invertible square M.")
      .def("intersect", &HPolytope::intersect, py::arg("other"))
      .def("normalized", &HPolytope::normalized)
      .def("box_enclosure", &HPolytope::boxEnclosure, "Smallest enclosing Interval (2n linear programs).")
      .def(
          "chebyshev_ball",
          [](const HPolytope& self) {
            const HPolytope::Ball ball = self.chebyshevBall();
            return py::make_tuple(ball.center, ball.radius);
          },
          "(center, radius) of the largest inscribed ball (2.9).")
      .def("is_empty", &HPolytope::isEmpty)
      .def("has_bounded_recession_cone", &HPolytope::hasBoundedRecessionCone)
      .def(
          "vertices", [](const HPolytope& self) { return pointsAsRows(vertices(self), self.dim()); },
          "Vertices as a k x n array (n <= 3; n = 2: counter-clockwise).")
      .def(py::pickle([](const HPolytope& self) { return py::make_tuple(self.H(), self.h()); },
                      [](const py::tuple& t) { return HPolytope(t[0].cast<Matrix>(), t[1].cast<Vector>()); }))
      .def("__repr__", [](const HPolytope& self) {
        return "HPolytope(dim=" + std::to_string(self.dim()) + ", halfspaces=" + std::to_string(self.numHalfspaces()) +
               ")";
      });
}

void bindEllipsoid(py::class_<Ellipsoid>& e) {
  e.def(py::init<Vector, Matrix>(), py::arg("center"), py::arg("shape"))
      .def_property_readonly("center", [](const Ellipsoid& self) -> Vector { return self.center(); })
      .def_property_readonly("shape", [](const Ellipsoid& self) -> Matrix { return self.shape(); })
      .def_property_readonly("dim", &Ellipsoid::dim)
      .def("root", &Ellipsoid::root, "S^(1/2).")
      .def("linear_map", &Ellipsoid::linearMap, py::arg("M"))
      .def("contains", &Ellipsoid::contains, py::arg("point"), py::arg("tol") = 0.0)
      .def("support", &Ellipsoid::support, py::arg("direction"))
      .def("interval_hull", &Ellipsoid::intervalHull)
      .def("volume", &Ellipsoid::volume)
      .def(py::pickle([](const Ellipsoid& self) { return py::make_tuple(self.center(), self.shape()); },
                      [](const py::tuple& t) { return Ellipsoid(t[0].cast<Vector>(), t[1].cast<Matrix>()); }))
      .def("__repr__", [](const Ellipsoid& self) { return "Ellipsoid(dim=" + std::to_string(self.dim()) + ")"; });
}

void bindContainment(py::module_& m) {
  m.def(
      "reduce",
      [](const Zonotope& z, std::string_view method, double order) { return reduce(z, order, parseReductionMethod(method)); },
      py::arg("z"), py::arg("method") = "girard", py::arg("order") = 1.0, "reduce(Z, method, order) as in CORA.");
  m.def("convex_hull_over", &convexHullOver, py::arg("z1"), py::arg("z2"), "Enclosure of conv(Z1, Z2) (2.12).");

  m.def(
      "is_contained", [](const Zonotope& inner, const HPolytope& outer, double tol) { return isContained(inner, outer, tol); },
      py::arg("inner"), py::arg("outer"), py::arg("tol") = 0.0, "Z in P, exact (2.14).");
  m.def(
      "is_contained", [](const Zonotope& inner, const Interval& outer, double tol) { return isContained(inner, outer, tol); },
      py::arg("inner"), py::arg("outer"), py::arg("tol") = 0.0, "Z in a box, exact (2.14).");
  m.def(
      "is_contained",
      [](const Zonotope& inner, const Zonotope& outer) { return containedIn(inner, outer).contained; },
      py::arg("inner"), py::arg("outer"),
      "Z1 in Z2 by the linear program (2.15): True is a proof, False is not (sufficient only).");
  m.def(
      "containment_slack",
      [](const HPolytope& outer, const Zonotope& inner) { return containmentSlack(outer, inner); }, py::arg("outer"),
      py::arg("inner"), "h - H c - |H G| 1 per half-space (2.14).");
  m.def(
      "containment_slack", [](const Interval& outer, const Zonotope& inner) { return containmentSlack(outer, inner); },
      py::arg("outer"), py::arg("inner"));
  m.def(
      "containment_margin",
      [](const HPolytope& outer, const Zonotope& inner) { return containmentMargin(outer, inner); }, py::arg("outer"),
      py::arg("inner"), "min of containment_slack.");
  m.def(
      "containment_margin", [](const Interval& outer, const Zonotope& inner) { return containmentMargin(outer, inner); },
      py::arg("outer"), py::arg("inner"));
  m.def(
      "contained_in",
      [](const Zonotope& inner, const Zonotope& outer) {
        const ZonotopeContainment c = containedIn(inner, outer);
        py::dict d;
        d["contained"] = c.contained;
        d["scaling"] = c.scaling;
        d["gamma_matrix"] = c.gamma_matrix;
        d["gamma_vector"] = c.gamma_vector;
        d["generator_residual"] = c.generator_residual;
        d["center_residual"] = c.center_residual;
        return d;
      },
      py::arg("inner"), py::arg("outer"),
      "The certificate of (2.15) as a dict: contained, scaling s*, gamma_matrix, gamma_vector, residuals.");
  m.def(
      "hausdorff_distance",
      [](const Zonotope& inner, const Interval& outer, const std::optional<Vector>& weights) {
        return hausdorffDistance(inner, outer, optionalWeights(weights));
      },
      py::arg("inner"), py::arg("outer"), py::arg("weights") = py::none(),
      "Directed Hausdorff distance (2.8g) to a box, exact, (weighted) box norm.");
  m.def(
      "hausdorff_distance_upper_bound",
      [](const Zonotope& inner, const Zonotope& outer, const std::optional<Vector>& weights) {
        return hausdorffDistanceUpperBound(inner, outer, optionalWeights(weights));
      },
      py::arg("inner"), py::arg("outer"), py::arg("weights") = py::none(),
      "Upper bound of the directed Hausdorff distance to a zonotope, by (2.15).");
}

}  // namespace

void bindSets(py::module_& m) {
  // All classes are registered before any method, so signatures show their Python names.
  py::class_<Zonotope> zonotope(m, "Zonotope", R"doc(
Zonotope <c, G> = {c + G l : |l|_inf <= 1} (Definition 2.6).

Zonotope(center, generators): center a length-n vector, generators an n x m array with one
generator per column (m may be 0: a point). Value type: every operation returns a new set.)doc");
  py::class_<Interval> interval(m, "Interval", "Axis-aligned box [lower, upper] (Definition 2.7).");
  py::class_<HPolytope> polytope(m, "HPolytope", "Polytope {x : H x <= h} (Definition 2.5).");
  py::class_<Ellipsoid> ellipsoid(m, "Ellipsoid", "Ellipsoid {x : (x - c)^T S^-1 (x - c) <= 1} (Definition 2.4).");
  bindZonotope(zonotope);
  bindInterval(interval);
  bindPolytope(polytope);
  bindEllipsoid(ellipsoid);
  bindContainment(m);
}

}  // namespace safeset::python
