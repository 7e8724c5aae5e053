#include "safeset/core/linalg.hpp"

#include "safeset/core/error.hpp"

namespace safeset {

void requireFinite(const Eigen::Ref<const Matrix>& m, const std::string& what) {
  require(m.allFinite(), what + ": contains NaN or Inf");
}

}  // namespace safeset
