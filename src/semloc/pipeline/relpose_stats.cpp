#include "semloc/pipeline/relpose_stats.h"

#include "semloc/evaluation/error_stats.h"

namespace semloc {

RelposeGroupStats relposeGroupStats(const std::vector<const TwoViewEvaluation*>& pairs) {
  RelposeGroupStats g;
  std::vector<double> rot, head, ratio, rot_all, head_all;
  for (const TwoViewEvaluation* e : pairs) {
    ++g.pairs;
    ratio.push_back(e->correct_ratio);
    rot_all.push_back(e->estimated ? e->rotation_deg : kWorstRotationDeg);
    if (!e->rotation_only) head_all.push_back(e->estimated ? e->heading_deg : kWorstHeadingDeg);
    if (!e->estimated) continue;
    ++g.estimated;
    g.accurate += e->accurate;
    rot.push_back(e->rotation_deg);
    if (!e->rotation_only) head.push_back(e->heading_deg);
  }
  const ErrorStats r = ErrorStats::of(rot), h = ErrorStats::of(head);
  g.mean_rotation_deg = r.mean;
  g.median_rotation_deg = r.median;
  g.mean_heading_deg = h.mean;
  g.median_heading_deg = h.median;
  g.mean_correct_ratio = ErrorStats::of(ratio).mean;
  g.median_all_rotation_deg = ErrorStats::of(rot_all).median;
  g.median_all_heading_deg = ErrorStats::of(head_all).median;
  return g;
}

}  // namespace semloc
