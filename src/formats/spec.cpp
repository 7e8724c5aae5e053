#include "safeset/formats/spec.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {

namespace {

std::string dims(const Matrix& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

/// Checks lower <= upper entrywise, naming the first offending coordinate.
void requireOrdered(const SpecNode& node, const Vector& lower, const Vector& upper) {
  for (Index i = 0; i < lower.size(); ++i) {
    if (lower(i) > upper(i)) {
      node.fail("lower[" + std::to_string(i + 1) + "] = " + std::to_string(lower(i)) + " exceeds upper[" +
                std::to_string(i + 1) + "] = " + std::to_string(upper(i)) + " (the set would be empty)");
    }
  }
}

}  // namespace

HPolytope parseSpecPolytope(const SpecNode& node, Index n) {
  node.requireMapWithKeys({"lower", "upper", "H", "h"});
  const bool box = node.has("lower") || node.has("upper");
  const bool halfspaces = node.has("H") || node.has("h");
  if (box && halfspaces) node.fail("give either {lower, upper} or {H, h}, not both");
  if (box) {
    const Vector lower = node.at("lower").vector(n);
    const Vector upper = node.at("upper").vector(n);
    requireOrdered(node, lower, upper);
    return Interval(lower, upper).toPolytope();  // (2.6)
  }
  if (!halfspaces) node.fail("expected either {lower, upper} or {H, h}");
  const Matrix H = node.at("H").matrix(-1, n);
  const Vector h = node.at("h").vector(H.rows());
  HPolytope polytope(H, h);
  if (polytope.isEmpty()) node.fail("the polytope {x : H x <= h} is empty");
  return polytope;
}

Zonotope parseSpecZonotope(const SpecNode& node, Index n) {
  node.requireMapWithKeys({"lower", "upper", "center", "generators"});
  const bool box = node.has("lower") || node.has("upper");
  const bool gens = node.has("center") || node.has("generators");
  if (box && gens) node.fail("give either {lower, upper} or {center, generators}, not both");
  if (box) {
    const Vector lower = node.at("lower").vector(n);
    const Vector upper = node.at("upper").vector(n);
    requireOrdered(node, lower, upper);
    return Interval(lower, upper).toZonotope();
  }
  if (!gens) node.fail("expected either {lower, upper} or {center, generators}");
  Vector center = node.at("center").vector(n);
  Matrix generators = node.at("generators").columnList(n, "generator");
  return Zonotope(std::move(center), std::move(generators));
}

namespace {

/// 0 ∈ W by the parameter LP (2.1); it throws Infeasible exactly when the point is outside.
bool zonotopeContainsOrigin(const Zonotope& z) {
  try {
    (void)parameterVector(z, Vector::Zero(z.dim()), ParameterCost::Feasibility);
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Infeasible) return false;
    throw;
  }
  return true;
}

void requireSymmetric(const SpecNode& node, const Matrix& m) {
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) node.fail("must be symmetric");
}

double smallestEigenvalue(const Matrix& symmetric) {
  Eigen::SelfAdjointEigenSolver<Matrix> solver(0.5 * (symmetric + symmetric.transpose()), Eigen::EigenvaluesOnly);
  return solver.eigenvalues().minCoeff();
}

LinearSystem parseSystem(const SpecNode& node) {
  node.requireMapWithKeys({"time", "A", "B", "E", "dt"});
  LinearSystem system;
  system.time = node.at("time").choice({"continuous", "discrete"}) == "continuous" ? TimeDomain::Continuous
                                                                                   : TimeDomain::Discrete;
  const SpecNode a = node.at("A");
  system.A = a.matrix();
  if (system.A.rows() != system.A.cols()) a.fail("must be square, got " + dims(system.A));
  const Index n = system.A.rows();
  system.B = node.at("B").matrix(n, -1);
  if (auto e = node.find("E")) {
    system.E = e->matrix(n, -1);
  } else {
    system.E = Matrix::Identity(n, n);
  }
  if (auto dt = node.find("dt")) {
    system.dt = dt->number();
    if (system.dt <= 0.0) dt->fail("must be positive, got " + dt->yaml().Scalar());
  } else if (system.time == TimeDomain::Continuous) {
    node.fail("missing required field 'dt' (the sampling period of a continuous-time system)");
  } else {
    system.dt = 1.0;
  }
  system.validate();
  return system;
}

