// The rigorous check of (2.15) witnesses, verifyContainmentWitness and ContainmentWitnessChecker
// (docs/numerics.md §9.6).
//
// Rounding. Every bound below is an upper bound in real arithmetic of a quantity computed in
// floating point. Directed rounding (std::fesetround(FE_UPWARD)) is not used: GCC does not
// implement FENV_ACCESS and, without -frounding-math, may fold or move arithmetic across the
// mode switch, and Eigen's kernels are neither written nor tested for another mode. Instead the
// code stays in round-to-nearest and emulates upward rounding with error-free transformations
// (Knuth's TwoSum, TwoProduct by fma; Ogita, Rump, Oishi, "Accurate sum and dot product", SISC
// 2005): a sum or product is rounded up to the next float only if its exact error says the
// true value lies above. Where the arithmetic is exact (a matched generator times 1, a sum of
// zeros) the bound is exact too, so a witness with a row sum of exactly 1 still certifies.
// Only sums of error terms, which are O(u) already, use the a-priori bound γ_k = k u / (1 - k u)
// of Higham, "Accuracy and Stability of Numerical Algorithms", Ch. 3-4.
//
// The transformations need each product to be rounded on its own: a fused multiply-add formed
// by the compiler out of p = a * b; s + p would change p between its uses. Contraction is
// therefore switched off for this file.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "safeset/core/decompositions.hpp"
#include "safeset/core/error.hpp"
#include "safeset/sets/containment_witness.hpp"

