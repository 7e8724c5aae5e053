#pragma once
/// Shared Eigen aliases and small numerical checks used by every layer.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>

namespace safeset {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Triplet = Eigen::Triplet<double, int>;
using Index = Eigen::Index;

/// True if every entry is finite (no NaN, no Inf).
template <typename Derived>
bool allFinite(const Eigen::DenseBase<Derived>& m) {
  return m.allFinite();
}

/// Throws InvalidInput naming `what` if `m` holds NaN or Inf.
void requireFinite(const Eigen::Ref<const Matrix>& m, const std::string& what);

}  // namespace safeset
