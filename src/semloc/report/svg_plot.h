#pragma once

#include <limits>
#include <string>
#include <vector>

namespace semloc {

// A small deterministic SVG chart writer (line plots, step plots for CDFs, marker plots, grouped
// bar charts). Every function returns the SVG text; the same input gives the same bytes. The SVG
// has no XML prolog, no script and no external reference, so it can be written to a .svg file
// or inlined in HTML.

// Axis ticks: `values` from `lo` to `hi` (the axis range, widened to whole steps) every `step`,
// with a step of 1, 2 or 5 times a power of ten.
struct Ticks {
  double lo = 0;
  double hi = 1;
  double step = 0.2;
  std::vector<double> values;
};

// "Nice" ticks covering [lo, hi] with about `target` intervals. An empty range (lo == hi) is
// widened around its value; non-finite bounds give [0, 1].
Ticks niceTicks(double lo, double hi, int target = 5);
// Decade ticks (1, 10, 100, ...) covering [lo, hi] (both > 0) for a log axis.
Ticks logTicks(double lo, double hi);
// A tick label: as many decimals as the step needs (no "-0").
std::string formatTick(double value, double step);

// The fixed colour (#rrggbb) of a series by its name: the modes (baseline, semantic,
// semantic-fallback, exclude-movable, pre, post) and "ground truth" have their own; any other
// name gets one of a spare palette picked by a hash of the name.
std::string seriesColor(const std::string& name);
// The legend order of a name: known modes first, in the order above, then the rest.
int seriesRank(const std::string& name);

// Escapes & < > " ' for XML and HTML text and attribute values; with `drop_controls`, control
// characters other than tab, CR and LF (not allowed in XML 1.0) become spaces.
std::string escapeMarkup(const std::string& text, bool drop_controls);
// XML text and attribute values (control characters dropped).
inline std::string xmlEscape(const std::string& text) { return escapeMarkup(text, true); }

enum class SeriesStyle {
  kLine,         // straight segments between points
  kStep,         // horizontal then vertical ("post" steps), as an empirical CDF
  kMarkers,      // markers only
  kLineMarkers,  // both
};

struct PlotSeries {
  std::string name;  // legend label; picks the colour unless `color` is set
  std::vector<double> x;
  std::vector<double> y;  // same size as x; a non-finite x or y breaks the line (a gap)
  SeriesStyle style = SeriesStyle::kLine;
  std::string color;          // "" = seriesColor(name)
  bool dashed = false;        // dashed line
  bool legend = true;         // listed in the legend
  bool extend_right = false;  // step style: continue the last level to the right edge
  double line_width = 1.8;
  double marker_radius = 2.6;
};

// A vertical reference line (e.g. a success threshold), dashed, labelled at the top.
struct ReferenceLine {
  double x = 0;
  std::string label;
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<ReferenceLine> vlines;
  int width = 640;
  int height = 380;
  bool log_x = false;  // log-scaled x axis; x <= 0 is drawn at the left edge
  // Fixed axis ranges; NaN = from the data (widened to nice ticks).
  double x_min = std::numeric_limits<double>::quiet_NaN();
  double x_max = std::numeric_limits<double>::quiet_NaN();
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
  // Text shown in the plot area when no series has a finite point.
  std::string empty_text = "no data";
};

// Renders a line plot: title, a legend row above the plot area (never over the data), axes with
// ticks, grid lines and labels, the series clipped to the plot area. Throws OptionError when a
// series' x and y sizes differ or the size is not positive.
std::string renderLinePlot(const LinePlot& plot);

// Several line plots in one SVG: a grid of `columns` panels of each plot's own size, under an
// overall title ("" = none).
std::string renderPanels(const std::vector<LinePlot>& panels, int columns,
                         const std::string& title = "");

struct BarChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<std::string> categories;      // groups along the x axis (e.g. sequences)
  std::vector<std::string> series;          // bars within a group (e.g. modes); colour by name
  std::vector<std::vector<double>> values;  // [series][category]; NaN = no bar ("n/a")
  int width = 760;
  int height = 380;
  double y_min = 0;
  double y_max = std::numeric_limits<double>::quiet_NaN();  // NaN = from the data
};

// Renders a grouped bar chart (legend row above the plot area; category labels slanted when
// they do not fit). Each bar carries its value as a hover tooltip (<title>). Throws OptionError
// when `values` does not match series x categories.
std::string renderBarChart(const BarChart& chart);

}  // namespace semloc
