#pragma once
/// Progress messages of long computations (k_{x,0} increments, binary-search steps, solver
/// calls). The CLI prints them on stderr unless --quiet; library callers may ignore them.
#include <functional>
#include <string>

namespace safeset {

/// Receives one human-readable line per event (no trailing newline). Empty = silent.
using ProgressSink = std::function<void(const std::string& line)>;

/// Calls `sink(line)` if a sink is set.
inline void reportProgress(const ProgressSink& sink, const std::string& line) {
  if (sink) sink(line);
}

}  // namespace safeset
