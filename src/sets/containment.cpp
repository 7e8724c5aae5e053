#include "safeset/sets/containment.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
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
  /// [Γ γ], gen(outer) × (gen(inner) + 1), from the LP's point: the optimum, or for a limit or
  /// numerical failure Clp's last point (a witness to repair). Empty without a point.
  Matrix gamma;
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
  // (2.15c) sums over every inner column: the linking rows of the block-angular layout (one
  // block per column of [Γ γ], coupled only here).
  const Index first_sum = lp.numRows();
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
  lp.markLinking(first_sum, m2);

  const LpSolution sol = solveLp(lp, options);
  CertificateSolution out;
  out.info = sol.info;
  const bool has_point = sol.x.size() == lp.numVariables() && sol.info.status != SolveStatus::Infeasible &&
                         sol.info.status != SolveStatus::Unbounded && sol.x.allFinite();
  if (!has_point) return out;
  out.gamma.resize(m2, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index k = 0; k < m2; ++k) out.gamma(k, j) = sol.x(p[j * m2 + k]) - sol.x(nn[j * m2 + k]);
  return out;
}

/// A witness [Γ γ] of (2.15) found without an LP (not yet checked).
struct ClosedFormWitness {
  Matrix gamma;
  Vector gamma_vector;
  /// The equality rows (2.15a,b) have no other solution, so the LP could not do better.
  bool unique = false;
};

/// Inner generators that are also columns of the outer set (reduce() keeps its largest
/// generators unchanged) map to those columns with weight 1; the other inner generators and
/// c2 - c1 are solved for in the remaining outer columns, which must have full column rank (a
/// parallelotope, the box part of a reduction, or such a set embedded in a higher-dimensional
/// space like the augmented W~ with zero input rows). Without matched columns that Γ is the
/// only candidate of the equality rows; with matched columns it is one witness among others.
/// nullopt if the remaining columns are rank deficient. The LP would have gen(outer) ·
/// gen(inner) columns (the return sets of recurrent sets have thousands of generators).
std::optional<ClosedFormWitness> structuredWitness(const Zonotope& inner, const Zonotope& outer) {
  const Matrix& g1 = inner.generators();
  const Matrix& g2 = outer.generators();
  const Index m1 = g1.cols(), m2 = g2.cols();
  std::vector<Index> matched_to(static_cast<size_t>(m1), -1);
  std::vector<bool> used(static_cast<size_t>(m2), false);
  for (Index j = 0; j < m1; ++j)
    for (Index k = 0; k < m2; ++k)
      if (!used[static_cast<size_t>(k)] && g2.col(k) == g1.col(j)) {
        matched_to[static_cast<size_t>(j)] = k;
        used[static_cast<size_t>(k)] = true;
        break;
      }
  std::vector<Index> rest, unmatched;
  for (Index k = 0; k < m2; ++k)
    if (!used[static_cast<size_t>(k)]) rest.push_back(k);
  for (Index j = 0; j < m1; ++j)
    if (matched_to[static_cast<size_t>(j)] < 0) unmatched.push_back(j);
  const Index r = static_cast<Index>(rest.size());
  if (r > g2.rows()) return std::nullopt;
  Matrix rest_generators(g2.rows(), r);
  for (Index i = 0; i < r; ++i) rest_generators.col(i) = g2.col(rest[static_cast<size_t>(i)]);
  Matrix rhs(g2.rows(), static_cast<Index>(unmatched.size()) + 1);
  for (size_t i = 0; i < unmatched.size(); ++i) rhs.col(static_cast<Index>(i)) = g1.col(unmatched[i]);
  rhs.col(rhs.cols() - 1) = outer.center() - inner.center();
  Matrix solved = Matrix::Zero(r, rhs.cols());
  if (r > 0) {
    Eigen::JacobiSVD<Matrix> svd(rest_generators);
    svd.setThreshold(1e-10);  // rank: singular values above 1e-10 times the largest
    if (svd.rank() < r) return std::nullopt;
    solved = r == g2.rows() ? Matrix(Eigen::PartialPivLU<Matrix>(rest_generators).solve(rhs))
                            : Matrix(Eigen::ColPivHouseholderQR<Matrix>(rest_generators).solve(rhs));
  }
  ClosedFormWitness w;
  w.gamma = Matrix::Zero(m2, m1);
  w.gamma_vector = Vector::Zero(m2);
  for (Index j = 0; j < m1; ++j)
    if (matched_to[static_cast<size_t>(j)] >= 0) w.gamma(matched_to[static_cast<size_t>(j)], j) = 1.0;
  for (Index i = 0; i < r; ++i) {
    for (size_t u = 0; u < unmatched.size(); ++u)
      w.gamma(rest[static_cast<size_t>(i)], unmatched[u]) = solved(i, static_cast<Index>(u));
    w.gamma_vector(rest[static_cast<size_t>(i)]) = solved(i, solved.cols() - 1);
  }
  w.unique = unmatched.size() == static_cast<size_t>(m1);
  return w;
}

