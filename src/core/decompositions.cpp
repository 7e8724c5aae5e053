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
