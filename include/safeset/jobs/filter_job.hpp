#pragma once
/// The `safeset filter` job (Chapter 5 end to end, the runs of Sec. 5.5): training data from
/// the true plant (N uniform samples from X, U and W_D, as the dissertation makes them) or
/// given, set-membership identification by the box LP (5.6) (the box update of Sec. 5.4.4
/// needs a box Ŵ_D), the filter design (filter/filter_design.hpp), then T steps of the closed
/// loop of the true plant under UpdatingSafetyFilter (Alg. 5.1 with online updates) and the
/// spec's desired input. One random stream (std::mt19937_64(seed)): the training data first,
/// then per step ũ (uniform case) and w.
#include <cstdint>
#include <optional>
#include <string>

#include "safeset/core/progress.hpp"
#include "safeset/filter/identification.hpp"
#include "safeset/formats/filter_result.hpp"
#include "safeset/formats/spec.hpp"

namespace safeset {

struct FilterJobOptions {
  int steps = 0;                           ///< T >= 1; 0: the spec's filter.steps
  std::uint64_t seed = 1;
  std::optional<TransitionData> data;      ///< training data instead of sampling them
  std::string data_source;                 ///< its name in the result
  bool record = false;                     ///< keep x, ũ, u of every step (figures)
  ProgressSink progress;
};

/// The first part of runFilterJob: training data (from std::mt19937_64(seed)), identification
/// and design; the result has no closed loop (steps, update options set). Throws as runFilterJob.
[[nodiscard]] FilterJobResult designFilterJob(const ProblemSpec& spec, const FilterJobOptions& options);

/// Throws InvalidInput (the spec's filter section, data that do not fit the plant, a K that
/// does not stabilise the identified (Â_D, B̂_D)), what identifyModel throws (InvalidInput on
/// bad data), what designSafetyFilter throws (NotCertified / Infeasible: no safe set for the
/// identified model), and NotCertified if a backup must start outside the safe set (the
/// guarantee is void after non-conformant samples).
[[nodiscard]] FilterJobResult runFilterJob(const ProblemSpec& spec, const FilterJobOptions& options);

}  // namespace safeset
