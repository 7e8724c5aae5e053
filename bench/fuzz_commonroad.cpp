// Time-budgeted fuzz driver of the CommonRoad reader: random structure-aware mutations of every
// scenario file in a directory, each parsed with parseCommonRoad and, if it parses, used
// (lanes from every lanelet, lanelet outlines, point queries). Exits 1 when anything other than
// safeset::Error escapes; a crash (best run under -DSAFESET_SANITIZE=ON) leaves the input in
// the file given by --current.
//
//   fuzz_commonroad [--seconds S] [--seed N] [--data DIR] [--current FILE]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/lane.hpp"
#include "traffic/commonroad_mutator.hpp"

namespace {

namespace fs = std::filesystem;
using safeset::traffic::Point;

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeAll(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

int usage() {
  std::cerr << "usage: fuzz_commonroad [--seconds S] [--seed N] [--data DIR] [--current FILE]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60.0;
  std::uint64_t seed = 1;
  fs::path data = fs::path(SAFESET_SOURCE_DIR) / "data" / "commonroad";
  fs::path current = fs::temp_directory_path() / "fuzz_commonroad_current.xml";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage();
    const std::string value = argv[++i];
    try {
      if (arg == "--seconds")
        seconds = std::stod(value);
      else if (arg == "--seed")
        seed = std::stoull(value);
      else if (arg == "--data")
        data = value;
      else if (arg == "--current")
        current = value;
      else
        return usage();
    } catch (const std::exception&) {
      return usage();
    }
  }
  std::vector<std::string> corpus;
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(data))
    if (entry.path().extension() == ".xml") {
      corpus.push_back(readAll(entry.path()));
      names.push_back(entry.path().string());
    }
  if (corpus.empty()) {
    std::cerr << "no .xml files under " << data << "\n";
    return 2;
  }

  safeset::traffic::testing::CommonRoadMutator mutator(seed);
  std::mt19937_64 pick(seed ^ 0x9e3779b97f4a7c15ULL);
  const safeset::Stopwatch clock;
  const auto elapsed = [&] { return clock.seconds(); };
  long runs = 0, parsed = 0, rejected = 0;
  double slowest = 0.0;
  double next_report = 60.0;
  while (elapsed() < seconds) {
    const std::size_t k = std::uniform_int_distribution<std::size_t>(0, corpus.size() - 1)(pick);
    const std::string input = mutator.mutate(corpus[k], 3);
    writeAll(current, input);
    const double t0 = elapsed();
    try {
      const safeset::traffic::Scenario s = safeset::traffic::parseCommonRoad(input, "fuzz.xml");
      for (const auto& l : s.lanelets) {
        (void)safeset::traffic::lanesFrom(s, l.id, 50.0);
        (void)safeset::traffic::laneletPolygon(l);
      }
      if (!s.obstacles.empty()) (void)safeset::traffic::laneletsContaining(s, s.obstacles.front().initial.position);
      ++parsed;
    } catch (const safeset::Error& e) {
      if (e.code() != safeset::ErrorCode::InvalidInput) {
        std::cerr << "run " << runs << " (from " << names[k] << "): unexpected error code: " << e.what()
                  << "\ninput kept in " << current << "\n";
        return 1;
      }
      ++rejected;
    } catch (const std::exception& e) {
      std::cerr << "run " << runs << " (from " << names[k] << "): non-safeset exception: " << e.what()
                << "\ninput kept in " << current << "\n";
      return 1;
    }
    slowest = std::max(slowest, elapsed() - t0);
    ++runs;
    if (elapsed() >= next_report) {
      std::cout << "  " << static_cast<long>(elapsed()) << " s: " << runs << " runs" << std::endl;
      next_report += 60.0;
    }
  }
  std::printf("fuzz_commonroad: %ld runs in %.1f s (seed %llu, %zu files): %ld parsed, %ld rejected with "
              "InvalidInput, 0 other exceptions, slowest run %.3f s\n",
              runs, elapsed(), static_cast<unsigned long long>(seed), corpus.size(), parsed, rejected, slowest);
  std::error_code ec;
  fs::remove(current, ec);
  return 0;
}
