#include "safeset/plot/svg_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "safeset/core/error.hpp"
#include "safeset/formats/spec_node.hpp"

namespace safeset {

namespace {

// Pixel margins of the plot area inside a panel: room for tick labels, axis labels and title.
constexpr double kMarginLeft = 66.0;
constexpr double kMarginRight = 16.0;
constexpr double kMarginTop = 30.0;
constexpr double kMarginBottom = 50.0;
constexpr double kPadding = 0.05;  // of the content range, on each side

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

std::string exact(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string tickLabel(double v, double step) {
  if (std::abs(v) < 1e-12 * step) v = 0.0;  // no "-0" or "1e-17"
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

void requireFinitePoint(const Point2& p, const char* what) {
  require(std::isfinite(p.x) && std::isfinite(p.y), std::string("svg: ") + what + ": non-finite coordinate");
}

std::string styleAttributes(const Style& s) {
  std::string out;
  out += " fill=\"" + (s.fill ? s.fill->hex() : std::string("none")) + "\"";
  if (s.fill && s.fill_opacity < 1.0) out += " fill-opacity=\"" + num(std::clamp(s.fill_opacity, 0.0, 1.0)) + "\"";
  if (s.stroke) {
    out += " stroke=\"" + s.stroke->hex() + "\" stroke-width=\"" + num(s.stroke_width) + "\"";
    if (s.stroke_opacity < 1.0) out += " stroke-opacity=\"" + num(std::clamp(s.stroke_opacity, 0.0, 1.0)) + "\"";
    if (!s.dash.empty()) out += " stroke-dasharray=\"" + escapeXml(s.dash) + "\"";
    out += " stroke-linejoin=\"round\"";
  } else {
    out += " stroke=\"none\"";
  }
  return out;
}

/// Widens a degenerate range [v, v] so a view can be formed.
void widen(double& lo, double& hi) {
  if (hi - lo > 1e-12 * std::max(1.0, std::max(std::abs(lo), std::abs(hi)))) return;
  const double mid = 0.5 * (lo + hi);
  const double half = std::abs(mid) > 10.0 ? 0.05 * std::abs(mid) : 0.5;
  lo = mid - half;
  hi = mid + half;
}

}  // namespace

std::string Color::hex() const {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", r, g, b);
  return buffer;
}

Color Color::mix(const Color& a, const Color& b, double t) {
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  const auto channel = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround((1.0 - t) * x + t * y));
  };
  return Color{channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
}

Style Style::filled(Color fill, double opacity) {
  Style s;
  s.fill = fill;
  s.fill_opacity = opacity;
  return s;
}

Style Style::outlined(Color stroke, double width) {
  Style s;
  s.stroke = stroke;
  s.stroke_width = width;
  return s;
}

Style Style::filledOutlined(Color fill, double opacity, Color stroke, double width) {
  Style s = filled(fill, opacity);
  s.stroke = stroke;
  s.stroke_width = width;
  return s;
}

void WorldBox::include(const Point2& p) {
  if (empty()) {
    x_min = x_max = p.x;
    y_min = y_max = p.y;
    return;
  }
  x_min = std::min(x_min, p.x);
  x_max = std::max(x_max, p.x);
  y_min = std::min(y_min, p.y);
  y_max = std::max(y_max, p.y);
}

void WorldBox::include(const WorldBox& other) {
  if (other.empty()) return;
  include(Point2{other.x_min, other.y_min});
  include(Point2{other.x_max, other.y_max});
}

Point2 PanelTransform::toPixel(const Point2& world) const {
  const double sx = width / (view.x_max - view.x_min);
  const double sy = height / (view.y_max - view.y_min);
  return Point2{left + (world.x - view.x_min) * sx, top + (view.y_max - world.y) * sy};
}

void SvgPanel::setAxisLabels(std::string x_label, std::string y_label) {
  x_label_ = std::move(x_label);
  y_label_ = std::move(y_label);
}

void SvgPanel::setLimits(const WorldBox& view) {
  require(std::isfinite(view.x_min) && std::isfinite(view.x_max) && std::isfinite(view.y_min) &&
              std::isfinite(view.y_max) && view.x_min < view.x_max && view.y_min < view.y_max,
          "svg: panel limits: need finite x_min < x_max and y_min < y_max");
  limits_ = view;
}

void SvgPanel::polygon(const std::vector<Point2>& points, const Style& style) {
  require(!points.empty(), "svg: polygon: no points");
  for (const Point2& p : points) {
    requireFinitePoint(p, "polygon");
    content_.include(p);
  }
  items_.push_back(Item{Kind::Polygon, points, style, 0.0, {}, {}});
}

void SvgPanel::polyline(const std::vector<Point2>& points, const Style& style) {
  require(points.size() >= 2, "svg: polyline: needs at least 2 points");
  for (const Point2& p : points) {
    requireFinitePoint(p, "polyline");
    content_.include(p);
  }
  items_.push_back(Item{Kind::Polyline, points, style, 0.0, {}, {}});
}

void SvgPanel::marker(const Point2& center, double radius_px, const Style& style) {
  requireFinitePoint(center, "marker");
  require(std::isfinite(radius_px) && radius_px > 0.0, "svg: marker: radius must be positive");
  content_.include(center);
  items_.push_back(Item{Kind::Marker, {center}, style, radius_px, {}, {}});
}

void SvgPanel::text(const Point2& at, std::string content, double size_px, std::string anchor, Color color) {
  requireFinitePoint(at, "text");
  require(anchor == "start" || anchor == "middle" || anchor == "end", "svg: text: anchor must be start, middle or end");
  items_.push_back(Item{Kind::Text, {at}, Style::filled(color), size_px, std::move(content), std::move(anchor)});
}

SvgFigure::SvgFigure(int rows, int cols, double panel_width, double panel_height, double legend_width)
    : rows_(rows), cols_(cols), panel_width_(panel_width), panel_height_(panel_height), legend_width_(legend_width) {
  require(rows >= 1 && cols >= 1 && rows * cols <= 100, "svg: figure: need 1..100 panels");
  require(panel_width >= 100.0 && panel_width <= 10000.0 && panel_height >= 100.0 && panel_height <= 10000.0,
          "svg: figure: panel width and height must be in [100, 10000] pixels");
  require(legend_width >= 0.0 && legend_width <= 10000.0, "svg: figure: legend width must be in [0, 10000] pixels");
  panels_.resize(static_cast<std::size_t>(rows * cols));
}

SvgPanel& SvgFigure::panel(int row, int col) {
  require(row >= 0 && row < rows_ && col >= 0 && col < cols_, "svg: panel index out of range");
  return panels_[static_cast<std::size_t>(row * cols_ + col)];
}

const SvgPanel& SvgFigure::panel(int row, int col) const {
  require(row >= 0 && row < rows_ && col >= 0 && col < cols_, "svg: panel index out of range");
  return panels_[static_cast<std::size_t>(row * cols_ + col)];
}

void SvgFigure::addLegendEntry(const std::string& label, const Style& style) {
  for (const LegendEntry& e : legend_) {
    if (e.label == label) return;
  }
  legend_.push_back(LegendEntry{label, style});
}

double SvgFigure::legendWidth() const {
  if (!hasLegend()) return 0.0;
  // Wide enough for the longest label at about 7 px per character of the 12 px font.
  std::size_t longest = 0;
  for (const LegendEntry& e : legend_) longest = std::max(longest, e.label.size());
  return std::max(legend_width_, 40.0 + 7.0 * static_cast<double>(longest));
}

double SvgFigure::width() const { return cols_ * panel_width_ + legendWidth(); }
double SvgFigure::height() const { return titleHeight() + rows_ * panel_height_; }

PanelTransform SvgFigure::transform(int row, int col) const {
  const SvgPanel& p = panel(row, col);
  PanelTransform t;
  t.left = col * panel_width_ + kMarginLeft;
  t.top = titleHeight() + row * panel_height_ + kMarginTop;
  t.width = panel_width_ - kMarginLeft - kMarginRight;
  t.height = panel_height_ - kMarginTop - kMarginBottom;
  WorldBox v;
  if (p.limits_) {
    v = *p.limits_;
  } else if (p.content_.empty()) {
    v = WorldBox{-1.0, 1.0, -1.0, 1.0};
  } else {
    v = p.content_;
    widen(v.x_min, v.x_max);
    widen(v.y_min, v.y_max);
    const double px = kPadding * (v.x_max - v.x_min), py = kPadding * (v.y_max - v.y_min);
    v.x_min -= px;
    v.x_max += px;
    v.y_min -= py;
    v.y_max += py;
  }
  if (p.aspect_ == Aspect::Equal) {
    // One scale for both axes: the smaller one; the other range is widened about its middle.
    const double scale = std::min(t.width / (v.x_max - v.x_min), t.height / (v.y_max - v.y_min));
    const double half_x = 0.5 * t.width / scale, half_y = 0.5 * t.height / scale;
    const double mx = 0.5 * (v.x_min + v.x_max), my = 0.5 * (v.y_min + v.y_max);
    v = WorldBox{mx - half_x, mx + half_x, my - half_y, my + half_y};
  }
  t.view = v;
  return t;
}

std::vector<double> niceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(std::isfinite(lo) && std::isfinite(hi) && hi > lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first; k * step <= hi + 1e-9 * step && ticks.size() < 100; k += 1.0) ticks.push_back(k * step);
  return ticks;
}

std::string escapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

void writeSvgFile(const std::string& text, const std::string& path) {
  if (path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) throw Error(ErrorCode::IoError, "cannot write to standard output");
    return;
  }
  writeTextFileAtomically(path, text);
}

