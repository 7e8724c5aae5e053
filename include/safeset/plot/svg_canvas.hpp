#pragma once
/// A small SVG writer for 2-D figures: a grid of panels (axes), each mapping world coordinates
/// to pixels, with polygons, polylines, markers and text drawn in world coordinates, ticks and
/// axis labels, and one legend for the whole figure. No dependencies beyond the standard
/// library; the output is plain SVG 1.1 (renders in browsers and in rsvg-convert).
///
/// Usage:
///   SvgFigure fig(1, 2);                          // 1 row, 2 columns of 480 × 420 px panels
///   SvgPanel& p = fig.panel(0, 0);
///   p.setAxisLabels("x_1", "x_2");
///   p.polygon({{0, 0}, {1, 0}, {0, 1}}, Style::filled(Color{0, 0, 255}, 0.5));
///   fig.addLegendEntry("safe set", Style::filled(Color{0, 0, 255}, 0.5));
///   std::string svg = fig.render();
///
/// Coordinates: world y points up; the view of a panel is its explicit limits (setLimits) or
/// the bounding box of everything drawn in it, padded by 5 % on each side. With equal aspect
/// (the default) one world unit has the same pixel length on both axes and the shorter range is
/// widened symmetrically so the view fills the plot area. transform() gives the final mapping
/// (the same one render() uses), so callers and tests can locate any world point in pixels.
/// Each panel is a <g id="panel<r * cols + c>"> with data-view="x_min x_max y_min y_max" and
/// data-plot-area="left top width height" (pixels), so tools reading the SVG can map world
/// points to pixels too. Panels without any content, title, labels or limits are left out
/// (e.g. the empty tail of the last grid row); other empty panels get the view [-1, 1]^2.
/// Degenerate (zero-width) ranges are widened to ±0.5
/// (or ±5 % of |value|) around their value. Non-finite coordinates throw InvalidInput.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace safeset {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
  /// "#rrggbb".
  [[nodiscard]] std::string hex() const;
  /// (1 - t) a + t b per channel, t clamped to [0, 1].
  [[nodiscard]] static Color mix(const Color& a, const Color& b, double t);
  friend bool operator==(const Color&, const Color&) = default;
};

/// How a shape is painted. No fill / no stroke = the optional is empty.
struct Style {
  std::optional<Color> fill;
  double fill_opacity = 1.0;       ///< [0, 1]
  std::optional<Color> stroke;
  double stroke_width = 1.0;       ///< pixels (not scaled with the view)
  double stroke_opacity = 1.0;     ///< [0, 1]
  std::string dash;                ///< SVG stroke-dasharray in pixels, e.g. "4 2"; empty = solid

  [[nodiscard]] static Style filled(Color fill, double opacity = 1.0);
  [[nodiscard]] static Style outlined(Color stroke, double width = 1.0);
  [[nodiscard]] static Style filledOutlined(Color fill, double opacity, Color stroke, double width = 1.0);
};

/// Axis-aligned world rectangle; starts empty (x_min > x_max).
struct WorldBox {
  double x_min = 1.0, x_max = -1.0, y_min = 1.0, y_max = -1.0;
  [[nodiscard]] bool empty() const { return x_min > x_max || y_min > y_max; }
  void include(const Point2& p);
  void include(const WorldBox& other);
};

enum class Aspect { Equal, Free };

/// The world → pixel map of one panel: px = left + (x - x_min) sx, py = top + (y_max - y) sy.
struct PanelTransform {
  WorldBox view;                    ///< the world rectangle shown (after padding / aspect)
  double left = 0.0, top = 0.0;     ///< pixel position of the plot area in the figure
  double width = 0.0, height = 0.0; ///< pixel size of the plot area
  [[nodiscard]] Point2 toPixel(const Point2& world) const;
};

class SvgPanel {
 public:
  void setTitle(std::string title) { title_ = std::move(title); }
  void setAxisLabels(std::string x_label, std::string y_label);
  /// Fixes the view (no padding). Precondition: finite, x_min < x_max, y_min < y_max.
  void setLimits(const WorldBox& view);
  void setAspect(Aspect aspect) { aspect_ = aspect; }

