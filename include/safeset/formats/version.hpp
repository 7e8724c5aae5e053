#pragma once
/// The safeset version (the CMake project version), written into every result file.

namespace safeset {

[[nodiscard]] const char* safesetVersion();

}  // namespace safeset
