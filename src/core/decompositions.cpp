#include "safeset/core/decompositions.hpp"

// The one instantiation of each decomposition declared extern in the header.
template class Eigen::JacobiSVD<safeset::Matrix>;
template class Eigen::FullPivLU<safeset::Matrix>;
template class Eigen::PartialPivLU<safeset::Matrix>;
template class Eigen::HouseholderQR<safeset::Matrix>;
template class Eigen::ColPivHouseholderQR<safeset::Matrix>;
template class Eigen::LLT<safeset::Matrix>;
template class Eigen::LDLT<safeset::Matrix>;
template class Eigen::SelfAdjointEigenSolver<safeset::Matrix>;
template class Eigen::EigenSolver<safeset::Matrix>;
template Eigen::LLT<safeset::Matrix>& Eigen::LLT<safeset::Matrix>::compute<safeset::Matrix>(
    const Eigen::EigenBase<safeset::Matrix>&);
template Eigen::LDLT<safeset::Matrix>& Eigen::LDLT<safeset::Matrix>::compute<safeset::Matrix>(
    const Eigen::EigenBase<safeset::Matrix>&);
template Eigen::SelfAdjointEigenSolver<safeset::Matrix>&
Eigen::SelfAdjointEigenSolver<safeset::Matrix>::compute<safeset::Matrix>(const Eigen::EigenBase<safeset::Matrix>&, int);
template Eigen::EigenSolver<safeset::Matrix>& Eigen::EigenSolver<safeset::Matrix>::compute<safeset::Matrix>(
    const Eigen::EigenBase<safeset::Matrix>&, bool);
