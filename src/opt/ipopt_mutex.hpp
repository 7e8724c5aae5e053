#pragma once
// Internal to safeset_opt: the process-wide lock around every Ipopt solve (docs/numerics.md §6.3: the
// Debian build of Ipopt/MUMPS aborts the process when two solves run in two threads).
#include <mutex>

namespace safeset::detail {

std::mutex& ipoptMutex();

}  // namespace safeset::detail
