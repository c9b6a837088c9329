#include "semloc/pipeline/learned_rows.h"

#include <limits>

namespace semloc {

std::string pairExtractorName(const RelposeExperiment& ex) {
  const auto& s = ex.settings;
  if (s.contains("pair_extractor")) return s["pair_extractor"].value("name", "?");
  if (s.contains("extractor")) return s["extractor"].value("name", "?");
  return "?";
}

namespace {

// Mean milliseconds of matching + pose per pair of `mode` (pairs with a map frame).
double meanPairMs(const RelposeExperiment& ex, const std::string& mode) {
  double sum = 0;
  int n = 0;
  for (const auto& p : ex.pairs)
    if (p.mode == mode && p.map_frame_index >= 0) {
      sum += p.ms_matching + p.ms_pose;
      ++n;
    }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

void addRows(Table& t, const RelposeExperiment& ex) {
  const std::string name = pairExtractorName(ex);
  for (const auto& mode : ex.modes) {
    const RelposeModeStats* s = ex.find("all", mode);
    if (!s) continue;
    t.addRow(name + " " + mode,
             {s->mean_heading_deg, s->mean_rotation_deg, s->mean_correct_ratio, s->estimated_rate,
              s->accurate_rate, s->mean_matches, meanPairMs(ex, mode)});
  }
}

}  // namespace

Table learnedComparisonTable(const RelposeExperiment& classical, const RelposeExperiment& learned) {
  Table t;
  t.title = "Classical and learned features on the same pairs (all sequences)";
  t.row_header = "features mode";
  t.columns = {"error t (deg)", "error R (deg)", "correct ratio", "success rate",
               "accurate rate", "matches",       "ms match+pose"};
  addRows(t, classical);
  addRows(t, learned);
  return t;  // no best marks: Table marks within a row, and these rows are the compared items
}

}  // namespace semloc
