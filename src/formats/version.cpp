#include "safeset/formats/version.hpp"

#ifndef SAFESET_VERSION
#error "SAFESET_VERSION must be defined by the build (CMakeLists.txt, safeset_io)"
#endif

namespace safeset {

const char* safesetVersion() { return SAFESET_VERSION; }

}  // namespace safeset
