#include "safeset/traffic/commonroad_reader.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <boost/geometry.hpp>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <system_error>
#include <utility>

#include "safeset/core/error.hpp"

namespace safeset::traffic {
namespace {

using pugi::xml_node;

bool named(const xml_node& node, const char* name) { return std::strcmp(node.name(), name) == 0; }

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

/// Text from the file, shortened and with control bytes replaced, so that an error message
/// stays one readable line whatever the input.
std::string printable(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (s.size() > kMax) out += "...";
  return out;
}
std::string quote(std::string_view s) { return "'" + printable(s) + "'"; }

// Names of the XSD's element and value lists the reader checks against.
constexpr std::initializer_list<const char*> kOptionalStateFields = {
    "yawRate", "slipAngle", "steeringAngle", "rollAngle", "rollRate", "pitchAngle", "pitchRate",
    "velocityY", "positionZ", "velocityZ", "rollAngleFront", "rollRateFront", "velocityYFront",
    "positionZFront", "velocityZFront", "rollAngleRear", "rollRateRear", "velocityYRear", "positionZRear",
    "velocityZRear", "leftFrontWheelAngularSpeed", "rightFrontWheelAngularSpeed", "leftRearWheelAngularSpeed",
    "rightRearWheelAngularSpeed", "deltaYFront", "deltaYRear", "curvature", "curvatureChange", "jerk", "jounce"};
constexpr std::initializer_list<const char*> kTypes2018b = {
    "unknown", "parkedVehicle", "constructionZone", "roadBoundary", "car", "truck",
    "bus", "bicycle", "pedestrian", "priorityVehicle", "train"};
constexpr std::initializer_list<const char*> kTypesStatic = {"unknown", "parkedVehicle", "constructionZone",
                                                             "roadBoundary"};
constexpr std::initializer_list<const char*> kTypesDynamic = {
    "unknown", "car", "truck", "bus", "motorcycle", "bicycle", "pedestrian", "priorityVehicle", "train", "taxi"};
constexpr std::initializer_list<const char*> kTypesEnvironment = {"unknown", "building", "pillar", "median_strip"};
/// Maximum-speed signs whose additionalValue is the limit in m/s: German 274 (also used by
/// the other European scenarios) and 274.1 (zone), US R2-1, Spanish r301.
constexpr std::initializer_list<const char*> kMaxSpeedSigns = {"274", "274.1", "R2-1", "r301"};

bool oneOf(std::string_view s, std::initializer_list<const char*> list) {
  return std::any_of(list.begin(), list.end(), [&](const char* e) { return s == e; });
}

/// Allowed child element: its name and whether it may occur more than once.
struct ChildRule {
  const char* name;
  bool repeatable = false;
};

/// A reference (ref attribute) to check once all targets are read.
struct PendingRef {
  int target = 0;
  xml_node node;
  std::string referrer;  ///< e.g. "lanelet 12"
};

struct LaneletEntry {
  Lanelet lanelet;
  std::vector<std::pair<int, xml_node>> sign_refs;
};

class Reader {
 public:
  Reader(std::string_view text, std::string_view source) : text_(text), source_(source) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') newlines_.push_back(i);
  }

  Scenario read();

 private:
  std::string_view text_;
  std::string source_;
  std::vector<std::size_t> newlines_;
  std::string version_;
  std::map<int, xml_node> ids_;  ///< every id read so far, for the uniqueness check

  // ---- diagnostics -------------------------------------------------------------------
  [[nodiscard]] std::size_t lineAt(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    const auto it = std::lower_bound(newlines_.begin(), newlines_.end(), static_cast<std::size_t>(offset));
    return static_cast<std::size_t>(it - newlines_.begin()) + 1;
  }
  [[nodiscard]] std::string where(const xml_node& node) const {
    const std::size_t line = lineAt(node.offset_debug());
    std::string s = source_ + ":";
    if (line > 0) s += std::to_string(line) + ":";
    const std::string_view name = node.type() == pugi::node_element ? node.name() : "document";
    return s + " <" + printable(name) + ">";
  }
  [[noreturn]] void fail(const xml_node& node, const std::string& what) const {
    throw Error(ErrorCode::InvalidInput, where(node) + ": " + what);
  }

