#pragma once
// The Ipopt back-end of maximizeLogSum (log_sum_ipopt.cpp). maximizeLogSum (log_sum.cpp) chooses
// between it and the structured interior point method.
#include "safeset/opt/log_sum.hpp"

namespace safeset::detail {

[[nodiscard]] LogSumSolution maximizeLogSumWithIpopt(const LinearProgram& lp, std::span<const Term> log_terms,
                                                     const LogSumOptions& options);

[[nodiscard]] LogSumSolution maximizeLogDetLogSumWithIpopt(const LinearProgram& lp, std::span<const Term> log_terms,
                                                           const LogDetTerm& log_det, const LogSumOptions& options);

}  // namespace safeset::detail
