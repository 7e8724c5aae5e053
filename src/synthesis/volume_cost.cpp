#include "safeset/synthesis/volume_cost.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

void requireZeroCost(const LinearProgram& lp) {
  bool zero = lp.objectiveOffset() == 0.0;
  for (double c : lp.cost()) zero = zero && c == 0.0;
  require(zero, "solveWithVolumeCost: the program's own cost must be zero (the volume cost is added here)");
}

void requireSet(const LinearProgram& lp, const ScaledZonotopeVariables& set) {
  const Index n = set.generators.rows(), m = set.generators.cols();
  require(n >= 1 && m >= 1, "solveWithVolumeCost: set.generators must be n x m with n, m >= 1");
  requireFinite(set.generators, "solveWithVolumeCost: set.generators");
  require(set.center_offset.size() == n, "solveWithVolumeCost: set.center_offset must have " +
                                             std::to_string(n) + " entries");
  requireFinite(set.center_offset, "solveWithVolumeCost: set.center_offset");
  require(set.center.rows == 0 || (set.center.rows == n && set.center.cols == 1),
          "solveWithVolumeCost: set.center must be n x 1 or empty");
  require(set.scaling.rows == 0 || (set.scaling.rows == m && set.scaling.cols == 1),
          "solveWithVolumeCost: set.scaling must be m x 1 or empty");
  const auto inside = [&](const VariableMatrix& v) {
    return v.rows == 0 || (v.start >= 0 && v(v.rows - 1, v.cols - 1) < lp.numVariables());
  };
  require(inside(set.center) && inside(set.scaling),
          "solveWithVolumeCost: set variables exceed the program's variables");
}

/// The centre value of the set at a primal point.
Vector centerAt(const ScaledZonotopeVariables& set, const Eigen::Ref<const Vector>& x) {
  Vector c = set.center_offset;
  if (set.center.rows > 0) c += set.center.valueIn(x);
  return c;
}

/// Non-optimal log-sum / max-det answers on programs whose linear part is infeasible are
/// reported as Infeasible (the interior-point back-ends do not always prove it themselves).
void classifyInfeasible(const LinearProgram& lp, const LpOptions& lp_options, SolveInfo& info) {
  if (info.status == SolveStatus::Optimal || info.status == SolveStatus::Infeasible) return;
  LpOptions feasibility = lp_options;
  feasibility.maximize = false;
  LinearProgram copy = lp;
  for (Index j = 0; j < copy.numVariables(); ++j) copy.setCost(j, 0.0);
  copy.setObjectiveOffset(0.0);
  if (solveLp(copy, feasibility).info.status == SolveStatus::Infeasible) {
    info.status = SolveStatus::Infeasible;
    info.message += " (linear constraints infeasible)";
  }
}

VolumeCostSolution solveSum(LinearProgram lp, const ScaledZonotopeVariables& set, const VolumeCostOptions& options) {
  for (Index i = 0; i < set.scaling.rows; ++i) lp.addCost(set.scaling(i, 0), 1.0);  // 1^T s
  VolumeCostSolution out;
  const bool large = lp.numNonzeros() > options.sparse_ipm_min_nonzeros;
  if (large && lp.numLinkingRows() == 0) {
    // Clp's barrier factorises the normal equations A D A^T, which the dense reachable-set
    // columns of large (3.20) programs fill in; Ipopt factorises the sparse KKT system instead.
    // With a block-angular layout the structured interior point method does better still
    // (below; N = 10, k_x0 = 10: 37-50 s against Ipopt's 240 s, docs/numerics.md §5.6).
    LogSumOptions ipopt = options.log_sum;
    ipopt.backend = LogSumBackend::Ipopt;
    LogSumSolution sol = maximizeLogSum(lp, {}, ipopt);
    out.info = sol.info;
    out.x = std::move(sol.x);
    if (!out.info.optimal()) classifyInfeasible(lp, options.lp, out.info);
  } else {
    LpOptions lp_options = options.lp;
    lp_options.maximize = true;
    // With linking rows, solveLp's Automatic takes the structured method for such programs.
    LpSolution sol = solveLp(lp, lp_options);
    out.info = sol.info;
    out.x = std::move(sol.x);
  }
  if (out.info.optimal()) out.cost = out.info.objective;
  return out;
}