  /// Closed polygon (≥ 1 point; 1 or 2 points are drawn as a marker / segment).
  void polygon(const std::vector<Point2>& points, const Style& style);
  /// Open polyline (≥ 2 points).
  void polyline(const std::vector<Point2>& points, const Style& style);
  /// Circle of `radius_px` pixels at a world point.
  void marker(const Point2& center, double radius_px, const Style& style);
  /// Text anchored at a world point ("start", "middle" or "end"), font size in pixels.
  void text(const Point2& at, std::string content, double size_px = 12.0, std::string anchor = "start",
            Color color = Color{0, 0, 0});

  /// The bounding box of everything drawn (empty if nothing).
  [[nodiscard]] const WorldBox& contentBox() const { return content_; }
  /// Nothing drawn, no title, labels or limits: render() leaves the panel out.
  [[nodiscard]] bool unused() const {
    return items_.empty() && title_.empty() && x_label_.empty() && y_label_.empty() && !limits_;
  }

 private:
  friend class SvgFigure;
  enum class Kind { Polygon, Polyline, Marker, Text };
  struct Item {
    Kind kind = Kind::Polygon;
    std::vector<Point2> points;
    Style style;
    double size = 0.0;       ///< marker radius / font size (px)
    std::string text, anchor;
  };
  std::string title_, x_label_, y_label_;
  std::optional<WorldBox> limits_;
  Aspect aspect_ = Aspect::Equal;
  WorldBox content_;
  std::vector<Item> items_;
};

class SvgFigure {
 public:
  /// `rows` × `cols` panels (each ≥ 1, at most 100 panels) of `panel_width` × `panel_height`
  /// pixels (each in [100, 10000]); the legend, if any, is a column on the right, at least
  /// `legend_width` pixels wide and wider if its longest label needs it.
  SvgFigure(int rows, int cols, double panel_width = 480.0, double panel_height = 420.0,
            double legend_width = 190.0);

  [[nodiscard]] int rows() const { return rows_; }
  [[nodiscard]] int cols() const { return cols_; }
  [[nodiscard]] SvgPanel& panel(int row, int col);
  [[nodiscard]] const SvgPanel& panel(int row, int col) const;
  void setTitle(std::string title) { title_ = std::move(title); }

  /// One legend line: a swatch painted with `style` (a filled square if it has a fill, else a
  /// line) and the label. Entries with the same label are listed once (the first kept).
  void addLegendEntry(const std::string& label, const Style& style);

  /// The final world → pixel map of a panel (as used by render()).
  [[nodiscard]] PanelTransform transform(int row, int col) const;
  /// Total size in pixels.
  [[nodiscard]] double width() const;
  [[nodiscard]] double height() const;

  /// The complete SVG document.
  [[nodiscard]] std::string render() const;

 private:
  struct LegendEntry {
    std::string label;
    Style style;
  };
  [[nodiscard]] bool hasLegend() const { return !legend_.empty(); }
  [[nodiscard]] double legendWidth() const;
  [[nodiscard]] double titleHeight() const { return title_.empty() ? 0.0 : 30.0; }
  int rows_, cols_;
  double panel_width_, panel_height_, legend_width_;
  std::string title_;
  std::vector<SvgPanel> panels_;
  std::vector<LegendEntry> legend_;
};

/// Escapes &, <, >, " and ' for SVG text and attribute values.
[[nodiscard]] std::string escapeXml(const std::string& text);

/// Writes `text` (an SVG document) to `path` ("-" = stdout): parent folders are created, the
/// file is written under a temporary name and renamed, so a failure leaves no partial file.
/// IoError on failure.
void writeSvgFile(const std::string& text, const std::string& path);

/// "Nice" tick positions (steps 1, 2 or 5 × 10^k, about `target` of them) within [lo, hi].
[[nodiscard]] std::vector<double> niceTicks(double lo, double hi, int target = 5);

}  // namespace safeset
