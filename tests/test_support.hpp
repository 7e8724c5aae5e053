#pragma once
/// Small helpers shared by the test executables of several layers.
#include <functional>

#include "safeset/core/error.hpp"

namespace safeset::test {

/// The ErrorCode that `f` throws as safeset::Error, or Internal if it throws nothing.
inline ErrorCode codeOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  return ErrorCode::Internal;
}

}  // namespace safeset::test