VolumeCostSolution solveGeometricMean(const LinearProgram& lp, const ScaledZonotopeVariables& set,
                                      const VolumeCostOptions& options) {
  // (Π s_i)^{1/m} is maximised through (1/m) Σ log s_i (same maximiser, concave).
  const Index m = set.scaling.rows;
  std::vector<Term> logs;
  for (Index i = 0; i < m; ++i) logs.push_back({set.scaling(i, 0), 1.0 / static_cast<double>(m)});
  LogSumSolution sol = maximizeLogSum(lp, logs, options.log_sum);
  VolumeCostSolution out;
  out.info = sol.info;
  classifyInfeasible(lp, options.lp, out.info);
  out.x = std::move(sol.x);
  if (out.info.optimal()) out.cost = std::exp(out.info.objective);
  return out;
}

VolumeCostSolution solveLogDet(LinearProgram lp, const ScaledZonotopeVariables& set,
                               const VolumeCostOptions& options) {
  // Subsection 3.5.4: ellipsoid <c_E, S>, B = S^{1/2} symmetric, with c_E + B e_i ∈ Z. The
  // centre is the zonotope's centre c_E = c: with a free c_E the program is unbounded (c_E
  // moving along -1 while B grows by t 1 1^T keeps every point c_E + B e_i fixed). Since Z is
  // symmetric about c, c + B e_i ∈ Z also gives c - B e_i ∈ Z. Each point is
  // c + B e_i = c + G μ_i with |μ_i| <= (1 - backoff) s (docs/numerics.md §3.4, §3.8), i.e. B e_i = G μ_i.
  const Matrix& G = set.generators;
  const Index n = G.rows(), m = G.cols();
  const LinearProgram feasibility_copy = lp;
  const VariableBlock b = addSymmetricMatrix(lp, n);
  const double shrink = 1.0 - options.backoff;
  std::vector<Term> row;
  for (Index i = 0; i < n; ++i) {
    const double bound = set.scaling.rows == 0 ? shrink : kInf;
    const VariableBlock mu = lp.addVariables(m, -bound, bound);
    for (Index r = 0; r < n; ++r) {
      row.clear();
      row.push_back({b[symmetricIndex(r, i)], 1.0});
      for (Index j = 0; j < m; ++j)
        if (G(r, j) != 0.0) row.push_back({mu[j], -G(r, j)});
      // B e_i = G μ_i couples every generator column (through μ_ij <= s_j): a linking row.
      lp.markLinking(lp.addRow(row, 0.0, 0.0));
    }
    if (set.scaling.rows > 0) {
      for (Index j = 0; j < m; ++j) {
        lp.addRow({{mu[j], 1.0}, {set.scaling(j, 0), -shrink}}, -kInf, 0.0);   // μ_ij <= s_j
        lp.addRow({{mu[j], -1.0}, {set.scaling(j, 0), -shrink}}, -kInf, 0.0);  // -μ_ij <= s_j
      }
    }
  }
  // The point rows B e_i = G mu_i are linking rows, so the Automatic back-end is the structured
  // interior point method with its dense log det block (Ipopt its fallback). Measured on the
  // MSD chain (3.20) programs, one run: N = 2, k_x0 = 5: 0.07 s against 0.68 s for the dense
  // max-det IPM and 0.18 s for Ipopt; N = 4, k_x0 = 20: 4.3 s against Ipopt's 17 s
  // (docs/numerics.md §5.6).
  VolumeCostSolution out;
  Matrix root;
  LogSumSolution sol = maximizeLogDetLogSum(lp, {}, LogDetTerm{b, n, 1.0}, options.log_sum);
  out.info = sol.info;
  out.x = std::move(sol.x);
  if (out.x.size() > 0) root = symmetricFromVariables(out.x, b, n);
  if (!out.info.optimal()) classifyInfeasible(feasibility_copy, options.lp, out.info);
  if (out.info.optimal()) {
    out.cost = 2.0 * out.info.objective;  // log det S = 2 log det B (Tables 3.6/3.7)
    Matrix shape = root * root;
    shape = 0.5 * (shape + shape.transpose());
    try {
      out.ellipsoid = Ellipsoid(centerAt(set, out.x), shape);
    } catch (const Error&) {
      out.info.status = SolveStatus::NumericalFailure;
      out.info.message += " (ellipsoid shape not positive definite)";
    }
  }
  return out;
}

