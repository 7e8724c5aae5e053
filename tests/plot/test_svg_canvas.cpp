#include "safeset/plot/svg_canvas.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

TEST(SvgCanvas, ExplicitLimitsMapCornersToThePlotArea) {
  SvgFigure fig(1, 1, 500.0, 400.0);
  SvgPanel& p = fig.panel(0, 0);
  p.setAspect(Aspect::Free);
  p.setLimits(WorldBox{-2.0, 2.0, 0.0, 1.0});
  const PanelTransform t = fig.transform(0, 0);
  const Point2 lower_left = t.toPixel(Point2{-2.0, 0.0});
  const Point2 upper_right = t.toPixel(Point2{2.0, 1.0});
  EXPECT_DOUBLE_EQ(lower_left.x, t.left);
  EXPECT_DOUBLE_EQ(lower_left.y, t.top + t.height);  // world y up, pixel y down
  EXPECT_DOUBLE_EQ(upper_right.x, t.left + t.width);
  EXPECT_DOUBLE_EQ(upper_right.y, t.top);
}

TEST(SvgCanvas, EqualAspectUsesOneScaleAndKeepsTheContentCentred) {
  SvgFigure fig(1, 1);
  SvgPanel& p = fig.panel(0, 0);
  p.polygon({{0.0, 0.0}, {10.0, 0.0}, {10.0, 1.0}, {0.0, 1.0}}, Style::filled(Color{0, 0, 255}));
  const PanelTransform t = fig.transform(0, 0);
  const double sx = t.width / (t.view.x_max - t.view.x_min), sy = t.height / (t.view.y_max - t.view.y_min);
  EXPECT_NEAR(sx, sy, 1e-9 * sx);
  EXPECT_NEAR(0.5 * (t.view.y_min + t.view.y_max), 0.5, 1e-12);
  EXPECT_NEAR(t.view.x_min, -0.5, 1e-12);  // 5 % padding of the wider range
  EXPECT_NEAR(t.view.x_max, 10.5, 1e-12);
}

TEST(SvgCanvas, RenderWritesPolygonPixelsAndEscapedText) {
  SvgFigure fig(1, 2, 300.0, 300.0);
  fig.setTitle("a < b & c");
  SvgPanel& p = fig.panel(0, 1);
  p.setLimits(WorldBox{0.0, 1.0, 0.0, 1.0});
  p.setAxisLabels("x", "y");
  p.polygon({{0.0, 0.0}, {1.0, 0.0}, {0.5, 1.0}}, Style::filledOutlined(Color{255, 0, 0}, 0.5, Color{0, 0, 0}));
  fig.addLegendEntry("triangle", Style::filled(Color{255, 0, 0}));
  fig.addLegendEntry("triangle", Style::filled(Color{0, 255, 0}));  // listed once
  const std::string svg = fig.render();
  const PanelTransform t = fig.transform(0, 1);
  const Point2 apex = t.toPixel(Point2{0.5, 1.0});
  char expected[64];
  std::snprintf(expected, sizeof expected, "%.2f,%.2f", apex.x, apex.y);
  EXPECT_NE(svg.find(expected), std::string::npos) << svg;
  EXPECT_NE(svg.find("fill=\"#ff0000\" fill-opacity=\"0.50\""), std::string::npos);
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_EQ(svg.find("triangle"), svg.rfind("triangle"));
  EXPECT_GT(t.left, 300.0);  // the second column
  EXPECT_DOUBLE_EQ(fig.width(), 2 * 300.0 + 190.0);
}

TEST(SvgCanvas, NiceTicksAreRoundAndInside) {
  const std::vector<double> ticks = niceTicks(-1.3, 2.7);
  ASSERT_FALSE(ticks.empty());
  EXPECT_DOUBLE_EQ(ticks.front(), -1.0);
  EXPECT_DOUBLE_EQ(ticks.back(), 2.0);  // step 1 for a range of 4
  EXPECT_EQ(ticks.size(), 4u);
  EXPECT_TRUE(niceTicks(1.0, 1.0).empty());
}

TEST(SvgCanvas, ColorsMixAndFormat) {
  EXPECT_EQ((Color{255, 0, 16}).hex(), "#ff0010");
  EXPECT_EQ(Color::mix(Color{0, 0, 0}, Color{255, 255, 255}, 0.5), (Color{128, 128, 128}));
  EXPECT_EQ(Color::mix(Color{0, 0, 0}, Color{255, 255, 255}, 7.0), (Color{255, 255, 255}));
}

TEST(SvgCanvas, RejectsBadInput) {
  EXPECT_THROW(SvgFigure(0, 1), Error);
  EXPECT_THROW(SvgFigure(1, 1, 10.0, 400.0), Error);
  SvgFigure fig(1, 1);
  EXPECT_THROW((void)fig.panel(1, 0), Error);
  SvgPanel& p = fig.panel(0, 0);
  EXPECT_THROW(p.polygon({}, Style{}), Error);
  EXPECT_THROW(p.polygon({{0.0, std::nan("")}}, Style{}), Error);
  EXPECT_THROW(p.polyline({{0.0, 0.0}}, Style{}), Error);
  EXPECT_THROW(p.setLimits(WorldBox{1.0, 0.0, 0.0, 1.0}), Error);
}

TEST(SvgCanvas, DegenerateContentGetsAView) {
  SvgFigure fig(1, 1);
  fig.panel(0, 0).marker(Point2{3.0, 3.0}, 2.0, Style::filled(Color{}));
  const PanelTransform t = fig.transform(0, 0);
  EXPECT_LT(t.view.x_min, 3.0);
  EXPECT_GT(t.view.x_max, 3.0);
  EXPECT_LT(t.view.y_min, 3.0);
  EXPECT_GT(t.view.y_max, 3.0);
}

}  // namespace
}  // namespace safeset
