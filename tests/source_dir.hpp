#pragma once
/// The source tree the tests were built from (set by tests/CMakeLists.txt), for example specs.
#include <string>

namespace safeset::test {

inline std::string sourceDir() { return SAFESET_SOURCE_DIR; }

}  // namespace safeset::test