namespace safeset {
namespace {

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2.0;  // u = 2^-53
/// TwoProduct by fma is exact unless the product's error underflows; below this magnitude the
/// product is treated as inexact with an absolute error of at most kTinyProductError
/// (u |a b| + 2^-1075 < 2^-1012 for |a b| < 2^-958).
const double kExactProductMin = std::ldexp(1.0, -958);
const double kTinyProductError = std::ldexp(1.0, -1000);
/// Singular values below this times the largest make the pseudo-inverse pointless; whether a
/// right inverse is usable is decided by the rigorous bound α, not by this threshold.
constexpr double kRankThreshold = 1e-13;
/// A right inverse Y is used if ||I - A Y||_∞ <= kMaxAlpha (it proves full row rank for any
/// value below 1; 1/2 keeps the factor 1 / (1 - α) of the bound at most 2).
constexpr double kMaxAlpha = 0.5;

double nextUp(double x) { return std::nextafter(x, kInf); }
double nextDown(double x) { return std::nextafter(x, -kInf); }

/// a + b = value + error exactly (Knuth's TwoSum; exact in round-to-nearest without overflow).
struct ExactSum {
  double value;
  double error;
};
ExactSum twoSum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}

/// Upper bounds of a + b, a b, a / b and a lower bound of a - b (operands >= 0, b > 0 for the
/// division); the result is the rounded-to-nearest value whenever that is already on the
/// correct side. Infinite operands give +inf (a valid upper bound).
double addUp(double a, double b) {
  const ExactSum s = twoSum(a, b);
  return s.error > 0.0 ? nextUp(s.value) : s.value;
}
double subDown(double a, double b) {
  const ExactSum s = twoSum(a, -b);
  return s.error < 0.0 ? nextDown(s.value) : s.value;
}
double mulUp(double a, double b) {
  if (a == 0.0 || b == 0.0) return 0.0;
  const double p = a * b;
  if (!std::isfinite(p)) return kInf;
  if (p < kExactProductMin) return nextUp(p);  // within half an ulp of a b, also when subnormal
  return std::fma(a, b, -p) > 0.0 ? nextUp(p) : p;
}
/// Upper bound of x 2^s (exact unless the result underflows).
double scaleUp(double x, int s) {
  const double y = std::ldexp(x, s);
  return std::ldexp(y, -s) == x ? y : nextUp(y);
}
double divUp(double a, double b) {
  if (a == 0.0) return 0.0;
  return nextUp(a / b);  // a / b lies within half an ulp of the rounded quotient
}

/// Upper bound of the exact sum of the nonnegative numbers whose floating-point sum (any order,
/// at most `terms` addends) is x: x / (1 - γ_{terms-1}) <= x (1 + 2 terms u) for terms u <= 1/4
/// (Higham (4.4)), and the product rounded up.
double inflateSum(double x, Index terms) {
  if (x == 0.0 || terms <= 1) return x;
  require(static_cast<double>(terms) * kUnitRoundoff <= 0.25, "witness check: too many terms");
  return nextUp(x * (1.0 + 2.0 * static_cast<double>(terms) * kUnitRoundoff));
}

/// max_k sum_j |M_kj| rounded upwards term by term (rows of a column-major matrix).
Vector rowAbsSumsUp(const Matrix& m) {
  Vector sums = Vector::Zero(m.rows());
  for (Index j = 0; j < m.cols(); ++j)
    for (Index k = 0; k < m.rows(); ++k) sums(k) = addUp(sums(k), std::abs(m(k, j)));
  return sums;
}

double maxOrZero(const Vector& v) { return v.size() == 0 ? 0.0 : v.maxCoeff(); }

/// R = plus - minus - G W (minus may be null) with error-free transformations: every product
/// g_ik w_kj = p + e and every partial sum s + (-p) = s' + q are split exactly, so
/// R = s + Σ (q - e) exactly (up to kTinyProductError per tiny product). `value` is the
/// compensated R (Dot2), `abs_upper` >= |R| entrywise in real arithmetic: |s| + Σ (|q| + |e|),
/// the last sum inflated by its own rounding error.
struct Residual {
  Matrix value;
  Matrix abs_upper;
};

Residual exactResidual(const Matrix& plus, const Matrix* minus, const Matrix& g, const Matrix& w) {
  const Index rows = g.rows();
  const Index cols = w.cols();
  Residual out{Matrix(rows, cols), Matrix(rows, cols)};
  Vector s(rows), comp(rows), err(rows), tiny(rows);
  for (Index j = 0; j < cols; ++j) {
    s = plus.col(j);
    comp.setZero();
    err.setZero();
    tiny.setZero();
    Index terms = 1;
    if (minus != nullptr) {
      ++terms;
      for (Index i = 0; i < rows; ++i) {
        const ExactSum t = twoSum(s(i), -(*minus)(i, j));
        s(i) = t.value;
        comp(i) += t.error;
        err(i) += std::abs(t.error);
      }
    }
    for (Index k = 0; k < g.cols(); ++k) {
      const double wk = w(k, j);
      if (wk == 0.0) continue;
      ++terms;
      for (Index i = 0; i < rows; ++i) {
        const double a = g(i, k);
        if (a == 0.0) continue;
        const double p = a * wk;
        double e = 0.0;  // a wk - p
        if (std::abs(p) >= kExactProductMin) {
          e = std::fma(a, wk, -p);
        } else {
          tiny(i) += 1.0;
        }
        const ExactSum t = twoSum(s(i), -p);
        s(i) = t.value;
        comp(i) += t.error - e;
        err(i) += std::abs(t.error) + std::abs(e);
      }
    }
    for (Index i = 0; i < rows; ++i) {
      out.value(i, j) = s(i) + comp(i);
      const double rest = addUp(inflateSum(err(i), 2 * terms), mulUp(tiny(i), kTinyProductError));
      out.abs_upper(i, j) = addUp(std::abs(s(i)), rest);
    }
  }
  return out;
}

/// Y ≈ A⁺ (A: rows × cols, rows <= cols) with rigorous α >= ||I - A Y||_∞ and
/// norm >= ||Y||_∞. valid iff α <= kMaxAlpha: then A Y is invertible, Y (A Y)^{-1} is an exact
/// right inverse of A and ||Y (A Y)^{-1}||_∞ <= norm / (1 - α).
struct RightInverse {
  bool valid = false;
  Matrix y;
  double alpha = kInf;
  double norm = kInf;
};

RightInverse rightInverse(const Matrix& a) {
  RightInverse out;
  if (a.rows() == 0 || a.cols() < a.rows()) return out;
  const Eigen::JacobiSVD<Matrix> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Vector& sigma = svd.singularValues();
  if (!(sigma(sigma.size() - 1) > kRankThreshold * sigma(0))) return out;
  out.y = svd.matrixV() * sigma.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  const Matrix identity = Matrix::Identity(a.rows(), a.rows());
  out.alpha = maxOrZero(rowAbsSumsUp(exactResidual(identity, nullptr, a, out.y).abs_upper));
  out.norm = maxOrZero(rowAbsSumsUp(out.y));
  out.valid = out.alpha <= kMaxAlpha;
  return out;
}

Matrix selectRows(const Matrix& m, const std::vector<Index>& rows) {
  Matrix out(static_cast<Index>(rows.size()), m.cols());
  for (size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Index>(r)) = m.row(rows[r]);
  return out;
}

Matrix selectCols(const Matrix& m, const std::vector<Index>& cols) {
  Matrix out(m.rows(), static_cast<Index>(cols.size()));
  for (size_t c = 0; c < cols.size(); ++c) out.col(static_cast<Index>(c)) = m.col(cols[c]);
  return out;
}

double maxAbsCols(const Matrix& m, Index first, Index count) {
  return m.rows() == 0 || count == 0 ? 0.0 : m.middleCols(first, count).cwiseAbs().maxCoeff();
}

}  // namespace

