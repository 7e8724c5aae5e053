#include "safeset/sets/parameter_fit.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/vertices.hpp"

namespace safeset {

namespace {

/// Square generator matrices with a condition number below this are inverted directly (2.2).
constexpr double kMaxDirectCondition = 1e10;
/// The facet path is built for n <= 3 and at most this many (n-1)-subsets of generators.
constexpr long long kMaxFacetSubsets = 5000;
/// Relative accuracy the LP-free answers must reach, else the LP decides.
constexpr double kFitTolerance = 1e-10;
/// Points within this ∞-distance of Z, relative to 1 + max(|p|, |c|), are inside (membership
/// tolerance of the runtime, see the header).
constexpr double kMembershipSlack = 1e-9;
/// Relative singular value below which a direction of G counts as absent (flat zonotopes).
constexpr double kFlatRank = 1e-12;

double membershipSlack(const Vector& point, const Vector& center) {
  return kMembershipSlack * (1.0 + std::max(point.cwiseAbs().maxCoeff(), center.cwiseAbs().maxCoeff()));
}

}  // namespace

struct ZonotopeParameterFitter::Parallelotope {
  Eigen::FullPivLU<Matrix> lu;
};

/// A flat zonotope (rank r < n): fitted in the coordinates U_r of its range, where it is
/// full-dimensional (the facet path applies for r <= 3).
struct ZonotopeParameterFitter::Flat {
  Matrix range;  ///< U_r, n × r, orthonormal
  std::shared_ptr<const ZonotopeParameterFitter> in_range;  ///< for <0, U_r^T G>
};

struct ZonotopeParameterFitter::Facets {
  Matrix A;  ///< unit facet normals of <0, G>, one per row
  Vector b;  ///< support values, > 0
};

ZonotopeParameterFitter::ZonotopeParameterFitter(const Zonotope& z) : z_(z) {
  requireFinite(z.center(), "zonotope centre");
  requireFinite(z.generators(), "zonotope generators");
  const Index n = z.dim(), m = z.numGenerators();
  if (m == n && m > 0) {
    Eigen::FullPivLU<Matrix> lu(z.generators());
    if (lu.isInvertible()) {
      const double condition = z.generators().norm() * lu.inverse().norm();
      if (std::isfinite(condition) && condition < kMaxDirectCondition) {
        parallelotope_ = std::make_shared<const Parallelotope>(Parallelotope{std::move(lu)});
      }
    }
  }
  if (!parallelotope_ && m > 0 && n > 1) {
    // Directions with singular values below 1e-12 of the largest carry only rounding (a platoon
    // RCI set spans 1e-17 in four of nine); the LP on them is degenerate and slow.
    const Eigen::JacobiSVD<Matrix> svd(z.generators(), Eigen::ComputeThinU);
    const Vector& sigma = svd.singularValues();
    Index rank = 0;
    while (rank < sigma.size() && sigma(rank) > kFlatRank * sigma(0)) ++rank;
    if (rank > 0 && rank < n) {
      const Matrix range = svd.matrixU().leftCols(rank);
      flat_ = std::make_shared<const Flat>(
          Flat{range, std::make_shared<const ZonotopeParameterFitter>(
                          Zonotope(Vector::Zero(rank), range.transpose() * z.generators()))});
      return;
    }
  }
  const long long subsets = n == 2 ? m : m * (m - 1) / 2;
  if (!parallelotope_ && (n == 2 || n == 3) && m >= n && subsets <= kMaxFacetSubsets) {
    try {
      const HPolytope h = toHPolytope(Zonotope(Vector::Zero(n), z.generators()));
      if (h.numHalfspaces() > 0 && (h.h().array() > 0.0).all()) {
        facets_ = std::make_shared<const Facets>(Facets{h.H(), h.h()});
      }
    } catch (const Error&) {
      // lower-dimensional zonotope: the LP decides
    }
  }
}

namespace {

/// The facet path of the header comment; nullopt when it is not exact.
std::optional<ParameterFit> fitByFacets(const Matrix& A, const Vector& b, const Matrix& G, const Vector& d) {
  const Vector ratios = (A * d).cwiseQuotient(b);
  Index facet = 0;
  const double t = ratios.maxCoeff(&facet);
  const double scale = 1.0 + d.cwiseAbs().maxCoeff();
  ParameterFit fit;
  fit.found = true;
  fit.lambda = Vector::Zero(G.cols());
  if (!(t > 1e-14)) {
    if (d.cwiseAbs().maxCoeff() > 1e-12 * scale) return std::nullopt;
    return fit;
  }
  const Vector s = G.transpose() * A.row(facet).transpose();
  std::vector<Index> parallel;
  for (Index j = 0; j < G.cols(); ++j) {
    if (std::abs(s(j)) <= 1e-12 * G.col(j).norm()) {
      parallel.push_back(j);
    } else {
      fit.lambda(j) = s(j) > 0.0 ? t : -t;
    }
  }
  if (!parallel.empty()) {
    const Vector rest = d - G * fit.lambda;
    Matrix Gp(G.rows(), static_cast<Index>(parallel.size()));
    for (std::size_t k = 0; k < parallel.size(); ++k) Gp.col(static_cast<Index>(k)) = G.col(parallel[k]);
    const Vector lp = Gp.colPivHouseholderQr().solve(rest);
    for (std::size_t k = 0; k < parallel.size(); ++k) fit.lambda(parallel[k]) = lp(static_cast<Index>(k));
  }
  if ((G * fit.lambda - d).cwiseAbs().maxCoeff() > kFitTolerance * scale) return std::nullopt;
  fit.scaling = fit.lambda.cwiseAbs().maxCoeff();
  if (fit.scaling > t * (1.0 + kFitTolerance) + 1e-14) return std::nullopt;
  return fit;
}

// The bounded (2.1) LP by Clp's dual simplex, then, if that answer fails its optimality checks
// (a degenerate vertex whose duals miss the gap: the MSD chain N = 7 (3.15) set, 28 generators,
// in a 200-run simulation), by the primal simplex and the barrier: each answer is checked the
// same way, and the first optimal or infeasible one decides.
LpSolution solveFitLp(const LinearProgram& lp) {
  LpSolution solution = solveLp(lp);
  for (const LpAlgorithm algorithm : {LpAlgorithm::PrimalSimplex, LpAlgorithm::Barrier}) {
    if (solution.info.optimal() || solution.info.status == SolveStatus::Infeasible) break;
    LpOptions options;
    options.algorithm = algorithm;
    LpSolution again = solveLp(lp, options);
    again.info.message = solution.info.message + "; then " + again.info.message;
    solution = std::move(again);
  }
  return solution;
}

ParameterFit fitByLp(const Matrix& G, const Vector& d) {
  const Index m = G.cols();
  // minimise t  s.t.  G λ = d,  -t <= λ_i <= t   (2.1) with J = ||λ||_∞, λ unbounded.
  const LinearProgram lp = parameterProgram(G, d, ParameterCost::InfNorm, kInf);
  // Tighter than the defaults: a point on the boundary (a vertex λ) must come back with
  // ||λ||_∞ within about 1e-9 of 1, not within Clp's default 1e-7 feasibility tolerance.
  LpOptions options;
  options.algorithm = LpAlgorithm::DualSimplex;
  options.primal_tolerance = kFitTolerance;
  options.residual_tolerance = kFitTolerance;
  LpSolution solution = solveLp(lp, options);
  if (!solution.info.optimal() && solution.info.status != SolveStatus::Infeasible) {
    solution = solveLp(lp);  // the tight tolerances were not reachable: Clp's defaults
  }
  ParameterFit fit;
  if (solution.info.status == SolveStatus::Infeasible) {
    fit.scaling = kInf;
    return fit;
  }
  if (!solution.info.optimal()) {
    throw Error(ErrorCode::SolverFailure, std::string("parameter vector (2.1): LP ended with status ") +
                                              toString(solution.info.status) + " (" + solution.info.message + ")");
  }
  fit.found = true;
  fit.lambda = solution.x.head(m);
  fit.scaling = fit.lambda.cwiseAbs().maxCoeff();
  return fit;
}

}  // namespace

ParameterFit ZonotopeParameterFitter::fit(const Vector& point) const {
  require(point.size() == z_.dim(), "parameter vector (2.1): point has " + std::to_string(point.size()) +
                                        " entries, the zonotope dimension " + std::to_string(z_.dim()));
  requireFinite(point, "parameter vector (2.1): point");
  const Vector d = point - z_.center();
  const Matrix& G = z_.generators();
  ParameterFit fit;
  if (z_.numGenerators() == 0) {
    // A point set: the point must coincide with it (relative rounding slack).
    const double scale = 1.0 + z_.center().cwiseAbs().maxCoeff();
    fit.found = d.cwiseAbs().maxCoeff() <= 1e-9 * scale;
    fit.lambda = Vector::Zero(0);
    fit.scaling = fit.found ? 0.0 : kInf;
    return fit;
  }
  if (flat_) {
    // The part of p - c outside the range must be within the membership slack; the rest is
    // fitted in range coordinates (same λ: U_r^T G λ = U_r^T (p - c)).
    const Vector inside = flat_->range.transpose() * d;
    const double off = (d - flat_->range * inside).cwiseAbs().maxCoeff();
    if (off > membershipSlack(point, z_.center())) {
      fit.found = false;
      fit.scaling = kInf;
      return fit;
    }
    return flat_->in_range->fit(inside);
  }
  if (parallelotope_) {
    fit.found = true;
    fit.lambda = parallelotope_->lu.solve(d);
    fit.scaling = fit.lambda.cwiseAbs().maxCoeff();
    return fit;
  }
  if (facets_) {
    if (std::optional<ParameterFit> direct = fitByFacets(facets_->A, facets_->b, G, d)) return *direct;
  }
  try {
    fit = fitByLp(G, d);
  } catch (const Error& e) {
    if (e.code() != ErrorCode::SolverFailure) throw;
    fit = ParameterFit{};  // the unbounded form failed numerically: decided below
  }
  if (fit.found && fit.scaling <= 1.0) return fit;
  // Outside, beyond the boundary by the solver's accuracy (seen: 1 + 1.1e-7 for ill-conditioned
  // platoon generators), or undecided: the LP with |λ| <= 1 as column bounds, which the simplex
  // meets exactly, and the membership slack decides; its λ describes the nearest point c + G λ.
  const LpSolution near =
      solveFitLp(parameterProgram(G, d, ParameterCost::InfNorm, 1.0, membershipSlack(point, z_.center())));
  if (near.info.optimal()) {
    fit.found = true;
    fit.lambda = near.x.head(G.cols()).cwiseMax(-1.0).cwiseMin(1.0);
    fit.scaling = fit.lambda.cwiseAbs().maxCoeff();
    return fit;
  }
  if (near.info.status != SolveStatus::Infeasible)
    throw Error(ErrorCode::SolverFailure, std::string("parameter vector (2.1): LP ended with status ") +
                                              toString(near.info.status) + " (" + near.info.message + ")");
  if (!fit.found) fit.scaling = kInf;
  return fit;
}

}  // namespace safeset
