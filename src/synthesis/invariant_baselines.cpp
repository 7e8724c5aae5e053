#include "safeset/synthesis/invariant_baselines.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "certify_retry.hpp"
#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/reach/lqr.hpp"
#include "safeset/sets/containment.hpp"
#include "safeset/sets/interval.hpp"
#include "safeset/sets/vertices.hpp"
#include "safeset/opt/lp_solver.hpp"

namespace safeset {
namespace {

/// W as a zero-centred zonotope: a centre c ≠ 0 becomes one more generator, which encloses W
/// (c + G λ = [G c] [λ; 1]), so an RPI set for the enclosure is RPI for W. Line 7 of Alg. 2.1
/// scales about the origin, which needs the zero centre.
Matrix centredDisturbanceGenerators(const Zonotope& disturbance) {
  const Zonotope w = disturbance.withoutZeroGenerators();
  if (w.center().cwiseAbs().maxCoeff() == 0.0) return w.generators();
  Matrix g(w.dim(), w.numGenerators() + 1);
  g << w.generators(), w.center();
  return g;
}

/// Line 7: min{δ >= 0 : <0, M> ⊆ δ <0, G>}. For a square invertible G (a box or parallelotope
/// W_D) Γ = G^{-1} M is unique and δ = max_k (|Γ| 1)_k exactly; otherwise the (2.15) scaling s*
/// (sufficient: <0, M> ⊆ s* <0, G>).
class DisturbanceScaling {
 public:
  DisturbanceScaling(const Matrix& generators, const ContainmentOptions& options)
      : generators_(generators), options_(options) {
    if (generators.rows() == generators.cols()) {
      const Eigen::JacobiSVD<Matrix> svd(generators);
      const Vector& sigma = svd.singularValues();
      if (sigma.minCoeff() > 1e-10 * sigma.maxCoeff()) {
        inverse_ = Eigen::PartialPivLU<Matrix>(generators).inverse();
        square_ = true;
      }
    }
  }

  [[nodiscard]] double operator()(const Matrix& inner) const {
    if (square_) return (inverse_ * inner).cwiseAbs().rowwise().sum().maxCoeff();
    const Index n = generators_.rows();
    return containedIn(Zonotope(Vector::Zero(n), inner), Zonotope(Vector::Zero(n), generators_), options_).scaling;
  }