VolumeCostSolution solveBox(LinearProgram lp, const ScaledZonotopeVariables& set, const VolumeCostOptions& options) {
  // Subsection 3.5.4: <c_I, diag(s_I)> ⊆ Z by (2.15), maximise the geometric mean of s_I.
  const Index n = set.generators.rows();
  const LinearProgram feasibility_copy = lp;
  const VariableMatrix center = addVariableMatrix(lp, n, 1);
  const VariableMatrix radii = addVariableMatrix(lp, n, 1, 0.0, kInf);
  AffineZonotope inner;
  inner.dim = n;
  inner.center_offset = Vector::Zero(n);
  inner.center.push_back({Matrix::Identity(n, n), center});
  inner.constant_generators = Matrix(n, 0);
  inner.box_weights = Matrix::Identity(n, n);
  inner.box_vars = radii;
  (void)addZonotopeContainmentRows(lp, inner, set, options.backoff);
  std::vector<Term> logs;
  for (Index i = 0; i < n; ++i) logs.push_back({radii(i, 0), 1.0 / static_cast<double>(n)});
  LogSumSolution sol = maximizeLogSum(lp, logs, options.log_sum);
  VolumeCostSolution out;
  out.info = sol.info;
  if (!out.info.optimal()) classifyInfeasible(feasibility_copy, options.lp, out.info);
  out.x = std::move(sol.x);
  if (out.info.optimal()) {
    out.cost = std::exp(out.info.objective);
    out.inner_box = Zonotope(center.valueIn(out.x), radii.valueIn(out.x).col(0).asDiagonal());
  }
  return out;
}

}  // namespace

VolumeCost parseVolumeCost(std::string_view name) {
  if (name == "sum") return VolumeCost::Sum;
  if (name == "geomean") return VolumeCost::GeometricMean;
  if (name == "logdet") return VolumeCost::LogDet;
  if (name == "box") return VolumeCost::Box;
  throw Error(ErrorCode::InvalidInput,
              "unknown volume cost '" + std::string(name) + "' (expected sum, geomean, logdet or box)");
}

std::string toString(VolumeCost cost) {
  switch (cost) {
    case VolumeCost::Sum: return "sum";
    case VolumeCost::GeometricMean: return "geomean";
    case VolumeCost::LogDet: return "logdet";
    case VolumeCost::Box: return "box";
  }
  throw Error(ErrorCode::Internal, "toString(VolumeCost): invalid value");
}

VolumeCostSolution solveWithVolumeCost(const LinearProgram& lp, VolumeCost cost, const ScaledZonotopeVariables& set,
                                       const VolumeCostOptions& options) {
  requireZeroCost(lp);
  requireSet(lp, set);
  require(std::isfinite(options.backoff) && options.backoff >= 0.0 && options.backoff < 1.0,
          "solveWithVolumeCost: backoff must be in [0, 1)");
  if (cost == VolumeCost::Sum || cost == VolumeCost::GeometricMean)
    require(set.scaling.rows > 0, "solveWithVolumeCost: the " + toString(cost) +
                                      " cost needs scaling variables (set.scaling is empty)");
  switch (cost) {
    case VolumeCost::Sum: return solveSum(lp, set, options);
    case VolumeCost::GeometricMean: return solveGeometricMean(lp, set, options);
    case VolumeCost::LogDet: return solveLogDet(lp, set, options);
    case VolumeCost::Box: return solveBox(lp, set, options);
  }
  throw Error(ErrorCode::Internal, "solveWithVolumeCost: invalid cost");
}

}  // namespace safeset