struct ContainmentWitnessChecker::Outer {
  Zonotope zonotope;
  std::vector<Index> dims;       ///< dimensions where G2 has a nonzero entry
  std::vector<bool> zero_dim;    ///< per dimension: G2's row is zero there
  Matrix g2_d;                   ///< G2 on dims
  Matrix g2_scaled;              ///< g2_d with its rows scaled by 2^shift (exact)
  std::vector<int> shift;
  RightInverse all_rows;         ///< of g2_scaled (every outer generator absorbs the correction)
};

ContainmentWitnessChecker::ContainmentWitnessChecker(const Zonotope& outer) {
  auto o = std::make_shared<Outer>();
  o->zonotope = outer;
  const Index n = outer.dim();
  const Index m2 = outer.numGenerators();
  const Matrix& g2 = outer.generators();
  // Dimensions where G2 vanishes: G2 W is exactly 0 there, so (2.15) holds only if the inner
  // set is exactly flat at c2 (the embedded W~ with zero input rows). They are dropped.
  o->zero_dim.assign(static_cast<size_t>(n), true);
  for (Index i = 0; i < n; ++i) {
    if (m2 > 0 && g2.row(i).cwiseAbs().maxCoeff() > 0.0) {
      o->dims.push_back(i);
      o->zero_dim[static_cast<size_t>(i)] = false;
    }
  }
  o->g2_d = selectRows(g2, o->dims);

  // Row equilibration by powers of two, exact: G2 X = R iff D G2 X = D R. It keeps the bound
  // from mixing the units of dimensions of very different extent (flat directions).
  const Index nd = static_cast<Index>(o->dims.size());
  o->shift.assign(static_cast<size_t>(nd), 0);
  o->g2_scaled = o->g2_d;
  for (Index i = 0; i < nd; ++i) {
    const int e = std::clamp(std::ilogb(o->g2_d.row(i).cwiseAbs().maxCoeff()), -1000, 1000);
    bool exact = true;
    for (Index k = 0; k < m2 && exact; ++k) {
      const double scaled = std::ldexp(o->g2_d(i, k), -e);
      exact = std::ldexp(scaled, e) == o->g2_d(i, k);
      o->g2_scaled(i, k) = scaled;
    }
    if (exact) {
      o->shift[static_cast<size_t>(i)] = -e;
    } else {
      o->g2_scaled.row(i) = o->g2_d.row(i);
    }
  }
  if (nd > 0) o->all_rows = rightInverse(o->g2_scaled);
  outer_ = std::move(o);
}

const Zonotope& ContainmentWitnessChecker::outer() const { return outer_->zonotope; }

ZonotopeContainment verifyContainmentWitness(const Zonotope& inner, const Zonotope& outer,
                                             const Matrix& gamma_matrix, const Vector& gamma_vector) {
  return ContainmentWitnessChecker(outer).verify(inner, gamma_matrix, gamma_vector);
}

