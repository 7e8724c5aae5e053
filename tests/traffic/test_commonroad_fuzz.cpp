// Bounded deterministic fuzzing of the CommonRoad reader: every mutated input either parses or
// throws safeset::Error (InvalidInput); nothing else escapes, nothing crashes (this also runs
// under ASan/UBSan). The long, time-budgeted run is bench/fuzz_commonroad.cpp.
#include <gtest/gtest.h>

#include <string>

#include "safeset/core/error.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/lane.hpp"
#include "traffic/commonroad_mutator.hpp"
#include "traffic/commonroad_samples.hpp"

namespace safeset::traffic {
namespace {

/// Parses `text`; true if it parsed, false on safeset::Error; any other exception fails the test.
bool parsesOrThrowsError(const std::string& text, std::uint64_t run) {
  try {
    const Scenario s = parseCommonRoad(text, "fuzz.xml");
    // What parses must be usable: lanes from every lanelet and point queries.
    for (const Lanelet& l : s.lanelets) {
      (void)lanesFrom(s, l.id, 30.0);
      (void)laneletPolygon(l);
    }
    (void)laneletsContaining(s, Point(5, 0));
    return true;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << "run " << run << ": " << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "run " << run << ": multi-line message";
    return false;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "run " << run << ": non-safeset exception: " << e.what();
    return false;
  }
}

void fuzz(std::string_view sample, std::uint64_t seed, int runs) {
  testing::CommonRoadMutator mutator(seed);
  int parsed = 0;
  for (int run = 0; run < runs; ++run)
    parsed += parsesOrThrowsError(mutator.mutate(std::string(sample)), static_cast<std::uint64_t>(run)) ? 1 : 0;
  // Both outcomes occur: the mutations are neither all fatal nor all harmless.
  EXPECT_GT(parsed, 0);
  EXPECT_LT(parsed, runs);
}

TEST(CommonRoadFuzz, MutatedMiniScenario2018bParsesOrThrowsError) { fuzz(testing::kScenario2018b, 2018, 1500); }

TEST(CommonRoadFuzz, MutatedMiniScenario2020aParsesOrThrowsError) { fuzz(testing::kScenario2020a, 2020, 1500); }

}  // namespace
}  // namespace safeset::traffic
