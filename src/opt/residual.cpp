#include "residual.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace safeset::detail {

namespace {

// Violation of lower <= v <= upper (0 if satisfied), and the bound it violates.
struct Violation {
  double amount = 0.0;
  double bound = 0.0;
};

Violation violation(double v, double lower, double upper) {
  if (std::isnan(v)) return {kInf, 0.0};
  if (v < lower) return {lower - v, lower};
  if (v > upper) return {v - upper, upper};
  return {};
}

}  // namespace

ResidualCheck checkResidual(const LinearProgram& lp, const SparseMatrix& a, const Vector& x,
                            double tolerance, Vector& activity) {
  ResidualCheck check;
  const Index n = lp.numVariables();
  const Index m = lp.numRows();
  activity.setZero(m);
  Vector abs_activity = Vector::Zero(m);
  for (Index j = 0; j < n; ++j) {
    const double xj = x[j];
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      activity[it.row()] += it.value() * xj;
      abs_activity[it.row()] += std::abs(it.value() * xj);
    }
  }
  auto record = [&](const Violation& v, double scale) {
    check.max_abs = std::max(check.max_abs, v.amount);
    if (!(v.amount <= tolerance * (1.0 + scale))) check.accepted = false;
  };
  for (Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const Violation v = violation(x[j], lp.colLower()[k], lp.colUpper()[k]);
    record(v, std::abs(v.bound));
  }
  for (Index i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Violation v = violation(activity[i], lp.rowLower()[k], lp.rowUpper()[k]);
    record(v, std::max(std::abs(v.bound), abs_activity[i]));
  }
  return check;
}

std::string formatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

}  // namespace safeset::detail
