#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>

#include "report/xml_check.h"
#include "semloc/report/svg_plot.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// Every attribute value that looks numeric is finite (no nan/inf written).
void expectFiniteNumbers(const std::string& svg) {
  const std::regex attr("=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), attr); it != std::sregex_iterator();
       ++it) {
    std::string v = (*it)[1];
    for (auto& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    EXPECT_EQ(v.find("nan"), std::string::npos) << v;
    EXPECT_EQ(v.find("inf"), std::string::npos) << v;
  }
}

LinePlot samplePlot() {
  LinePlot p;
  p.title = "Errors <a & b> \"quoted\"";
  p.x_label = "error (m)";
  p.y_label = "share";
  PlotSeries a;
  a.name = "baseline";
  a.x = {0, 0.1, 0.2, kNaN, 0.4, 0.5};
  a.y = {0, 0.2, 0.4, 0.5, 0.6, kInf};
  PlotSeries b;
  b.name = "semantic";
  b.style = SeriesStyle::kStep;
  b.extend_right = true;
  b.x = {0, 0.05, 0.3};
  b.y = {0, 0.5, 0.9};
  PlotSeries c;
  c.name = "custom & <odd>";
  c.style = SeriesStyle::kMarkers;
  c.x = {0.1, 0.2};
  c.y = {0.3, 0.7};
  p.series = {a, b, c};
  p.vlines = {{0.3, "0.3 m"}};
  return p;
}

TEST(SvgTicks, NiceStepsCoverTheRange) {
  Ticks t = niceTicks(0, 0.93);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  EXPECT_DOUBLE_EQ(t.lo, 0);
  EXPECT_NEAR(t.hi, 1.0, 1e-12);
  ASSERT_EQ(t.values.size(), 6u);
  EXPECT_NEAR(t.values[3], 0.6, 1e-12);

  t = niceTicks(-3.7, 12.1);
  EXPECT_DOUBLE_EQ(t.step, 5);
  EXPECT_DOUBLE_EQ(t.lo, -5);
  EXPECT_DOUBLE_EQ(t.hi, 15);
  EXPECT_EQ(t.values.size(), 5u);
  EXPECT_EQ(t.values[1], 0.0);  // exactly zero, not -1e-16

  t = niceTicks(1000, 1000);  // empty range: widened around the value
  EXPECT_LT(t.lo, 1000);
  EXPECT_GT(t.hi, 1000);

  t = niceTicks(kNaN, 3);
  EXPECT_DOUBLE_EQ(t.lo, 0);
  EXPECT_DOUBLE_EQ(t.hi, 1);

  t = niceTicks(0, 1e-4, 4);
  EXPECT_NEAR(t.step, 2e-5, 1e-18);
  EXPECT_LE(t.lo, 0);
  EXPECT_GE(t.hi, 1e-4 * (1 - 1e-12));
}

TEST(SvgTicks, LogDecadesAndLabels) {
  const Ticks t = logTicks(0.03, 40);
  ASSERT_EQ(t.values.size(), 5u);
  EXPECT_NEAR(t.values.front(), 0.01, 1e-15);
  EXPECT_NEAR(t.values.back(), 100, 1e-12);
  EXPECT_EQ(formatTick(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(formatTick(-1e-17, 0.5), "0.0");  // no "-0.0"
  EXPECT_EQ(formatTick(-1e-17, 1), "0");
  EXPECT_EQ(formatTick(15, 5), "15");
  EXPECT_EQ(formatTick(0.05, 0.05), "0.05");
  EXPECT_EQ(formatTick(0.01, 0.01), "0.01");
}

TEST(SvgPlot, EscapesText) {
  EXPECT_EQ(xmlEscape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  const std::string svg = renderLinePlot(samplePlot());
  EXPECT_NE(svg.find("Errors &lt;a &amp; b&gt; &quot;quoted&quot;"), std::string::npos);
  EXPECT_NE(svg.find("custom &amp; &lt;odd&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("<a &"), std::string::npos);
}

TEST(SvgPlot, LinePlotIsWellFormedFiniteAndDeterministic) {
  const std::string svg = renderLinePlot(samplePlot());
  EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
  EXPECT_EQ(test::checkMarkup(svg), "");
  expectFiniteNumbers(svg);
  EXPECT_EQ(svg, renderLinePlot(samplePlot()));
  LinePlot other = samplePlot();
  other.series[0].y[1] = 0.25;
  EXPECT_NE(svg, renderLinePlot(other));
  // The NaN in the first series and its non-finite last point give two line pieces: "M" twice.
  const size_t start = svg.find("fill=\"none\" stroke=\"" + seriesColor("baseline") + "\"");
  ASSERT_NE(start, std::string::npos);
  const size_t path = svg.rfind("<path d=\"", start);
  const std::string d = svg.substr(path, start - path);
  EXPECT_EQ(count(d, "M"), 2u) << d;
  // Two markers, one reference line label, three legend entries in mode order.
  EXPECT_EQ(count(svg, "<circle"), 2u + 1u);  // + the marker swatch in the legend
  EXPECT_NE(svg.find(">0.3 m<"), std::string::npos);
  EXPECT_LT(svg.find(">baseline<"), svg.find(">semantic<"));
  EXPECT_LT(svg.find(">semantic<"), svg.find(">custom &amp;"));
}

TEST(SvgPlot, LegendIsAboveThePlotArea) {
  LinePlot p = samplePlot();
  const std::string svg = renderLinePlot(p);
  // The plot frame is the last rect; its y is below every legend text.
  const std::regex frame(
      "<rect x=\"([0-9.]+)\" y=\"([0-9.]+)\" width=\"[0-9.]+\" height=\"[0-9.]+\" "
      "fill=\"none\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, frame));
  const double top = std::stod(m[2]);
  const std::regex legend_text(
      "<text x=\"[0-9.]+\" y=\"([0-9.]+)\" font-size=\"12\" fill=\"#222222\">baseline<");
  ASSERT_TRUE(std::regex_search(svg, m, legend_text));
  EXPECT_LT(std::stod(m[1]), top);
}

TEST(SvgPlot, EmptyAndLogPlots) {
  LinePlot p;
  p.title = "nothing";
  std::string svg = renderLinePlot(p);
  EXPECT_EQ(test::checkMarkup(svg), "");
  EXPECT_NE(svg.find("no data"), std::string::npos);

  p = samplePlot();
  p.log_x = true;
  svg = renderLinePlot(p);
  EXPECT_EQ(test::checkMarkup(svg), "");
  expectFiniteNumbers(svg);
  EXPECT_NE(svg.find(">0.01<"), std::string::npos);  // decade labels
  EXPECT_NE(svg.find(">1<"), std::string::npos);

  PlotSeries bad;
  bad.x = {1, 2};
  bad.y = {1};
  p.series = {bad};
  EXPECT_THROW(renderLinePlot(p), OptionError);
}

TEST(SvgPlot, PanelsNestOnePlotPerCell) {
  std::vector<LinePlot> panels(3, samplePlot());
  panels[1].title = "second";
  const std::string svg = renderPanels(panels, 2, "three & more");
  EXPECT_EQ(test::checkMarkup(svg), "");
  EXPECT_EQ(count(svg, "<svg"), 4u);
  EXPECT_NE(svg.find("three &amp; more"), std::string::npos);
  EXPECT_NE(svg.find("width=\"1280\" height=\"792\""), std::string::npos);  // 2 x 640, 32 + 2 x 380
}

TEST(SvgPlot, BarChartBarsAndMissingValues) {
  BarChart c;
  c.title = "Success rate";
  c.categories = {"td_yaw", "iva_kibo_rot", "a_rather_long_sequence_name"};
  c.series = {"semantic", "baseline"};
  c.values = {{0.9, 0.8, kNaN}, {0.5, 1.0, 0.25}};
  c.y_max = 1;
  const std::string svg = renderBarChart(c);
  EXPECT_EQ(test::checkMarkup(svg), "");
  expectFiniteNumbers(svg);
  EXPECT_EQ(count(svg, "<title>"), 5u);  // one tooltip per finite bar
  EXPECT_NE(svg.find("td_yaw, baseline: 0.5"), std::string::npos);
  EXPECT_EQ(count(svg, ">n/a<"), 1u);
  EXPECT_LT(svg.find(">semantic<"), svg.find(">baseline<"));  // legend in the bars' order
  EXPECT_EQ(svg, renderBarChart(c));
  c.values[0].pop_back();
  EXPECT_THROW(renderBarChart(c), OptionError);
}

TEST(SvgPlot, FixedColoursPerName) {
  EXPECT_EQ(seriesColor("baseline"), seriesColor("baseline"));
  const std::vector<std::string> modes = {
      "baseline", "semantic", "semantic-fallback", "exclude-movable", "semantic-weighted",
      "pre",      "post",     "ground truth"};
  for (size_t i = 0; i < modes.size(); ++i) {
    EXPECT_EQ(seriesRank(modes[i]), static_cast<int>(i));
    for (size_t j = 0; j < i; ++j) EXPECT_NE(seriesColor(modes[i]), seriesColor(modes[j]));
  }
  EXPECT_EQ(seriesColor("something else"), seriesColor("something else"));
  EXPECT_EQ(seriesColor("x").size(), 7u);
}

}  // namespace
}  // namespace semloc
