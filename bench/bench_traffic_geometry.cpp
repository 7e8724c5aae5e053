// Occupancy models and convex geometry of the traffic layer: per-interval occupancy of M1,
// M2, M3, the intersection (6.3) and the collision check, separating-axis overlap and convex
// clipping of random convex 8-gons, and the per-observation update on DEU_Muc-3_1_T-1.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/geometry.hpp"
#include "safeset/traffic/occupancy.hpp"

namespace {

using namespace safeset::traffic;

constexpr double kDt = 0.1;
constexpr int kHorizon = 17;

Polygon randomOctagon(std::mt19937& rng, double cx, double cy) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Point> pts;
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.8 * u(rng)) / 8.0;
    const double r = 0.7 + 0.3 * u(rng);
    pts.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
  }
  return convexHull(std::move(pts));
}

std::vector<std::pair<Polygon, Polygon>> octagonPairs(std::size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> off(-2.0, 2.0);
  std::vector<std::pair<Polygon, Polygon>> pairs;
  for (std::size_t i = 0; i < n; ++i) pairs.emplace_back(randomOctagon(rng, 0, 0), randomOctagon(rng, off(rng), off(rng)));
  return pairs;
}

void BM_SatOverlap(benchmark::State& state) {
  const auto pairs = octagonPairs(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ & 1023];
    benchmark::DoNotOptimize(convexOverlap(a, b));
  }
}
BENCHMARK(BM_SatOverlap);

void BM_ConvexClip(benchmark::State& state) {
  const auto pairs = octagonPairs(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ & 1023];
    benchmark::DoNotOptimize(clipConvex(a, b));
  }
}
BENCHMARK(BM_ConvexClip);

void BM_BoostOverlapNonConvexPath(benchmark::State& state) {
  auto pairs = octagonPairs(1024);
  for (auto& [a, b] : pairs) a.convex = b.convex = false;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ & 1023];
    benchmark::DoNotOptimize(overlap(a, b));
  }
}
BENCHMARK(BM_BoostOverlapNonConvexPath);

void BM_M1Interval(benchmark::State& state) {
  int j = 0;
  for (auto _ : state) {
    j = j % kHorizon + 1;
    benchmark::DoNotOptimize(infiniteAccelerationOccupancy({10.0, 5.0}, 30.0, 2.4, j * kDt));
  }
}
BENCHMARK(BM_M1Interval);

void BM_M2Interval(benchmark::State& state) {
  const double v0 = static_cast<double>(state.range(0));
  int j = 0;
  for (auto _ : state) {
    j = j % kHorizon + 1;
    benchmark::DoNotOptimize(accelerationBasedOccupancy({10.0, 5.0}, 0.3, v0, 4.5, 1.8, 5.0, (j - 1) * kDt, j * kDt));
  }
}
BENCHMARK(BM_M2Interval)->Arg(0)->Arg(3)->Arg(15);

/// A lane with a 90-degree left arc of radius 30 m, points every 3 degrees.
Lane curvedLane() {
  Lane lane;
  lane.speed_limit = 13.9;
  std::vector<Point> c;
  for (double x = 0.0; x < 40.0; x += 5.0) c.emplace_back(x, 0.0);
  for (int k = 0; k <= 30; ++k) {
    const double a = k * (std::numbers::pi / 2.0) / 30.0;
    c.emplace_back(40.0 + 30.0 * std::sin(a), 30.0 * (1.0 - std::cos(a)));
  }
  for (double y = 5.0; y <= 100.0; y += 5.0) c.emplace_back(70.0, 30.0 + y);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Point d = i + 1 < c.size() ? Point(c[i + 1] - c[i]) : Point(c[i] - c[i - 1]);
    const Point n = Point(-d.y(), d.x()).normalized();
    lane.left_border.push_back(c[i] + 1.75 * n);
    lane.right_border.push_back(c[i] - 1.75 * n);
    lane.center_line.push_back(c[i]);
  }
  return lane;
}

