#include "safeset/mpc/tightened_constraints.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/reach/affine_reach.hpp"
#include "safeset/sets/containment.hpp"

namespace safeset {
namespace {

/// X × U = <blkdiag(H_X, H_U), [h_X; h_U]>_P on [x; u].
HPolytope stateInputPolytope(const HPolytope& X, const HPolytope& U) {
  const Index nx = X.dim();
  const Index nu = U.dim();
  Matrix H = Matrix::Zero(X.numHalfspaces() + U.numHalfspaces(), nx + nu);
  H.topLeftCorner(X.numHalfspaces(), nx) = X.H();
  H.bottomRightCorner(U.numHalfspaces(), nu) = U.H();
  Vector h(X.numHalfspaces() + U.numHalfspaces());
  h << X.h(), U.h();
  return HPolytope(std::move(H), std::move(h));
}

/// The larger of |lower| and |upper| per entry of P's box enclosure.
Vector absoluteBound(const HPolytope& polytope) {
  const Interval box = polytope.boxEnclosure();
  return box.lower().cwiseAbs().cwiseMax(box.upper().cwiseAbs());
}

/// The LP (4.16) with J = ||Γ||_∞: Γ = P − N, P, N >= 0, min t s.t. G_outer Γ = G_inner,
/// (P + N) 1 <= t 1, t <= 1 (docs/numerics.md §5.2 for the split).
Matrix minimalGamma(const Matrix& inner, const Matrix& outer, const LpOptions& options, int k) {
  const Index n = outer.rows();
  const Index m2 = outer.cols();
  const Index m1 = inner.cols();
  LinearProgram lp;
  const VariableBlock positive = lp.addVariables(m2 * m1, 0.0, kInf);
  const VariableBlock negative = lp.addVariables(m2 * m1, 0.0, kInf);
  const Index t = lp.addVariable(0.0, 1.0, 1.0);
  const auto at = [&](const VariableBlock& block, Index j, Index l) { return block[j + m2 * l]; };
  std::vector<Term> row;
  for (Index l = 0; l < m1; ++l)
    for (Index d = 0; d < n; ++d) {
      row.clear();
      for (Index j = 0; j < m2; ++j) {
        if (outer(d, j) == 0.0) continue;
        row.push_back({at(positive, j, l), outer(d, j)});
        row.push_back({at(negative, j, l), -outer(d, j)});
      }
      lp.addRow(row, inner(d, l), inner(d, l));
    }
  for (Index j = 0; j < m2; ++j) {
    row.clear();
    for (Index l = 0; l < m1; ++l) {
      row.push_back({at(positive, j, l), 1.0});
      row.push_back({at(negative, j, l), 1.0});
    }
    row.push_back({t, -1.0});
    lp.addRow(row, -kInf, 0.0);
  }
  const LpSolution solution = solveLp(lp, options);
  if (solution.info.status == SolveStatus::Infeasible)
    throw Error(ErrorCode::Infeasible, "terminal constraint (4.16): the uncontrollable part of start index " +
                                           std::to_string(k) + " does not fit into the terminal set");
  if (solution.x.size() == 0)
    throw Error(ErrorCode::SolverFailure, std::string("terminal constraint (4.16): LP failed (") +
                                              toString(solution.info.status) + ")");
  Matrix gamma(m2, m1);
  for (Index l = 0; l < m1; ++l)
    for (Index j = 0; j < m2; ++j) gamma(j, l) = solution.x(at(positive, j, l)) - solution.x(at(negative, j, l));
  return gamma;
}

}  // namespace

double TightenedConstraints::violation(int k, int i, const Vector& parameters) const {
  const Matrix& A = coefficients.at(static_cast<size_t>(i));
  require(parameters.size() == A.cols(), "tightened constraints: p has " + std::to_string(parameters.size()) +
                                             " entries, expected " + std::to_string(A.cols()));
  return (A * parameters - upper.at(static_cast<size_t>(k)).at(static_cast<size_t>(i))).maxCoeff();
}

TightenedConstraints tightenedRows(const ControllableMaps& maps, const HPolytope& X, const HPolytope& U) {
  const int N = maps.horizon;
  const Index n = maps.interval_center.rows();
  require(X.dim() + U.dim() == n, "tightened constraints: X and U have dimensions " + std::to_string(X.dim()) +
                                      " + " + std::to_string(U.dim()) + ", expected n_x + n_u = " +
                                      std::to_string(n));
  const HPolytope XU = stateInputPolytope(X, U);
  const Matrix& H = XU.H();
  const Index faces = XU.numHalfspaces();
  TightenedConstraints out;
  out.horizon = N;
  out.center_bound.resize(n);
  out.center_bound << absoluteBound(X), absoluteBound(U);
  const Matrix upper_end = H * (maps.interval_center + maps.interval_segment);
  const Matrix lower_end = H * (maps.interval_center - maps.interval_segment);
  for (int i = 0; i < N; ++i) {
    const Matrix& M = maps.time_point[static_cast<size_t>(i)];
    Matrix A(2 * faces + 2 * n, M.cols());
    A << upper_end * M, lower_end * M, M, -M;
    out.coefficients.push_back(std::move(A));
  }
  return out;
}

TightenedConstraints tightenConstraints(const ControllableMaps& maps, const std::vector<UncontrollableTube>& tubes,
                                        const HPolytope& X, const HPolytope& U) {
  const int N = maps.horizon;
  TightenedConstraints out = tightenedRows(maps, X, U);
  const Index n = maps.interval_center.rows();
  require(tubes.size() == static_cast<size_t>(N) + 1,
          "tightened constraints: expected the tubes of the start indices 0..N (" + std::to_string(N + 1) + "), got " +
              std::to_string(tubes.size()));
  for (size_t k = 0; k < tubes.size(); ++k)
    require(tubes[k].start == static_cast<int>(k) && tubes[k].time_interval.size() == static_cast<size_t>(N),
            "tightened constraints: tube " + std::to_string(k) + " must start at k = " + std::to_string(k) +
                " and have N = " + std::to_string(N) + " time intervals");
  const HPolytope XU = stateInputPolytope(X, U);
  const Matrix& H = XU.H();
  const Index faces = XU.numHalfspaces();
  // The offline box of the controllable interval part: |H| R_F r per face.
  const Vector box_tightening = H.cwiseAbs() * (maps.interval_box_weights * out.center_bound);
  out.upper.resize(tubes.size());
  for (size_t k = 0; k < tubes.size(); ++k) {
    for (int i = 0; i < N; ++i) {
      // Prop. 4.5: X × U ⊖ R~_unc([t_i, t_{i+1})), exact for a polytope minus a zonotope.
      const HPolytope tightened = tightenByDisturbance(XU, tubes[k].time_interval[static_cast<size_t>(i)]);
      const Vector faces_upper = tightened.h() - box_tightening;
      Vector b(2 * faces + 2 * n);
      b << faces_upper, faces_upper, out.center_bound, out.center_bound;
      out.upper[k].push_back(std::move(b));
    }
  }
  return out;
}

TerminalConstraint terminalConstraint(const std::vector<UncontrollableTube>& tubes, const Zonotope& terminal_set,
                                      const LpOptions& lp) {
  require(!tubes.empty(), "terminal constraint: no tubes");
  const Index nx = terminal_set.dim();
  TerminalConstraint out;
  out.terminal_set = terminal_set;
  const Index m2 = terminal_set.numGenerators();
  for (size_t k = 0; k < tubes.size(); ++k) {
    require(!tubes[k].time_point.empty() && tubes[k].time_point.back().dim() > nx,
            "terminal constraint: tube " + std::to_string(k) + " is empty or has dimension <= n_x");
    const Zonotope last = tubes[k].time_point.back().project(0, nx).withoutZeroGenerators();
    const Matrix& inner = last.generators();
    const Matrix gamma = inner.cols() == 0 ? Matrix(m2, 0) : minimalGamma(inner, terminal_set.generators(), lp,
                                                                            static_cast<int>(k));
    // Rigorous repair and bound of Γ* (centres equal: the γ of (4.19) is the online part).
    const ZonotopeContainment check = verifyContainmentWitness(Zonotope(terminal_set.center(), inner), terminal_set,
                                                               gamma, Vector::Zero(m2));
    if (!std::isfinite(check.correction_bound) || !check.contained)
      throw Error(ErrorCode::Infeasible, "terminal constraint (4.16): Gamma* of start index " + std::to_string(k) +
                                             " does not certify (row sums " + std::to_string(check.scaling) + ")");
    const Matrix& repaired = check.gamma_matrix;
    // Rounded down by 1e-12 relative: the row sums above are floating-point sums.
    const Vector row_sums = repaired.cwiseAbs().rowwise().sum();
    Vector bound = (Vector::Ones(m2) - row_sums).array() - check.correction_bound - 1e-12 * (1.0 + row_sums.array());
    bound = bound.cwiseMax(0.0);
    out.uncontrollable_center.push_back(last.center());
    out.gamma.push_back(repaired);
    out.gamma_bound.push_back(std::move(bound));
    out.gamma_norm.push_back(row_sums.size() == 0 ? 0.0 : row_sums.maxCoeff());
  }
  return out;
}

}  // namespace safeset