/// The least-norm solution [Γ γ] = G2⁺ [G1, c2 - c1] of the equality rows; nullopt unless G2
/// has (numerically) full row rank, apart from zero rows.
std::optional<ClosedFormWitness> leastNormWitness(const Zonotope& inner, const Zonotope& outer) {
  const Matrix& g2 = outer.generators();
  const Index nonzero_rows = (g2.cwiseAbs().rowwise().maxCoeff().array() > 0.0).count();
  if (nonzero_rows == 0) return std::nullopt;
  const Eigen::JacobiSVD<Matrix> svd(g2, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (svd.rank() < nonzero_rows) return std::nullopt;
  Matrix rhs(g2.rows(), inner.numGenerators() + 1);
  rhs << inner.generators(), outer.center() - inner.center();
  const Matrix solution = svd.solve(rhs);
  ClosedFormWitness w;
  w.gamma = solution.leftCols(inner.numGenerators());
  w.gamma_vector = solution.col(inner.numGenerators());
  return w;
}

/// Inner generators that are multiples α g2_k of an outer column up to a relative residual of
/// 1e-6 map to that column with weight α, the others start at 0: the repair of
/// verifyContainmentWitness then solves them (and the centre) by least norm. This is the
/// return set of a program that equates the reached generators with scaled copies of the
/// initial ones ((3.15e) with its backoff, generators reached by a shift), where the LP would
/// certify only to its own accuracy, about the backoff. nullopt if no column matches.
std::optional<ClosedFormWitness> parallelWitness(const Zonotope& inner, const Zonotope& outer) {
  constexpr double kParallel = 1e-12;  // 1 - cos² of a match: relative residual 1e-6
  const Matrix& g1 = inner.generators();
  const Matrix& g2 = outer.generators();
  const Vector norms2 = g2.colwise().squaredNorm().transpose();
  const Matrix products = g2.transpose() * g1;  // g2_k^T g1_j
  ClosedFormWitness w;
  w.gamma = Matrix::Zero(g2.cols(), g1.cols());
  w.gamma_vector = Vector::Zero(g2.cols());
  // Among the matching outer columns the one with the smallest weight |α|, an unused one if
  // any: parallel copies among the outer generators then share the inner ones instead of
  // doubling a row sum.
  std::vector<bool> used(static_cast<size_t>(g2.cols()), false);
  bool any = false;
  for (Index j = 0; j < g1.cols(); ++j) {
    const double norm1 = g1.col(j).squaredNorm();
    if (!(norm1 > 0.0)) continue;
    Index best = -1;
    double best_weight = kInf;
    bool best_unused = false;
    for (Index k = 0; k < g2.cols(); ++k) {
      if (!(norms2(k) > 0.0)) continue;
      const double cos2 = products(k, j) * products(k, j) / (norms2(k) * norm1);
      if (!(cos2 >= 1.0 - kParallel)) continue;
      const double weight = std::abs(products(k, j)) / norms2(k);
      const bool unused = !used[static_cast<size_t>(k)];
      if ((unused && !best_unused) || (unused == best_unused && weight < best_weight)) {
        best = k;
        best_weight = weight;
        best_unused = unused;
      }
    }
    if (best < 0) continue;
    used[static_cast<size_t>(best)] = true;
    w.gamma(best, j) = products(best, j) / norms2(best);
    any = true;
  }
  if (!any) return std::nullopt;
  return w;
}

/// (2.15) by the LP for the inner set with all but its `keep` largest generators replaced by
/// their interval hull diag(b), b = Σ |g_j| (the (2.7) box, which contains them): a witness
/// [Γ_big Γ_box γ] of that larger set gives one of the inner set, Γ_j = Γ_box diag(b)^{-1} g_j
/// for a boxed g_j, whose row sums are no larger (Σ_j |g_j| / b = 1 in every dimension). The LP
/// has keep + n instead of gen(inner) column blocks: the return sets of recurrent sets have
/// thousands of small disturbance generators. Generators are ranked by what boxing them costs,
/// ||g||_1 - ||g||_∞ (Girard's criterion). nullopt if nothing would be boxed or the LP returns no
/// point; `info` receives the LP's diagnostics.
std::optional<ClosedFormWitness> boxedLpWitness(const Zonotope& inner, const Zonotope& outer, Index keep,
                                               const LpOptions& options, SolveInfo& info) {
  const Matrix& g1 = inner.generators();
  const Index n = g1.rows(), m1 = g1.cols(), m2 = outer.numGenerators();
  if (keep >= m1) return std::nullopt;
  std::vector<Index> order(static_cast<size_t>(m1));
  for (Index j = 0; j < m1; ++j) order[static_cast<size_t>(j)] = j;
  const Vector cost = (g1.cwiseAbs().colwise().sum() - g1.cwiseAbs().colwise().maxCoeff()).transpose();
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return cost(a) > cost(b); });
  Vector box = Vector::Zero(n);
  for (size_t r = static_cast<size_t>(keep); r < order.size(); ++r) box += g1.col(order[r]).cwiseAbs();
  std::vector<Index> box_rows;
  for (Index i = 0; i < n; ++i)
    if (box(i) > 0.0) box_rows.push_back(i);
  const Index nb = static_cast<Index>(box_rows.size());
  Matrix reduced = Matrix::Zero(n, keep + nb);
  for (Index r = 0; r < keep; ++r) reduced.col(r) = g1.col(order[static_cast<size_t>(r)]);
  for (Index i = 0; i < nb; ++i) reduced(box_rows[static_cast<size_t>(i)], keep + i) = box(box_rows[static_cast<size_t>(i)]);
  const std::vector<bool> scaled(static_cast<size_t>(m2), true);
  const CertificateSolution cert =
      solveCertificateLp(reduced, outer.center() - inner.center(), outer.generators(), scaled, options);
  info = cert.info;
  if (cert.gamma.size() == 0) return std::nullopt;
  ClosedFormWitness w;
  w.gamma = Matrix(m2, m1);
  for (Index r = 0; r < keep; ++r) w.gamma.col(order[static_cast<size_t>(r)]) = cert.gamma.col(r);
  Matrix per_unit = Matrix::Zero(m2, n);  // Γ_box diag(b)^{-1}, by dimension
  for (Index i = 0; i < nb; ++i) {
    const Index row = box_rows[static_cast<size_t>(i)];
    per_unit.col(row) = cert.gamma.col(keep + i) / box(row);
  }
  for (size_t r = static_cast<size_t>(keep); r < order.size(); ++r) w.gamma.col(order[r]) = per_unit * g1.col(order[r]);
  w.gamma_vector = cert.gamma.col(keep + nb);
  return w;
}

