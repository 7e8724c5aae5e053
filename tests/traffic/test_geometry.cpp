// Convex geometry of the traffic layer against hand-computed cases and Boost.Geometry.
#include "safeset/traffic/geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace safeset::traffic {
namespace {

Polygon box(double x0, double y0, double x1, double y1) {
  return Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, true};
}

Polygon randomConvex(std::mt19937& rng, double cx, double cy, double r) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Point> pts;
  for (int i = 0; i < 12; ++i) pts.emplace_back(cx + r * u(rng), cy + r * u(rng));
  return convexHull(std::move(pts));
}

Polygon asGeneral(Polygon p) {  // forces the Boost.Geometry path
  p.convex = false;
  return p;
}

TEST(Geometry, ConvexHullDropsInteriorAndCollinearPoints) {
  const Polygon h = convexHull({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}, {0, 1}, {2, 2}});
  ASSERT_EQ(h.vertices.size(), 4U);
  EXPECT_TRUE(h.convex);
  EXPECT_DOUBLE_EQ(signedArea(h.vertices), 4.0);  // counter-clockwise
  EXPECT_LT(convexHull({{0, 0}, {1, 1}, {2, 2}}).vertices.size(), 3U);
}

TEST(Geometry, ContainsIncludesBorders) {
  const Polygon sq = box(0, 0, 2, 2);
  EXPECT_TRUE(contains(sq, {1, 1}));
  EXPECT_TRUE(contains(sq, {2, 1}));
  EXPECT_TRUE(contains(sq, {0, 0}));
  EXPECT_FALSE(contains(sq, {2.001, 1}));
  // Non-convex L shape: the notch is outside.
  const Polygon ell{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, false};
  EXPECT_TRUE(contains(ell, {0.5, 1.5}));
  EXPECT_FALSE(contains(ell, {1.5, 1.5}));
}

TEST(Geometry, SeparatingAxisHandCases) {
  const Polygon a = box(0, 0, 1, 1);
  EXPECT_TRUE(convexOverlap(a, box(0.5, 0.5, 2, 2)));
  EXPECT_TRUE(convexOverlap(a, box(1, 0, 2, 1)));      // shared edge: touching collides
  EXPECT_TRUE(convexOverlap(a, box(1, 1, 2, 2)));      // shared corner
  EXPECT_TRUE(convexOverlap(a, box(-1, -1, 3, 3)));    // containment
  EXPECT_FALSE(convexOverlap(a, box(1.01, 0, 2, 1)));
  // Diamond near the corner: separated only along its own edge normal.
  const Polygon diamond{{{2, 1.6}, {2.6, 2.2}, {2, 2.8}, {1.4, 2.2}}, true};
  EXPECT_FALSE(convexOverlap(box(0, 0, 1.5, 1.5), diamond));
  EXPECT_FALSE(convexOverlap(box(0, 0, 1.7, 1.7), diamond));  // x + y = 3.4 < 3.6
  EXPECT_TRUE(convexOverlap(box(0, 0, 1.85, 1.85), diamond));
}

TEST(Geometry, ClipHandCases) {
  const Polygon c = clipConvex(box(0, 0, 2, 2), box(1, 1, 3, 3));
  EXPECT_NEAR(area(c), 1.0, 1e-12);
  EXPECT_TRUE(clipConvex(box(0, 0, 1, 1), box(2, 2, 3, 3)).vertices.empty());
  // Clockwise clip polygon gives the same result.
  Polygon cw = box(1, 1, 3, 3);
  std::reverse(cw.vertices.begin(), cw.vertices.end());
  EXPECT_NEAR(area(clipConvex(box(0, 0, 2, 2), cw)), 1.0, 1e-12);
  const Polygon half = clipHalfPlane(box(0, 0, 2, 2), Point(1, 1) / std::sqrt(2.0), std::sqrt(2.0));
  EXPECT_NEAR(area(half), 2.0, 1e-12);  // below the diagonal x + y <= 2
}

