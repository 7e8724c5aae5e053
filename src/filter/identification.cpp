// Set-membership identification (Sec. 5.3): (5.5), (5.6), (5.7) and the least-squares baseline.
#include "safeset/filter/identification.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/opt/linear_program.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/opt/maxdet.hpp"
#include "safeset/sets/parameter_fit.hpp"

namespace safeset {

namespace {

// Rank test of the regressors [x; u; 1]: singular values below this times the largest count
// as zero (docs/numerics.md §11.1).
constexpr double kRankTolerance = 1e-10;

std::string sizeText(const Matrix& m) { return std::to_string(m.rows()) + " × " + std::to_string(m.cols()); }

// Regressors [x; u; 1], (n_x + n_u + 1) × N.
Matrix regressors(const TransitionData& data) {
  Matrix phi(data.nx() + data.nu() + 1, data.numSamples());
  phi << data.x, data.u, Matrix::Ones(1, data.numSamples());
  return phi;
}

void requireSolved(const SolveInfo& info, const char* what) {
  if (info.optimal()) return;
  throw Error(ErrorCode::SolverFailure, std::string("identification ") + what + ": " + info.solver + " ended " +
                                            toString(info.status) + " (" + info.message + ")");
}

void addSolveInfo(SolveInfo& total, const SolveInfo& one) {
  total.status = one.status;
  total.solver = one.solver;
  total.message = one.message;
  total.iterations += one.iterations;
  total.objective += one.objective;
  total.max_primal_residual = std::max(total.max_primal_residual, one.max_primal_residual);
  total.max_dual_residual = std::max(total.max_dual_residual, one.max_dual_residual);
  total.relative_gap = std::max(total.relative_gap, one.relative_gap);
  total.build_seconds += one.build_seconds;
  total.solve_seconds += one.solve_seconds;
  total.num_variables += one.num_variables;
  total.num_constraints += one.num_constraints;
  total.num_nonzeros += one.num_nonzeros;
}

// Ŵ re-fitted to the residuals r_k with the generator directions T (square, invertible)
// kept: in the coordinates μ_k = T⁻¹ r_k the smallest box [lo, hi] gives
// <T (lo + hi) / 2, T diag((hi - lo) / 2)>, the smallest parallelotope with these directions.
Zonotope refitParallelotope(const Matrix& residuals, const Matrix& directions) {
  const Eigen::PartialPivLU<Matrix> lu(directions);
  const Matrix mu = lu.solve(residuals);
  const Vector lo = mu.rowwise().minCoeff();
  const Vector hi = mu.rowwise().maxCoeff();
  const Vector mid = 0.5 * (lo + hi);
  const Vector half = 0.5 * (hi - lo);
  return Zonotope(directions * mid, directions * half.asDiagonal());
}

double parallelotopeVolume(const Zonotope& w) {
  return std::abs(w.generators().determinant()) * std::pow(2.0, static_cast<double>(w.dim()));
}

// (5.6): row i of [A B c] and g_i by the Chebyshev regression
//   minimise g  s.t.  |x_next_i,k - a^T x_k - b^T u_k - c| <= g,  k = 1..N.
IdentifiedModel identifyBox(const TransitionData& data) {
  const Index nx = data.nx(), nu = data.nu(), N = data.numSamples();
  const Matrix phi = regressors(data);
  const Index p = phi.rows();
  IdentifiedModel model;
  model.A_D.resize(nx, nx);
  model.B_D.resize(nx, nu);
  model.solve.status = SolveStatus::Optimal;
  std::vector<Term> terms(static_cast<std::size_t>(p + 1));
  for (Index i = 0; i < nx; ++i) {
    LinearProgram lp;
    const VariableBlock theta = lp.addVariables(p);
    const Index g = lp.addVariable(0.0, kInf, 1.0);
    for (Index k = 0; k < N; ++k) {
      for (Index j = 0; j < p; ++j) terms[static_cast<std::size_t>(j)] = {theta[j], phi(j, k)};
      terms[static_cast<std::size_t>(p)] = {g, 1.0};
      lp.addRow(terms, data.x_next(i, k), kInf);   // θᵀφ_k + g >= x_next
      terms[static_cast<std::size_t>(p)] = {g, -1.0};
      lp.addRow(terms, -kInf, data.x_next(i, k));  // θᵀφ_k - g <= x_next
    }
    LpOptions lp_options;
    lp_options.algorithm = LpAlgorithm::DualSimplex;
    const LpSolution sol = solveLp(lp, lp_options);
    requireSolved(sol.info, "(5.6)");
    addSolveInfo(model.solve, sol.info);
    model.A_D.row(i) = sol.x.segment(0, nx).transpose();
    model.B_D.row(i) = sol.x.segment(nx, nu).transpose();
  }
  // The LP fixes (A, B); the box is the exact hull of their residuals (its centre replaces c).
  model.W = refitParallelotope(identificationResiduals(data, model.A_D, model.B_D), Matrix::Identity(nx, nx));
  model.volume = parallelotopeVolume(model.W);
  return model;
}

// The max-det program of (5.5): maximise log det G s.t. |G y_k - A_D x_k - B_D u_k - c| <= 1
// with y_k = x_next_k. With fit_dynamics false, y_k are the residuals of a fixed (A, B) and
// A_D, B_D are left out (the second step of the least-squares baseline).
struct ParallelotopeFit {
  Matrix G;         ///< G*
  Matrix A_D, B_D;  ///< A_D*, B_D* (empty without fit_dynamics)
  SolveInfo info;
};

ParallelotopeFit maxDetParallelotope(const Matrix& targets, const TransitionData& data, bool fit_dynamics) {
  const Index nx = targets.rows(), nu = data.nu(), N = targets.cols();
  MaxDetProblem problem;
  problem.n = nx;
  LinearProgram& lp = problem.lp;
  problem.sym_matrix = addSymmetricMatrix(lp, nx);
  const VariableBlock a = fit_dynamics ? lp.addVariables(nx * nx) : VariableBlock{};
  const VariableBlock b = fit_dynamics ? lp.addVariables(nx * nu) : VariableBlock{};
  const VariableBlock c = lp.addVariables(nx);
  std::vector<Term> terms;
  for (Index k = 0; k < N; ++k) {
    for (Index i = 0; i < nx; ++i) {
      terms.clear();
      for (Index j = 0; j < nx; ++j) terms.push_back({problem.sym_matrix[symmetricIndex(i, j)], targets(j, k)});
      if (fit_dynamics) {
        for (Index j = 0; j < nx; ++j) terms.push_back({a[i * nx + j], -data.x(j, k)});
        for (Index j = 0; j < nu; ++j) terms.push_back({b[i * nu + j], -data.u(j, k)});
      }
      terms.push_back({c[i], -1.0});
      lp.addRow(terms, -1.0, 1.0);  // (5.5c)
    }
  }
  const MaxDetSolution sol = solveMaxDet(problem);
  if (sol.info.status == SolveStatus::Unbounded) {
    throw Error(ErrorCode::Infeasible,
                "identification (5.5): no bounded optimum: the residuals span fewer than n_x = " +
                    std::to_string(nx) + " dimensions (e.g. noise-free data), so no parallelotope of positive "
                    "volume is minimal; use the box method (5.6)");
  }
  requireSolved(sol.info, "(5.5)");
  ParallelotopeFit fit;
  fit.G = sol.b;
  fit.info = sol.info;
  if (fit_dynamics) {
    fit.A_D = Eigen::Map<const Matrix>(sol.x.data() + a.start, nx, nx).transpose();
    fit.B_D = Eigen::Map<const Matrix>(sol.x.data() + b.start, nu, nx).transpose();
  }
  return fit;
}

// G* must be positive definite and well conditioned enough to invert (Prop. 5.2 needs G*⁻¹).
Matrix invertGenerator(const Matrix& g) {
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(g);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  if (!(lo > 0.0) || lo < 1e-12 * hi) {
    throw Error(ErrorCode::SolverFailure, "identification (5.5): G* is not safely invertible (eigenvalues in [" +
                                              std::to_string(lo) + ", " + std::to_string(hi) + "])");
  }
  return eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
}

// (5.5), Prop. 5.2: Â = G*⁻¹A_D*, B̂ = G*⁻¹B_D*, Ŵ = <G*⁻¹c*, G*⁻¹> (re-fitted to the residuals).
IdentifiedModel identifyParallelotope(const TransitionData& data) {
  IdentifiedModel model;
  const ParallelotopeFit fit = maxDetParallelotope(data.x_next, data, true);
  const Matrix t = invertGenerator(fit.G);
  model.A_D = t * fit.A_D;
  model.B_D = t * fit.B_D;
  model.W = refitParallelotope(identificationResiduals(data, model.A_D, model.B_D), t);
  model.volume = parallelotopeVolume(model.W);
  model.solve = fit.info;
  return model;
}

// Baseline of Fig. 5.4: [A B c] by least squares (QR with column pivoting), then the (5.5)
// parallelotope of the residuals with (A, B) fixed.
IdentifiedModel identifyLeastSquares(const TransitionData& data) {
  const Index nx = data.nx(), nu = data.nu();
  const Matrix phi = regressors(data);
  const Matrix theta = phi.transpose().colPivHouseholderQr().solve(data.x_next.transpose()).transpose();
  IdentifiedModel model;
  model.A_D = theta.leftCols(nx);
  model.B_D = theta.middleCols(nx, nu);
  const Matrix residuals = identificationResiduals(data, model.A_D, model.B_D);
  const ParallelotopeFit fit = maxDetParallelotope(residuals, data, false);
  model.W = refitParallelotope(residuals, invertGenerator(fit.G));
  model.volume = parallelotopeVolume(model.W);
  model.solve = fit.info;
  return model;
}

void requireGenerators(const Matrix& g, Index nx) {
  require(g.rows() == nx && g.cols() >= nx,
          "identification (5.7): the generators G_fixed must be n_x × p with p >= n_x = " + std::to_string(nx) +
              ", got " + sizeText(g));
  requireFinite(g, "identification (5.7): generators");
  for (Index j = 0; j < g.cols(); ++j) {
    require(g.col(j).lpNorm<Eigen::Infinity>() > 0.0,
            "identification (5.7): generator " + std::to_string(j + 1) + " is zero");
  }
  require(g.fullPivLu().rank() == nx, "identification (5.7): the generators G_fixed do not span R^n_x");
}

// (5.7), Prop. 5.4, with J_M = Σ_j ‖g_j‖₂ λ_max,j and (5.7b) as the epigraph λ_max >= ±λ_k.
IdentifiedModel identifyZonotope(const TransitionData& data, const IdentificationOptions& options) {
  const Index nx = data.nx(), nu = data.nu(), N = data.numSamples();
  const Matrix& gen = options.generators;
  requireGenerators(gen, nx);
  const Index p = gen.cols();
  LinearProgram lp;
  const VariableBlock a = lp.addVariables(nx * nx);
  const VariableBlock b = lp.addVariables(nx * nu);
  const VariableBlock c = lp.addVariables(nx);
  const VariableBlock lambda_max = lp.addVariables(p, 0.0, kInf);
  for (Index j = 0; j < p; ++j) lp.setCost(lambda_max[j], gen.col(j).norm());
  const VariableBlock lambda = lp.addVariables(N * p);
  std::vector<Term> terms;
  for (Index k = 0; k < N; ++k) {
    for (Index i = 0; i < nx; ++i) {  // (5.7e)
      terms.clear();
      for (Index j = 0; j < nx; ++j) terms.push_back({a[i * nx + j], data.x(j, k)});
      for (Index j = 0; j < nu; ++j) terms.push_back({b[i * nu + j], data.u(j, k)});
      terms.push_back({c[i], 1.0});
      for (Index j = 0; j < p; ++j) {
        if (gen(i, j) != 0.0) terms.push_back({lambda[k * p + j], gen(i, j)});
      }
      lp.addRow(terms, data.x_next(i, k), data.x_next(i, k));
    }
    for (Index j = 0; j < p; ++j) {  // (5.7b)
      lp.addRow({{lambda[k * p + j], 1.0}, {lambda_max[j], -1.0}}, -kInf, 0.0);
      lp.addRow({{lambda[k * p + j], 1.0}, {lambda_max[j], 1.0}}, 0.0, kInf);
    }
  }
  // Dual simplex with a tighter feasibility tolerance (docs/numerics.md §11.1: the barrier was
  // slower, and with Clp's default 1e-7 the answers for the 2-D example failed the residual
  // acceptance of lp_solver.hpp).
  LpOptions lp_options;
  lp_options.algorithm = LpAlgorithm::DualSimplex;
  lp_options.primal_tolerance = 1e-9;
  const LpSolution sol = solveLp(lp, lp_options);
  requireSolved(sol.info, "(5.7)");
  IdentifiedModel model;
  model.solve = sol.info;
  model.A_D = Eigen::Map<const Matrix>(sol.x.data() + a.start, nx, nx).transpose();
  model.B_D = Eigen::Map<const Matrix>(sol.x.data() + b.start, nu, nx).transpose();
  const Eigen::Map<const Matrix> lambdas(sol.x.data() + lambda.start, p, N);
  const Vector scale = lambdas.cwiseAbs().rowwise().maxCoeff();
  const Vector center = sol.x.segment(c.start, nx);
  model.W = Zonotope(center, gen * scale.asDiagonal()).withoutZeroGenerators();
  if (options.state_constraints) model.state_scaling = stateScaling(model.W, *options.state_constraints);
  return model;
}

}  // namespace

const char* toString(IdentificationMethod method) {
  switch (method) {
    case IdentificationMethod::Box: return "box";
    case IdentificationMethod::Parallelotope: return "parallelotope";
    case IdentificationMethod::Zonotope: return "zonotope";
    case IdentificationMethod::LeastSquares: return "lls";
  }
  return "?";
}

IdentificationMethod identificationMethodFromString(std::string_view name) {
  for (const IdentificationMethod m : {IdentificationMethod::Box, IdentificationMethod::Parallelotope,
                                       IdentificationMethod::Zonotope, IdentificationMethod::LeastSquares}) {
    if (name == toString(m)) return m;
  }
  throw Error(ErrorCode::InvalidInput, "unknown identification method '" + std::string(name) +
                                           "' (accepted: box, parallelotope, zonotope, lls)");
}

const char* reference(IdentificationMethod method) {
  switch (method) {
    case IdentificationMethod::Box: return "(5.6)";
    case IdentificationMethod::Parallelotope: return "(5.5)";
    case IdentificationMethod::Zonotope: return "(5.7)";
    case IdentificationMethod::LeastSquares: return "LLS + (5.5)";
  }
  return "?";
}

double stateScaling(const Zonotope& W, const HPolytope& X) {
  require(X.dim() == W.dim(), "identification (5.7): state constraints have dimension " + std::to_string(X.dim()) +
                                  ", expected n_x = " + std::to_string(W.dim()));
  require(X.h().minCoeff() > 0.0, "identification (5.7): s_X needs the origin in the interior of X (every h_i > 0)");
  // (5.7c, d) by (2.14): H c + |H G| 1 <= s_X h.
  const Vector support = X.H() * W.center() + (X.H() * W.generators()).cwiseAbs().rowwise().sum();
  return std::max(0.0, support.cwiseQuotient(X.h()).maxCoeff());
}

Matrix identificationResiduals(const TransitionData& data, const Matrix& A, const Matrix& B) {
  Matrix r = data.x_next;
  r.noalias() -= A * data.x;
  r.noalias() -= B * data.u;
  return r;
}

void requireIdentifiableData(const TransitionData& data) {
  const Index nx = data.nx(), nu = data.nu(), N = data.numSamples();
  require(nx >= 1, "identification data: no state columns (n_x = 0)");
  require(data.x_next.rows() == nx && data.x_next.cols() == N,
          "identification data: x_next is " + sizeText(data.x_next) + ", expected " + sizeText(data.x));
  require(data.u.cols() == N, "identification data: u has " + std::to_string(data.u.cols()) +
                                  " samples, x has " + std::to_string(N));
  requireFinite(data.x, "identification data: x");
  requireFinite(data.u, "identification data: u");
  requireFinite(data.x_next, "identification data: x_next");
  const Index parameters = nx + nu + 1;
  require(N >= parameters + 1, "identification data: too few samples: N = " + std::to_string(N) +
                                   ", need at least n_x + n_u + 2 = " + std::to_string(parameters + 1) +
                                   " to determine (A, B, c) and a disturbance set");
  const Eigen::JacobiSVD<Matrix> svd(regressors(data));
  const Vector& sv = svd.singularValues();
  Index rank = 0;
  for (Index i = 0; i < sv.size(); ++i) rank += sv[i] > kRankTolerance * sv[0] ? 1 : 0;
  require(rank == parameters, "identification data: rank-deficient: the regressors [x; u; 1] have rank " +
                                  std::to_string(rank) + " < n_x + n_u + 1 = " + std::to_string(parameters) +
                                  " (too little excitation to determine A and B)");
}

ConformanceCheck checkConformance(const TransitionData& data, const Matrix& A, const Matrix& B, const Zonotope& W,
                                  double tolerance) {
  require(W.dim() == data.nx(), "conformance check: Ŵ has dimension " + std::to_string(W.dim()) +
                                    ", expected n_x = " + std::to_string(data.nx()));
  const Matrix residuals = identificationResiduals(data, A, B);
  const ZonotopeParameterFitter fitter(W);
  ConformanceCheck check;
  check.samples = data.numSamples();
  check.tolerance = tolerance;
  for (Index k = 0; k < residuals.cols(); ++k) {
    const ParameterFit fit = fitter.fit(residuals.col(k));
    const double norm = fit.found ? fit.scaling : kInf;
    if (k == 0 || norm > check.max_parameter_norm) {
      check.max_parameter_norm = norm;
      check.worst_sample = k;
    }
  }
  return check;
}

IdentifiedModel identifyModel(const TransitionData& data, const IdentificationOptions& options) {
  const Stopwatch start;
  requireIdentifiableData(data);
  require(options.conformance_tolerance >= 0.0 && options.conformance_tolerance < 1e-3,
          "identification: conformance_tolerance must be in [0, 1e-3)");
  if (options.method != IdentificationMethod::Zonotope) {
    require(options.generators.size() == 0, std::string("identification: generators are used only by the "
                                                        "zonotope method (5.7), not by ") + toString(options.method));
  }
  IdentifiedModel model;
  switch (options.method) {
    case IdentificationMethod::Box: model = identifyBox(data); break;
    case IdentificationMethod::Parallelotope: model = identifyParallelotope(data); break;
    case IdentificationMethod::Zonotope: model = identifyZonotope(data, options); break;
    case IdentificationMethod::LeastSquares: model = identifyLeastSquares(data); break;
  }
  model.method = options.method;
  model.conformance = checkConformance(data, model.A_D, model.B_D, model.W, options.conformance_tolerance);
  if (!model.conformance.holds()) {
    throw Error(ErrorCode::NotCertified,
                std::string("identification ") + reference(options.method) + ": sample " +
                    std::to_string(model.conformance.worst_sample + 1) + " lies outside Ŵ_D (parameter norm " +
                    std::to_string(model.conformance.max_parameter_norm) + " > 1 + " + std::to_string(options.conformance_tolerance) + ")");
  }
  model.seconds = start.seconds();
  return model;
}

}  // namespace safeset
