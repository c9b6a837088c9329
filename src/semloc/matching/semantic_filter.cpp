#include "semloc/matching/semantic_filter.h"

#include <algorithm>
#include <map>

namespace semloc {

std::vector<cv::DMatch> filterClassConsistent(const std::vector<cv::DMatch>& matches,
                                              const std::vector<LabelSet>& labels0,
                                              const std::vector<LabelSet>& labels1) {
  std::vector<cv::DMatch> out;
  for (const auto& m : matches)
    if (classConsistent(labels0.at(m.queryIdx), labels1.at(m.trainIdx))) out.push_back(m);
  return out;
}

std::vector<cv::DMatch> matchWithinClasses(const Features& f0, const std::vector<LabelSet>& labels0,
                                           const Features& f1, const std::vector<LabelSet>& labels1,
                                           const LabelSet& classes, const MatcherOptions& options,
                                           const std::vector<int8_t>& signs0,
                                           const std::vector<int8_t>& signs1) {
  std::map<int, cv::DMatch> best;  // query index -> closest match over classes
  for (const int c : classes.ids()) {
    std::vector<int> rows0, rows1;
    for (size_t i = 0; i < labels0.size(); ++i)
      if (hasLabel(labels0[i], c)) rows0.push_back(static_cast<int>(i));
    for (size_t i = 0; i < labels1.size(); ++i)
      if (hasLabel(labels1[i], c)) rows1.push_back(static_cast<int>(i));
    if (rows0.empty() || rows1.empty()) continue;
    for (const auto& m : matchSubsets(f0.descriptors, rows0, f1.descriptors, rows1, f0.norm,
                                      options, signs0, signs1)) {
      auto it = best.find(m.queryIdx);
      if (it == best.end() || m.distance < it->second.distance) best[m.queryIdx] = m;
    }
  }
  std::vector<cv::DMatch> out;
  out.reserve(best.size());
  for (const auto& [q, m] : best) out.push_back(m);
  return out;
}

}  // namespace semloc
