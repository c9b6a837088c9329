#include "semloc/evaluation/map_accuracy.h"

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <vector>

#include "semloc/estimators/triangulation.h"

namespace semloc {

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

}  // namespace

LandmarkAccuracy evaluateLandmarks(const SparseMap& map,
                                   const std::function<double(const Eigen::Vector3d&)>& distance) {
  LandmarkAccuracy a;
  a.landmarks = map.landmarks.size();
  std::vector<Rigid3> T_cam_world;
  for (const auto& f : map.frames) T_cam_world.push_back(f.T_world_cam.inverse());
  const double focal = map.camera.meanFocal();
  std::vector<double> d, reproj, per_landmark;
  size_t within = 0;
  for (const auto& l : map.landmarks) {
    const double x = distance(l.position);
    d.push_back(x);
    within += x < 0.03;
    per_landmark.push_back(l.reprojection_error);
    for (const auto& o : l.observations) {
      const auto& kp = map.frames[o.frame].keypoints[o.keypoint];
      const Eigen::Vector2d n = map.camera.pixelToNormalized({kp.pt.x, kp.pt.y});
      reproj.push_back(focal * reprojectionError(T_cam_world[o.frame], n, l.position));
    }
  }
  a.observations = reproj.size();
  a.median_distance_m = quantile(d, 0.5);
  a.p90_distance_m = quantile(d, 0.9);
  a.within_3cm = d.empty() ? 0 : static_cast<double>(within) / static_cast<double>(d.size());
  a.median_reprojection_px = quantile(reproj, 0.5);
  a.median_landmark_reprojection_px = quantile(per_landmark, 0.5);
  return a;
}

nlohmann::json LandmarkAccuracy::toJson() const {
  return {{"landmarks", landmarks},
          {"observations", observations},
          {"median_distance_m", median_distance_m},
          {"p90_distance_m", p90_distance_m},
          {"within_3cm", within_3cm},
          {"median_reprojection_px", median_reprojection_px},
          {"median_landmark_reprojection_px", median_landmark_reprojection_px}};
}

std::string LandmarkAccuracy::toText() const {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3) << "landmarks " << landmarks << " (" << observations
    << " observations): distance to the true surface median " << median_distance_m * 100
    << " cm, p90 " << p90_distance_m * 100 << " cm, within 3 cm " << within_3cm * 100
    << " %; median reprojection error " << median_reprojection_px << " px (per observation), "
    << median_landmark_reprojection_px << " px (per-landmark mean)";
  return o.str();
}

}  // namespace semloc
