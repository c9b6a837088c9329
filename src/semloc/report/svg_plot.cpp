#include "semloc/report/svg_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "semloc/util/error.h"

namespace semloc {

namespace {

constexpr const char* kFont = "DejaVu Sans, Liberation Sans, Arial, Helvetica, sans-serif";
constexpr double kCharWidth = 0.6;  // estimated glyph width per font size (DejaVu Sans is wide)

// Coordinates with two decimals; never "nan" (callers only pass finite numbers).
std::string num(double v) {
  char buf[48];
  if (!std::isfinite(v)) v = 0;
  std::snprintf(buf, sizeof buf, "%.2f", v);
  // Trim trailing zeros ("12.50" -> "12.5", "3.00" -> "3").
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

double textWidth(const std::string& s, double font_size) {
  return static_cast<double>(s.size()) * font_size * kCharWidth;
}

// FNV-1a over bytes, for deterministic element ids.
struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
  void add(const std::string& s) {
    add(s.data(), s.size());
    add("\0", 1);
  }
  void add(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    add(&bits, sizeof bits);
  }
};

std::string hexId(const std::string& prefix, uint64_t h) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return prefix + buf;
}

std::string text(double x, double y, const std::string& s, double size,
                 const std::string& anchor = "start", const std::string& extra = "") {
  std::ostringstream o;
  o << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-size=\"" << num(size) << "\"";
  if (anchor != "start") o << " text-anchor=\"" << anchor << "\"";
  if (!extra.empty()) o << " " << extra;
  o << ">" << xmlEscape(s) << "</text>\n";
  return o.str();
}

std::string svgOpen(int width, int height) {
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"" << kFont << "\">\n";
  o << "<rect x=\"0\" y=\"0\" width=\"" << width << "\" height=\"" << height
    << "\" fill=\"#ffffff\"/>\n";
  return o.str();
}

struct LegendEntry {
  std::string name;
  std::string color;
  bool line = true;
  bool marker = false;
  bool dashed = false;
  bool bar = false;
};

// Lays the legend entries out in rows no wider than `width` starting at x0; returns the number
// of rows and writes the SVG to `out` (at y0 = centre of the first row).
int legendRows(const std::vector<LegendEntry>& entries, double x0, double width, double y0,
               std::ostringstream* out) {
  if (entries.empty()) return 0;
  constexpr double kFontSize = 12, kSwatch = 22, kGap = 16, kRow = 18;
  double x = x0;
  int rows = 1;
  for (const auto& e : entries) {
    const double w = kSwatch + 6 + textWidth(e.name, kFontSize);
    if (x > x0 && x + w > x0 + width) {
      x = x0;
      ++rows;
    }
    const double y = y0 + (rows - 1) * kRow;
    if (out) {
      if (e.bar) {
        *out << "<rect x=\"" << num(x + 4) << "\" y=\"" << num(y - 6) << "\" width=\"14\" "
             << "height=\"12\" fill=\"" << e.color << "\"/>\n";
      }
      if (e.line) {
        *out << "<line x1=\"" << num(x) << "\" y1=\"" << num(y) << "\" x2=\"" << num(x + kSwatch)
             << "\" y2=\"" << num(y) << "\" stroke=\"" << e.color << "\" stroke-width=\"2\""
             << (e.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
      }
      if (e.marker) {
        *out << "<circle cx=\"" << num(x + kSwatch / 2) << "\" cy=\"" << num(y)
             << "\" r=\"3\" fill=\"" << e.color << "\"/>\n";
      }
      *out << text(x + kSwatch + 6, y + 4, e.name, kFontSize, "start", "fill=\"#222222\"");
    }
    x += w + kGap;
  }
  return rows;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

std::vector<LegendEntry> sortedLegend(std::vector<LegendEntry> entries) {
  std::stable_sort(entries.begin(), entries.end(), [](const LegendEntry& a, const LegendEntry& b) {
    return seriesRank(a.name) < seriesRank(b.name);
  });
  return entries;
}

// The body of one line plot, its top-left at (0, 0) of its own <svg>.
std::string linePlotBody(const LinePlot& p) {
  for (const auto& s : p.series)
    require(s.x.size() == s.y.size(), "renderLinePlot: series '" + s.name + "' has " +
                                          std::to_string(s.x.size()) + " x and " +
                                          std::to_string(s.y.size()) + " y values");
  require(p.width > 0 && p.height > 0, "renderLinePlot: the size must be positive");

  // Data ranges.
  Range xr, yr;
  for (const auto& s : p.series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (p.log_x && s.x[i] <= 0) continue;
      xr.add(s.x[i]);
      yr.add(s.y[i]);
    }
  for (const auto& v : p.vlines)
    if (!p.log_x || v.x > 0) xr.add(v.x);
  const bool empty = !yr.valid();
  double xlo = std::isfinite(p.x_min) ? p.x_min : (xr.valid() ? xr.lo : (p.log_x ? 0.1 : 0.0));
  double xhi = std::isfinite(p.x_max) ? p.x_max : (xr.valid() ? xr.hi : (p.log_x ? 10.0 : 1.0));
  double ylo = std::isfinite(p.y_min) ? p.y_min : (yr.valid() ? yr.lo : 0.0);
  double yhi = std::isfinite(p.y_max) ? p.y_max : (yr.valid() ? yr.hi : 1.0);
  if (p.log_x) {
    if (!(xlo > 0)) xlo = xhi > 0 ? xhi / 100 : 0.1;
    if (!(xhi > xlo)) xhi = xlo * 10;
  }
  const Ticks xt = p.log_x ? logTicks(xlo, xhi) : niceTicks(xlo, xhi);
  const Ticks yt = niceTicks(ylo, yhi);
  // A fixed range is kept exactly; a data range is widened to whole ticks.
  const double ax0 = std::isfinite(p.x_min) && !p.log_x ? p.x_min : xt.lo;
  const double ax1 = std::isfinite(p.x_max) && !p.log_x ? p.x_max : xt.hi;
  const double ay0 = std::isfinite(p.y_min) ? p.y_min : yt.lo;
  const double ay1 = std::isfinite(p.y_max) ? p.y_max : yt.hi;

  // Legend entries (sorted by mode order, then insertion order).
  std::vector<LegendEntry> legend;
  for (const auto& s : p.series) {
    if (!s.legend) continue;
    bool seen = false;
    for (const auto& e : legend) seen = seen || e.name == s.name;
    if (seen) continue;
    LegendEntry e;
    e.name = s.name;
    e.color = s.color.empty() ? seriesColor(s.name) : s.color;
    e.line = s.style != SeriesStyle::kMarkers;
    e.marker = s.style == SeriesStyle::kMarkers || s.style == SeriesStyle::kLineMarkers;
    e.dashed = s.dashed;
    legend.push_back(e);
  }
  legend = sortedLegend(legend);

  // Layout.
  double max_ytick = 0;
  for (double v : yt.values) max_ytick = std::max(max_ytick, textWidth(formatTick(v, yt.step), 11));
  const double left = 14 + (p.y_label.empty() ? 0 : 18) + max_ytick + 8;
  const double right = 18;
  const double title_h = p.title.empty() ? 8 : 30;
  const int rows = legendRows(legend, left, p.width - left - right, 0, nullptr);
  const double top = title_h + rows * 18 + (rows > 0 ? 6 : 4);
  const double bottom = 22 + (p.x_label.empty() ? 0 : 20);
  const double pw = std::max(10.0, p.width - left - right);
  const double ph = std::max(10.0, p.height - top - bottom);

  auto sx = [&](double x) {
    if (p.log_x) {
      const double lx = x > 0 ? std::log10(x) : std::log10(ax0);
      return left + (lx - std::log10(ax0)) / (std::log10(ax1) - std::log10(ax0)) * pw;
    }
    return left + (x - ax0) / (ax1 - ax0) * pw;
  };
  auto sy = [&](double y) { return top + ph - (y - ay0) / (ay1 - ay0) * ph; };

  Fnv fnv;
  fnv.add(p.title);
  fnv.add(p.x_label);
  fnv.add(p.y_label);
  for (const auto& s : p.series) {
    fnv.add(s.name);
    for (size_t i = 0; i < s.x.size(); ++i) {
      fnv.add(s.x[i]);
      fnv.add(s.y[i]);
    }
  }
  const std::string clip = hexId("semloc-clip-", fnv.h);

  std::ostringstream o;
  if (!p.title.empty())
    o << text(p.width / 2.0, 20, p.title, 15, "middle", "font-weight=\"bold\" fill=\"#111111\"");
  legendRows(legend, left, pw, title_h + 9, &o);

  // Grid and ticks.
  o << "<g stroke=\"#e3e3e3\" stroke-width=\"1\">\n";
  for (double v : xt.values) {
    if (v < std::min(ax0, ax1) - 1e-12 || v > std::max(ax0, ax1) + 1e-12) continue;
    o << "<line x1=\"" << num(sx(v)) << "\" y1=\"" << num(top) << "\" x2=\"" << num(sx(v))
      << "\" y2=\"" << num(top + ph) << "\"/>\n";
  }
  for (double v : yt.values) {
    if (v < ay0 - 1e-12 || v > ay1 + 1e-12) continue;
    o << "<line x1=\"" << num(left) << "\" y1=\"" << num(sy(v)) << "\" x2=\"" << num(left + pw)
      << "\" y2=\"" << num(sy(v)) << "\"/>\n";
  }
  o << "</g>\n";
  o << "<g fill=\"#333333\">\n";
  for (double v : xt.values) {
    if (v < std::min(ax0, ax1) - 1e-12 || v > std::max(ax0, ax1) + 1e-12) continue;
    o << text(sx(v), top + ph + 16, formatTick(v, p.log_x ? v : xt.step), 11, "middle");
  }
  for (double v : yt.values) {
    if (v < ay0 - 1e-12 || v > ay1 + 1e-12) continue;
    o << text(left - 6, sy(v) + 4, formatTick(v, yt.step), 11, "end");
  }
  o << "</g>\n";
  if (!p.x_label.empty())
    o << text(left + pw / 2, p.height - 8, p.x_label, 12, "middle", "fill=\"#222222\"");
  if (!p.y_label.empty()) {
    const double cx = 16, cy = top + ph / 2;
    o << text(cx, cy, p.y_label, 12, "middle",
              "fill=\"#222222\" transform=\"rotate(-90 " + num(cx) + " " + num(cy) + ")\"");
  }

  // Data, clipped to the plot area.
  o << "<defs><clipPath id=\"" << clip << "\"><rect x=\"" << num(left) << "\" y=\"" << num(top)
    << "\" width=\"" << num(pw) << "\" height=\"" << num(ph) << "\"/></clipPath></defs>\n";
  o << "<g clip-path=\"url(#" << clip << ")\">\n";
  for (const auto& v : p.vlines) {
    if (p.log_x && v.x <= 0) continue;
    o << "<line x1=\"" << num(sx(v.x)) << "\" y1=\"" << num(top) << "\" x2=\"" << num(sx(v.x))
      << "\" y2=\"" << num(top + ph) << "\" stroke=\"#777777\" stroke-width=\"1\" "
      << "stroke-dasharray=\"4 3\"/>\n";
    if (!v.label.empty())
      o << text(sx(v.x) + 4, top + 13, v.label, 10.5, "start", "fill=\"#555555\"");
  }
  for (const auto& s : p.series) {
    const std::string color = s.color.empty() ? seriesColor(s.name) : s.color;
    auto ok = [&](size_t i) { return std::isfinite(s.x[i]) && std::isfinite(s.y[i]); };
    if (s.style != SeriesStyle::kMarkers) {
      std::ostringstream d;
      bool open = false;
      double last_y = 0;
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!ok(i)) {
          open = false;
          continue;
        }
        const double x = sx(s.x[i]), y = sy(s.y[i]);
        if (!open) {
          d << "M" << num(x) << " " << num(y);
          open = true;
        } else if (s.style == SeriesStyle::kStep) {
          d << "H" << num(x) << "V" << num(y);
        } else {
          d << "L" << num(x) << " " << num(y);
        }
        last_y = y;
      }
      if (open && s.style == SeriesStyle::kStep && s.extend_right)
        d << "H" << num(left + pw + 2) << "V" << num(last_y);
      const std::string path = d.str();
      if (!path.empty())
        o << "<path d=\"" << path << "\" fill=\"none\" stroke=\"" << color << "\" stroke-width=\""
          << num(s.line_width) << "\" stroke-linejoin=\"round\""
          << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
    }
    if (s.style == SeriesStyle::kMarkers || s.style == SeriesStyle::kLineMarkers) {
      o << "<g fill=\"" << color << "\">\n";
      for (size_t i = 0; i < s.x.size(); ++i)
        if (ok(i))
          o << "<circle cx=\"" << num(sx(s.x[i])) << "\" cy=\"" << num(sy(s.y[i])) << "\" r=\""
            << num(s.marker_radius) << "\"/>\n";
      o << "</g>\n";
    }
  }
  o << "</g>\n";
  if (empty && !p.empty_text.empty())
    o << text(left + pw / 2, top + ph / 2, p.empty_text, 13, "middle", "fill=\"#888888\"");
  o << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw)
    << "\" height=\"" << num(ph) << "\" fill=\"none\" stroke=\"#444444\" stroke-width=\"1\"/>\n";
  return o.str();
}

}  // namespace

