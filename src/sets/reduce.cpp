#include "safeset/sets/reduce.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"

namespace safeset {
namespace {

/// Indices of the generators sorted by decreasing `score`; ties keep the original order so the
/// result is deterministic.
std::vector<Index> byDecreasingScore(const Vector& score) {
  std::vector<Index> idx(static_cast<size_t>(score.size()));
  std::iota(idx.begin(), idx.end(), Index{0});
  std::stable_sort(idx.begin(), idx.end(), [&](Index a, Index b) { return score(a) > score(b); });
  return idx;
}

/// Columns of g listed in idx[first, last).
Matrix columns(const Matrix& g, const std::vector<Index>& idx, size_t first, size_t last) {
  Matrix out(g.rows(), static_cast<Index>(last - first));
  for (size_t k = first; k < last; ++k) out.col(static_cast<Index>(k - first)) = g.col(idx[k]);
  return out;
}

/// Generators of U · interval(U^T <0, G>) = U diag(|U^T G| 1), zero columns dropped.
Matrix orientedBox(const Matrix& u, const Vector& radius) {
  Index nonzero = 0;
  for (Index i = 0; i < radius.size(); ++i) nonzero += radius(i) > 0.0 ? 1 : 0;
  Matrix out(u.rows(), nonzero);
  Index col = 0;
  for (Index i = 0; i < radius.size(); ++i)
    if (radius(i) > 0.0) out.col(col++) = radius(i) * u.col(i);
  return out;
}

/// Principal axes of the generators (left singular vectors of [G, -G], i.e. eigenvectors of
/// G G^T), most significant first. Orthonormal, so U · interval(U^T Z) ⊇ Z.
Matrix principalAxes(const Matrix& g) {
  const Matrix gram = g * g.transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(gram);
  if (eig.info() != Eigen::Success) return Matrix::Identity(g.rows(), g.rows());
  return eig.eigenvectors().rowwise().reverse();
}

/// Keeps the `keep` generators with the highest score and boxes the rest in orientation U
/// (identity for the axis-aligned methods, principal axes of the rest for PCA).
Zonotope keepAndBox(const Zonotope& z, const Vector& score, Index keep, bool pca) {
  const Matrix& g = z.generators();
  const std::vector<Index> idx = byDecreasingScore(score);
  const size_t k = static_cast<size_t>(keep);
  const Matrix kept = columns(g, idx, 0, k);
  const Matrix rest = columns(g, idx, k, idx.size());
  const Matrix u = pca ? principalAxes(rest) : Matrix::Identity(z.dim(), z.dim());
  // (2.7) in the frame U; for U = I the product U^T G is skipped (it dominates for large n).
  // The sums are rounded outward by (1 + 4 (m + n) eps), which bounds the floating-point error of
  // U^T G and of summing m terms, so that Z_red ⊇ Z holds for the computed numbers too (a
  // certificate checks W~ in its reduction with (2.15), where a one-ulp deficit shows).
  const double outward =
      1.0 + 4.0 * static_cast<double>(rest.cols() + z.dim()) * std::numeric_limits<double>::epsilon();
  const Vector radius = outward * (pca ? Vector((u.transpose() * rest).cwiseAbs().rowwise().sum())
                                       : Vector(rest.cwiseAbs().rowwise().sum()));
  const Matrix boxed = orientedBox(u, radius);
  Matrix out(z.dim(), kept.cols() + boxed.cols());
  out << kept, boxed;
  return Zonotope(z.center(), std::move(out));
}

}  // namespace

const char* toString(ReductionMethod method) {
  switch (method) {
    case ReductionMethod::Girard: return "girard";
    case ReductionMethod::Pca: return "pca";
    case ReductionMethod::Combastel: return "combastel";
    case ReductionMethod::Box: return "box";
  }
  return "unknown";
}

ReductionMethod parseReductionMethod(std::string_view name) {
  for (ReductionMethod m : {ReductionMethod::Girard, ReductionMethod::Pca,
                            ReductionMethod::Combastel, ReductionMethod::Box})
    if (name == toString(m)) return m;
  throw Error(ErrorCode::InvalidInput, "reduction method '" + std::string(name) +
                                           "' is unknown (expected girard, pca, combastel or box)");
}

Zonotope reduce(const Zonotope& z, double order, ReductionMethod method) {
  require(std::isfinite(order) && order >= 1.0,
          "reduce: order must be a finite number >= 1, got " + std::to_string(order));
  const Index n = z.dim();
  const Index m = z.numGenerators();
  // floor(order · n) computed with a small slack so that e.g. order = 0.3 · 10 / 3 is not
  // rounded down by representation error.
  const Index maxGenerators =
      static_cast<Index>(std::floor(order * static_cast<double>(n) * (1.0 + 1e-12)));
  if (m <= maxGenerators) return z;
  // The boxed part always has n generators, so n · (order - 1) generators are kept unchanged.
  const Index keep = maxGenerators - n;
  const Matrix& g = z.generators();
  switch (method) {
    case ReductionMethod::Girard: {
      const Vector score =
          g.cwiseAbs().colwise().sum().transpose() - g.cwiseAbs().colwise().maxCoeff().transpose();
      return keepAndBox(z, score, keep, false);
    }
    case ReductionMethod::Pca: {
      // Generators to be boxed are picked by Girard's criterion (as in CORA), then boxed in their
      // own principal-component orientation.
      const Vector score =
          g.cwiseAbs().colwise().sum().transpose() - g.cwiseAbs().colwise().maxCoeff().transpose();
      return keepAndBox(z, score, keep, true);
    }
    case ReductionMethod::Combastel: {
      const Vector score = g.colwise().norm().transpose();
      return keepAndBox(z, score, keep, false);
    }
    case ReductionMethod::Box:
      return keepAndBox(z, Vector::Zero(m), 0, false);
  }
  throw Error(ErrorCode::Internal, "reduce: unhandled reduction method");
}

}  // namespace safeset