void BM_M3IntervalCurvedLane(benchmark::State& state) {
  const LaneTrack track = makeLaneTrack(curvedLane());
  ObstacleState s;
  s.position = {30.0, 0.3};
  s.velocity = 12.0;
  const std::vector<LaneTrack> tracks{track};
  const std::vector<LaneStart> starts{locateOnLane(track, s.position, 0.0)};
  const ParticipantConstraints c;
  int j = 0;
  for (auto _ : state) {
    j = j % kHorizon + 1;
    benchmark::DoNotOptimize(laneFollowingSet(tracks, starts, s, 2.42, c, (j - 1) * kDt, j * kDt));
  }
}
BENCHMARK(BM_M3IntervalCurvedLane);

/// The dissertation's intersection benchmark: every dynamic obstacle observed at step 0.
struct Muc {
  Scenario scenario;
  std::vector<ParticipantPredictor> predictors;
  Muc() : scenario(readCommonRoad(std::string(SAFESET_SOURCE_DIR) + "/data/commonroad/2018b/DEU_Muc-3_1_T-1.xml")) {
    for (const Obstacle& o : scenario.obstacles) {
      if (o.role != ObstacleRole::Dynamic) continue;
      predictors.emplace_back(scenario, o, ParticipantConstraints{}, kDt, kHorizon);
      predictors.back().updateModelParameters(o.initial);
    }
  }
};

const Muc& muc() {
  static const Muc instance;
  return instance;
}

void BM_MucUpdateModelParameters(benchmark::State& state) {
  const Muc& m = muc();
  std::vector<ParticipantPredictor> copies = m.predictors;
  std::size_t i = 0;
  for (auto _ : state) {
    ParticipantPredictor& p = copies[i++ % copies.size()];
    const Obstacle* o = nullptr;
    for (const Obstacle& ob : m.scenario.obstacles)
      if (ob.id == p.participantId()) o = &ob;
    benchmark::DoNotOptimize(p.updateModelParameters(o->initial));
  }
  state.counters["participants"] = static_cast<double>(copies.size());
}
BENCHMARK(BM_MucUpdateModelParameters)->Unit(benchmark::kMicrosecond);

void BM_MucOccupancy(benchmark::State& state) {
  const Muc& m = muc();
  const auto model = static_cast<OccupancyModelKind>(state.range(0));
  std::size_t i = 0;
  double parts = 0.0;
  for (auto _ : state) {
    const ParticipantPredictor& p = m.predictors[i % m.predictors.size()];
    const int j = static_cast<int>(i % kHorizon) + 1;
    ++i;
    OccupancySet o = p.occupancy(model, j);
    parts += static_cast<double>(o.parts.size());
    benchmark::DoNotOptimize(o);
  }
  state.counters["parts"] = benchmark::Counter(parts, benchmark::Counter::kAvgIterations);
  state.SetLabel(modelName(model));
}
BENCHMARK(BM_MucOccupancy)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

/// Alg. 6.1 line 3 + 4 for one interval: M1 ∩ M2 ∩ M3 and the check against a 4.5 x 1.8 box
/// 8 m ahead of the participant.
void BM_MucIntersectionAndCheck(benchmark::State& state) {
  const Muc& m = muc();
  std::size_t i = 0;
  for (auto _ : state) {
    const ParticipantPredictor& p = m.predictors[i % m.predictors.size()];
    const int j = static_cast<int>(i % kHorizon) + 1;
    ++i;
    const Obstacle* o = nullptr;
    for (const Obstacle& ob : m.scenario.obstacles)
      if (ob.id == p.participantId()) o = &ob;
    const Point ahead = o->initial.position + 8.0 * Point(std::cos(o->initial.orientation), std::sin(o->initial.orientation));
    const Polygon ego = orientedRectangle(ahead, 4.5, 1.8, o->initial.orientation);
    OccupancySet occ = intersect(intersect(p.occupancy(OccupancyModelKind::InfiniteAcceleration, j),
                                           p.occupancy(OccupancyModelKind::AccelerationBased, j)),
                                 p.occupancy(OccupancyModelKind::LaneFollowing, j));
    benchmark::DoNotOptimize(intersects(occ, ego));
  }
}
BENCHMARK(BM_MucIntersectionAndCheck)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
