#pragma once
/// 2-D geometry of the traffic layer: points, polylines and polygons in the road plane
/// (metres, CommonRoad's global X-Y frame). Convex polygons are handled directly (separating
/// axes, convex clipping); general, possibly non-convex polygons (lane sections of M3) with
/// Boost.Geometry (docs/numerics.md §7.8, "Geometry cost").
#include <Eigen/Core>

#include <vector>

namespace safeset::traffic {

using Point = Eigen::Vector2d;
using Polyline = std::vector<Point>;

/// Simple polygon, vertices counter-clockwise, first vertex not repeated at the end.
/// `convex` is true when the constructor of the polygon guarantees convexity (then the fast
/// convex routines apply); otherwise it may be non-convex but must not self-intersect.
/// The routines below accept either orientation; fewer than three vertices is the empty set.
struct Polygon {
  std::vector<Point> vertices;
  bool convex = false;
};

/// Axis-aligned bounding box; lo > hi componentwise for an empty polygon.
struct Box {
  Point lo, hi;
  [[nodiscard]] bool overlaps(const Box& o) const {
    return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y();
  }
};

/// z-component of (b - a) x (c - a): > 0 if a, b, c turn counter-clockwise.
[[nodiscard]] inline double cross(const Point& a, const Point& b, const Point& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// Shoelace area, positive for counter-clockwise vertices.
[[nodiscard]] double signedArea(const std::vector<Point>& vertices);
/// |signedArea|; 0 for fewer than three vertices.
[[nodiscard]] double area(const Polygon& polygon);

[[nodiscard]] Box boundingBox(const Polygon& polygon);

/// Convex hull (Andrew's monotone chain), counter-clockwise, collinear and duplicate points
/// dropped, convex = true. Fewer than three vertices if all points are collinear.
[[nodiscard]] Polygon convexHull(std::vector<Point> points);

/// Rectangle of `length` along `orientation` (rad) and `width` across it, centred at `center`.
[[nodiscard]] Polygon orientedRectangle(const Point& center, double length, double width, double orientation);

/// Point in polygon, borders included (any simple polygon).
[[nodiscard]] bool contains(const Polygon& polygon, const Point& p);

/// Separating-axis overlap test of two convex polygons; touching (gap <= 1e-9 m) overlaps.
[[nodiscard]] bool convexOverlap(const Polygon& a, const Polygon& b);

/// Sutherland–Hodgman clip of a convex polygon by a convex polygon: their intersection
/// (convex; fewer than three vertices if they do not overlap with positive area).
[[nodiscard]] Polygon clipConvex(const Polygon& subject, const Polygon& clip);

/// The part of a convex polygon with normal·x <= offset.
[[nodiscard]] Polygon clipHalfPlane(const Polygon& subject, const Point& normal, double offset);

/// Minkowski sum of two convex polygons (edge merge, O(n + m)); convex = true.
[[nodiscard]] Polygon minkowskiSum(const Polygon& a, const Polygon& b);

/// Regular octagon circumscribing the disc <center, radius> (its edges touch the circle).
[[nodiscard]] Polygon circumscribedOctagon(const Point& center, double radius);

/// Overlap test of any two simple polygons (touching overlaps): SAT if both are convex,
/// Boost.Geometry `intersects` otherwise.
[[nodiscard]] bool overlap(const Polygon& a, const Polygon& b);

/// a ∩ b as polygons: clipConvex if both are convex, Boost.Geometry `intersection` otherwise.
/// Pieces with fewer than three vertices are dropped.
[[nodiscard]] std::vector<Polygon> intersection(const Polygon& a, const Polygon& b);

/// Euclidean distance between the segments [a0, a1] and [b0, b1] (0 if they cross).
[[nodiscard]] double segmentDistance(const Point& a0, const Point& a1, const Point& b0, const Point& b1);

}  // namespace safeset::traffic