  // ---- structure ---------------------------------------------------------------------
  /// Every child must be an element named in `rules` (singletons at most once); no text.
  void checkChildren(const xml_node& node, std::initializer_list<ChildRule> rules,
                     std::initializer_list<const char*> also_allowed = {}) const {
    std::vector<int> seen(rules.size(), 0);
    for (const xml_node& child : node.children()) {
      if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata)
        fail(node, "unexpected text " + quote(trim(child.value())));
      if (child.type() != pugi::node_element) continue;
      std::size_t k = 0;
      for (const ChildRule& rule : rules) {
        if (named(child, rule.name)) break;
        ++k;
      }
      if (k == rules.size()) {
        if (oneOf(child.name(), also_allowed)) continue;
        fail(child, std::string("unknown element in <") + node.name() + ">");
      }
      if (++seen[k] > 1 && !std::data(rules)[k].repeatable)
        fail(child, std::string("more than one <") + child.name() + "> in <" + node.name() + ">");
    }
  }
  [[nodiscard]] xml_node required(const xml_node& parent, const char* name) const {
    const xml_node child = parent.child(name);
    if (!child) fail(parent, std::string("missing <") + name + ">");
    return child;
  }
  [[nodiscard]] std::string_view leafText(const xml_node& node) const {
    std::string_view text;
    int pieces = 0;
    for (const xml_node& child : node.children()) {
      if (child.type() == pugi::node_element) fail(child, std::string("unexpected element in <") + node.name() + ">");
      if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
        text = child.value();
        ++pieces;
      }
    }
    if (pieces > 1) fail(node, "value split by markup");
    return trim(text);
  }

  // ---- values ------------------------------------------------------------------------
  [[nodiscard]] double parseNumber(std::string_view s, const xml_node& node, const std::string& what) const {
    std::string_view digits = trim(s);
    const bool plus = !digits.empty() && digits.front() == '+';  // xs:decimal allows '+'
    if (plus) digits.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (digits.empty() || (plus && (digits.front() == '+' || digits.front() == '-')) ||
        ec == std::errc::invalid_argument || end != digits.data() + digits.size())
      fail(node, what + " is not a number: " + quote(s));
    if (ec == std::errc::result_out_of_range) fail(node, what + " is out of range: " + quote(s));
    if (!std::isfinite(v)) fail(node, what + " is not finite: " + quote(s));
    return v;
  }
  [[nodiscard]] int parseInt(std::string_view s, const xml_node& node, const std::string& what) const {
    std::string_view digits = trim(s);
    const bool plus = !digits.empty() && digits.front() == '+';
    if (plus) digits.remove_prefix(1);
    long long v = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (digits.empty() || (plus && (digits.front() == '+' || digits.front() == '-')) ||
        ec == std::errc::invalid_argument || end != digits.data() + digits.size())
      fail(node, what + " is not an integer: " + quote(s));
    if (ec == std::errc::result_out_of_range || v < std::numeric_limits<int>::min() ||
        v > std::numeric_limits<int>::max())
      fail(node, what + " is out of range: " + quote(s));
    return static_cast<int>(v);
  }
  [[nodiscard]] double number(const xml_node& node) const { return parseNumber(leafText(node), node, "value"); }
  [[nodiscard]] double positive(const xml_node& node) const {
    const double v = number(node);
    if (!(v > 0.0)) fail(node, "must be positive, got " + quote(leafText(node)));
    return v;
  }
  [[nodiscard]] std::string_view attribute(const xml_node& node, const char* name) const {
    const pugi::xml_attribute a = node.attribute(name);
    if (!a) fail(node, std::string("missing attribute '") + name + "'");
    return a.value();
  }
  [[nodiscard]] int intAttribute(const xml_node& node, const char* name) const {
    return parseInt(attribute(node, name), node, std::string("attribute '") + name + "'");
  }
  /// An id attribute, registered for the uniqueness check across the file.
  int idAttribute(const xml_node& node) {
    const int id = intAttribute(node, "id");
    const auto [it, inserted] = ids_.emplace(id, node);
    if (!inserted)
      fail(node, "duplicate id " + std::to_string(id) + " (also used at line " +
                     std::to_string(lineAt(it->second.offset_debug())) + ")");
    return id;
  }

  // ---- geometry ----------------------------------------------------------------------
  Point point(const xml_node& node) const {
    if (version_ == "2018b")
      checkChildren(node, {{"x"}, {"y"}});
    else
      checkChildren(node, {{"x"}, {"y"}, {"z"}});
    if (const xml_node z = node.child("z")) (void)number(z);
    return {number(required(node, "x")), number(required(node, "y"))};
  }
  Polyline bound(const xml_node& node) const {
    checkChildren(node, {{"point", true}, {"lineMarking"}});
    Polyline points;
    for (const xml_node& p : node.children("point")) points.push_back(point(p));
    if (points.size() < 2) fail(node, "a border needs at least 2 <point>s, got " + std::to_string(points.size()));
    return points;
  }
  Rectangle rectangle(const xml_node& node) const {
    checkChildren(node, {{"length"}, {"width"}, {"orientation"}, {"center"}});
    Rectangle r;
    r.length = positive(required(node, "length"));
    r.width = positive(required(node, "width"));
    if (const xml_node o = node.child("orientation")) r.orientation = number(o);
    if (const xml_node c = node.child("center")) r.center = point(c);
    return r;
  }
  Circle circle(const xml_node& node) const {
    checkChildren(node, {{"radius"}, {"center"}});
    Circle c;
    c.radius = positive(required(node, "radius"));
    if (const xml_node center = node.child("center")) c.center = point(center);
    return c;
  }
  Polygon polygon(const xml_node& node) const {
    checkChildren(node, {{"point", true}});
    Polygon poly;
    for (const xml_node& p : node.children("point")) poly.vertices.push_back(point(p));
    if (poly.vertices.size() >= 2 && poly.vertices.front() == poly.vertices.back()) poly.vertices.pop_back();
    if (poly.vertices.size() < 3) fail(node, "a polygon needs at least 3 distinct <point>s");
    const std::size_t n = poly.vertices.size();
    double twice_area = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Point& a = poly.vertices[i];
      const Point& b = poly.vertices[(i + 1) % n];
      twice_area += a.x() * b.y() - a.y() * b.x();
    }
    if (twice_area < 0.0) std::reverse(poly.vertices.begin(), poly.vertices.end());
    namespace bg = boost::geometry;
    using BgPoint = bg::model::d2::point_xy<double>;
    bg::model::polygon<BgPoint, false, false> shape;  // counter-clockwise, open
    for (const Point& v : poly.vertices) shape.outer().emplace_back(v.x(), v.y());
    if (!bg::is_valid(shape)) fail(node, "polygon is degenerate or self-intersecting");
    bool convex = true;
    for (std::size_t i = 0; i < n && convex; ++i) {
      const Point e1 = poly.vertices[(i + 1) % n] - poly.vertices[i];
      const Point e2 = poly.vertices[(i + 2) % n] - poly.vertices[(i + 1) % n];
      convex = e1.x() * e2.y() - e1.y() * e2.x() >= 0.0;
    }
    poly.convex = convex;  // all left turns and simple (checked above): convex
    return poly;
  }
  /// Shapes of a <shape> or a set-valued <position>; lanelet references go to `lanelets`.
  Shape shapes(const xml_node& node, std::vector<PendingRef>* lanelets, const std::string& referrer) const {
    Shape shape;
    if (lanelets)
      checkChildren(node, {{"rectangle", true}, {"circle", true}, {"polygon", true}, {"lanelet", true}});
    else
      checkChildren(node, {{"rectangle", true}, {"circle", true}, {"polygon", true}});
    bool any = false;
    for (const xml_node& child : node.children()) {
      if (child.type() != pugi::node_element) continue;
      any = true;
      if (named(child, "rectangle")) shape.rectangles.push_back(rectangle(child));
      if (named(child, "circle")) shape.circles.push_back(circle(child));
      if (named(child, "polygon")) shape.polygons.push_back(polygon(child));
      if (named(child, "lanelet")) lanelets->push_back({intAttribute(child, "ref"), child, referrer});
    }
    if (!any) fail(node, "empty shape");
    return shape;
  }

  // ---- states ------------------------------------------------------------------------
  /// The <exact> value of a decimalExactOrInterval; intervals are rejected because the
  /// occupancy models need the exact state (taking e.g. the midpoint would not be sound).
  double exact(const xml_node& node) const {
    checkChildren(node, {{"exact"}, {"intervalStart"}, {"intervalEnd"}});
    if (node.child("intervalStart") || node.child("intervalEnd"))
      fail(node, "an interval is not supported here: this state must be exact");
    return number(required(node, "exact"));
  }
  int exactTime(const xml_node& node) const {
    checkChildren(node, {{"exact"}, {"intervalStart"}, {"intervalEnd"}});
    if (node.child("intervalStart") || node.child("intervalEnd"))
      fail(node, "an interval is not supported here: this time step must be exact");
    const xml_node e = required(node, "exact");
    const int t = parseInt(leafText(e), e, "time step");
    if (t < 0) fail(e, "time step must be >= 0, got " + std::to_string(t));
    return t;
  }
  ValueInterval interval(const xml_node& node, bool integral) const {
    checkChildren(node, {{"exact"}, {"intervalStart"}, {"intervalEnd"}});
    const auto value = [&](const xml_node& n) {
      return integral ? static_cast<double>(parseInt(leafText(n), n, "time step")) : number(n);
    };
    ValueInterval v;
    if (const xml_node e = node.child("exact")) {
      if (node.child("intervalStart") || node.child("intervalEnd")) fail(node, "both <exact> and an interval");
      v.lo = v.hi = value(e);
    } else {
      v.lo = value(required(node, "intervalStart"));
      v.hi = value(required(node, "intervalEnd"));
      if (v.lo > v.hi) fail(node, "intervalStart > intervalEnd");
    }
    return v;
  }
  /// An exact state: obstacle initial/trajectory state or planning-problem initial state.
  ObstacleState state(const xml_node& node, bool velocity_required) const {
    checkChildren(node, {{"position"}, {"orientation"}, {"time"}, {"velocity"}, {"acceleration"}},
                  kOptionalStateFields);
    ObstacleState s;
    const xml_node position = required(node, "position");
    checkChildren(position, {{"point"}, {"rectangle", true}, {"circle", true}, {"polygon", true}, {"lanelet", true}});
    const xml_node p = position.child("point");
    for (const xml_node& child : position.children())
      if (!p || (child.type() == pugi::node_element && !named(child, "point")))
        fail(position, "an exact <point> position is required here (set-valued positions are not supported)");
    s.position = point(p);
    s.orientation = exact(required(node, "orientation"));
    s.time_step = exactTime(required(node, "time"));
    if (const xml_node v = node.child("velocity"))
      s.velocity = exact(v);
    else if (velocity_required)
      fail(node, "missing <velocity> (required for dynamic obstacles and planning problems)");
    if (const xml_node a = node.child("acceleration")) s.acceleration = exact(a);
    return s;
  }

  // ---- top-level elements ------------------------------------------------------------
  LaneletEntry lanelet(const xml_node& node, std::vector<PendingRef>& refs) {
    if (version_ == "2018b")
      checkChildren(node, {{"leftBound"}, {"rightBound"}, {"predecessor", true}, {"successor", true},
                           {"adjacentLeft"}, {"adjacentRight"}, {"speedLimit"}});
    else
      checkChildren(node, {{"leftBound"}, {"rightBound"}, {"predecessor", true}, {"successor", true},
                           {"adjacentLeft"}, {"adjacentRight"}, {"stopLine"}, {"laneletType", true},
                           {"userOneWay", true}, {"userBidirectional", true}, {"trafficSignRef", true},
                           {"trafficLightRef", true}});
    LaneletEntry entry;
    Lanelet& l = entry.lanelet;
    l.id = idAttribute(node);
    if (l.id < 0) fail(node, "lanelet ids must be >= 0 (-1 marks 'no neighbour')");
    const std::string me = "lanelet " + std::to_string(l.id);
    l.left_border = bound(required(node, "leftBound"));
    l.right_border = bound(required(node, "rightBound"));
    if (l.left_border.size() != l.right_border.size())
      fail(node, "leftBound has " + std::to_string(l.left_border.size()) + " points, rightBound " +
                     std::to_string(l.right_border.size()) + " (must be equal)");
    for (const xml_node& child : node.children()) {
      if (named(child, "predecessor") || named(child, "successor")) {
        checkChildren(child, {});
        const int ref = intAttribute(child, "ref");
        (named(child, "predecessor") ? l.predecessors : l.successors).push_back(ref);
        refs.push_back({ref, child, me});
      } else if (named(child, "adjacentLeft") || named(child, "adjacentRight")) {
        checkChildren(child, {});
        AdjacentLanelet& adj = named(child, "adjacentLeft") ? l.adjacent_left : l.adjacent_right;
        adj.id = intAttribute(child, "ref");
        const std::string_view dir = attribute(child, "drivingDir");
        if (dir != "same" && dir != "opposite")
          fail(child, "drivingDir must be 'same' or 'opposite', got " + quote(dir));
        adj.same_direction = dir == "same";
        refs.push_back({adj.id, child, me});
      } else if (named(child, "speedLimit")) {
        l.speed_limit = positive(child);
      } else if (named(child, "laneletType")) {
        const std::string_view type = leafText(child);
        if (type.empty()) fail(child, "empty lanelet type");
        l.types.emplace_back(type);
      } else if (named(child, "trafficSignRef")) {
        checkChildren(child, {});
        entry.sign_refs.emplace_back(intAttribute(child, "ref"), child);
      }
    }
    return entry;
  }

  /// Traffic sign id -> its largest maximum speed (m/s), or none if it sets no limit.
  std::pair<int, double> trafficSign(const xml_node& node) {
    checkChildren(node, {{"trafficSignElement", true}, {"position"}, {"virtual", true}});
    const int id = idAttribute(node);
    if (!node.child("trafficSignElement")) fail(node, "missing <trafficSignElement>");
    double limit = kNoSpeedLimit;
    for (const xml_node& element : node.children("trafficSignElement")) {
      checkChildren(element, {{"trafficSignID"}, {"additionalValue", true}});
      const xml_node sign_id = required(element, "trafficSignID");
      const std::string_view code = leafText(sign_id);
      if (code.empty()) fail(sign_id, "empty traffic sign id");
      std::vector<double> values;
      for (const xml_node& value : element.children("additionalValue")) {
        // Only the values of speed signs are numbers; others (e.g. times, texts) are kept opaque.
        if (oneOf(code, kMaxSpeedSigns)) values.push_back(positive(value));
      }
      if (!oneOf(code, kMaxSpeedSigns)) continue;
      if (values.empty()) fail(element, "maximum-speed sign " + quote(code) + " without <additionalValue>");
      const double v = *std::max_element(values.begin(), values.end());
      limit = limit == kNoSpeedLimit ? v : std::max(limit, v);
    }
    if (const xml_node position = node.child("position")) {
      checkChildren(position, {{"point"}});
      (void)point(required(position, "point"));
    }
    return {id, limit};
  }

  Obstacle obstacle(const xml_node& node) {
    Obstacle o;
    o.id = idAttribute(node);
    std::initializer_list<const char*> types = kTypes2018b;
    if (named(node, "obstacle")) {
      checkChildren(node, {{"role"}, {"type"}, {"shape"}, {"initialState"}, {"trajectory"}, {"occupancySet"}});
      const xml_node role = required(node, "role");
      const std::string_view r = leafText(role);
      if (r != "static" && r != "dynamic") fail(role, "role must be 'static' or 'dynamic', got " + quote(r));
      o.role = r == "static" ? ObstacleRole::Static : ObstacleRole::Dynamic;
    } else if (named(node, "dynamicObstacle")) {
      checkChildren(node, {{"type"}, {"shape"}, {"initialState"}, {"initialSignalState"}, {"trajectory"},
                           {"occupancySet"}, {"signalSeries"}});
      o.role = ObstacleRole::Dynamic;
      types = kTypesDynamic;
      if (!node.child("trajectory") && !node.child("occupancySet")) fail(node, "missing <trajectory>");
    } else if (named(node, "staticObstacle")) {
      checkChildren(node, {{"type"}, {"shape"}, {"initialState"}});
      o.role = ObstacleRole::Static;
      types = kTypesStatic;
    } else {  // environmentObstacle: a static body given by its absolute shape
      checkChildren(node, {{"type"}, {"shape"}});
      o.role = ObstacleRole::Static;
      types = kTypesEnvironment;
    }
    const xml_node type = required(node, "type");
    o.type = leafText(type);
    if (!oneOf(o.type, types)) fail(type, "unknown obstacle type " + quote(o.type));
    o.shape = shapes(required(node, "shape"), nullptr, "");
    if (named(node, "environmentObstacle")) return o;  // initial state: origin, orientation 0
    const bool dynamic = o.role == ObstacleRole::Dynamic;
    o.initial = state(required(node, "initialState"), dynamic);
    if (const xml_node occupancy = node.child("occupancySet"))
      fail(occupancy, "occupancy-set predictions are not supported (an exact <trajectory> is required)");
    if (const xml_node trajectory = node.child("trajectory")) {
      checkChildren(trajectory, {{"state", true}});
      if (!trajectory.child("state")) fail(trajectory, "empty trajectory");
      int last = o.initial.time_step;
      for (const xml_node& s : trajectory.children("state")) {
        o.trajectory.push_back(state(s, dynamic));
        const int t = o.trajectory.back().time_step;
        if (t <= last)
          fail(s, "time step " + std::to_string(t) + " does not follow the previous state's " + std::to_string(last));
        last = t;
      }
    }
    return o;
  }

  PlanningProblem planningProblem(const xml_node& node, std::vector<PendingRef>& refs) {
    checkChildren(node, {{"initialState"}, {"goalState", true}});
    PlanningProblem p;
    p.id = idAttribute(node);
    const std::string me = "planning problem " + std::to_string(p.id);
    const xml_node initial = required(node, "initialState");
    p.initial = state(initial, true);
    for (const char* field : {"yawRate", "slipAngle"})  // exact, not needed by the traffic layer
      if (const xml_node f = initial.child(field)) (void)exact(f);
    if (!node.child("goalState")) fail(node, "missing <goalState>");
    for (const xml_node& g : node.children("goalState")) {
      checkChildren(g, {{"time"}, {"position"}, {"orientation"}, {"velocity"}});
      GoalState goal;
      goal.time_step = interval(required(g, "time"), true);
      if (const xml_node position = g.child("position")) {
        std::vector<PendingRef> lanelets;
        goal.position = shapes(position, &lanelets, me);
        for (const PendingRef& r : lanelets) goal.lanelets.push_back(r.target);
        refs.insert(refs.end(), lanelets.begin(), lanelets.end());
      }
      if (const xml_node o = g.child("orientation")) goal.orientation = interval(o, false);
      if (const xml_node v = g.child("velocity")) goal.velocity = interval(v, false);
      p.goals.push_back(std::move(goal));
    }
    return p;
  }
};

