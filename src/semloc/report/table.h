#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace semloc {

// One cell of a results table: the text shown and the number behind it (NaN for text cells and
// missing values). `best` marks the best value of its row within its column group.
struct TableCell {
  std::string text;
  double value = std::numeric_limits<double>::quiet_NaN();
  bool best = false;
};

// A results table shaped like the paper's: one row per sequence, columns grouped by metric
// (group "APE max (m)": columns baseline, semantic, ...). The evaluation stage fills it; the
// report stage renders it as Markdown, CSV, JSON or HTML.
struct Table {
  std::string title;  // caption, e.g. "APE (m)"
  std::string row_header = "sequence";
  std::vector<std::string> columns;  // column labels (usually modes)
  std::vector<std::string> groups;   // per column: its metric group ("" = none); empty = none
  std::vector<std::string> row_names;
  std::vector<std::vector<TableCell>> cells;  // [row][column]

  // Appends a row; `values` has one entry per column (NaN = missing, shown as "-"), formatted
  // with `precision` significant digits.
  void addRow(const std::string& name, const std::vector<double>& values, int precision = 4);
  // Marks, in every row and within every column group, the lowest (or highest) finite value as
  // best (ties: every equal cell). Nothing is marked in a group with fewer than two finite values.
  void markBest(bool lower_is_better);
  // Same, for the columns of one group only (tables whose groups differ in direction).
  void markBest(const std::string& group, bool lower_is_better);

  // GitHub Markdown: a caption line, the header (group and column as "group: column" where
  // groups exist), best cells in bold.
  std::string toMarkdown() const;
  // CSV: header row_header,<group: column>...; numbers in full precision (%.17g), missing empty.
  std::string toCsv() const;
  // {"title", "row_header", "columns", "groups", "rows": [{"name", "values": [num|null],
  //  "best": [bool]}]}
  nlohmann::json toJson() const;
  // The header label of column c ("group: column", or the column alone).
  std::string columnLabel(size_t c) const;
};

// A CSV field, quoted (and inner quotes doubled) when it holds a comma, a quote or a newline.
std::string csvField(const std::string& field);

// Formats a number with `precision` significant digits ("-" for NaN/inf).
std::string formatNumber(double value, int precision = 4);

}  // namespace semloc
