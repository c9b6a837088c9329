#include "semloc/report/table.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "semloc/util/error.h"

namespace semloc {

std::string formatNumber(double value, int precision) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, value);
  return buf;
}

void Table::addRow(const std::string& name, const std::vector<double>& values, int precision) {
  require(values.size() == columns.size(), "Table::addRow: " + std::to_string(values.size()) +
                                               " values for " + std::to_string(columns.size()) +
                                               " columns in table '" + title + "'");
  std::vector<TableCell> row;
  row.reserve(values.size());
  for (double v : values) row.push_back({formatNumber(v, precision), v, false});
  row_names.push_back(name);
  cells.push_back(std::move(row));
}

namespace {

void markColumns(Table& t, const std::vector<size_t>& cols, bool lower_is_better) {
  for (auto& row : t.cells) {
    int finite = 0;
    double best = 0;
    for (size_t c : cols) {
      const double v = row.at(c).value;
      if (!std::isfinite(v)) continue;
      if (finite == 0 || (lower_is_better ? v < best : v > best)) best = v;
      ++finite;
    }
    for (size_t c : cols) row.at(c).best = finite >= 2 && row.at(c).value == best;
  }
}

}  // namespace

void Table::markBest(bool lower_is_better) {
  std::vector<std::string> seen;
  for (size_t c = 0; c < columns.size(); ++c) {
    const std::string g = groups.empty() ? std::string() : groups.at(c);
    bool known = false;
    for (const auto& s : seen) known = known || s == g;
    if (!known) seen.push_back(g);
  }
  for (const auto& g : seen) markBest(g, lower_is_better);
}

void Table::markBest(const std::string& group, bool lower_is_better) {
  std::vector<size_t> cols;
  for (size_t c = 0; c < columns.size(); ++c)
    if ((groups.empty() ? std::string() : groups.at(c)) == group) cols.push_back(c);
  markColumns(*this, cols, lower_is_better);
}

std::string Table::columnLabel(size_t c) const {
  if (groups.empty() || groups.at(c).empty()) return columns.at(c);
  return groups.at(c) + ": " + columns.at(c);
}

std::string Table::toMarkdown() const {
  std::ostringstream s;
  if (!title.empty()) s << "**" << title << "**\n\n";
  s << "| " << row_header;
  for (size_t c = 0; c < columns.size(); ++c) s << " | " << columnLabel(c);
  s << " |\n|---";
  for (size_t c = 0; c < columns.size(); ++c) s << "|---:";
  s << "|\n";
  for (size_t r = 0; r < cells.size(); ++r) {
    s << "| " << row_names.at(r);
    for (const auto& cell : cells[r])
      s << " | " << (cell.best ? "**" + cell.text + "**" : cell.text);
    s << " |\n";
  }
  return s.str();
}

std::string csvField(const std::string& f) {
  if (f.find_first_of(",\"\n") == std::string::npos) return f;
  std::string q = "\"";
  for (char ch : f) {
    if (ch == '"') q += '"';
    q += ch;
  }
  return q + "\"";
}

std::string Table::toCsv() const {
  std::ostringstream s;
  s << csvField(row_header);
  for (size_t c = 0; c < columns.size(); ++c) s << ',' << csvField(columnLabel(c));
  s << '\n';
  for (size_t r = 0; r < cells.size(); ++r) {
    s << csvField(row_names.at(r));
    for (const auto& cell : cells[r]) {
      s << ',';
      if (std::isfinite(cell.value)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", cell.value);
        s << buf;
      } else if (std::isnan(cell.value) && cell.text != "-") {
        s << csvField(cell.text);
      }
    }
    s << '\n';
  }
  return s.str();
}

nlohmann::json Table::toJson() const {
  nlohmann::json rows = nlohmann::json::array();
  for (size_t r = 0; r < cells.size(); ++r) {
    nlohmann::json values = nlohmann::json::array(), best = nlohmann::json::array();
    for (const auto& cell : cells[r]) {
      values.push_back(std::isfinite(cell.value) ? nlohmann::json(cell.value) : nlohmann::json());
      best.push_back(cell.best);
    }
    rows.push_back({{"name", row_names.at(r)}, {"values", values}, {"best", best}});
  }
  return {{"title", title},
          {"row_header", row_header},
          {"columns", columns},
          {"groups", groups},
          {"rows", rows}};
}

}  // namespace semloc
