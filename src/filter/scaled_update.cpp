#include "safeset/filter/scaled_update.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/opt/lp_solver.hpp"
#include "safeset/reach/affine_reach.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/reach/sampled_model.hpp"
#include "safeset/synthesis/certificate.hpp"

namespace safeset {
namespace {

// The rows Σ_j a_ij σ_j <= b_i of (3.20d,e) for the scaled set (scaled_update.hpp).
struct ScalingRows {
  Matrix a;  // rows × p, a_ij = |H_i G~_{k,j}| >= 0
  Vector b;  // h_i − H_i c~_k − δ_{i,k} − backoff
};

// Rows of X × U at k = 0..L-1 (DT: time points, Sec. 5.4.1) for the controller (3.4) of `design`
// from Z_x*(t_0), split by Theorem 3.6 into the controllable part (centre c~_k, generators G~_k,
// column j proportional to σ_j) and the disturbance part D_k, whose support δ enters the bound.
// Both are the synthesis/reach layers' sets: the controllable part is controllerReach (the
// certificate's propagation of the controller) for W = {0}, the disturbance part
// disturbanceReach, and δ the exact tightening tightenByDisturbance (Prop. 4.5).
ScalingRows scalingRows(const SafeSetProblem& problem, const SafeSetResult& design, double backoff) {
  const SampledModel& m = problem.model;
  require(!m.continuous(), "scaled update: the model must be discrete-time (an identified model)");
  const HPolytope& X = problem.state_constraints;
  const HPolytope& U = problem.input_constraints;
  const Index nx = m.nx(), nu = m.nu(), nX = X.numHalfspaces(), nU = U.numHalfspaces();
  const int L = static_cast<int>(design.controller.correction.size());
  SafeSetProblem undisturbed = problem;
  undisturbed.model = discretize(m.system, Zonotope::origin(m.system.nw()));
  const ReachSequence controllable = controllerReach(undisturbed, design, L);
  const ReachSequence disturbance = disturbanceReach(m, problem.K, L);

  ScalingRows rows{Matrix(L * (nX + nU), design.safe_set.numGenerators()), Vector(L * (nX + nU))};
  for (int k = 0; k < L; ++k) {
    const size_t kk = static_cast<size_t>(k);
    const Zonotope& z = controllable.time_point[kk];  // [x; u], generator j ∝ σ_j
    const Zonotope& d = disturbance.time_point[kk];
    const HPolytope state_rows = tightenByDisturbance(X, d.project(0, nx));
    const HPolytope input_rows = tightenByDisturbance(U, d.project(nx, nu));
    const Index r = k * (nX + nU);
    rows.a.middleRows(r, nX) = (X.H() * z.generators().topRows(nx)).cwiseAbs();
    rows.a.middleRows(r + nX, nU) = (U.H() * z.generators().bottomRows(nu)).cwiseAbs();
    const Vector state_centre = X.H() * z.center().head(nx), input_centre = U.H() * z.center().tail(nu);
    for (Index i = 0; i < nX; ++i)
      rows.b[r + i] = state_rows.h()[i] - state_centre[i] - backoff * (1.0 + std::abs(X.h()[i]));
    for (Index i = 0; i < nU; ++i)
      rows.b[r + nX + i] = input_rows.h()[i] - input_centre[i] - backoff * (1.0 + std::abs(U.h()[i]));
  }
  return rows;
}

Vector uniformScaling(const ScalingRows& rows, Index p) {
  double sigma = 1.0;  // the ratio test: the largest σ with σ a_i 1 <= b_i for every row
  for (Index i = 0; i < rows.b.size(); ++i) {
    const double a = rows.a.row(i).sum();
    if (a > 0.0) sigma = std::min(sigma, rows.b[i] / a);
  }
  return Vector::Constant(p, std::max(0.0, sigma));
}

Vector perGeneratorScaling(const ScalingRows& rows, const Vector& weights) {
  const Index p = weights.size();
  LinearProgram lp;
  const VariableBlock sigma = lp.addVariables(p, 0.0, 1.0);
  std::vector<Index> vars(static_cast<size_t>(p));
  for (Index j = 0; j < p; ++j) {
    vars[static_cast<size_t>(j)] = sigma[j];
    lp.setCost(sigma[j], weights[j]);
  }
  (void)lp.addDenseRows(rows.a, vars, Vector::Constant(rows.b.size(), -kInf), rows.b);
  LpOptions options;
  options.maximize = true;
  const LpSolution solution = solveLp(lp, options);
  if (!solution.info.optimal())
    throw Error(ErrorCode::SolverFailure, "scaled update: the LP over the scalings ended " +
                                              std::string(toString(solution.info.status)) + " (" +
                                              solution.info.message + ")");
  return solution.x.head(p).cwiseMax(0.0).cwiseMin(1.0);
}

}  // namespace

FilterModel scaledFilterModel(const FilterModel& initial, const DisturbanceBox& box, const FilterDesignOptions& options,
                              ScaledUpdateVariant variant) {
  const LinearSystem& system = initial.problem.model.system;
  require(system.E.rows() == system.E.cols() && system.E.isIdentity(0.0),
          "scaled update: the identified model must have E = I (Sec. 5.4.4 updates the box W_D itself)");
  require(box.lower.size() == system.nx(), "scaled update: the box has " + std::to_string(box.lower.size()) +
                                               " entries, expected n_x = " + std::to_string(system.nx()));
  const FilterDesign& offline = initial.design;
  const SafeSetResult& base = offline.safe_set;
  require(!base.controller.correction.empty() && base.controller.after == AfterSequence::StateFeedback,
          "scaled update: the design must be a (3.20) safe set with its correction sequence");

  FilterModel updated{initial.problem, FilterDesign{}};
  updated.problem.model = discretize(system, boxZonotope(box));
  const SafeSetProblem& problem = updated.problem;
  FilterDesign& design = updated.design;
  design.recurrent = recurrentSafeSet(problem, options);  // Sec. 5.4.4 (1): S_Kx still exists
  design.steps = offline.steps;
  design.fixed_generators = offline.fixed_generators;
  design.erased_generators = offline.erased_generators;

  const double backoff = SynthesisTolerances{}.constraint_backoff;
  const ScalingRows rows = scalingRows(problem, base, backoff);
  for (Index i = 0; i < rows.b.size(); ++i) {
    if (!(rows.b[i] >= 0.0))
      throw Error(ErrorCode::Infeasible, "scaled update: the centres and the disturbance part alone violate X x U (row " +
                                             std::to_string(i) + ", margin " + std::to_string(rows.b[i]) +
                                             "); no scaled safe set exists for the enlarged W_D");
  }
  const Index p = base.safe_set.numGenerators();
  // The (3.20a) cost 1ᵀs of the scaled set: s_j = s*_j σ_j, s*_j the column length ratio.
  Vector weights(p);
  for (Index j = 0; j < p; ++j)
    weights[j] = base.safe_set.generators().col(j).norm() / design.fixed_generators.col(j).norm();
  const Vector sigma =
      variant == ScaledUpdateVariant::Uniform ? uniformScaling(rows, p) : perGeneratorScaling(rows, weights);

  SafeSetResult scaled = base;
  scaled.safe_set = Zonotope(base.safe_set.center(), base.safe_set.generators() * sigma.asDiagonal());
  for (Zonotope& z : scaled.controller.correction) z = Zonotope(z.center(), z.generators() * sigma.asDiagonal());
  scaled.disturbance_set = problem.model.W_aug;
  scaled.cost = weights.dot(sigma);
  scaled.series.clear();
  scaled.values["scaled_update_min_sigma"] = sigma.minCoeff();
  scaled.values["scaled_update_mean_sigma"] = sigma.mean();
  scaled.notes["update"] = variant == ScaledUpdateVariant::Uniform ? "scaled (uniform)" : "scaled (per generator)";
  scaled.certificate = certifySafeSet(problem, scaled, &design.recurrent);  // a posteriori, as every set
  if (!scaled.certificate.holds)
    throw Error(ErrorCode::NotCertified, "scaled update: the scaled safe set failed its certificate (" +
                                             scaled.certificate.summary + ")");
  design.safe_set = std::move(scaled);
  setTwoStepParallelotopeOf(problem, design);
  return updated;
}

}  // namespace safeset
