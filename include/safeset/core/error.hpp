#pragma once
/// Error types of safeset. Every failure the library can diagnose is thrown as a
/// safeset::Error carrying an ErrorCode; the CLI maps the code to its exit status
/// (see docs/cli.md, "Exit codes"). Messages are one line and name the offending field.
#include <stdexcept>
#include <string>

namespace safeset {

/// Failure classes; the numeric values are the CLI exit codes.
enum class ErrorCode : int {
  InvalidInput = 2,     ///< malformed spec, dimension mismatch, NaN/Inf, empty/unbounded set
  Infeasible = 3,       ///< a program or algorithm has no solution (e.g. no safe set found)
  SolverFailure = 4,    ///< a numerical back-end failed or returned an unusable answer
  NotCertified = 5,     ///< a result failed its a-posteriori check
  IoError = 6,          ///< a file could not be read or written
  Internal = 70,        ///< a bug: an invariant of safeset itself was violated
};

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  [[nodiscard]] ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

/// Throws Error(InvalidInput, message) unless `condition` holds. For precondition checks on
/// user-reachable inputs (never for internal invariants).
inline void require(bool condition, const std::string& message) {
  if (!condition) throw Error(ErrorCode::InvalidInput, message);
}

}  // namespace safeset
