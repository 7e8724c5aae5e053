#include "safeset/traffic/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

// Boost.Geometry 1.74 trips -Wmaybe-uninitialized in its rescale policy (a false positive
// in inlined library code); silenced for this file only, where the calls are instantiated.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// No integer rescaling of coordinates (it moves intersection points by ~1e-7 relative; later
// Boost versions dropped it): plain floating point, as in the convex routines.
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#include <boost/geometry/algorithms/correct.hpp>
#include <boost/geometry/algorithms/intersection.hpp>
#include <boost/geometry/algorithms/intersects.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

namespace safeset::traffic {
namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint>;  // clockwise, closed
using BMultiPolygon = bg::model::multi_polygon<BPolygon>;

/// Separation below which touching counts as overlap (conservative collision checks).
constexpr double kTouchTolerance = 1e-9;

BPolygon toBoost(const Polygon& p) {
  BPolygon out;
  auto& ring = out.outer();
  ring.reserve(p.vertices.size() + 1);
  for (const Point& v : p.vertices) ring.emplace_back(v.x(), v.y());
  if (!p.vertices.empty()) ring.emplace_back(p.vertices.front().x(), p.vertices.front().y());
  bg::correct(out);
  return out;
}

Polygon fromBoostOuter(const BPolygon& p) {
  // Holes are dropped: the outer ring is a superset (sound for occupancies).
  Polygon out;
  const auto& ring = p.outer();
  if (ring.size() < 4) return out;
  out.vertices.reserve(ring.size() - 1);
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) out.vertices.emplace_back(ring[i].x(), ring[i].y());
  std::reverse(out.vertices.begin(), out.vertices.end());  // Boost's clockwise -> counter-clockwise
  return out;
}

/// Projection interval of a polygon onto an axis.
void project(const std::vector<Point>& v, const Point& axis, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const Point& p : v) {
    const double s = axis.dot(p);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
}

/// True if some edge normal of `edges_of` separates a and b by more than the tolerance.
bool separatedByEdgesOf(const std::vector<Point>& edges_of, const std::vector<Point>& a, const std::vector<Point>& b) {
  const std::size_t n = edges_of.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point e = edges_of[(i + 1) % n] - edges_of[i];
    const Point axis(-e.y(), e.x());  // not normalized: the tolerance is scaled instead
    double alo = 0, ahi = 0, blo = 0, bhi = 0;
    project(a, axis, alo, ahi);
    project(b, axis, blo, bhi);
    const double tol = kTouchTolerance * std::abs(e.x()) + kTouchTolerance * std::abs(e.y());
    if (alo - bhi > tol || blo - ahi > tol) return true;
  }
  return false;
}

