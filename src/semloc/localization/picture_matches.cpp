#include "semloc/localization/picture_matches.h"

#include <algorithm>

#include "semloc/localization/query_pose.h"

namespace semloc {

void pictureMatches(const MapMatchContext& ctx, const std::vector<CandidateMatches>& matched,
                    LocalizationResult& result) {
  const bool posed = result.inliers >= 4;
  const Rigid3 T_cam_world = result.T_world_cam.inverse();
  const double bound = ctx.options.ransac.inlier_px;
  auto isInlier = [&](const Correspondence2D3D& c) {
    return posed && reprojectsWithin(ctx.map, ctx.query, c, T_cam_world, bound);
  };
  int best = -1, best_in = -1;
  for (size_t i = 0; i < matched.size(); ++i) {
    int in = 0;
    for (const Correspondence2D3D& c : matched[i].corrs) in += isInlier(c);
    const size_t n = matched[i].corrs.size();
    if (n > 0 && (in > best_in || (in == best_in && n > matched[best].corrs.size()))) {
      best = static_cast<int>(i);
      best_in = in;
    }
  }
  if (best < 0) return;
  result.best_frame = matched[best].frame;
  for (const Correspondence2D3D& c : matched[best].corrs)
    result.frame_matches.push_back({c.query, c.map_keypoint, isInlier(c)});
  std::stable_sort(result.frame_matches.begin(), result.frame_matches.end(),
                   [](const FrameMatch& a, const FrameMatch& b) { return a.query < b.query; });
}

}  // namespace semloc
