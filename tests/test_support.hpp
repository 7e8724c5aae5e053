#pragma once
/// Small helpers shared by the test executables of several layers.
#include <gtest/gtest.h>

#include <functional>
#include <string>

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

/// The message of the InvalidInput error `f` throws; a test failure (and "") if it throws
/// nothing or another code.
inline std::string invalidInputMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

}  // namespace safeset::test
