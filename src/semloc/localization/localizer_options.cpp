#include "semloc/localization/localizer_options.h"

#include "semloc/util/error.h"

namespace semloc {

void LocalizerOptions::Check() const {
  require(candidates >= 1, "localizer: candidates must be >= 1");
  matcher.Check();
  require(!matcher.laplacian_sign,
          "localizer: Laplacian-sign matching needs the signs of the map's keypoints, which the "
          "map file does not store");
  require(early_break_landmarks >= 0, "localizer: early_break_landmarks must be >= 0 (0 = off)");
  require(neighbourhood_m >= 0 && neighbourhood_deg >= 0,
          "localizer: neighbourhood_m and neighbourhood_deg must be >= 0");
  require(essential_px > 0, "localizer: essential_px must be > 0");
  require(essential_min_inliers >= 5, "localizer: essential_min_inliers must be >= 5");
  ransac.Check();
  require(min_inliers >= 4, "localizer: min_inliers must be >= 4 (P3P needs four points)");
  require(fallback_inliers >= min_inliers, "localizer: fallback_inliers must be >= min_inliers");
  prior.Check();
}

nlohmann::json LocalizerOptions::toJson() const {
  return {{"mode", localizationModeName(mode)},
          {"candidates", candidates},
          {"ratio", matcher.ratio},
          {"mutual", matcher.mutual},
          {"flann_trees", matcher.flann_trees},
          {"flann_checks", matcher.flann_checks},
          {"brute_force", matcher.brute_force},
          {"per_class_ratio", per_class_ratio},
          {"movable_landmarks", movable_landmarks},
          {"early_break_landmarks", early_break_landmarks},
          {"neighbourhood_m", neighbourhood_m},
          {"neighbourhood_deg", neighbourhood_deg},
          {"essential_check", essential_check},
          {"essential_px", essential_px},
          {"ransac_inlier_px", ransac.inlier_px},
          {"ransac_max_iterations", ransac.max_iterations},
          {"ransac_confidence", ransac.confidence},
          {"refine", ransac.refine},
          {"cauchy_px", ransac.cauchy_px},
          {"min_inliers", min_inliers},
          {"fallback_inliers", fallback_inliers},
          {"prior", prior.toJson()},
          {"seed", seed}};
}

}  // namespace semloc