ZonotopeContainment ContainmentWitnessChecker::verify(const Zonotope& inner, const Matrix& gamma_matrix,
                                                      const Vector& gamma_vector) const {
  const Outer& o = *outer_;
  const Zonotope& outer = o.zonotope;
  require(inner.dim() == outer.dim(), "witness check (2.15): dimensions " + std::to_string(inner.dim()) +
                                          " and " + std::to_string(outer.dim()) + " differ");
  const Index n = inner.dim();
  const Index m1 = inner.numGenerators();
  const Index m2 = outer.numGenerators();
  require(gamma_matrix.rows() == m2 && gamma_matrix.cols() == m1 && gamma_vector.size() == m2,
          "witness check (2.15): Γ must be gen(outer) x gen(inner) and γ must have gen(outer) entries");
  requireFinite(gamma_matrix, "witness check (2.15): Γ");
  requireFinite(gamma_vector, "witness check (2.15): γ");
  const Matrix& g2 = outer.generators();

  // (2.15a), (2.15b) as one system G2 W = plus - minus with W = [Γ γ]: the centre column is
  // c2 - c1 with both centres kept, so their difference is not rounded either.
  Matrix plus(n, m1 + 1);
  plus << inner.generators(), outer.center();
  Matrix minus = Matrix::Zero(n, m1 + 1);
  minus.col(m1) = inner.center();
  Matrix w(m2, m1 + 1);
  w << gamma_matrix, gamma_vector;

  ZonotopeContainment out;
  out.info.status = SolveStatus::Optimal;
  out.info.solver = "witness check";

  bool flat_matches = true;
  for (Index i = 0; i < n; ++i) {
    if (!o.zero_dim[static_cast<size_t>(i)]) continue;
    if ((m1 > 0 && inner.generators().row(i).cwiseAbs().maxCoeff() > 0.0) || inner.center()(i) != outer.center()(i))
      flat_matches = false;
  }
  if (!flat_matches) {
    const Residual r = exactResidual(plus, &minus, g2, w);
    out.gamma_matrix = gamma_matrix;
    out.gamma_vector = gamma_vector;
    out.generator_residual = maxAbsCols(r.value, 0, m1);
    out.center_residual = maxAbsCols(r.value, m1, 1);
    return out;  // G1 or c2 - c1 outside the range of G2: scaling stays +inf
  }
  const std::vector<Index>& dims = o.dims;
  const Matrix plus_d = selectRows(plus, dims);
  const Matrix minus_d = selectRows(minus, dims);
  const Matrix& g2_d = o.g2_d;
  const Index nd = static_cast<Index>(dims.size());
  const std::vector<int>& shift = o.shift;

  // The outer generators that absorb the correction: those with a row sum below 1. A row at
  // exactly 1 (a matched generator of the closed-form witness) keeps its entries, so its sum
  // stays exact; all rows are used if the free ones do not have full row rank.
  const Vector initial_sums = w.cwiseAbs().rowwise().sum();
  std::vector<Index> free_rows, all_rows;
  for (Index k = 0; k < m2; ++k) {
    all_rows.push_back(k);
    if (initial_sums(k) < 1.0) free_rows.push_back(k);
  }
  RightInverse subset;
  if (nd > 0 && free_rows.size() < all_rows.size() && static_cast<Index>(free_rows.size()) >= nd)
    subset = rightInverse(selectCols(o.g2_scaled, free_rows));
  if (!subset.valid) free_rows = all_rows;
  const RightInverse& inv = subset.valid ? subset : o.all_rows;
  if (!inv.valid) free_rows.clear();

  const auto scaledRows = [&](const Matrix& m) {
    Matrix out_m = m;
    for (Index j = 0; j < m.cols(); ++j)
      for (Index i = 0; i < nd; ++i) out_m(i, j) = std::ldexp(m(i, j), shift[static_cast<size_t>(i)]);
    return out_m;
  };

  // Repair: W += Y D R on the free rows, two passes (the second removes the first's rounding).
  Residual r = exactResidual(plus_d, &minus_d, g2_d, w);
  for (int pass = 0; pass < 2 && inv.valid && nd > 0 && r.abs_upper.maxCoeff() > 0.0; ++pass) {
    const Matrix delta = inv.y * scaledRows(r.value);
    if (delta.cwiseAbs().maxCoeff() == 0.0) break;
    for (size_t f = 0; f < free_rows.size(); ++f) w.row(free_rows[f]) += delta.row(static_cast<Index>(f));
    out.repaired = true;
    r = exactResidual(plus_d, &minus_d, g2_d, w);
  }

  // ||D R||_∞ for the repaired witness, rigorously; then the bound on the exact correction.
  // (A witness that overflowed has no finite bound.)
  const Vector residual_rows = rowAbsSumsUp(r.abs_upper);
  double residual_norm = residual_rows.allFinite() ? 0.0 : kInf;
  for (Index i = 0; i < nd && std::isfinite(residual_norm); ++i)
    residual_norm = std::max(residual_norm, scaleUp(residual_rows(i), shift[static_cast<size_t>(i)]));
  if (residual_norm == 0.0) {
    out.correction_bound = 0.0;
  } else if (inv.valid && std::isfinite(residual_norm)) {
    out.correction_bound = divUp(mulUp(inv.norm, residual_norm), subDown(1.0, inv.alpha));
  }

  // (2.15c): row sums rounded upwards, plus the correction on the rows that absorb it.
  std::vector<bool> is_free(static_cast<size_t>(m2), false);
  for (const Index k : free_rows) is_free[static_cast<size_t>(k)] = true;
  const Vector sums = rowAbsSumsUp(w);
  const bool bounded = std::isfinite(out.correction_bound);
  double scaling = 0.0;
  for (Index k = 0; k < m2; ++k) {
    const double row = bounded && is_free[static_cast<size_t>(k)] ? addUp(sums(k), out.correction_bound) : sums(k);
    scaling = std::max(scaling, row);
  }
  out.scaling = scaling;
  out.contained = bounded && scaling <= 1.0;
  out.gamma_matrix = w.leftCols(m1);
  out.gamma_vector = w.col(m1);
  out.generator_residual = maxAbsCols(r.value, 0, m1);
  out.center_residual = maxAbsCols(r.value, m1, 1);
  return out;
}

}  // namespace safeset