Scenario Reader::read() {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    const std::size_t line = lineAt(parsed.offset);
    throw Error(ErrorCode::InvalidInput, source_ + ":" + (line > 0 ? std::to_string(line) + ":" : "") +
                                             " XML syntax error: " + parsed.description());
  }
  xml_node root;
  for (const xml_node& child : doc.children()) {
    if (child.type() != pugi::node_element) continue;
    if (root) fail(child, "more than one root element");
    root = child;
  }
  if (!named(root, "commonRoad")) fail(root, "the root element must be <commonRoad>");
  version_ = attribute(root, "commonRoadVersion");
  if (version_ != "2018b" && version_ != "2020a")
    fail(root, "unsupported commonRoadVersion " + quote(version_) + " (supported: 2018b, 2020a)");

  Scenario scenario;
  scenario.version = version_;
  scenario.benchmark_id = attribute(root, "benchmarkID");
  scenario.source = root.attribute("source").as_string();
  scenario.dt = parseNumber(attribute(root, "timeStepSize"), root, "attribute 'timeStepSize'");
  if (!(scenario.dt > 0.0)) fail(root, "timeStepSize must be positive");

  std::vector<LaneletEntry> lanelets;
  std::vector<PendingRef> lanelet_refs;
  std::map<int, double> signs;
  const bool v2018 = version_ == "2018b";
  for (const xml_node& child : root.children()) {
    if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata)
      fail(root, "unexpected text " + quote(trim(child.value())));
    if (child.type() != pugi::node_element) continue;
    if (named(child, "lanelet")) {
      lanelets.push_back(lanelet(child, lanelet_refs));
    } else if (named(child, "planningProblem")) {
      scenario.planning_problems.push_back(planningProblem(child, lanelet_refs));
    } else if (v2018 && named(child, "obstacle")) {
      scenario.obstacles.push_back(obstacle(child));
    } else if (!v2018 && (named(child, "dynamicObstacle") || named(child, "staticObstacle") ||
                          named(child, "environmentObstacle"))) {
      scenario.obstacles.push_back(obstacle(child));
    } else if (!v2018 && named(child, "trafficSign")) {
      signs.insert(trafficSign(child));
    } else if (!v2018 && named(child, "phantomObstacle")) {
      fail(child, "phantom obstacles (occupancy sets only) are not supported");
    } else if (!v2018 && (named(child, "location") || named(child, "scenarioTags") ||
                          named(child, "trafficLight") || named(child, "intersection"))) {
      // valid CommonRoad content the traffic layer does not use
    } else {
      fail(child, "unknown element in a " + version_ + " scenario");
    }
  }
  if (lanelets.empty()) fail(root, "no <lanelet>");

  // Speed limits from the referenced signs: the largest, so that the lane-following model's
  // furthest reach stays an over-approximation.
  for (LaneletEntry& e : lanelets) {
    for (const auto& [ref, node] : e.sign_refs) {
      const auto it = signs.find(ref);
      if (it == signs.end())
        fail(node, "traffic sign " + std::to_string(ref) + " (referenced by lanelet " + std::to_string(e.lanelet.id) +
                       ") does not exist");
      if (it->second == kNoSpeedLimit) continue;
      double& limit = e.lanelet.speed_limit;
      limit = limit == kNoSpeedLimit ? it->second : std::max(limit, it->second);
    }
  }
  std::sort(lanelets.begin(), lanelets.end(),
            [](const LaneletEntry& a, const LaneletEntry& b) { return a.lanelet.id < b.lanelet.id; });
  scenario.lanelets.reserve(lanelets.size());
  for (LaneletEntry& e : lanelets) scenario.lanelets.push_back(std::move(e.lanelet));
  for (const PendingRef& r : lanelet_refs)
    if (!scenario.lanelet(r.target))
      fail(r.node, "lanelet " + std::to_string(r.target) + " (referenced by " + r.referrer + ") does not exist");
  return scenario;
}

}  // namespace

Scenario parseCommonRoad(std::string_view xml_text, std::string_view source_name) {
  return Reader(xml_text, source_name).read();
}

Scenario readCommonRoad(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(ErrorCode::IoError, "'" + path + "' is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::IoError, "cannot open CommonRoad file '" + path + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error(ErrorCode::IoError, "cannot read CommonRoad file '" + path + "'");
  const std::string text = buffer.str();
  return parseCommonRoad(text, path);
}

}  // namespace safeset::traffic
