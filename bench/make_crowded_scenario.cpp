// Writes a synthetic crowded highway (crowdedHighwayXml, CommonRoad 2020a) to a file, for
// `safeset traffic` runs on scenes with many participants (docs/traffic.md, "Crowded scenes").
//
//   make_crowded_scenario --out FILE [--participants N] [--seed S] [--lanes L] [--ego-speed V]
//                         [--min-gap M] [--speed-spread D] [--steps K] [--unsafe]
#include <fstream>
#include <iostream>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/traffic/crowded_scenario.hpp"

namespace {

int usage() {
  std::cerr << "usage: make_crowded_scenario --out FILE [--participants N] [--seed S] [--lanes L] [--ego-speed V]\n"
               "                             [--min-gap M] [--speed-spread D] [--steps K] [--unsafe]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  safeset::traffic::CrowdedHighwayOptions options;
  std::string out;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--unsafe") {
        options.unsafe = true;
        continue;
      }
      if (i + 1 >= argc) return usage();
      const std::string value = argv[++i];
      if (arg == "--out") out = value;
      else if (arg == "--participants") options.participants = std::stoi(value);
      else if (arg == "--seed") options.seed = std::stoull(value);
      else if (arg == "--lanes") options.lanes = std::stoi(value);
      else if (arg == "--ego-speed") options.ego_speed = std::stod(value);
      else if (arg == "--min-gap") options.min_gap = std::stod(value);
      else if (arg == "--speed-spread") options.speed_spread = std::stod(value);
      else if (arg == "--steps") options.recorded_steps = std::stoi(value);
      else return usage();
    }
    if (out.empty()) return usage();
    const std::string xml = safeset::traffic::crowdedHighwayXml(options);
    std::ofstream file(out, std::ios::binary | std::ios::trunc);
    file << xml;
    file.close();
    if (!file) {
      std::cerr << "make_crowded_scenario: error: cannot write " << out << "\n";
      return 6;
    }
  } catch (const safeset::Error& e) {
    std::cerr << "make_crowded_scenario: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {  // std::stoi and friends on malformed numbers
    std::cerr << "make_crowded_scenario: error: invalid number (" << e.what() << ")\n";
    return 2;
  }
  return 0;
}
