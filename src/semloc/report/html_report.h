#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "semloc/report/table.h"

namespace semloc {

// Standard base64 (RFC 4648, with '=' padding, no line breaks).
std::string base64Encode(std::string_view bytes);
std::string base64Encode(const std::vector<uint8_t>& bytes);

// Escapes & < > " ' for HTML text and attribute values.
std::string htmlEscape(const std::string& text);

// A results table as an HTML <table>: a caption, a header row per column group (when the table
// has groups) and a row of column labels, numbers right-aligned, best cells bold and shaded,
// missing values "-".
std::string tableToHtml(const Table& table);

// A self-contained HTML report: one file with its CSS inline, SVG figures inline and PNG images
// as base64 data URIs; no external reference and no script, so it opens offline.
class HtmlReport {
 public:
  explicit HtmlReport(std::string title);

  // A line of the "Inputs" block (dataset seed and generator version, detections used,
  // extractor, command line, ...), in the order added.
  void addInput(const std::string& key, const std::string& value);
  // A heading (level 2 or 3).
  void addSection(const std::string& heading, int level = 2);
  // A paragraph of plain text (escaped).
  void addParagraph(const std::string& text);
  // Preformatted text (escaped), e.g. a command or a log excerpt.
  void addPreformatted(const std::string& text);
  void addTable(const Table& table);
  // An SVG figure (as written by svg_plot.h) with a caption. Throws OptionError when `svg` does
  // not start with an <svg element, holds a script or refers to an external resource.
  void addSvg(const std::string& svg, const std::string& caption = "");
  // An image (BGR or gray) encoded as PNG and embedded as a data URI, shown at most at its own
  // width. Throws OptionError on an empty image.
  void addImage(const cv::Mat& image, const std::string& caption = "", const std::string& alt = "");

  // The whole document.
  std::string html() const;
  // Writes html() atomically (InputError when the file cannot be written).
  void write(const std::filesystem::path& path) const;

 private:
  std::string title_;
  std::vector<std::pair<std::string, std::string>> inputs_;
  std::vector<std::string> body_;                              // rendered blocks, in order
  std::vector<std::pair<std::string, std::string>> contents_;  // level-2 sections: id, heading
};

}  // namespace semloc
