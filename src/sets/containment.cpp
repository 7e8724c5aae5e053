#include "safeset/sets/containment.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"

namespace safeset {
namespace {

double maxAbs(const Matrix& m) { return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff(); }
double maxAbs(const Vector& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

[[noreturn]] void throwSolverFailure(const std::string& what, const SolveInfo& info) {
  throw Error(ErrorCode::SolverFailure, what + ": LP " + toString(info.status) +
                                            (info.message.empty() ? "" : " (" + info.message + ")"));
}

/// Solution of the (2.15) program for inner <c1, G1> and outer generators G2:
/// G1 = G2 Γ, c2 - c1 = G2 γ, (|[Γ γ]| 1)_k <= t for the rows k flagged `scaled`,
/// <= 1 for the others; minimise t. |[Γ γ]| is split as P + N with [Γ γ] = P - N, P, N >= 0
/// (docs/numerics.md §5.2: better conditioned for Clp than an epigraph of free variables).
struct CertificateSolution {
  bool feasible = false;
  Matrix gamma;  // [Γ γ], gen(outer) × (gen(inner) + 1)
  SolveInfo info;
};

CertificateSolution solveCertificateLp(const Matrix& g1, const Vector& centerOffset,
                                       const Matrix& g2, const std::vector<bool>& scaled,
                                       const LpOptions& options) {
  const Index n = g2.rows();
  const Index m2 = g2.cols();
  const Index cols = g1.cols() + 1;  // the columns of [Γ γ]
  LinearProgram lp;
  // Variable layout: P(k, j) at p.start + j * m2 + k (column-major, one block per column of
  // [Γ γ]), N likewise, then t.
  const VariableBlock p = lp.addVariables(m2 * cols, 0.0, kInf);
  const VariableBlock nn = lp.addVariables(m2 * cols, 0.0, kInf);
  const Index t = lp.addVariable(0.0, kInf, 1.0);

  Matrix block(n, 2 * m2);  // [G2, -G2] acting on [P(:, j); N(:, j)]
  block << g2, -g2;
  std::vector<Index> vars(static_cast<size_t>(2 * m2));
  for (Index j = 0; j < cols; ++j) {
    for (Index k = 0; k < m2; ++k) {
      vars[static_cast<size_t>(k)] = p[j * m2 + k];
      vars[static_cast<size_t>(m2 + k)] = nn[j * m2 + k];
    }
    const Vector rhs = j < g1.cols() ? Vector(g1.col(j)) : centerOffset;
    lp.addDenseRows(block, vars, rhs, rhs);  // (2.15a), (2.15b)
  }
  std::vector<Term> terms;
  terms.reserve(static_cast<size_t>(2 * cols + 1));
  for (Index k = 0; k < m2; ++k) {  // (2.15c)
    terms.clear();
    for (Index j = 0; j < cols; ++j) {
      terms.push_back({p[j * m2 + k], 1.0});
      terms.push_back({nn[j * m2 + k], 1.0});
    }
    if (scaled[static_cast<size_t>(k)]) {
      terms.push_back({t, -1.0});
      lp.addRow(terms, -kInf, 0.0);
    } else {
      lp.addRow(terms, -kInf, 1.0);
    }
  }

  const LpSolution sol = solveLp(lp, options);
  CertificateSolution out;
  out.info = sol.info;
  if (sol.info.status == SolveStatus::Infeasible) return out;
  if (!sol.info.optimal()) throwSolverFailure("zonotope containment (2.15)", sol.info);
  out.feasible = true;
  out.gamma.resize(m2, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index k = 0; k < m2; ++k) out.gamma(k, j) = sol.x(p[j * m2 + k]) - sol.x(nn[j * m2 + k]);
  return out;
}

Vector checkedWeights(const Vector* weights, Index n, const char* what) {
  if (weights == nullptr) return Vector::Ones(n);
  require(weights->size() == n, std::string(what) + ": weights have " +
                                    std::to_string(weights->size()) + " entries, dimension is " +
                                    std::to_string(n));
  require(weights->allFinite() && (weights->array() > 0.0).all(),
          std::string(what) + ": weights must be finite and > 0");
  return *weights;
}

}  // namespace

// ---- (2.14) ------------------------------------------------------------------------------

Vector containmentSlack(const HPolytope& outer, const Zonotope& inner) {
  require(outer.dim() == inner.dim(), "containment (2.14): polytope dimension " +
                                          std::to_string(outer.dim()) + " differs from zonotope " +
                                          std::to_string(inner.dim()));
  const Matrix hg = outer.H() * inner.generators();
  return outer.h() - outer.H() * inner.center() - hg.cwiseAbs().rowwise().sum();  // (2.14)
}

double containmentMargin(const HPolytope& outer, const Zonotope& inner) {
  const Vector slack = containmentSlack(outer, inner);
  return slack.size() == 0 ? kInf : slack.minCoeff();
}

bool isContained(const Zonotope& inner, const HPolytope& outer, double tol) {
  return containmentMargin(outer, inner) >= -tol;
}

Vector containmentSlack(const Interval& outer, const Zonotope& inner) {
  require(outer.dim() == inner.dim(), "containment (2.14): interval dimension " +
                                          std::to_string(outer.dim()) + " differs from zonotope " +
                                          std::to_string(inner.dim()));
  const Vector r = inner.generators().cwiseAbs().rowwise().sum();
  Vector slack(2 * inner.dim());
  slack << outer.upper() - (inner.center() + r), (inner.center() - r) - outer.lower();
  return slack;
}

double containmentMargin(const Interval& outer, const Zonotope& inner) {
  const Vector slack = containmentSlack(outer, inner);
  return slack.size() == 0 ? kInf : slack.minCoeff();
}

bool isContained(const Zonotope& inner, const Interval& outer, double tol) {
  return containmentMargin(outer, inner) >= -tol;
}

// ---- (2.15) ------------------------------------------------------------------------------

ZonotopeContainment containedIn(const Zonotope& inner, const Zonotope& outer,
                                const ContainmentOptions& options) {
  require(inner.dim() == outer.dim(), "zonotope containment (2.15): dimensions " +
                                          std::to_string(inner.dim()) + " and " +
                                          std::to_string(outer.dim()) + " differ");
  require(std::isfinite(options.tol) && options.tol >= 0.0,
          "zonotope containment (2.15): tol must be finite and >= 0");
  const Matrix& g1 = inner.generators();
  const Matrix& g2 = outer.generators();
  const Vector offset = outer.center() - inner.center();
  const double scale = std::max({maxAbs(g1), maxAbs(g2), maxAbs(inner.center()),
                                 maxAbs(outer.center())});
  const double acceptance = options.tol * (1.0 + scale);

  ZonotopeContainment result;
  if (g2.cols() == 0) {
    // A point outer set: (2.15) holds iff inner is that same point.
    result.generator_residual = maxAbs(g1);
    result.center_residual = maxAbs(offset);
    result.contained = result.generator_residual <= acceptance &&
                       result.center_residual <= acceptance;
    result.scaling = result.contained ? 0.0 : kInf;
    result.gamma_matrix = Matrix::Zero(0, g1.cols());
    result.gamma_vector = Vector::Zero(0);
    result.info.status = result.contained ? SolveStatus::Optimal : SolveStatus::Infeasible;
    result.info.solver = "none";
    return result;
  }

  const std::vector<bool> scaled(static_cast<size_t>(g2.cols()), true);
  CertificateSolution cert = solveCertificateLp(g1, offset, g2, scaled, options.lp);
  result.info = cert.info;
  if (!cert.feasible) return result;
  result.gamma_matrix = cert.gamma.leftCols(g1.cols());
  result.gamma_vector = cert.gamma.col(g1.cols());
  // Check the certificate on the unscaled data (docs/numerics.md §6.2), not Clp's objective.
  result.generator_residual = maxAbs(Matrix(g1 - g2 * result.gamma_matrix));
  result.center_residual = maxAbs(Vector(offset - g2 * result.gamma_vector));
  result.scaling = cert.gamma.cwiseAbs().rowwise().sum().maxCoeff();
  result.contained = result.generator_residual <= acceptance &&
                     result.center_residual <= acceptance && result.scaling <= 1.0 + options.tol;
  return result;
}

// ---- (2.8g) ------------------------------------------------------------------------------

double hausdorffDistance(const Zonotope& inner, const Interval& outer, const Vector* weights) {
  require(inner.dim() == outer.dim(), "Hausdorff distance: dimensions " +
                                          std::to_string(inner.dim()) + " and " +
                                          std::to_string(outer.dim()) + " differ");
  const Vector w = checkedWeights(weights, inner.dim(), "Hausdorff distance");
  const Interval hull = inner.intervalHull();  // (2.7)
  double dist = 0.0;
  for (Index i = 0; i < inner.dim(); ++i) {
    const double excess = std::max({0.0, hull.upper()(i) - outer.upper()(i),
                                    outer.lower()(i) - hull.lower()(i)});
    dist = std::max(dist, excess / w(i));
  }
  return dist;
}

double hausdorffDistanceUpperBound(const Zonotope& inner, const Zonotope& outer,
                                   const Vector* weights, const ContainmentOptions& options) {
  require(inner.dim() == outer.dim(), "Hausdorff distance: dimensions " +
                                          std::to_string(inner.dim()) + " and " +
                                          std::to_string(outer.dim()) + " differ");
  const Index n = inner.dim();
  const Index m2 = outer.numGenerators();
  const Vector w = checkedWeights(weights, n, "Hausdorff distance");
  // (2.15) with outer generators [G2, δ diag(w)]; substituting Γ_box := δ Γ_box keeps it
  // linear: the G2 rows keep budget 1, the diag(w) rows get budget δ, minimised.
  Matrix g2aug(n, m2 + n);
  g2aug << outer.generators(), Matrix(w.asDiagonal());
  std::vector<bool> scaled(static_cast<size_t>(m2 + n), false);
  std::fill(scaled.begin() + m2, scaled.end(), true);
  const Matrix& g1 = inner.generators();
  const Vector offset = outer.center() - inner.center();
  const CertificateSolution cert = solveCertificateLp(g1, offset, g2aug, scaled, options.lp);
  if (!cert.feasible) throwSolverFailure("Hausdorff distance (2.8g)", cert.info);

  // Make the bound rigorous for the computed (inexact) certificate: inner ⊆ c2 + G2aug μ ⊕ E
  // with |μ| <= b = |[Γ γ]| 1 and E the box of radius |G1 - G2aug Γ| 1 + |offset - G2aug γ|.
  // Budget of G2 columns above 1 moves into the box as well.
  const Matrix gamma = cert.gamma.leftCols(g1.cols());
  const Vector gammaVec = cert.gamma.col(g1.cols());
  const Vector budget = cert.gamma.cwiseAbs().rowwise().sum();
  Vector error = (g1 - g2aug * gamma).cwiseAbs().rowwise().sum() +
                 (offset - g2aug * gammaVec).cwiseAbs();
  for (Index k = 0; k < m2; ++k)
    if (budget(k) > 1.0) error += (budget(k) - 1.0) * outer.generators().col(k).cwiseAbs();
  double dist = 0.0;
  for (Index i = 0; i < n; ++i) dist = std::max(dist, budget(m2 + i) + error(i) / w(i));
  return dist;
}

// ---- (2.1), (2.2) ------------------------------------------------------------------------

LinearProgram parameterProgram(const Matrix& g, const Vector& d, ParameterCost cost, double bound, double slack) {
  require(g.rows() == d.size(), "parameter program (2.1): G has " + std::to_string(g.rows()) + " rows, d has " +
                                    std::to_string(d.size()) + " entries");
  require(bound > 0.0, "parameter program (2.1): bound must be > 0");
  require(std::isfinite(slack) && slack >= 0.0, "parameter program (2.1): slack must be finite and >= 0");
  const Index m = g.cols();
  const Index n = g.rows();
  LinearProgram lp;
  const VariableBlock lambda = lp.addVariables(m, -bound, bound);  // (2.1c)
  std::vector<Index> vars(static_cast<size_t>(m));
  for (Index j = 0; j < m; ++j) vars[static_cast<size_t>(j)] = lambda[j];
  if (slack > 0.0) {
    const VariableBlock e = lp.addVariables(n, -slack, slack);
    for (Index i = 0; i < n; ++i) vars.push_back(e[i]);
    Matrix with_slack(n, m + n);
    with_slack << g, Matrix::Identity(n, n);
    lp.addDenseRows(with_slack, vars, d, d);  // (2.1b) up to the slack
  } else {
    lp.addDenseRows(g, vars, d, d);  // (2.1b)
  }
  switch (cost) {  // (2.1a)
    case ParameterCost::InfNorm: {
      const Index t = lp.addVariable(0.0, kInf, 1.0);
      for (Index j = 0; j < m; ++j) {
        lp.addRow({{lambda[j], 1.0}, {t, -1.0}}, -kInf, 0.0);
        lp.addRow({{lambda[j], -1.0}, {t, -1.0}}, -kInf, 0.0);
      }
      break;
    }
    case ParameterCost::OneNorm: {
      const VariableBlock e = lp.addVariables(m, 0.0, kInf);
      for (Index j = 0; j < m; ++j) {
        lp.setCost(e[j], 1.0);
        lp.addRow({{lambda[j], 1.0}, {e[j], -1.0}}, -kInf, 0.0);
        lp.addRow({{lambda[j], -1.0}, {e[j], -1.0}}, -kInf, 0.0);
      }
      break;
    }
    case ParameterCost::Feasibility:
      break;
  }
  return lp;
}

Vector parameterVector(const Zonotope& z, const Vector& point, ParameterCost cost,
                       const LpOptions& lp_options) {
  require(point.size() == z.dim(), "parameter vector: point has " + std::to_string(point.size()) +
                                       " entries, zonotope dimension is " +
                                       std::to_string(z.dim()));
  requireFinite(point, "parameter vector: point");
  const Index n = z.dim();
  const Index m = z.numGenerators();
  const Matrix& g = z.generators();
  const Vector offset = point - z.center();
  const double scale = std::max({maxAbs(g), maxAbs(z.center()), maxAbs(point)});
  const auto notInZ = [] {
    return Error(ErrorCode::Infeasible, "parameter vector: the point is not in the zonotope");
  };

  if (m == 0) {
    if (maxAbs(offset) <= 1e-9 * (1.0 + scale)) return Vector::Zero(0);
    throw notInZ();
  }
  if (m == n) {
    // Parallelotope: the unique λ = G^{-1} (s - c), (2.2), if G is well conditioned.
    const Eigen::JacobiSVD<Matrix> svd(g, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vector& sv = svd.singularValues();
    if (sv(n - 1) > 1e-10 * sv(0)) {
      const Vector lambda = svd.solve(offset);
      if (maxAbs(lambda) > 1.0 + 1e-9) throw notInZ();
      return lambda.cwiseMax(-1.0).cwiseMin(1.0);
    }
  }

  const LinearProgram lp = parameterProgram(g, offset, cost);
  const LpSolution sol = solveLp(lp, lp_options);
  if (sol.info.status == SolveStatus::Infeasible) throw notInZ();
  if (!sol.info.optimal()) throwSolverFailure("parameter vector (2.1)", sol.info);
  return sol.x.head(m).cwiseMax(-1.0).cwiseMin(1.0);
}

bool containsPoint(const Zonotope& z, const Vector& point, const LpOptions& lp_options) {
  try {
    (void)parameterVector(z, point, ParameterCost::Feasibility, lp_options);
    return true;
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Infeasible) return false;
    throw;
  }
}

}  // namespace safeset
