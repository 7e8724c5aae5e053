// `safeset batch MANIFEST --out DIR [--scheduler ADDRESS] [--workers N] [--resume]`: many jobs on a
// Dask cluster. The batch layer is the Python package safeset.batch (python/safeset/batch/,
// docs/batch.md); this command only finds it and replaces itself by
// `<python> -m safeset.batch ARGS..`, with the package's folder on PYTHONPATH and SAFESET_CLI set
// to this binary, so every job runs the same `safeset` as the batch. All arguments, --help
// included, are passed on unchanged; the exit code is the Python entry's.
//
// The package is looked for next to the binary (the build tree: <build>/python/safeset) and in
// the install folder (<prefix>/SAFESET_PYTHON_INSTALL_DIR, found relative to <prefix>/bin).
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.hpp"
#include "safeset/core/error.hpp"

namespace safeset::cli {
namespace {

namespace fs = std::filesystem;

#ifdef SAFESET_BATCH_PYTHON
constexpr const char* kPython = SAFESET_BATCH_PYTHON;
/// Folders that may hold the package `safeset`: relative ones are relative to the binary's folder.
const std::vector<std::string> kPackageRoots = {SAFESET_BATCH_BUILD_ROOT, SAFESET_BATCH_INSTALL_ROOT};

fs::path thisBinary() {
  std::error_code error;
  fs::path path = fs::read_symlink("/proc/self/exe", error);
  if (error) throw Error(ErrorCode::IoError, "batch: cannot find the safeset binary itself (/proc/self/exe)");
  return path;
}

int runBatch(const std::vector<std::string>& arguments) {
  const fs::path binary = thisBinary();
  std::string looked;
  for (const std::string& root : kPackageRoots) {
    const fs::path folder = fs::path(root).is_absolute() ? fs::path(root) : binary.parent_path() / root;
    const fs::path entry = folder / "safeset" / "batch" / "__main__.py";
    if (!looked.empty()) looked += ", ";
    looked += entry.lexically_normal().string();
    if (!fs::exists(entry)) continue;
    const char* old_path = std::getenv("PYTHONPATH");
    std::string python_path = folder.lexically_normal().string();
    if (old_path != nullptr && *old_path != '\0') python_path += ":" + std::string(old_path);
    // PYTHONSAFEPATH (Python >= 3.11): `-m` does not put the working directory first on sys.path,
    // where a source checkout's python/safeset (without the extension) could shadow the package.
    if (setenv("PYTHONPATH", python_path.c_str(), 1) != 0 || setenv("SAFESET_CLI", binary.c_str(), 1) != 0 ||
        setenv("PYTHONSAFEPATH", "1", 1) != 0) {
      throw Error(ErrorCode::Internal, "batch: cannot set the environment of the Python entry");
    }
    std::vector<std::string> argv_text = {kPython, "-m", "safeset.batch"};
    argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    argv.reserve(argv_text.size() + 1);
    for (std::string& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(kPython, argv.data());
    throw Error(ErrorCode::IoError, std::string("batch: cannot run ") + kPython + ": " + std::strerror(errno));
  }
  throw Error(ErrorCode::IoError, "batch: cannot find the Python package safeset.batch (looked for " + looked + ")");
}
#else
int runBatch(const std::vector<std::string>&) {
  throw Error(ErrorCode::IoError,
              "batch: this safeset was built without its Python package (SAFESET_BUILD_PYTHON=OFF or a sanitizer "
              "build), which holds the batch layer safeset.batch");
}
#endif

}  // namespace

Command addBatchCommand(CLI::App& app) {
  CLI::App* batch = app.add_subcommand(
      "batch", "Run the jobs of a manifest on a Dask cluster (the Python package safeset.batch; docs/batch.md)");
  // Everything after `batch`, --help included, belongs to the Python entry.
  batch->prefix_command();
  batch->allow_extras();
  batch->set_help_flag();
  return {batch, [batch] { return runBatch(batch->remaining()); }};
}

}  // namespace safeset::cli