TEST(Geometry, MinkowskiSumOfSquares) {
  const Polygon s = minkowskiSum(box(0, 0, 1, 1), box(-1, -1, 1, 1));
  EXPECT_NEAR(area(s), 9.0, 1e-12);
  EXPECT_TRUE(contains(s, {2, 2}));
  EXPECT_TRUE(contains(s, {-1, -1}));
}

TEST(Geometry, OctagonCircumscribesDisc) {
  const Polygon o = circumscribedOctagon({1, 2}, 3.0);
  for (int k = 0; k < 64; ++k) {
    const double a = 2.0 * 3.14159265358979 * k / 64;
    EXPECT_TRUE(contains(o, Point(1 + 3.0 * std::cos(a), 2 + 3.0 * std::sin(a))));
  }
}

TEST(Geometry, SegmentDistance) {
  EXPECT_DOUBLE_EQ(segmentDistance({0, 0}, {2, 0}, {1, -1}, {1, 1}), 0.0);  // crossing
  EXPECT_DOUBLE_EQ(segmentDistance({0, 0}, {2, 0}, {0, 1}, {2, 1}), 1.0);   // parallel
  EXPECT_DOUBLE_EQ(segmentDistance({0, 0}, {1, 0}, {4, 4}, {4, 5}), 5.0);   // endpoints
}

TEST(Geometry, NonConvexIntersectionWithBoost) {
  const Polygon ell{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, false};
  EXPECT_FALSE(overlap(ell, box(1.2, 1.2, 1.8, 1.8)));  // inside the notch
  EXPECT_TRUE(overlap(ell, box(0.5, 0.5, 1.5, 1.5)));
  double total = 0.0;
  for (const Polygon& p : intersection(ell, box(0.5, 0.5, 1.5, 1.5))) total += area(p);
  EXPECT_NEAR(total, 0.75, 1e-12);
}

// Random convex pairs: SAT and Sutherland–Hodgman agree with Boost.Geometry.
TEST(Geometry, ConvexRoutinesMatchBoostOnRandomPolygons) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> offset(-2.5, 2.5);
  int overlapping = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Polygon a = randomConvex(rng, 0.0, 0.0, 1.0);
    const Polygon b = randomConvex(rng, offset(rng), offset(rng), 1.0);
    ASSERT_GE(a.vertices.size(), 3U);
    ASSERT_GE(b.vertices.size(), 3U);
    const bool sat = convexOverlap(a, b);
    const bool boost = overlap(asGeneral(a), asGeneral(b));
    double boost_area = 0.0;
    for (const Polygon& p : intersection(asGeneral(a), asGeneral(b))) boost_area += area(p);
    const double clip_area = area(clipConvex(a, b));
    EXPECT_NEAR(clip_area, boost_area, 1e-9 * std::max(1.0, clip_area)) << "trial " << trial;
    EXPECT_NEAR(clip_area, area(clipConvex(b, a)), 1e-12) << "trial " << trial;
    if (sat != boost) {
      EXPECT_LT(boost_area, 1e-9) << "trial " << trial;  // only near-touching pairs may differ
    }
    overlapping += sat ? 1 : 0;
  }
  EXPECT_GT(overlapping, 200);
  EXPECT_LT(overlapping, 1800);
}

TEST(Geometry, MinkowskiSumMatchesHullOfSums) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Polygon a = randomConvex(rng, 1.0, -1.0, 2.0);
    const Polygon b = randomConvex(rng, -3.0, 0.5, 0.7);
    std::vector<Point> sums;
    for (const Point& p : a.vertices)
      for (const Point& q : b.vertices) sums.push_back(p + q);
    const Polygon hull = convexHull(sums);
    const Polygon sum = minkowskiSum(a, b);
    EXPECT_NEAR(area(sum), area(hull), 1e-9 * area(hull));
    for (const Point& p : hull.vertices) EXPECT_TRUE(contains(sum, p));
  }
}

}  // namespace
}  // namespace safeset::traffic
