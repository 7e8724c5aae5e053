#pragma once
/// Eigen's dense decompositions for safeset::Matrix, compiled once (src/core/decompositions.cpp).
/// Include this header instead of <Eigen/SVD>, <Eigen/LU>, <Eigen/QR>, <Eigen/Cholesky> or
/// <Eigen/Eigenvalues>: its extern template declarations keep every other translation unit
/// from instantiating and optimising them again. Measured with g++ 12 -O3: a file using one
/// SVD compiled in 29 s, 2.7 s with the declaration; the sanitizer build gains the same way.
#include <Eigen/Dense>

#include "safeset/core/linalg.hpp"

extern template class Eigen::JacobiSVD<safeset::Matrix>;
extern template class Eigen::FullPivLU<safeset::Matrix>;
extern template class Eigen::PartialPivLU<safeset::Matrix>;
extern template class Eigen::HouseholderQR<safeset::Matrix>;
extern template class Eigen::ColPivHouseholderQR<safeset::Matrix>;
extern template class Eigen::LLT<safeset::Matrix>;
extern template class Eigen::LDLT<safeset::Matrix>;
extern template class Eigen::SelfAdjointEigenSolver<safeset::Matrix>;
extern template class Eigen::EigenSolver<safeset::Matrix>;
// Where Eigen's compute() is a member template, the class declaration above does not cover it.
extern template Eigen::LLT<safeset::Matrix>& Eigen::LLT<safeset::Matrix>::compute<safeset::Matrix>(
    const Eigen::EigenBase<safeset::Matrix>&);
extern template Eigen::LDLT<safeset::Matrix>& Eigen::LDLT<safeset::Matrix>::compute<safeset::Matrix>(
    const Eigen::EigenBase<safeset::Matrix>&);
extern template Eigen::SelfAdjointEigenSolver<safeset::Matrix>&
Eigen::SelfAdjointEigenSolver<safeset::Matrix>::compute<safeset::Matrix>(const Eigen::EigenBase<safeset::Matrix>&, int);
extern template Eigen::EigenSolver<safeset::Matrix>& Eigen::EigenSolver<safeset::Matrix>::compute<safeset::Matrix>(
    const Eigen::EigenBase<safeset::Matrix>&, bool);
