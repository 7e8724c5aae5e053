#pragma once
/// 2-D geometry of the traffic layer: points, polylines and polygons in the road plane
/// (metres, CommonRoad's global X-Y frame). Convex polygons are handled directly (separating
/// axes, convex clipping); general, possibly non-convex polygons (lane sections of M3) with
/// Boost.Geometry (TRAFFIC.md, "Geometry cost").
#include <Eigen/Core>

#include <vector>

namespace safeset::traffic {

using Point = Eigen::Vector2d;
using Polyline = std::vector<Point>;

/// Simple polygon, vertices counter-clockwise, first vertex not repeated at the end.
/// `convex` is true when the constructor of the polygon guarantees convexity (then the fast
/// convex routines apply); otherwise it may be non-convex but must not self-intersect.
struct Polygon {
  std::vector<Point> vertices;
  bool convex = false;
};

}  // namespace safeset::traffic
