#include "safeset/traffic/crowded_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "safeset/core/error.hpp"

namespace safeset::traffic {
namespace {

constexpr double kSlotSpacing = 20.0;    ///< m between car slots in one lane
constexpr double kLaneletLength = 200.0; ///< m
constexpr double kRoadMargin = 200.0;    ///< m of road beyond every car and the ego's path
constexpr double kCarLength = 4.5, kCarWidth = 1.8;
constexpr int kMaxParticipants = 100000;

std::string number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", v);
  return buffer;
}

/// Uniform in [0, 1) from the top 53 bits (std::uniform_real_distribution is not specified
/// bit for bit across standard libraries).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Car {
  int lane = 0;
  double x = 0.0, speed = 0.0;
};

void appendPoint(std::string& out, double x, double y) {
  out += "<point><x>" + number(x) + "</x><y>" + number(y) + "</y></point>";
}

void appendState(std::string& out, double x, double y, int time_step, double speed, bool in_trajectory) {
  out += in_trajectory ? "      <state>\n" : "    <initialState>\n";
  out += "        <position>";
  appendPoint(out, x, y);
  out += "</position>\n        <orientation><exact>0.000000</exact></orientation>\n";
  out += "        <time><exact>" + std::to_string(time_step) + "</exact></time>\n";
  out += "        <velocity><exact>" + number(speed) + "</exact></velocity>\n";
  out += "        <acceleration><exact>0.000000</exact></acceleration>\n";
  out += in_trajectory ? "      </state>\n" : "    </initialState>\n";
}

}  // namespace

