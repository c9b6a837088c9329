#include "semloc/report/html_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "semloc/report/svg_plot.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/image_codec.h"
#include "semloc/version.h"

namespace semloc {

namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

constexpr const char* kCss = R"css(
:root { color-scheme: light; }
body { font-family: "DejaVu Sans", "Liberation Sans", Arial, Helvetica, sans-serif;
       color: #1a1a1a; background: #ffffff; margin: 0; line-height: 1.45; font-size: 15px; }
main { max-width: 1180px; margin: 0 auto; padding: 24px 28px 48px; }
h1 { font-size: 26px; margin: 0 0 14px; border-bottom: 2px solid #0072b2; padding-bottom: 8px; }
h2 { font-size: 20px; margin: 34px 0 10px; border-bottom: 1px solid #d0d0d0; padding-bottom: 4px; }
h3 { font-size: 16px; margin: 22px 0 8px; }
p { margin: 8px 0; max-width: 900px; }
pre { background: #f5f5f5; border: 1px solid #e0e0e0; padding: 8px 10px; overflow-x: auto;
      font-size: 13px; white-space: pre-wrap; word-break: break-all; }
nav.contents { background: #f7f9fb; border: 1px solid #dde3ea; padding: 8px 14px; margin: 14px 0;
               display: inline-block; }
nav.contents ol { margin: 4px 0; padding-left: 22px; }
nav.contents a { color: #0a5a8c; text-decoration: none; }
table { border-collapse: collapse; margin: 10px 0 6px; font-size: 14px; }
div.table-scroll { max-width: 100%; overflow-x: auto; }
caption { caption-side: top; text-align: left; font-weight: bold; padding: 4px 0 6px; }
th, td { border: 1px solid #cfcfcf; padding: 4px 10px; }
thead th { background: #eef2f6; font-weight: 600; text-align: center; }
tbody th { text-align: left; font-weight: normal; background: #fafafa; white-space: nowrap; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.best { font-weight: bold; background: #dff0d8; }
td.missing { color: #999999; }
table.inputs th { text-align: left; background: #f3f3f3; font-weight: 600; vertical-align: top; }
table.inputs td { font-family: "DejaVu Sans Mono", "Liberation Mono", monospace; font-size: 13px;
                  word-break: break-all; }
figure { margin: 14px 0 20px; }
figure svg, figure img { max-width: 100%; height: auto; display: block; border: 1px solid #e6e6e6; }
figcaption { font-size: 13px; color: #444444; margin-top: 5px; max-width: 900px; }
footer { margin-top: 40px; font-size: 12px; color: #777777; }
)css";

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string figure(const std::string& content, const std::string& caption) {
  std::string out = "<figure>\n" + content;
  if (!caption.empty()) out += "<figcaption>" + htmlEscape(caption) + "</figcaption>\n";
  return out + "</figure>\n";
}

}  // namespace

std::string base64Encode(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (static_cast<uint32_t>(static_cast<unsigned char>(bytes[i])) << 16) |
                       (static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8) |
                       static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 2]));
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const size_t rest = bytes.size() - i;
  if (rest > 0) {
    uint32_t v = static_cast<uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (rest == 2) v |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string base64Encode(const std::vector<uint8_t>& bytes) {
  return base64Encode(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::string htmlEscape(const std::string& s) { return escapeMarkup(s, false); }

std::string tableToHtml(const Table& t) {
  std::ostringstream o;
  o << "<div class=\"table-scroll\">\n<table class=\"results\">\n";
  if (!t.title.empty()) o << "<caption>" << htmlEscape(t.title) << "</caption>\n";
  o << "<thead>\n";
  bool has_groups = false;
  for (const auto& g : t.groups) has_groups = has_groups || !g.empty();
  if (has_groups) {
    o << "<tr><th rowspan=\"2\">" << htmlEscape(t.row_header) << "</th>";
    for (size_t c = 0; c < t.columns.size();) {
      size_t n = 1;
      while (c + n < t.columns.size() && t.groups.at(c + n) == t.groups.at(c)) ++n;
      o << "<th colspan=\"" << n << "\">" << htmlEscape(t.groups.at(c)) << "</th>";
      c += n;
    }
    o << "</tr>\n<tr>";
  } else {
    o << "<tr><th>" << htmlEscape(t.row_header) << "</th>";
  }
  for (const auto& col : t.columns) o << "<th>" << htmlEscape(col) << "</th>";
  o << "</tr>\n</thead>\n<tbody>\n";
  for (size_t r = 0; r < t.cells.size(); ++r) {
    o << "<tr><th>" << htmlEscape(r < t.row_names.size() ? t.row_names[r] : std::string())
      << "</th>";
    for (const auto& cell : t.cells[r]) {
      const bool number = std::isfinite(cell.value);
      const bool missing = !number && (cell.text == "-" || cell.text.empty());
      std::string cls;
      if (number || missing) cls = "num";
      if (missing) cls += " missing";
      if (cell.best) cls += cls.empty() ? "best" : " best";
      o << "<td" << (cls.empty() ? "" : " class=\"" + cls + "\"") << ">"
        << htmlEscape(missing ? "-" : cell.text) << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</tbody>\n</table>\n</div>\n";
  return o.str();
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::addInput(const std::string& key, const std::string& value) {
  inputs_.emplace_back(key, value);
}

void HtmlReport::addSection(const std::string& heading, int level) {
  require(level == 2 || level == 3, "HtmlReport::addSection: level must be 2 or 3");
  if (level == 2) {
    const std::string id = "section-" + std::to_string(contents_.size() + 1);
    contents_.emplace_back(id, heading);
    body_.push_back("<h2 id=\"" + id + "\">" + htmlEscape(heading) + "</h2>\n");
  } else {
    body_.push_back("<h3>" + htmlEscape(heading) + "</h3>\n");
  }
}

void HtmlReport::addParagraph(const std::string& text) {
  body_.push_back("<p>" + htmlEscape(text) + "</p>\n");
}

void HtmlReport::addPreformatted(const std::string& text) {
  body_.push_back("<pre>" + htmlEscape(text) + "</pre>\n");
}

void HtmlReport::addTable(const Table& table) { body_.push_back(tableToHtml(table)); }

void HtmlReport::addSvg(const std::string& svg, const std::string& caption) {
  const size_t start = svg.find_first_not_of(" \t\r\n");
  require(start != std::string::npos && svg.compare(start, 4, "<svg") == 0,
          "HtmlReport::addSvg: the figure does not start with an <svg> element");
  // Inline SVG in HTML needs no namespace declaration; dropping it leaves the file without any
  // URL at all.
  std::string s = svg.substr(start);
  const std::string ns = " xmlns=\"http://www.w3.org/2000/svg\"";
  for (size_t p; (p = s.find(ns)) != std::string::npos;) s.erase(p, ns.size());
  const std::string l = lower(s);
  for (const char* bad : {"<script", "http:", "https:", "file:", "javascript:", "<foreignobject"})
    require(l.find(bad) == std::string::npos,
            std::string("HtmlReport::addSvg: the figure contains '") + bad +
                "' (a report figure must be self-contained and script-free)");
  body_.push_back(figure(s, caption));
}

void HtmlReport::addImage(const cv::Mat& image, const std::string& caption,
                          const std::string& alt) {
  require(!image.empty(), "HtmlReport::addImage: the image is empty");
  const std::string png = encodePng(image);
  const std::string img = "<img src=\"data:image/png;base64," + base64Encode(png) + "\" alt=\"" +
                          htmlEscape(alt.empty() ? caption : alt) + "\" width=\"" +
                          std::to_string(image.cols) + "\" height=\"" + std::to_string(image.rows) +
                          "\">\n";
  body_.push_back(figure(img, caption));
}

std::string HtmlReport::html() const {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<meta name=\"generator\" content=\"semloc " << kVersion << "\">\n"
    << "<title>" << htmlEscape(title_) << "</title>\n<style>" << kCss << "</style>\n"
    << "</head>\n<body>\n<main>\n<h1>" << htmlEscape(title_) << "</h1>\n";
  if (!inputs_.empty()) {
    o << "<table class=\"inputs\">\n<caption>Inputs</caption>\n<tbody>\n";
    for (const auto& [k, v] : inputs_)
      o << "<tr><th>" << htmlEscape(k) << "</th><td>" << htmlEscape(v) << "</td></tr>\n";
    o << "</tbody>\n</table>\n";
  }
  if (contents_.size() >= 2) {
    o << "<nav class=\"contents\"><strong>Contents</strong>\n<ol>\n";
    for (const auto& [id, heading] : contents_)
      o << "<li><a href=\"#" << id << "\">" << htmlEscape(heading) << "</a></li>\n";
    o << "</ol>\n</nav>\n";
  }
  for (const auto& block : body_) o << block;
  o << "<footer>Written by semloc " << kVersion
    << ". This file is self-contained: figures are inline SVG, images are embedded PNG.</footer>\n"
    << "</main>\n</body>\n</html>\n";
  return o.str();
}

void HtmlReport::write(const std::filesystem::path& path) const { writeFileAtomic(path, html()); }

}  // namespace semloc