Ticks niceTicks(double lo, double hi, int target) {
  Ticks t;
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0;
    hi = 1;
  }
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  target = std::max(target, 1);
  const double rough = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(rough)));
  // Of the steps 1, 2, 5, 10 x mag (all >= rough / 2), the one whose whole-step range has the
  // number of intervals closest to the target (ties: the larger step).
  double step = 0, k0 = 0, k1 = 0;
  int best = -1;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    const double st = f * mag;
    const double a = std::floor(lo / st + 1e-9), b = std::ceil(hi / st - 1e-9);
    const int n = static_cast<int>(b - a);
    const int miss = std::abs(n - target);
    if (best < 0 || miss <= best) {
      best = miss;
      step = st;
      k0 = a;
      k1 = b;
    }
  }
  t.step = step;
  t.lo = k0 * step;
  t.hi = k1 * step;
  for (double k = k0; k <= k1 + 0.5; k += 1) {
    double v = k * step;
    if (std::abs(v) < step * 1e-9) v = 0;
    t.values.push_back(v);
  }
  return t;
}

Ticks logTicks(double lo, double hi) {
  Ticks t;
  if (!(lo > 0) || !std::isfinite(lo)) lo = 0.1;
  if (!(hi > lo) || !std::isfinite(hi)) hi = lo * 10;
  const int e0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  int e1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  if (e1 <= e0) e1 = e0 + 1;
  t.lo = std::pow(10.0, e0);
  t.hi = std::pow(10.0, e1);
  t.step = 10;
  for (int e = e0; e <= e1; ++e) t.values.push_back(std::pow(10.0, e));
  return t;
}