std::string SvgFigure::render() const {
  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + num(width()) + "\" height=\"" +
       num(height()) + "\" viewBox=\"0 0 " + num(width()) + " " + num(height()) +
       "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  s += "<rect x=\"0\" y=\"0\" width=\"" + num(width()) + "\" height=\"" + num(height()) + "\" fill=\"#ffffff\"/>\n";
  if (!title_.empty()) {
    s += "<text x=\"" + num(0.5 * cols_ * panel_width_) + "\" y=\"21\" font-size=\"16\" text-anchor=\"middle\">" +
         escapeXml(title_) + "</text>\n";
  }
  for (int row = 0; row < rows_; ++row) {
    for (int col = 0; col < cols_; ++col) {
      const SvgPanel& p = panel(row, col);
      if (p.unused()) continue;  // e.g. the tail of the last row
      const PanelTransform t = transform(row, col);
      const std::string id = "panel" + std::to_string(row * cols_ + col);
      s += "<g id=\"" + id + "\" data-view=\"" + exact(t.view.x_min) + " " + exact(t.view.x_max) + " " +
           exact(t.view.y_min) + " " + exact(t.view.y_max) + "\" data-plot-area=\"" + exact(t.left) + " " +
           exact(t.top) + " " + exact(t.width) + " " + exact(t.height) + "\">\n";
      s += "<clipPath id=\"" + id + "-clip\"><rect x=\"" + num(t.left) + "\" y=\"" + num(t.top) + "\" width=\"" +
           num(t.width) + "\" height=\"" + num(t.height) + "\"/></clipPath>\n";
      // Grid lines and ticks first, so the sets are drawn over them.
      const std::vector<double> xt = niceTicks(t.view.x_min, t.view.x_max);
      const std::vector<double> yt = niceTicks(t.view.y_min, t.view.y_max);
      const double x_step = xt.size() > 1 ? xt[1] - xt[0] : 1.0, y_step = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
      for (const double x : xt) {
        const double px = t.toPixel(Point2{x, 0.0}).x;
        s += "<line x1=\"" + num(px) + "\" y1=\"" + num(t.top) + "\" x2=\"" + num(px) + "\" y2=\"" +
             num(t.top + t.height) + "\" stroke=\"#e6e6e6\" stroke-width=\"1\"/>\n";
        s += "<text x=\"" + num(px) + "\" y=\"" + num(t.top + t.height + 16) +
             "\" font-size=\"11\" text-anchor=\"middle\">" + tickLabel(x, x_step) + "</text>\n";
      }
      for (const double y : yt) {
        const double py = t.toPixel(Point2{0.0, y}).y;
        s += "<line x1=\"" + num(t.left) + "\" y1=\"" + num(py) + "\" x2=\"" + num(t.left + t.width) + "\" y2=\"" +
             num(py) + "\" stroke=\"#e6e6e6\" stroke-width=\"1\"/>\n";
        s += "<text x=\"" + num(t.left - 6) + "\" y=\"" + num(py + 4) + "\" font-size=\"11\" text-anchor=\"end\">" +
             tickLabel(y, y_step) + "</text>\n";
      }
      s += "<g clip-path=\"url(#" + id + "-clip)\">\n";
      for (const SvgPanel::Item& item : p.items_) {
        switch (item.kind) {
          case SvgPanel::Kind::Polygon:
          case SvgPanel::Kind::Polyline: {
            if (item.kind == SvgPanel::Kind::Polygon && item.points.size() == 1) {
              const Point2 c = t.toPixel(item.points.front());
              Style dot = item.style;
              if (!dot.fill) dot.fill = dot.stroke;
              s += "<circle cx=\"" + num(c.x) + "\" cy=\"" + num(c.y) + "\" r=\"2\"" + styleAttributes(dot) + "/>\n";
              break;
            }
            const bool closed = item.kind == SvgPanel::Kind::Polygon && item.points.size() > 2;
            std::string points;
            for (const Point2& w : item.points) {
              const Point2 px = t.toPixel(w);
              if (!points.empty()) points += ' ';
              points += num(px.x);
              points += ',';
              points += num(px.y);
            }
            Style style = item.style;
            if (!closed) {
              style.fill.reset();  // a segment or polyline has no area
              if (!style.stroke) style.stroke = item.style.fill;
            }
            s += std::string(closed ? "<polygon" : "<polyline") + " points=\"" + points + "\"" +
                 styleAttributes(style) + "/>\n";
            break;
          }
          case SvgPanel::Kind::Marker: {
            const Point2 c = t.toPixel(item.points.front());
            s += "<circle cx=\"" + num(c.x) + "\" cy=\"" + num(c.y) + "\" r=\"" + num(item.size) + "\"" +
                 styleAttributes(item.style) + "/>\n";
            break;
          }
          case SvgPanel::Kind::Text: {
            const Point2 a = t.toPixel(item.points.front());
            s += "<text x=\"" + num(a.x) + "\" y=\"" + num(a.y) + "\" font-size=\"" + num(item.size) +
                 "\" text-anchor=\"" + item.anchor + "\" fill=\"" + item.style.fill->hex() + "\">" +
                 escapeXml(item.text) + "</text>\n";
            break;
          }
        }
      }
      s += "</g>\n";
      s += "<rect x=\"" + num(t.left) + "\" y=\"" + num(t.top) + "\" width=\"" + num(t.width) + "\" height=\"" +
           num(t.height) + "\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
      if (!p.title_.empty()) {
        s += "<text x=\"" + num(t.left + 0.5 * t.width) + "\" y=\"" + num(t.top - 10) +
             "\" font-size=\"13\" text-anchor=\"middle\">" + escapeXml(p.title_) + "</text>\n";
      }
      if (!p.x_label_.empty()) {
        s += "<text x=\"" + num(t.left + 0.5 * t.width) + "\" y=\"" + num(t.top + t.height + 38) +
             "\" font-size=\"13\" text-anchor=\"middle\">" + escapeXml(p.x_label_) + "</text>\n";
      }
      if (!p.y_label_.empty()) {
        const double x = t.left - 50, y = t.top + 0.5 * t.height;
        s += "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 " +
             num(x) + " " + num(y) + ")\">" + escapeXml(p.y_label_) + "</text>\n";
      }
      s += "</g>\n";
    }
  }
  if (hasLegend()) {
    const double x0 = cols_ * panel_width_ + 8.0;
    double y = titleHeight() + kMarginTop + 4.0;
    s += "<g id=\"legend\">\n";
    for (const LegendEntry& e : legend_) {
      if (e.style.fill) {
        Style swatch = e.style;
        if (!swatch.stroke) swatch.stroke = Color{80, 80, 80};
        swatch.stroke_width = std::min(swatch.stroke_width, 1.5);
        s += "<rect x=\"" + num(x0) + "\" y=\"" + num(y) + "\" width=\"16\" height=\"12\"" + styleAttributes(swatch) +
             "/>\n";
      } else {
        Style line = e.style;
        if (!line.stroke) line.stroke = Color{0, 0, 0};
        s += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y + 6) + "\" x2=\"" + num(x0 + 16) + "\" y2=\"" + num(y + 6) +
             "\"" + styleAttributes(line) + "/>\n";
      }
      s += "<text x=\"" + num(x0 + 22) + "\" y=\"" + num(y + 10.5) + "\" font-size=\"12\">" + escapeXml(e.label) +
           "</text>\n";
      y += 20.0;
    }
    s += "</g>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace safeset
