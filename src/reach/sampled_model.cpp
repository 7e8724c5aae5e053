#include "safeset/reach/sampled_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"

namespace safeset {
namespace {

double infNorm(const Matrix& m) { return m.cwiseAbs().rowwise().sum().maxCoeff(); }

/// The Taylor remainder Φ(η) = e^{M} - sum_{i=0..η} M^i / i! for an elementwise nonnegative
/// M = |Ã| dt, with η fixed (fixed_order > 0) or the smallest η <= max_order with
/// ||Φ(η)||_∞ <= tolerance (fixed_order == 0; η = max_order if none is).
///
/// Φ is accumulated from its own (nonnegative) terms T_i = M^i / i! instead of as the
/// difference e^{M} - sum: the difference cancels catastrophically once Φ drops below
/// eps·||e^{M}||, which is exactly the regime of a small tolerance. The terms beyond the last
/// one computed, T_L, are bounded by ||T_L|| r / (1 - r) with r = ||M|| / (L + 1) < 1 (from
/// ||M^{L+k}/(L+k)!|| <= ||T_L|| r^k); that bound is added to every entry (an entry of a
/// nonnegative matrix is at most its ∞-norm), so Φ is a rigorous upper bound in exact
/// arithmetic. A zero row of M (an input row of Ã) is a zero row of every M^i, i >= 1, so it
/// stays exactly zero in Φ: the bound goes to the other rows only. Otherwise W~ would get a
/// spurious input-row box of size ~1e-17, which no reduction of Π_x W~ contains exactly
/// (the certificate's rigorous (2.15) test, docs/numerics.md §9.6, would then reject it).
/// Terms are generated only until that bound is negligible for the η chosen.
struct Remainder {
  int order = 0;
  Matrix phi;
};

Remainder taylorRemainder(const Matrix& m, int fixed_order, double tolerance, int max_order) {
  const double norm_m = infNorm(m);
  const Index n = m.rows();
  std::vector<Matrix> terms{Matrix::Identity(n, n)};
  std::vector<double> term_norms{1.0};
  constexpr int kMaxTerms = 2000;
  // tail(η) with the rest bound `rest` beyond the last term: Σ_{η < i <= L} T_i + rest.
  const Eigen::Array<bool, Eigen::Dynamic, 1> nonzero_row = (m.array() != 0.0).rowwise().any();
  auto tail = [&](int eta, double rest) {
    Matrix t = Matrix::Zero(n, n);
    for (Index r = 0; r < n; ++r)
      if (nonzero_row(r)) t.row(r).setConstant(rest);
    for (size_t i = static_cast<size_t>(eta) + 1; i < terms.size(); ++i) t += terms[i];
    return t;
  };
  for (int i = 1;; ++i) {
    require(i < kMaxTerms,
            "discretize: ||Ã|| dt is too large for the Taylor remainder (reduce system.dt)");
    terms.push_back(terms.back() * m / static_cast<double>(i));
    term_norms.push_back(infNorm(terms.back()));
    const double r = norm_m / static_cast<double>(i + 1);
    if (r >= 0.5) continue;
    const double rest = term_norms.back() * r / (1.0 - r);
    if (fixed_order > 0) {
      // Rest negligible against the leading term of Φ(η) (relative 1e-13).
      if (i > fixed_order &&
          (rest <= 1e-13 * term_norms[static_cast<size_t>(fixed_order) + 1] || rest == 0.0))
        return {fixed_order, tail(fixed_order, rest)};
      continue;
    }
    if (rest > 1e-3 * tolerance && i <= max_order) continue;
    // Smallest η < i (Φ(η) needs T_{η+1}) meeting the tolerance, if any.
    for (int eta = 1; eta < i && eta <= max_order; ++eta) {
      Matrix t = tail(eta, rest);
      if (infNorm(t) <= tolerance) return {eta, std::move(t)};
    }
    if (i > max_order && (rest <= 1e-13 * term_norms[static_cast<size_t>(max_order) + 1] || rest == 0.0))
      return {max_order, tail(max_order, rest)};
  }
}

void validateOptions(const DiscretizationOptions& o) {
  require(o.taylor_order >= 0, "discretize: options.taylor_order must be >= 0");
  require(std::isfinite(o.remainder_tolerance) && o.remainder_tolerance > 0.0,
          "discretize: options.remainder_tolerance must be a positive finite number");
  require(o.max_taylor_order >= 1 && o.max_taylor_order <= 100,
          "discretize: options.max_taylor_order must lie in [1, 100]");
  require(o.taylor_order <= o.max_taylor_order,
          "discretize: options.taylor_order exceeds options.max_taylor_order");
  require(std::isfinite(o.negligible_generator_ratio) && o.negligible_generator_ratio >= 0.0 &&
              o.negligible_generator_ratio < 1.0,
          "discretize: options.negligible_generator_ratio must lie in [0, 1)");
}

/// Replaces every generator whose ∞-norm is at most `ratio` times the largest one by its
/// interval hull and adds the diagonal `extra_box` (>= 0); the box is merged into one diagonal
/// generator block, zero-length box generators are dropped. Sound: the result contains
/// <c, G> ⊕ <0, diag(extra_box)> (a set of generators is enclosed by its interval hull).
Zonotope mergeNegligibleIntoBox(const Vector& center, const Matrix& g, const Vector& extra_box,
                                double ratio) {
  const Index n = center.size();
  double largest = 0.0;
  for (Index j = 0; j < g.cols(); ++j) largest = std::max(largest, g.col(j).cwiseAbs().maxCoeff());
  Vector box = extra_box;
  std::vector<Index> keep;
  for (Index j = 0; j < g.cols(); ++j) {
    const double norm = g.col(j).cwiseAbs().maxCoeff();
    if (norm == 0.0) continue;
    if (norm <= ratio * largest)
      box += g.col(j).cwiseAbs();
    else
      keep.push_back(j);
  }
  Index box_count = 0;
  for (Index i = 0; i < n; ++i) box_count += box(i) > 0.0 ? 1 : 0;
  Matrix out = Matrix::Zero(n, static_cast<Index>(keep.size()) + box_count);
  Index col = 0;
  for (Index j : keep) out.col(col++) = g.col(j);
  for (Index i = 0; i < n; ++i)
    if (box(i) > 0.0) out(i, col++) = box(i);
  return Zonotope(center, std::move(out));
}

}  // namespace

SampledModel discretize(const LinearSystem& system, const Zonotope& disturbance,
                        const DiscretizationOptions& options) {
  system.validate();
  validateOptions(options);
  require(disturbance.dim() == system.nw(),
          "disturbance: dimension " + std::to_string(disturbance.dim()) +
              " differs from system.E columns " + std::to_string(system.nw()));

  const Index nx = system.nx(), nu = system.nu(), n = nx + nu;
  SampledModel model;
  model.system = system;
  model.disturbance = disturbance;
  model.A_aug = Matrix::Zero(n, n);  // (2.21)
  model.A_aug.topLeftCorner(nx, nx) = system.A;
  model.A_aug.topRightCorner(nx, nu) = system.B;

  // W_aug = (E W) × {0} ⊂ R^{n~}: the disturbance enters the state rows only.
  Vector w_center = Vector::Zero(n);
  w_center.head(nx) = system.E * disturbance.center();
  Matrix w_gen = Matrix::Zero(n, disturbance.numGenerators());
  w_gen.topRows(nx) = system.E * disturbance.generators();

  if (system.time == TimeDomain::Discrete) {
    model.exp_A_aug = Matrix::Identity(n, n);
    model.exp_A_aug.topLeftCorner(nx, nx) = system.A;
    model.exp_A_aug.topRightCorner(nx, nu) = system.B;
    model.A_D = system.A;
    model.B_D = system.B;
    model.W_aug = Zonotope(w_center, w_gen).withoutZeroGenerators();
    model.F = IntervalMatrix::point(Matrix::Zero(n, n));
    model.taylor_order = 0;
    model.remainder_norm = 0.0;
    return model;
  }

  require(containsPoint(disturbance, Vector::Zero(disturbance.dim())),
          "disturbance: a continuous-time disturbance set must contain the origin (Section 2.3)");

  const double dt = system.dt;
  model.exp_A_aug = (model.A_aug * dt).exp();  // (2.26), scaling and squaring Padé
  requireFinite(model.exp_A_aug, "discretize: e^{Ã dt} (system.A * system.dt too large)");
  model.A_D = model.exp_A_aug.topLeftCorner(nx, nx);   // (2.27a)
  model.B_D = model.exp_A_aug.topRightCorner(nx, nu);  // (2.27b)

  // Remainder E(dt) = [-Φ, Φ], Φ = e^{|Ã| dt} - sum_{i<=η} (|Ã| dt)^i / i!  [A10, Prop. 3.1].
  const Remainder rem = taylorRemainder(model.A_aug.cwiseAbs() * dt, options.taylor_order,
                                        options.remainder_tolerance, options.max_taylor_order);
  const int eta = rem.order;
  const Matrix& phi = rem.phi;
  model.taylor_order = eta;
  model.remainder_norm = infNorm(phi);
  const IntervalMatrix remainder = IntervalMatrix::fromCenterRadius(Matrix::Zero(n, n), phi);

  // W~ = (+)_{i=0..η} (Ã^i dt^{i+1} / (i+1)!) W_aug  (+)  E(dt) ⊗ (dt W_aug)  [A10, Thm. 3.2].
  // The scaled powers are kept as P_i = Ã^i dt^i / i!, so the factor is P_i dt / (i + 1).
  const Index m = w_gen.cols();
  Vector wt_center = Vector::Zero(n);
  Matrix wt_gen(n, (eta + 1) * m);
  Matrix power = Matrix::Identity(n, n);
  // F accumulates sum_{i=2..η} [ (i^{-i/(i-1)} - i^{-1/(i-1)}) dt^i, 0 ] Ã^i / i!  [A10, Prop. 3.1]
  Matrix f_lower = Matrix::Zero(n, n), f_upper = Matrix::Zero(n, n);
  for (int i = 0; i <= eta; ++i) {
    if (i > 0) power = power * model.A_aug * (dt / static_cast<double>(i));
    const double factor = dt / static_cast<double>(i + 1);
    wt_center += factor * (power * w_center);
    wt_gen.middleCols(i * m, m) = factor * (power * w_gen);
    if (i >= 2) {
      const double di = static_cast<double>(i);
      // a_i < 0; [a_i, 0] · p is [a_i p, 0] for p >= 0 and [0, a_i p] for p < 0. `power`
      // already carries dt^i / i!.
      const double a = std::pow(di, -di / (di - 1.0)) - std::pow(di, -1.0 / (di - 1.0));
      const Matrix scaled = a * power;
      f_lower += scaled.cwiseMin(0.0);
      f_upper += scaled.cwiseMax(0.0);
    }
  }
  const Zonotope remainder_part = multiplyOver(remainder, Zonotope(dt * w_center, dt * w_gen));
  // multiplyOver's centre C c is 0 (C = 0): only its box generators remain.
  Vector remainder_box = Vector::Zero(n);
  for (Index j = 0; j < remainder_part.numGenerators(); ++j)
    remainder_box += remainder_part.generators().col(j).cwiseAbs();
  model.W_aug = mergeNegligibleIntoBox(wt_center, wt_gen, remainder_box,
                                       options.negligible_generator_ratio);
  model.F = IntervalMatrix(f_lower - phi, f_upper + phi);
  return model;
}

}  // namespace safeset