std::string formatTick(double value, double step) {
  if (!std::isfinite(value)) return "-";
  int decimals = 0;
  if (step > 0 && std::isfinite(step)) {
    decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    decimals = std::min(decimals, 12);
  }
  if (std::abs(value) < 1e-12 * std::max(1.0, step)) value = 0;
  char buf[64];
  if (std::abs(value) >= 1e6) {
    std::snprintf(buf, sizeof buf, "%g", value);
  } else {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  }
  std::string s(buf);
  if (s.size() > 1 && s[0] == '-') {
    bool zero = true;
    for (char c : s.substr(1)) zero = zero && (c == '0' || c == '.');
    if (zero) s = s.substr(1);
  }
  return s;
}

namespace {
struct NamedColor {
  const char* name;
  const char* color;
};
// Okabe-Ito colours (distinguishable with colour-vision deficiencies), then ground truth.
constexpr std::array<NamedColor, 8> kKnown = {{{"baseline", "#d55e00"},
                                               {"semantic", "#0072b2"},
                                               {"semantic-fallback", "#009e73"},
                                               {"exclude-movable", "#cc79a7"},
                                               {"semantic-weighted", "#6a3d9a"},
                                               {"pre", "#e69f00"},
                                               {"post", "#56b4e9"},
                                               {"ground truth", "#222222"}}};
constexpr std::array<const char*, 6> kSpare = {"#8c564b", "#7f7f7f", "#9467bd",
                                               "#17becf", "#bcbd22", "#1f77b4"};
}  // namespace