/// σ_min <= ratio σ_max for the nonzero rows of G2 (or fewer generators than such rows).
bool flatGenerators(const Matrix& g2, double ratio) {
  std::vector<Index> rows;
  for (Index i = 0; i < g2.rows(); ++i)
    if (g2.cols() > 0 && g2.row(i).cwiseAbs().maxCoeff() > 0.0) rows.push_back(i);
  const Index nonzero = static_cast<Index>(rows.size());
  if (nonzero == 0) return false;
  if (g2.cols() < nonzero) return true;
  Matrix g(nonzero, g2.cols());
  for (Index r = 0; r < nonzero; ++r) g.row(r) = g2.row(rows[static_cast<size_t>(r)]);
  Eigen::JacobiSVD<Matrix> svd(g);
  svd.setThreshold(ratio);  // rank: singular values above ratio times the largest
  return svd.rank() < nonzero;
}

std::string shortNumber(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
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
  const Index m1 = g1.cols();
  if (g2.cols() == 0) {
    // A point outer set: (2.15) holds iff inner is that same point, exactly.
    ZonotopeContainment result = verifyContainmentWitness(inner, outer, Matrix::Zero(0, m1), Vector::Zero(0));
    result.info.status = result.contained ? SolveStatus::Optimal : SolveStatus::Infeasible;
    result.info.solver = "none";
    return result;
  }

  // A flat outer set — thinner than tol relative to its extent in some direction (σ_min <=
  // tol σ_max of G2 without its zero rows), e.g. one that spans 1e-17 where the dynamics keep
  // a subspace invariant — cannot be resolved by the data: the inner set's own rounding pokes
  // out of it, so verifyContainmentWitness rejects (or cannot bound) what the geometry means
  // to contain. There, and only there, a witness as given (not repaired: the repair of a flat
  // set blows up) with residuals <= tol (1 + data scale) and row sums <= 1 is accepted, with
  // within_tolerance set.
  std::optional<bool> flat;  // decided on the first witness that fails the rigorous check
  const double acceptance = options.tol * (1.0 + std::max({maxAbs(g1), maxAbs(g2), maxAbs(inner.center()),
                                                           maxAbs(outer.center())}));
  const auto verify = [&](const Matrix& gamma, const Vector& gamma_vector) {
    ZonotopeContainment c = verifyContainmentWitness(inner, outer, gamma, gamma_vector);
    if (c.contained || c.scaling == kInf) return c;  // +inf: no witness exists (zero rows)
    if (!flat) flat = options.tol > 0.0 && flatGenerators(g2, options.tol);
    if (!*flat) return c;
    const double generator_residual = maxAbs(Matrix(g1 - g2 * gamma));
    const double center_residual = maxAbs(Vector(outer.center() - inner.center() - g2 * gamma_vector));
    Matrix w(gamma.rows(), m1 + 1);
    w << gamma, gamma_vector;
    const double scaling = w.cwiseAbs().rowwise().sum().maxCoeff();
    if (!(generator_residual <= acceptance && center_residual <= acceptance && scaling <= 1.0)) return c;
    ZonotopeContainment accepted;
    accepted.contained = true;
    accepted.within_tolerance = true;
    accepted.scaling = scaling;
    accepted.gamma_matrix = gamma;
    accepted.gamma_vector = gamma_vector;
    accepted.generator_residual = generator_residual;
    accepted.center_residual = center_residual;
    accepted.info = c.info;
    return accepted;
  };
  const auto check = [&](const ClosedFormWitness& w, const char* solver) {
    ZonotopeContainment c = verify(w.gamma, w.gamma_vector);
    c.info.solver = solver;
    return c;
  };
  // Closed-form witnesses: the structured one decides alone when it is the only candidate;
  // any that certifies makes the LP unnecessary unless s* itself is wanted.
  std::optional<ZonotopeContainment> certified;
  if (const std::optional<ClosedFormWitness> w = structuredWitness(inner, outer)) {
    ZonotopeContainment c =
        check(*w, w->unique ? "closed form (full column rank)" : "closed form (matched generators)");
    if (w->unique || (c.contained && !options.minimize_scaling)) return c;
    if (c.contained) certified = std::move(c);
  }
  // The other closed-form witnesses, cheapest first, each tried once.
  using Candidate = std::optional<ClosedFormWitness> (*)(const Zonotope&, const Zonotope&);
  const std::vector<std::pair<Candidate, const char*>> candidates = {
      {parallelWitness, "closed form (parallel generators)"}, {leastNormWitness, "closed form (least norm)"}};
  size_t tried = 0;
  const auto nextCertified = [&]() -> std::optional<ZonotopeContainment> {
    for (; tried < candidates.size(); ++tried) {
      if (const std::optional<ClosedFormWitness> w = candidates[tried].first(inner, outer)) {
        ZonotopeContainment c = check(*w, candidates[tried].second);
        if (c.contained) {
          ++tried;
          return c;
        }
      }
    }
    return std::nullopt;
  };
  if (!options.minimize_scaling && !certified) {
    if (std::optional<ZonotopeContainment> c = nextCertified()) return *c;
    // Verdict only: the LP on the inner set with its small generators boxed, far smaller.
    SolveInfo boxed_info;
    const Index keep = 2 * g2.cols() + inner.dim();
    if (const std::optional<ClosedFormWitness> w = boxedLpWitness(inner, outer, keep, options.lp, boxed_info)) {
      ZonotopeContainment c = verify(w->gamma, w->gamma_vector);
      c.info = boxed_info;
      c.info.solver += " (inner generators beyond the " + std::to_string(keep) + " largest boxed)";
      if (c.contained) return c;
    }
  }
  // When the LP's witness does not certify, a closed-form one that does is the answer.
  const auto fallback = [&]() -> std::optional<ZonotopeContainment> {
    if (certified) return certified;
    return nextCertified();
  };

  const Vector offset = outer.center() - inner.center();
  const std::vector<bool> scaled(static_cast<size_t>(g2.cols()), true);
  const CertificateSolution cert = solveCertificateLp(g1, offset, g2, scaled, options.lp);
  if (cert.gamma.size() == 0) {
    if (std::optional<ZonotopeContainment> c = fallback()) return *c;
    if (cert.info.status != SolveStatus::Infeasible) throwSolverFailure("zonotope containment (2.15)", cert.info);
    ZonotopeContainment result;  // G1 or c2 - c1 not in the range of G2 (by the LP)
    result.info = cert.info;
    return result;
  }
  // Whatever the LP's status, its point is only an approximate witness: repaired and checked
  // rigorously (docs/numerics.md §9.6), not accepted on the LP's residual.
  ZonotopeContainment result = verify(cert.gamma.leftCols(m1), cert.gamma.col(m1));
  result.info = cert.info;
  if (result.contained) return result;
  // A flat outer set is accepted on a witness as given, and the structured method's witness is
  // interior (the centre of a degenerate optimal face), not exact in the flat directions; a
  // vertex witness (Clp) is tried before the verdict (docs/numerics.md §5.7).
  if (flat.value_or(false) && answeredByStructuredBarrier(cert.info) && options.lp.algorithm == LpAlgorithm::Automatic) {
    const CertificateSolution vertex = solveCertificateLp(g1, offset, g2, scaled, vertexSolutionOptions(options.lp));
    if (vertex.gamma.size() != 0) {
      ZonotopeContainment c = verify(vertex.gamma.leftCols(m1), vertex.gamma.col(m1));
      c.info = vertex.info;
      if (c.contained) return c;
    }
  }
  if (std::optional<ZonotopeContainment> c = fallback()) return *c;
  if (!cert.info.optimal()) {
    std::string what = "zonotope containment (2.15): LP ";
    what += toString(cert.info.status);
    if (!cert.info.message.empty()) {
      what += " (";
      what += cert.info.message;
      what += ")";
    }
    what += "; its last point, repaired, does not certify either (scaling bound ";
    what += shortNumber(result.scaling);
    what += ", correction bound ";
    what += shortNumber(result.correction_bound);
    what += ")";
    throw Error(ErrorCode::SolverFailure, what);
  }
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
  if (!cert.info.optimal()) throwSolverFailure("Hausdorff distance (2.8g)", cert.info);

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