std::string crowdedHighwayXml(const CrowdedHighwayOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(o.participants >= 0 && o.participants <= kMaxParticipants,
          "crowded scenario: participants must be in [0, " + std::to_string(kMaxParticipants) + "]");
  require(o.lanes >= 1 && o.lanes <= 100, "crowded scenario: lanes must be in [1, 100]");
  require(positive(o.lane_width), "crowded scenario: lane_width must be positive and finite");
  require(positive(o.ego_speed), "crowded scenario: ego_speed must be positive and finite");
  require(o.recorded_steps >= 1 && o.recorded_steps <= 100000, "crowded scenario: recorded_steps must be in [1, 100000]");
  require(positive(o.dt), "crowded scenario: dt must be positive and finite");
  require(nonNegative(o.min_gap), "crowded scenario: min_gap must be >= 0 and finite");
  require(nonNegative(o.speed_spread), "crowded scenario: speed_spread must be >= 0 and finite");

  // Slots outside the gap zone, half behind and half ahead of the ego, then a random subset.
  std::mt19937_64 rng(o.seed);
  const int per_side = (3 * o.participants + 4 * o.lanes - 1) / (4 * o.lanes) + 1;
  std::vector<Car> slots;
  for (int lane = 0; lane < o.lanes; ++lane)
    for (int i = 0; i < per_side; ++i) {
      slots.push_back({lane, o.min_gap + kSlotSpacing * i, 0.0});
      slots.push_back({lane, -o.min_gap - kSlotSpacing * i, 0.0});
    }
  for (int i = 0; i < o.participants; ++i) {  // partial Fisher-Yates shuffle
    const auto pick = static_cast<std::size_t>(i) +
                      static_cast<std::size_t>(uniform01(rng) * static_cast<double>(slots.size() - static_cast<std::size_t>(i)));
    std::swap(slots[static_cast<std::size_t>(i)], slots[std::min(pick, slots.size() - 1)]);
  }
  std::vector<Car> cars(slots.begin(), slots.begin() + o.participants);
  for (Car& c : cars) c.speed = std::max(0.0, o.ego_speed + o.speed_spread * (2.0 * uniform01(rng) - 1.0));
  if (o.unsafe) cars.push_back({0, 15.0, 0.6 * o.ego_speed});

  const double duration = o.recorded_steps * o.dt;
  double x_min = -kCarLength, x_max = o.ego_speed * (o.recorded_steps + 100) * o.dt;
  for (const Car& c : cars) {
    x_min = std::min(x_min, c.x - kCarLength);
    x_max = std::max(x_max, c.x + c.speed * duration + kCarLength);
  }
  x_min -= kRoadMargin;
  x_max += kRoadMargin;
  const int segments = static_cast<int>(std::ceil((x_max - x_min) / kLaneletLength));
  const auto laneletId = [&](int lane, int segment) { return 1 + lane * segments + segment; };
  const int first_obstacle_id = 1 + o.lanes * segments;

  std::string out;
  out.reserve(static_cast<std::size_t>(1000 + 600 * o.lanes * segments) +
              static_cast<std::size_t>(cars.size()) * static_cast<std::size_t>(400 + 330 * o.recorded_steps));
  const std::string benchmark_id =
      "ZAM_Crowded-" + std::to_string(o.participants) + "_" + std::to_string(o.seed) + "_T-1";
  out += "<?xml version='1.0' encoding='UTF-8'?>\n";
  out += "<commonRoad timeStepSize=\"" + number(o.dt) + "\" commonRoadVersion=\"2020a\" author=\"safeset\" "
         "affiliation=\"safeset\" source=\"safeset crowdedHighwayXml (synthetic)\" benchmarkID=\"" +
         benchmark_id + "\" date=\"2026-01-01\">\n";
  for (int lane = 0; lane < o.lanes; ++lane) {
    const double y_right = (lane - 0.5) * o.lane_width, y_left = (lane + 0.5) * o.lane_width;
    for (int s = 0; s < segments; ++s) {
      const double x0 = x_min + s * kLaneletLength, x1 = x0 + kLaneletLength;
      out += "  <lanelet id=\"" + std::to_string(laneletId(lane, s)) + "\">\n    <leftBound>";
      appendPoint(out, x0, y_left);
      appendPoint(out, x1, y_left);
      out += "</leftBound>\n    <rightBound>";
      appendPoint(out, x0, y_right);
      appendPoint(out, x1, y_right);
      out += "</rightBound>\n";
      if (s > 0) out += "    <predecessor ref=\"" + std::to_string(laneletId(lane, s - 1)) + "\"/>\n";
      if (s + 1 < segments) out += "    <successor ref=\"" + std::to_string(laneletId(lane, s + 1)) + "\"/>\n";
      if (lane + 1 < o.lanes)
        out += "    <adjacentLeft ref=\"" + std::to_string(laneletId(lane + 1, s)) + "\" drivingDir=\"same\"/>\n";
      if (lane > 0)
        out += "    <adjacentRight ref=\"" + std::to_string(laneletId(lane - 1, s)) + "\" drivingDir=\"same\"/>\n";
      out += "    <laneletType>highway</laneletType>\n  </lanelet>\n";
    }
  }
  for (std::size_t i = 0; i < cars.size(); ++i) {
    const Car& c = cars[i];
    const double y = c.lane * o.lane_width;
    out += "  <dynamicObstacle id=\"" + std::to_string(first_obstacle_id + static_cast<int>(i)) + "\">\n";
    out += "    <type>car</type>\n    <shape><rectangle><length>" + number(kCarLength) + "</length><width>" +
           number(kCarWidth) + "</width></rectangle></shape>\n";
    appendState(out, c.x, y, 0, c.speed, false);
    out += "    <trajectory>\n";
    for (int k = 1; k <= o.recorded_steps; ++k) appendState(out, c.x + c.speed * k * o.dt, y, k, c.speed, true);
    out += "    </trajectory>\n  </dynamicObstacle>\n";
  }
  out += "  <planningProblem id=\"" + std::to_string(first_obstacle_id + static_cast<int>(cars.size())) + "\">\n";
  out += "    <initialState>\n      <position>";
  appendPoint(out, 0.0, 0.0);
  out += "</position>\n      <orientation><exact>0.000000</exact></orientation>\n      <time><exact>0</exact></time>\n";
  out += "      <velocity><exact>" + number(o.ego_speed) + "</exact></velocity>\n";
  out += "      <yawRate><exact>0.0</exact></yawRate>\n      <slipAngle><exact>0.0</exact></slipAngle>\n";
  out += "    </initialState>\n    <goalState>\n      <position><lanelet ref=\"" +
         std::to_string(laneletId(0, segments - 1)) + "\"/></position>\n";
  out += "      <time><intervalStart>1</intervalStart><intervalEnd>" + std::to_string(o.recorded_steps + 100) +
         "</intervalEnd></time>\n    </goalState>\n  </planningProblem>\n</commonRoad>\n";
  return out;
}

}  // namespace safeset::traffic
