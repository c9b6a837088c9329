#include "semloc/map/landmark_labels.h"

#include <map>

#include "semloc/semantic/labels.h"

namespace semloc {

ClassVote voteLandmarkClass(const std::vector<Observation>& observations,
                            const std::vector<MapFrame>& frames) {
  std::map<int, int> votes;
  for (const auto& o : observations) {
    const LabelSet& s = frames[o.frame].labels[o.keypoint];
    if (s.empty()) ++votes[-1];
    s.forEach([&](int c) { ++votes[c]; });
  }
  int best = -1, best_n = -1;
  for (const auto& [c, n] : votes)  // ascending class id: a labelled class wins ties over none
    if (n > best_n || (n == best_n && best == -1)) {
      best = c;
      best_n = n;
    }
  return {best, static_cast<float>(best_n) / static_cast<float>(observations.size())};
}

void labelLandmarks(const std::vector<MapFrame>& frames, std::vector<Landmark>& landmarks) {
  for (auto& l : landmarks) {
    const ClassVote v = voteLandmarkClass(l.observations, frames);
    l.class_id = v.class_id;
    l.vote_share = v.vote_share;
  }
}

void linkLandmarks(std::vector<MapFrame>& frames, const std::vector<Landmark>& landmarks) {
  for (size_t id = 0; id < landmarks.size(); ++id)
    for (const auto& o : landmarks[id].observations)
      frames[o.frame].landmark[o.keypoint] = static_cast<int>(id);
}

}  // namespace semloc