 private:
  Matrix generators_;
  ContainmentOptions options_;
  Matrix inverse_;
  bool square_ = false;
};

/// A polytope of R^1 or R^2 with its vertices (counter-clockwise in R^2), irredundant.
struct SmallPolytope {
  HPolytope polytope;
  std::vector<Vector> vertices;
};

/// An interval [lo, hi] of R^1; Infeasible if it is empty or a point (the iteration of
/// Alg. 2.2 has lost its interior).
SmallPolytope intervalPolytope(double lo, double hi) {
  if (!(hi > lo)) throw Error(ErrorCode::Infeasible, "alg2.2: the RCI iteration became empty or a point (no RCI set)");
  SmallPolytope out;
  out.polytope = HPolytope(Matrix{{1.0}, {-1.0}}, Vector{{hi, -lo}});
  out.vertices = {Vector::Constant(1, lo), Vector::Constant(1, hi)};
  return out;
}

/// A polygon from valid rows (possibly redundant) and points whose convex hull it is: a row
/// is a facet iff it is active at two points a positive distance apart; vertices are then
/// enumerated from the facets alone. Infeasible if the polygon has no interior.
SmallPolytope polygon(const Matrix& H, const Vector& h, const std::vector<Vector>& points) {
  std::vector<Index> kept;
  for (Index i = 0; i < H.rows(); ++i) {
    const double tol = 1e-9 * (1.0 + std::abs(h(i)));
    const Vector tangent{{-H(i, 1), H(i, 0)}};
    double lo = kInf;
    double hi = -kInf;
    for (const Vector& v : points) {
      if (std::abs(H.row(i).dot(v) - h(i)) > tol) continue;
      lo = std::min(lo, tangent.dot(v));
      hi = std::max(hi, tangent.dot(v));
    }
    if (!(hi - lo > tol)) continue;
    bool duplicate = false;
    for (Index j : kept)
      duplicate = duplicate || ((H.row(j) - H.row(i)).cwiseAbs().maxCoeff() <= 1e-12 && std::abs(h(j) - h(i)) <= tol);
    if (!duplicate) kept.push_back(i);
  }
  if (kept.size() < 3)
    throw Error(ErrorCode::Infeasible, "alg2.2: the RCI iteration became empty or lower-dimensional (no RCI set)");
  Matrix Hk(static_cast<Index>(kept.size()), 2);
  Vector hk(static_cast<Index>(kept.size()));
  for (size_t r = 0; r < kept.size(); ++r) {
    Hk.row(static_cast<Index>(r)) = H.row(kept[r]);
    hk(static_cast<Index>(r)) = h(kept[r]);
  }
  SmallPolytope out;
  out.polytope = HPolytope(Hk, hk);
  out.vertices = vertices(out.polytope);  // counter-clockwise
  if (out.vertices.size() < 3)
    throw Error(ErrorCode::Infeasible, "alg2.2: the RCI iteration became lower-dimensional (no RCI set)");
  return out;
}

/// Fourier–Motzkin elimination of the last variable of {(x, u) : A x + b u <= c}, x ∈ R^2,
/// u ∈ R: the rows with b = 0 and every combination of a row with b > 0 and one with b < 0.
/// The normals are combinations of the data rows (no normals from differences of computed
/// vertices, which are ill-conditioned for short edges).
SmallPolytope eliminateInput(const Matrix& lifted, const Vector& rhs) {
  std::vector<Index> zero, positive, negative;
  for (Index i = 0; i < lifted.rows(); ++i) {
    const double b = lifted(i, 2);
    const double scale = lifted.row(i).cwiseAbs().maxCoeff();
    if (std::abs(b) <= 1e-14 * scale) {
      zero.push_back(i);
    } else {
      (b > 0.0 ? positive : negative).push_back(i);
    }
  }
  const Index rows = static_cast<Index>(zero.size() + positive.size() * negative.size());
  Matrix H(rows, 2);
  Vector h(rows);
  Index r = 0;
  for (Index i : zero) {
    H.row(r) = lifted.row(i).head(2);
    h(r++) = rhs(i);
  }
  for (Index p : positive) {
    for (Index n : negative) {
      const double wp = -lifted(n, 2);
      const double wn = lifted(p, 2);
      H.row(r) = wp * lifted.row(p).head(2) + wn * lifted.row(n).head(2);
      h(r++) = wp * rhs(p) + wn * rhs(n);
    }
  }
  for (Index i = 0; i < rows; ++i) {  // unit normals; rows 0 <= h carry no constraint
    const double norm = H.row(i).norm();
    if (norm > 0.0) {
      H.row(i) /= norm;
      h(i) /= norm;
    }
  }
  std::vector<Index> informative;
  for (Index i = 0; i < rows; ++i)
    if (H.row(i).norm() > 0.0) informative.push_back(i);
    else if (h(i) < 0.0) throw Error(ErrorCode::Infeasible, "alg2.2: the RCI iteration became empty (no RCI set)");
  Matrix Hi(static_cast<Index>(informative.size()), 2);
  Vector hi(static_cast<Index>(informative.size()));
  for (size_t j = 0; j < informative.size(); ++j) {
    Hi.row(static_cast<Index>(j)) = H.row(informative[j]);
    hi(static_cast<Index>(j)) = h(informative[j]);
  }
  std::vector<Vector> projected;
  for (const Vector& v : vertices(HPolytope(lifted, rhs))) projected.push_back(v.head(2));
  if (projected.empty()) throw Error(ErrorCode::Infeasible, "alg2.2: the RCI iteration became empty (no RCI set)");
  return polygon(Hi, hi, projected);
}

/// H c_W + |H G_W| 1: support of W in every row of H.
Vector supportRows(const Matrix& H, const Zonotope& w) {
  return H * w.center() + (H * w.generators()).cwiseAbs().rowwise().sum();
}

/// Line 4: X ∩ {x : ∃u ∈ U, {A x + B u} ⊕ W_D ⊕ ε[-1, 1] ⊆ S}, as the projection onto x of
/// the lifted polytope in (x, u) (vertices of a polytope of dimension n_x + n_u <= 3).
SmallPolytope precursor(const SmallPolytope& S, const SafeSetProblem& problem, const Zonotope& wd, double epsilon) {
  const SampledModel& model = problem.model;
  const HPolytope& X = problem.state_constraints;
  const HPolytope& U = problem.input_constraints;
  const Index nx = model.nx();
  const Index nu = model.nu();
  const Matrix& Hs = S.polytope.H();
  const Vector tightened = S.polytope.h() - supportRows(Hs, wd) - epsilon * Hs.cwiseAbs().rowwise().sum();
  const Index rows = X.numHalfspaces() + U.numHalfspaces() + Hs.rows();
  Matrix H = Matrix::Zero(rows, nx + nu);
  Vector h(rows);
  H.topLeftCorner(X.numHalfspaces(), nx) = X.H();
  H.block(X.numHalfspaces(), nx, U.numHalfspaces(), nu) = U.H();
  H.bottomLeftCorner(Hs.rows(), nx) = Hs * model.A_D;
  H.bottomRightCorner(Hs.rows(), nu) = Hs * model.B_D;
  h << X.h(), U.h(), tightened;
  if (nx == 2) return eliminateInput(H, h);  // n_u = 1
  // n_x = 1: the projection of the lifted polytope is [min x, max x] over its vertices.
  double lo = kInf;
  double hi = -kInf;
  for (const Vector& v : vertices(HPolytope(H, h))) {
    lo = std::min(lo, v(0));
    hi = std::max(hi, v(0));
  }
  return intervalPolytope(lo, hi);
}

/// Line 5: previous ⊆ next ⊕ ε[-1, 1], exactly: the facets of a polygon ⊕ box are those of
/// both (supports added), so the test is H v <= h + ε |H| 1 and the axis bounds of next's
/// vertices widened by ε, for every vertex v of `previous` (enough by convexity).
bool converged(const SmallPolytope& previous, const SmallPolytope& next, double epsilon, Index n) {
  const Matrix& H = next.polytope.H();
  const Vector bound = next.polytope.h() + epsilon * H.cwiseAbs().rowwise().sum();
  Vector lower = next.vertices.front();
  Vector upper = next.vertices.front();
  for (const Vector& v : next.vertices) {
    lower = lower.cwiseMin(v);
    upper = upper.cwiseMax(v);
  }
  for (const Vector& v : previous.vertices) {
    if (((H * v - bound).array() > 0.0).any()) return false;
    for (Index j = 0; j < n; ++j)
      if (v(j) > upper(j) + epsilon || v(j) < lower(j) - epsilon) return false;
  }
  return true;
}

/// RCI condition at a vertex v of S: an LP for u ∈ U with H_S (A v + B u) <= h_S - h_W; the
/// answer is re-checked on the data (violation <= 1e-9 (1 + |rhs|)).
bool vertexIsControllable(const SmallPolytope& S, const SafeSetProblem& problem, const Zonotope& wd,
                          const Vector& v) {
  const SampledModel& model = problem.model;
  const HPolytope& U = problem.input_constraints;
  const Index nu = model.nu();
  const Matrix& Hs = S.polytope.H();
  Matrix M(U.numHalfspaces() + Hs.rows(), nu);
  M << U.H(), Hs * model.B_D;
  Vector rhs(M.rows());
  rhs << U.h(), S.polytope.h() - supportRows(Hs, wd) - Hs * model.A_D * v;
  LinearProgram lp;
  const VariableBlock u = lp.addVariables(nu);
  std::vector<Index> vars;
  for (Index j = 0; j < nu; ++j) vars.push_back(u.start + j);
  lp.addDenseRows(M, vars, Vector::Constant(M.rows(), -kInf), rhs);
  const LpSolution sol = solveLp(lp);
  if (!sol.info.optimal()) return false;
  const Vector violation = M * sol.x.segment(u.start, nu) - rhs;
  return (violation.array() <= 1e-9 * (1.0 + rhs.cwiseAbs().array())).all();
}

double measure(const SmallPolytope& S, Index n) {
  if (n == 1) return S.vertices[1](0) - S.vertices[0](0);
  double area = 0.0;  // shoelace
  for (size_t j = 0; j < S.vertices.size(); ++j) {
    const Vector& a = S.vertices[j];
    const Vector& b = S.vertices[(j + 1) % S.vertices.size()];
    area += a(0) * b(1) - a(1) * b(0);
  }
  return 0.5 * std::abs(area);
}

}  // namespace

RpiOuterBound rpiOuterBound(const Matrix& dynamics, const Zonotope& disturbance, const RpiBoundOptions& options) {
  const Index nx = dynamics.rows();
  require(dynamics.rows() == dynamics.cols() && nx > 0, "alg2.1: the dynamics matrix must be square, non-empty");
  require(disturbance.dim() == nx, "alg2.1: the disturbance set has dimension " + std::to_string(disturbance.dim()) +
                                       ", the dynamics matrix " + std::to_string(nx));
  requireFinite(dynamics, "alg2.1: dynamics matrix");
  require(std::isfinite(options.epsilon) && options.epsilon > 0.0, "alg2.1: epsilon must be finite and > 0");
  require(options.max_iterations >= 1, "alg2.1: max_iterations must be >= 1");
  const double rho = spectralRadius(dynamics);
  require(rho < 1.0, "alg2.1: the dynamics matrix is not Schur, its spectral radius is " + std::to_string(rho));
  const Matrix w = centredDisturbanceGenerators(disturbance);
  require(w.cols() > 0 && Eigen::FullPivLU<Matrix>(w).rank() == nx,
          "alg2.1: the disturbance set must be full-dimensional (the origin in its interior) for line 7");
  const DisturbanceScaling scaling_of(w, options.containment);

  // Lines 1-10. `power` = A^{i-1} W's generators, S^{(i+1)} = ⊕_{j<i} A^j W.
  int i = 0;
  double alpha = kInf;
  double beta = 0.0;
  Matrix power = w;
  Matrix sum(nx, 0);
  while (options.epsilon / (options.epsilon + beta) < alpha) {
    if (i >= options.max_iterations)
      throw Error(ErrorCode::NotCertified, "alg2.1: alpha = " + std::to_string(alpha) + " still above eps/(eps + beta) = " +
                                               std::to_string(options.epsilon / (options.epsilon + beta)) +
                                               " after max_iterations = " + std::to_string(options.max_iterations));
    ++i;
    Matrix grown(nx, sum.cols() + power.cols());
    grown << sum, power;  // line 8: S^{(i+1)} = S^{(i)} ⊕ A^{i-1} W
    sum = std::move(grown);
    power = dynamics * power;  // A^i W
    alpha = scaling_of(power);    // line 7
    beta = sum.cwiseAbs().rowwise().sum().maxCoeff();  // line 9: S^{(i+1)} ⊆ β [-1, 1] (centre 0)
    if (i % 20 == 0) {
      std::ostringstream s;
      s << "alg2.1: i = " << i << ", alpha = " << alpha << ", beta = " << beta;
      reportProgress(options.progress, s.str());
    }
  }
  require(alpha < 1.0, "alg2.1: alpha >= 1");  // implied by the loop condition (eps/(eps+beta) <= 1)

  RpiOuterBound out;
  // Line 11 with the factor 1/(1-α) enlarged by 1e-9 (relative): with exactly 1/(1-α) the RPI
  // condition holds with equality, so a (2.15) check of it has a zero margin up to rounding
  // (-4e-14 was seen); any s >= 1/(1-α) keeps A S ⊕ W ⊆ S, a larger one with a positive margin.
  constexpr double kRpiInflation = 1.0 + 1e-9;
  out.scaling = kRpiInflation / (1.0 - alpha);
  out.set = Zonotope(Vector::Zero(nx), sum * out.scaling);  // line 11
  out.iterations = i;
  out.alpha = alpha;
  out.beta = beta;
  {
    std::ostringstream s;
    s << "alg2.1: converged after " << i << " iterations, alpha = " << alpha << ", " << sum.cols() << " generators";
    reportProgress(options.progress, s.str());
  }
  return out;
}

SafeSetResult rpiOuter(const SafeSetProblem& problem, const RpiOuterOptions& options) {
  const Stopwatch start;
  const SampledModel& model = problem.model;
  requireProblemShape(problem, "alg2.1", true);
  const Matrix closed_loop = model.A_D + model.B_D * problem.K;
  const double rho = spectralRadius(closed_loop);
  require(rho < 1.0, "alg2.1: K is not stabilizing, spectral radius of A_D + B_D K is " + std::to_string(rho));
  require(Eigen::FullPivLU<Matrix>(centredDisturbanceGenerators(model.W_D())).rank() == model.nx(),
          "alg2.1: W_D = Pi_x W~ must be full-dimensional (the origin in its interior) for line 7");
  const RpiOuterBound bound = rpiOuterBound(
      closed_loop, model.W_D(),
      {options.epsilon, options.max_iterations, options.certify.containment, options.progress});

  SafeSetResult result;
  result.method = "alg2.1";
  result.safe_set = bound.set;
  result.controller.kind = ControllerKind::StateFeedback;
  result.controller.K = problem.K;
  result.controller.after = AfterSequence::StateFeedback;
  result.disturbance_set = model.W_aug;
  result.return_step = 1;
  result.scaling = bound.scaling;
  result.cost = 0.0;
  result.values["iterations"] = bound.iterations;
  result.values["alpha"] = bound.alpha;
  result.values["beta"] = bound.beta;
  result.values["generators"] = static_cast<double>(bound.set.numGenerators());
  result.timing.model_seconds = start.seconds();

  detail::certifyTimed(problem, result, nullptr, options.certify);
  result.timing.total_seconds = start.seconds();
  if (!result.certificate.holds)
    throw Error(ErrorCode::NotCertified, "alg2.1: the certificate of S_RPI failed: " + result.certificate.summary);
  return result;
}

PolytopicRciResult rciInner(const SafeSetProblem& problem, const RciInnerOptions& options) {
  const Stopwatch start;
  const SampledModel& model = problem.model;
  const Index nx = model.nx();
  const Index nu = model.nu();
  require(nx + nu <= 3, "alg2.2: polytope operations are supported for n_x + n_u <= 3, got " +
                            std::to_string(nx + nu));
  requireProblemShape(problem, "alg2.2", false);
  require(std::isfinite(options.epsilon) && options.epsilon > 0.0, "alg2.2: epsilon must be finite and > 0");
  require(options.max_iterations >= 1, "alg2.2: max_iterations must be >= 1");
  require(!problem.input_constraints.isEmpty(), "alg2.2: U is empty");
  const Zonotope wd = model.W_D();

  // Line 2: S^{(1)} = X (vertices() throws InvalidInput if X is unbounded).
  SmallPolytope current;
  if (nx == 2) {
    const HPolytope& X = problem.state_constraints;
    current = polygon(X.normalized().H(), X.normalized().h(), vertices(X));
  } else {
    const Interval box = problem.state_constraints.boxEnclosure();
    current = intervalPolytope(box.lower()(0), box.upper()(0));
  }
  for (int i = 1; i <= options.max_iterations; ++i) {
    SmallPolytope next = precursor(current, problem, wd, options.epsilon);  // line 4
    if (i % 20 == 0) {
      std::ostringstream s;
      s << "alg2.2: i = " << i << ", " << next.polytope.numHalfspaces() << " half-spaces";
      reportProgress(options.progress, s.str());
    }
    if (converged(current, next, options.epsilon, nx)) {  // line 5
      PolytopicRciResult result;
      result.iterations = i;
      result.volume = measure(next, nx);
      result.certified = true;
      for (const Vector& v : next.vertices)
        result.certified = result.certified && vertexIsControllable(next, problem, wd, v);
      result.safe_set = std::move(next.polytope);
      result.seconds = start.seconds();
      return result;
    }
    current = std::move(next);
  }
  throw Error(ErrorCode::NotCertified, "alg2.2: no convergence within max_iterations = " +
                                           std::to_string(options.max_iterations) + "; raise it or epsilon");
}

}  // namespace safeset