FeedbackSpec parseFeedback(const SpecNode& node, Index nx, Index nu) {
  node.requireMapWithKeys({"K", "lqr"});
  const bool gain = node.has("K"), lqr = node.has("lqr");
  if (gain == lqr) node.fail("give exactly one of 'K' (a gain) and 'lqr' (weights Q, R)");
  FeedbackSpec feedback;
  if (gain) {
    feedback.K = node.at("K").matrix(nu, nx);
    return feedback;
  }
  const SpecNode weights = node.at("lqr");
  weights.requireMapWithKeys({"Q", "R"});
  const SpecNode q = weights.at("Q"), r = weights.at("R");
  LqrWeights w{q.matrix(nx, nx), r.matrix(nu, nu)};
  requireSymmetric(q, w.Q);
  requireSymmetric(r, w.R);
  const double q_scale = std::max(1.0, w.Q.cwiseAbs().maxCoeff());
  const double r_scale = std::max(1.0, w.R.cwiseAbs().maxCoeff());
  if (const double lq = smallestEigenvalue(w.Q); lq < -1e-10 * q_scale) {
    q.fail("must be positive semidefinite (smallest eigenvalue " + std::to_string(lq) + ")");
  }
  if (const double lr = smallestEigenvalue(w.R); lr <= 1e-12 * r_scale) {
    r.fail("must be positive definite (smallest eigenvalue " + std::to_string(lr) + ")");
  }
  feedback.lqr = std::move(w);
  return feedback;
}

}  // namespace

ProblemSpec parseSpec(const std::string& text, std::string_view source_name) {
  const SpecNode root = parseSpecDocument(text, source_name);
  if (root.isNull()) root.fail("the spec is empty; expected a map with 'system', 'disturbance', 'feedback', ...");
  std::vector<std::string_view> top_level = {"name",     "description", "system", "constraints", "disturbance",
                                             "feedback", "initial_set", "names"};
  top_level.insert(top_level.end(), std::begin(kReservedSpecSections), std::end(kReservedSpecSections));
  root.requireMapWithKeys(top_level);

  ProblemSpec spec;
  spec.source = std::string(source_name);
  if (auto name = root.find("name")) spec.name = name->string();
  if (auto description = root.find("description")) spec.description = description->string();

  spec.system = parseSystem(root.at("system"));
  const Index nx = spec.system.nx(), nu = spec.system.nu(), nw = spec.system.nw();

  if (auto constraints = root.find("constraints")) {
    constraints->requireMapWithKeys({"state", "input"});
    if (auto x = constraints->find("state")) spec.state_constraints = parseSpecPolytope(*x, nx);
    if (auto u = constraints->find("input")) spec.input_constraints = parseSpecPolytope(*u, nu);
  }

  const SpecNode w = root.at("disturbance");
  spec.disturbance = parseSpecZonotope(w, nw);
  if (spec.system.time == TimeDomain::Continuous && !zonotopeContainsOrigin(spec.disturbance)) {
    // The reachable disturbance set W~ of docs/numerics.md §1.3 is valid only for 0 ∈ W (Section 2.3).
    w.fail("must contain the origin for a continuous-time system");
  }

  // Optional: only reach and the state-feedback methods use K (they name it when it is missing).
  if (auto feedback = root.find("feedback")) spec.feedback = parseFeedback(*feedback, nx, nu);

  if (auto initial = root.find("initial_set")) spec.initial_set = parseSpecZonotope(*initial, nx);

  if (auto names = root.find("names")) {
    names->requireMapWithKeys({"states", "inputs", "disturbances"});
    if (auto s = names->find("states")) spec.state_names = s->stringList(nx);
    if (auto s = names->find("inputs")) spec.input_names = s->stringList(nu);
    if (auto s = names->find("disturbances")) spec.disturbance_names = s->stringList(nw);
  }

  for (std::string_view section : kReservedSpecSections) {
    if (auto node = root.find(section)) spec.sections.emplace(std::string(section), *node);
  }
  return spec;
}

ProblemSpec loadSpec(const std::string& path) { return parseSpec(readTextFile(path), path); }

}  // namespace safeset
