#include "safeset/sets/vertices.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"

namespace safeset {
namespace {

/// C(m, k), saturated just above kMaxEnumeratedSubsets.
long long binomialSaturated(Index m, Index k) {
  if (k < 0 || k > m) return 0;
  long long result = 1;
  for (Index i = 1; i <= k; ++i) {
    result = result * (m - k + i) / i;  // exact: each prefix is itself a binomial coefficient
    if (result > kMaxEnumeratedSubsets) return kMaxEnumeratedSubsets + 1;
  }
  return result;
}

/// Calls f(indices) for every k-subset of {0, ..., m-1} in lexicographic order.
template <typename F>
void forEachSubset(Index m, Index k, F&& f) {
  if (k > m) return;
  std::vector<Index> idx(static_cast<size_t>(k));
  std::iota(idx.begin(), idx.end(), Index{0});
  while (true) {
    f(idx);
    Index i = k - 1;
    while (i >= 0 && idx[static_cast<size_t>(i)] == m - k + i) --i;
    if (i < 0) return;
    ++idx[static_cast<size_t>(i)];
    for (Index j = i + 1; j < k; ++j)
      idx[static_cast<size_t>(j)] = idx[static_cast<size_t>(j - 1)] + 1;
  }
}

/// Removes points closer than tol (max norm) to an earlier kept point. Sorting by the first
/// coordinate bounds the comparisons to a window of width tol.
std::vector<Vector> dedupe(std::vector<Vector> points, double tol) {
  std::sort(points.begin(), points.end(),
            [](const Vector& a, const Vector& b) { return a(0) < b(0); });
  std::vector<Vector> kept;
  for (const Vector& p : points) {
    bool duplicate = false;
    for (auto it = kept.rbegin(); it != kept.rend() && (*it)(0) >= p(0) - tol; ++it) {
      if ((*it - p).cwiseAbs().maxCoeff() <= tol) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) kept.push_back(p);
  }
  return kept;
}

/// Generalized cross product of the n-1 columns of a (n × (n-1)): the vector orthogonal to
/// them with entries (-1)^i det(a without row i).
Vector generalizedCross(const Matrix& a) {
  const Index n = a.rows();
  Vector normal(n);
  Matrix minor(n - 1, n - 1);
  for (Index i = 0; i < n; ++i) {
    minor.topRows(i) = a.topRows(i);
    minor.bottomRows(n - 1 - i) = a.bottomRows(n - 1 - i);
    const double det = n == 1 ? 1.0 : minor.determinant();
    normal(i) = (i % 2 == 0 ? 1.0 : -1.0) * det;
  }
  return normal;
}

double scaleOf(const Zonotope& z) {
  double s = z.center().size() == 0 ? 0.0 : z.center().cwiseAbs().maxCoeff();
  if (z.numGenerators() > 0) s = std::max(s, z.generators().cwiseAbs().maxCoeff());
  return s;
}

void sortCounterClockwise(std::vector<Vector>& points) {
  if (points.size() < 2) return;
  Vector centroid = Vector::Zero(2);
  for (const Vector& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  std::sort(points.begin(), points.end(), [&](const Vector& a, const Vector& b) {
    return std::atan2(a(1) - centroid(1), a(0) - centroid(0)) <
           std::atan2(b(1) - centroid(1), b(0) - centroid(0));
  });
}

/// Candidate vertices of {H s <= h}: feasible intersections of n rows (no boundedness check).
std::vector<Vector> polytopeVertexCandidates(const HPolytope& p) {
  const HPolytope unit = p.normalized();
  const Index n = unit.dim();
  const Index m = unit.numHalfspaces();
  require(binomialSaturated(m, n) <= kMaxEnumeratedSubsets,
          "polytope vertices: C(" + std::to_string(m) + ", " + std::to_string(n) +
              ") row subsets exceed the limit of " + std::to_string(kMaxEnumeratedSubsets));
  const double scale = 1.0 + (m == 0 ? 0.0 : unit.h().cwiseAbs().maxCoeff());
  const double feasTol = 1e-9 * scale;
  std::vector<Vector> found;
  Matrix a(n, n);
  Vector b(n);
  forEachSubset(m, n, [&](const std::vector<Index>& rows) {
    for (Index i = 0; i < n; ++i) {
      a.row(i) = unit.H().row(rows[static_cast<size_t>(i)]);
      b(i) = unit.h()(rows[static_cast<size_t>(i)]);
    }
    Eigen::FullPivLU<Matrix> lu(a);
    lu.setThreshold(1e-10);
    if (!lu.isInvertible()) return;
    const Vector v = lu.solve(b);
    if (((unit.H() * v - unit.h()).array() <= feasTol).all()) found.push_back(v);
  });
  return dedupe(std::move(found), 1e-8 * scale);
}

}  // namespace

std::vector<Vector> vertices2d(const Zonotope& z) {
  require(z.dim() == 2, "vertices2d: zonotope has dimension " + std::to_string(z.dim()) +
                            ", expected 2");
  // Flip every generator into the upper half plane (angle in [0, π)).
  std::vector<Vector> gens;
  for (Index j = 0; j < z.numGenerators(); ++j) {
    Vector g = z.generators().col(j);
    if (g.cwiseAbs().maxCoeff() == 0.0) continue;
    if (g(1) < 0.0 || (g(1) == 0.0 && g(0) < 0.0)) g = -g;
    gens.push_back(std::move(g));
  }
  if (gens.empty()) return {z.center()};
  std::sort(gens.begin(), gens.end(), [](const Vector& a, const Vector& b) {
    return std::atan2(a(1), a(0)) < std::atan2(b(1), b(0));
  });
  // Merge parallel generators: they lie on one edge and would create collinear "vertices".
  const auto cross = [](const Vector& a, const Vector& b) { return a(0) * b(1) - a(1) * b(0); };
  const auto parallel = [&](const Vector& a, const Vector& b) {
    return std::abs(cross(a, b)) <= 1e-12 * a.norm() * b.norm();
  };
  std::vector<Vector> merged;
  for (const Vector& g : gens) {
    if (!merged.empty() && parallel(merged.back(), g))
      merged.back() += g;
    else
      merged.push_back(g);
  }
  // Angles near 0 and near π are parallel too (opposite orientation).
  if (merged.size() > 1 && parallel(merged.front(), merged.back())) {
    merged.front() -= merged.back();
    merged.pop_back();
  }

  Vector v = z.center();
  for (const Vector& g : merged) v -= g;
  std::vector<Vector> out;
  out.reserve(2 * merged.size());
  for (const Vector& g : merged) {  // lower chain, edge angles increasing in [0, π)
    out.push_back(v);
    v += 2.0 * g;
  }
  for (const Vector& g : merged) {  // upper chain, edge angles in [π, 2π)
    out.push_back(v);
    v -= 2.0 * g;
  }
  return out;
}

HPolytope toHPolytope(const Zonotope& zIn) {
  const Index n = zIn.dim();
  require(n >= 1, "toHPolytope: zonotope has dimension 0");
  const double scale = scaleOf(zIn);
  const Zonotope z = zIn.withoutZeroGenerators(1e-14 * scale);
  const Index m = z.numGenerators();
  const Matrix& g = z.generators();
  bool fullDimensional = m >= n;
  if (fullDimensional) {
    const Eigen::JacobiSVD<Matrix> svd(g);
    const Vector& sv = svd.singularValues();
    fullDimensional = sv(0) > 0.0 && sv(n - 1) > 1e-10 * sv(0);
  }
  require(fullDimensional,
          "toHPolytope: the zonotope is lower-dimensional (generators do not span R^n)");
  require(binomialSaturated(m, n - 1) <= kMaxEnumeratedSubsets,
          "toHPolytope: C(" + std::to_string(m) + ", " + std::to_string(n - 1) +
              ") generator subsets exceed the limit of " + std::to_string(kMaxEnumeratedSubsets));

  std::vector<Vector> normals;
  Matrix sub(n, n - 1);
  forEachSubset(m, n - 1, [&](const std::vector<Index>& cols) {
    double product = 1.0;
    for (Index k = 0; k < n - 1; ++k) {
      sub.col(k) = g.col(cols[static_cast<size_t>(k)]);
      product *= sub.col(k).norm();
    }
    const Vector normal = generalizedCross(sub);
    const double norm = normal.norm();
    if (norm <= 1e-10 * product) return;  // dependent subset: no facet
    normals.push_back(normal / norm);
    normals.push_back(-normal / norm);
  });
  normals = dedupe(std::move(normals), 1e-9);
  Matrix H(static_cast<Index>(normals.size()), n);
  Vector h(H.rows());
  for (Index i = 0; i < H.rows(); ++i) {
    H.row(i) = normals[static_cast<size_t>(i)].transpose();
    h(i) = z.support(normals[static_cast<size_t>(i)]);
  }
  return HPolytope(std::move(H), std::move(h));
}

std::vector<Vector> vertices(const Zonotope& z) {
  if (z.dim() == 2) return vertices2d(z);
  require(z.dim() == 3, "zonotope vertices: dimension " + std::to_string(z.dim()) +
                            " is not supported (only 2 and 3)");
  const double scale = scaleOf(z);
  const HPolytope p = toHPolytope(z);
  const Matrix& g = z.generators();
  std::vector<Vector> found;
  for (Index f = 0; f < p.numHalfspaces(); ++f) {
    // The facet with normal d is <c + Σ_{g·d != 0} sign(g·d) g, G_S>, S = {g ⊥ d}: a 2-D
    // zonotope in the plane ⊥ d, whose vertices are vertices of Z.
    const Vector d = p.H().row(f).transpose();
    Vector base = z.center();
    std::vector<Index> inPlane;
    for (Index k = 0; k < g.cols(); ++k) {
      const double proj = g.col(k).dot(d);
      if (std::abs(proj) <= 1e-10 * g.col(k).norm())
        inPlane.push_back(k);
      else
        base += (proj > 0.0 ? 1.0 : -1.0) * g.col(k);
    }
    // Orthonormal basis (u, w) of the plane ⊥ d.
    Index smallest = 0;
    d.cwiseAbs().minCoeff(&smallest);
    Vector u = Vector::Unit(3, smallest) - d(smallest) * d;
    u.normalize();
    Vector w(3);
    w << d(1) * u(2) - d(2) * u(1), d(2) * u(0) - d(0) * u(2), d(0) * u(1) - d(1) * u(0);
    Matrix basis(3, 2);
    basis << u, w;
    Matrix facetGens(2, static_cast<Index>(inPlane.size()));
    for (Index k = 0; k < facetGens.cols(); ++k)
      facetGens.col(k) = basis.transpose() * g.col(inPlane[static_cast<size_t>(k)]);
    for (const Vector& v2 : vertices2d(Zonotope(Vector::Zero(2), facetGens)))
      found.push_back(base + basis * v2);
  }
  return dedupe(std::move(found), 1e-8 * (1.0 + scale));
}

std::vector<Vector> vertices(const HPolytope& p) {
  require(p.dim() >= 1 && p.dim() <= 3, "polytope vertices: dimension " +
                                            std::to_string(p.dim()) +
                                            " is not supported (only 1, 2 and 3)");
  std::vector<Vector> found = polytopeVertexCandidates(p);
  if (found.empty()) {
    if (p.isEmpty()) return {};
    throw Error(ErrorCode::InvalidInput, "polytope vertices: the polytope is unbounded");
  }
  require(p.hasBoundedRecessionCone(), "polytope vertices: the polytope is unbounded");
  if (p.dim() == 2) sortCounterClockwise(found);
  return found;
}

}  // namespace safeset