double pointSegmentDistance(const Point& p, const Point& a, const Point& b) {
  const Point ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

double signedArea(const std::vector<Point>& v) {
  const std::size_t n = v.size();
  if (n < 3) return 0.0;
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = v[i];
    const Point& b = v[(i + 1) % n];
    s += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * s;
}

double area(const Polygon& polygon) { return std::abs(signedArea(polygon.vertices)); }

Box boundingBox(const Polygon& polygon) {
  const double inf = std::numeric_limits<double>::infinity();
  Box box{Point(inf, inf), Point(-inf, -inf)};
  for (const Point& p : polygon.vertices) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

Polygon convexHull(std::vector<Point> points) {
  std::sort(points.begin(), points.end(),
            [](const Point& a, const Point& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  Polygon hull;
  hull.convex = true;
  const std::size_t n = points.size();
  if (n < 3) {
    hull.vertices = std::move(points);
    return hull;
  }
  std::vector<Point>& h = hull.vertices;
  h.resize(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {  // lower chain
    while (k >= 2 && cross(h[k - 2], h[k - 1], points[i]) <= 0.0) --k;
    h[k++] = points[i];
  }
  for (std::size_t i = n - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(h[k - 2], h[k - 1], points[i]) <= 0.0) --k;
    h[k++] = points[i];
  }
  h.resize(k - 1);  // the last point equals the first
  return hull;
}

Polygon orientedRectangle(const Point& center, double length, double width, double orientation) {
  const Point u = Point(std::cos(orientation), std::sin(orientation)) * (0.5 * length);
  const Point n = Point(-std::sin(orientation), std::cos(orientation)) * (0.5 * width);
  return Polygon{{center - u - n, center + u - n, center + u + n, center - u + n}, true};
}

bool contains(const Polygon& polygon, const Point& p) {
  const auto& v = polygon.vertices;
  const std::size_t n = v.size();
  if (n < 3) return false;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    if (pointSegmentDistance(p, v[j], v[i]) <= kTouchTolerance) return true;
    if ((v[i].y() > p.y()) != (v[j].y() > p.y())) {
      const double x = v[j].x() + (p.y() - v[j].y()) * (v[i].x() - v[j].x()) / (v[i].y() - v[j].y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

bool convexOverlap(const Polygon& a, const Polygon& b) {
  if (a.vertices.empty() || b.vertices.empty()) return false;
  return !separatedByEdgesOf(a.vertices, a.vertices, b.vertices) &&
         !separatedByEdgesOf(b.vertices, a.vertices, b.vertices);
}

Polygon clipHalfPlane(const Polygon& subject, const Point& normal, double offset) {
  Polygon out;
  out.convex = true;
  const auto& in = subject.vertices;
  const std::size_t n = in.size();
  out.vertices.reserve(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = in[i];
    const Point& b = in[(i + 1) % n];
    const double da = normal.dot(a) - offset;
    const double db = normal.dot(b) - offset;
    if (da <= 0.0) out.vertices.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) out.vertices.push_back(a + (da / (da - db)) * (b - a));
  }
  return out;
}

Polygon clipConvex(const Polygon& subject, const Polygon& clip) {
  const auto& c = clip.vertices;
  const std::size_t m = c.size();
  if (m < 3 || subject.vertices.size() < 3) return Polygon{{}, true};
  const double orientation = signedArea(c) >= 0.0 ? 1.0 : -1.0;
  // Ping-pong buffers: one halfplane per clip edge, inside = left of the edge (for CCW).
  std::vector<Point> cur = subject.vertices, next;
  cur.reserve(cur.size() + m);
  next.reserve(cur.size() + m);
  for (std::size_t e = 0; e < m && cur.size() >= 3; ++e) {
    const Point& p = c[e];
    const Point& q = c[(e + 1) % m];
    next.clear();
    const std::size_t n = cur.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point& a = cur[i];
      const Point& b = cur[(i + 1) % n];
      const double da = -orientation * cross(p, q, a);  // <= 0 inside
      const double db = -orientation * cross(p, q, b);
      if (da <= 0.0) next.push_back(a);
      if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) next.push_back(a + (da / (da - db)) * (b - a));
    }
    cur.swap(next);
  }
  if (cur.size() < 3) cur.clear();
  return Polygon{std::move(cur), true};
}

Polygon minkowskiSum(const Polygon& a, const Polygon& b) {
  const auto& p = a.vertices;
  const auto& q = b.vertices;
  if (p.empty() || q.empty()) return Polygon{{}, true};
  if (p.size() < 3 || q.size() < 3) {  // degenerate summand: hull of all pairwise sums
    std::vector<Point> sums;
    sums.reserve(p.size() * q.size());
    for (const Point& x : p)
      for (const Point& y : q) sums.push_back(x + y);
    return convexHull(std::move(sums));
  }
  // Counter-clockwise copies starting at the lowest (then leftmost) vertex.
  const auto prepare = [](const std::vector<Point>& v) {
    std::vector<Point> out = v;
    if (signedArea(out) < 0.0) std::reverse(out.begin(), out.end());
    const auto lowest = std::min_element(out.begin(), out.end(), [](const Point& x, const Point& y) {
      return x.y() < y.y() || (x.y() == y.y() && x.x() < y.x());
    });
    std::rotate(out.begin(), lowest, out.end());
    return out;
  };
  const std::vector<Point> pa = prepare(p), qa = prepare(q);
  const std::size_t n = pa.size(), m = qa.size();
  Polygon sum;
  sum.convex = true;
  sum.vertices.reserve(n + m);
  std::size_t i = 0, j = 0;
  while (i < n || j < m) {
    sum.vertices.push_back(pa[i % n] + qa[j % m]);
    const Point ep = pa[(i + 1) % n] - pa[i % n];
    const Point eq = qa[(j + 1) % m] - qa[j % m];
    const double c = ep.x() * eq.y() - ep.y() * eq.x();
    if (j >= m || (i < n && c > 0.0)) {
      ++i;
    } else if (i >= n || c < 0.0) {
      ++j;
    } else {
      ++i;
      ++j;
    }
  }
  return sum;
}

Polygon circumscribedOctagon(const Point& center, double radius) {
  constexpr double kPi = 3.14159265358979323846;
  const double r = radius / std::cos(kPi / 8.0);
  Polygon o;
  o.convex = true;
  o.vertices.reserve(8);
  for (int k = 0; k < 8; ++k) {
    const double angle = kPi / 8.0 + k * kPi / 4.0;
    o.vertices.emplace_back(center.x() + r * std::cos(angle), center.y() + r * std::sin(angle));
  }
  return o;
}

bool overlap(const Polygon& a, const Polygon& b) {
  if (a.vertices.size() < 3 || b.vertices.size() < 3) return false;
  if (!boundingBox(a).overlaps(boundingBox(b))) return false;
  if (a.convex && b.convex) return convexOverlap(a, b);
  return bg::intersects(toBoost(a), toBoost(b));
}

std::vector<Polygon> intersection(const Polygon& a, const Polygon& b) {
  std::vector<Polygon> out;
  if (a.vertices.size() < 3 || b.vertices.size() < 3) return out;
  if (!boundingBox(a).overlaps(boundingBox(b))) return out;
  if (a.convex && b.convex) {
    Polygon c = clipConvex(a, b);
    if (c.vertices.size() >= 3) out.push_back(std::move(c));
    return out;
  }
  BMultiPolygon result;
  bg::intersection(toBoost(a), toBoost(b), result);
  for (const BPolygon& p : result) {
    Polygon q = fromBoostOuter(p);
    if (q.vertices.size() >= 3) out.push_back(std::move(q));
  }
  return out;
}

double segmentDistance(const Point& a0, const Point& a1, const Point& b0, const Point& b1) {
  const double d1 = cross(a0, a1, b0), d2 = cross(a0, a1, b1);
  const double d3 = cross(b0, b1, a0), d4 = cross(b0, b1, a1);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0.0;
  return std::min({pointSegmentDistance(a0, b0, b1), pointSegmentDistance(a1, b0, b1),
                   pointSegmentDistance(b0, a0, a1), pointSegmentDistance(b1, a0, a1)});
}

}  // namespace safeset::traffic
