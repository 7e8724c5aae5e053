#pragma once
/// Training data {x(t_k), u(t_k), x(t_{k+1})} of set-membership identification (Sec. 5.3) as CSV:
///
///   x1,x2,u1,x1_next,x2_next        <- header: the column names, in any order
///   0.5,-0.2,1.0,0.48,-0.31         <- one sample per line
///
/// Columns: x1..x<n_x>, u1..u<n_u> and x1_next..x<n_x>_next, each index exactly once with no
/// gaps (n_x >= 1, n_u >= 1). Fields are separated by commas and may be padded by spaces or
/// tabs; empty lines (also a final one) are skipped; CRLF line ends are accepted. Every field
/// must be a finite decimal number. Errors are Error(InvalidInput) with one line
/// "<source>: line L: <problem>" (unknown, duplicate or missing columns, a row with the wrong
/// number of fields, a field that is not a finite number, no samples); a file that cannot be
/// read is Error(IoError).
#include <string>
#include <string_view>

#include "safeset/filter/identification.hpp"

namespace safeset {

[[nodiscard]] TransitionData parseTransitionCsv(const std::string& text, std::string_view source);

/// Reads and parses the file at `path`.
[[nodiscard]] TransitionData loadTransitionCsv(const std::string& path);

/// The CSV text of `data` (header in the order x.., u.., x.._next; 17 significant digits, so
/// that parseTransitionCsv gives back the same numbers).
[[nodiscard]] std::string transitionCsv(const TransitionData& data);

}  // namespace safeset