std::string seriesColor(const std::string& name) {
  for (const auto& k : kKnown)
    if (name == k.name) return k.color;
  Fnv f;
  f.add(name);
  return kSpare[f.h % kSpare.size()];
}

int seriesRank(const std::string& name) {
  for (size_t i = 0; i < kKnown.size(); ++i)
    if (name == kKnown[i].name) return static_cast<int>(i);
  return static_cast<int>(kKnown.size());
}

std::string escapeMarkup(const std::string& s, bool drop_controls) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        // Control characters other than tab/newline are not allowed in XML 1.0.
        if (drop_controls && static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' &&
            c != '\r')
          out += ' ';
        else
          out += c;
    }
  }
  return out;
}

std::string renderLinePlot(const LinePlot& plot) {
  return svgOpen(plot.width, plot.height) + linePlotBody(plot) + "</svg>\n";
}

std::string renderPanels(const std::vector<LinePlot>& panels, int columns,
                         const std::string& title) {
  require(columns > 0, "renderPanels: columns must be positive");
  const double title_h = title.empty() ? 0 : 32;
  std::vector<int> col_w(static_cast<size_t>(columns), 0);
  std::vector<int> row_h((panels.size() + columns - 1) / columns, 0);
  for (size_t i = 0; i < panels.size(); ++i) {
    col_w[i % columns] = std::max(col_w[i % columns], panels[i].width);
    row_h[i / columns] = std::max(row_h[i / columns], panels[i].height);
  }
  int width = 0, height = static_cast<int>(title_h);
  for (int w : col_w) width += w;
  for (int h : row_h) height += h;
  width = std::max(width, 1);
  height = std::max(height, 1);
  std::ostringstream o;
  o << svgOpen(width, height);
  if (!title.empty())
    o << text(width / 2.0, 22, title, 16, "middle", "font-weight=\"bold\" fill=\"#111111\"");
  for (size_t i = 0; i < panels.size(); ++i) {
    int x = 0, y = static_cast<int>(title_h);
    for (size_t c = 0; c < i % columns; ++c) x += col_w[c];
    for (size_t r = 0; r < i / columns; ++r) y += row_h[r];
    const auto& p = panels[i];
    o << "<svg x=\"" << x << "\" y=\"" << y << "\" width=\"" << p.width << "\" height=\""
      << p.height << "\" viewBox=\"0 0 " << p.width << " " << p.height << "\">\n"
      << linePlotBody(p) << "</svg>\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::string renderBarChart(const BarChart& c) {
  require(c.values.size() == c.series.size(), "renderBarChart: " + std::to_string(c.values.size()) +
                                                  " value rows for " +
                                                  std::to_string(c.series.size()) + " series");
  for (size_t s = 0; s < c.values.size(); ++s)
    require(c.values[s].size() == c.categories.size(),
            "renderBarChart: series '" + c.series[s] + "' has " +
                std::to_string(c.values[s].size()) + " values for " +
                std::to_string(c.categories.size()) + " categories");
  require(c.width > 0 && c.height > 0, "renderBarChart: the size must be positive");

  Range r;
  for (const auto& row : c.values)
    for (double v : row) r.add(v);
  const double ylo = c.y_min;
  const double yhi = std::isfinite(c.y_max) ? c.y_max : (r.valid() ? std::max(r.hi, ylo) : 1.0);
  const Ticks yt = niceTicks(ylo, yhi);
  const double ay0 = ylo;
  const double ay1 = std::isfinite(c.y_max) ? c.y_max : yt.hi;

  std::vector<LegendEntry> legend;
  for (const auto& s : c.series) {
    LegendEntry e;
    e.name = s;
    e.color = seriesColor(s);
    e.line = false;
    e.bar = true;
    legend.push_back(e);
  }

  double max_ytick = 0;
  for (double v : yt.values) max_ytick = std::max(max_ytick, textWidth(formatTick(v, yt.step), 11));
  const double left = 14 + (c.y_label.empty() ? 0 : 18) + max_ytick + 8;
  const double right = 18;
  const double title_h = c.title.empty() ? 8 : 30;
  const double pw = std::max(10.0, c.width - left - right);
  const int rows = legendRows(legend, left, pw, 0, nullptr);
  const double top = title_h + rows * 18 + (rows > 0 ? 6 : 4);
  const double group_w = c.categories.empty() ? pw : pw / static_cast<double>(c.categories.size());
  double max_label = 0;
  for (const auto& cat : c.categories) max_label = std::max(max_label, textWidth(cat, 11));
  const bool slant = max_label > group_w - 6;
  const double label_h = slant ? max_label * 0.6 + 14 : 20;
  const double bottom = label_h + (c.x_label.empty() ? 4 : 22);
  // Slanted labels get their room below the plot area, which keeps the height it would have.
  const int height = c.height + static_cast<int>(std::ceil(label_h - 20));
  const double ph = std::max(10.0, height - top - bottom);
  auto sy = [&](double y) {
    y = std::clamp(y, std::min(ay0, ay1), std::max(ay0, ay1));
    return top + ph - (y - ay0) / (ay1 - ay0) * ph;
  };

  std::ostringstream o;
  o << svgOpen(c.width, height);
  if (!c.title.empty())
    o << text(c.width / 2.0, 20, c.title, 15, "middle", "font-weight=\"bold\" fill=\"#111111\"");
  legendRows(legend, left, pw, title_h + 9, &o);
  o << "<g stroke=\"#e3e3e3\" stroke-width=\"1\">\n";
  for (double v : yt.values) {
    if (v < ay0 - 1e-12 || v > ay1 + 1e-12) continue;
    o << "<line x1=\"" << num(left) << "\" y1=\"" << num(sy(v)) << "\" x2=\"" << num(left + pw)
      << "\" y2=\"" << num(sy(v)) << "\"/>\n";
  }
  o << "</g>\n<g fill=\"#333333\">\n";
  for (double v : yt.values) {
    if (v < ay0 - 1e-12 || v > ay1 + 1e-12) continue;
    o << text(left - 6, sy(v) + 4, formatTick(v, yt.step), 11, "end");
  }
  o << "</g>\n";
  if (!c.y_label.empty()) {
    const double cx = 16, cy = top + ph / 2;
    o << text(cx, cy, c.y_label, 12, "middle",
              "fill=\"#222222\" transform=\"rotate(-90 " + num(cx) + " " + num(cy) + ")\"");
  }
  if (!c.x_label.empty())
    o << text(left + pw / 2, height - 8, c.x_label, 12, "middle", "fill=\"#222222\"");

  const size_t ns = c.series.size();
  const double inner = group_w * 0.8;
  const double bar_w = ns > 0 ? inner / static_cast<double>(ns) : inner;
  for (size_t k = 0; k < c.categories.size(); ++k) {
    const double gx = left + group_w * static_cast<double>(k);
    for (size_t s = 0; s < ns; ++s) {
      const double v = c.values[s][k];
      const double bx = gx + group_w * 0.1 + bar_w * static_cast<double>(s);
      if (!std::isfinite(v)) {
        o << text(bx + bar_w / 2, sy(ay0) - 4, "n/a", 8, "middle", "fill=\"#999999\"");
        continue;
      }
      const double y0 = sy(std::max(ay0, 0.0)), y1 = sy(v);
      char value[32];
      std::snprintf(value, sizeof value, "%.4g", v);
      o << "<rect x=\"" << num(bx + 0.5) << "\" y=\"" << num(std::min(y0, y1)) << "\" width=\""
        << num(std::max(0.5, bar_w - 1)) << "\" height=\"" << num(std::abs(y0 - y1)) << "\" fill=\""
        << seriesColor(c.series[s]) << "\"><title>"
        << xmlEscape(c.categories[k] + ", " + c.series[s] + ": " + value) << "</title></rect>\n";
    }
    const double lx = gx + group_w / 2, ly = top + ph + 15;
    if (slant) {
      o << text(
          lx + 4, ly - 4, c.categories[k], 11, "end",
          "fill=\"#333333\" transform=\"rotate(-35 " + num(lx + 4) + " " + num(ly - 4) + ")\"");
    } else {
      o << text(lx, ly, c.categories[k], 11, "middle", "fill=\"#333333\"");
    }
  }
  o << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw)
    << "\" height=\"" << num(ph) << "\" fill=\"none\" stroke=\"#444444\" stroke-width=\"1\"/>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace semloc
