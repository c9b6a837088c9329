#include "semloc/localization/query_pose.h"

#include "semloc/estimators/absolute_pose.h"
#include "semloc/util/stopwatch.h"

namespace semloc {

namespace {

void correspondencePoints(const SparseMap& map, const QueryFeatures& query,
                          const std::vector<Correspondence2D3D>& corrs,
                          std::vector<Eigen::Vector2d>& px, std::vector<Eigen::Vector3d>& Xw) {
  px.resize(corrs.size());
  Xw.resize(corrs.size());
  for (size_t i = 0; i < corrs.size(); ++i) {
    const cv::Point2f& p = query.features.keypoints[corrs[i].query].pt;
    px[i] = {p.x, p.y};
    Xw[i] = map.landmarks[corrs[i].landmark].position;
  }
}

// The refinement, the RMS and the pose fields from a RANSAC result (ransac_ms: its time).
PoseEstimate finishPose(const SparseMap& map, const std::vector<Eigen::Vector2d>& px,
                        const std::vector<Eigen::Vector3d>& Xw, const LocalizerOptions& options,
                        const AbsolutePoseOptions& ao, AbsolutePoseResult& ap, double ransac_ms) {
  PoseEstimate out;
  out.matches = static_cast<int>(px.size());
  out.ms_ransac = ransac_ms;
  Stopwatch sw;
  if (options.ransac.refine) refineOnInliers(px, Xw, map.camera, ao, ap);
  const double rms = inlierRmsPx(px, Xw, map.camera, ap);
  out.ms_refinement = sw.ms();
  out.inliers = ap.num_inliers >= 4 ? ap.num_inliers : 0;
  out.rms_px = out.inliers ? rms : 0;
  out.T_world_cam = out.inliers ? ap.T_cam_world.inverse() : Rigid3::Identity();
  out.success = out.inliers >= options.min_inliers;
  return out;
}

}  // namespace

PoseEstimate estimatePose(const SparseMap& map, const QueryFeatures& query,
                          const std::vector<Correspondence2D3D>& corrs,
                          const LocalizerOptions& options, uint64_t seed) {
  std::vector<Eigen::Vector2d> px;
  std::vector<Eigen::Vector3d> Xw;
  correspondencePoints(map, query, corrs, px, Xw);
  Stopwatch sw;
  AbsolutePoseOptions ao = options.ransac;
  ao.seed = seed;
  ao.refine = false;
  AbsolutePoseResult ap = estimateAbsolutePose(px, Xw, map.camera, ao);
  return finishPose(map, px, Xw, options, ao, ap, sw.ms());
}

WeightedCorrespondences semanticPriors(const SparseMap& map, const QueryFeatures& query,
                                       const std::vector<Correspondence2D3D>& corrs,
                                       const ClassMasks& classes,
                                       const SemanticPriorOptions& options) {
  WeightedCorrespondences w;
  w.weights.reserve(corrs.size());
  w.movable.reserve(corrs.size());
  for (const Correspondence2D3D& c : corrs) {
    const MatchSemantics s =
        matchSemantics(query.labels[c.query], map.landmarks[c.landmark].class_id, classes);
    w.weights.push_back(options.weight(s));
    w.movable.push_back(s == MatchSemantics::kMovable);
  }
  return w;
}

PoseEstimate estimatePoseWeighted(const SparseMap& map, const QueryFeatures& query,
                                  const std::vector<Correspondence2D3D>& corrs,
                                  const ClassMasks& classes, const LocalizerOptions& options,
                                  uint64_t seed) {
  std::vector<Eigen::Vector2d> px;
  std::vector<Eigen::Vector3d> Xw;
  correspondencePoints(map, query, corrs, px, Xw);
  Stopwatch sw;
  AbsolutePoseOptions ao = options.ransac;
  ao.seed = seed;
  ao.refine = false;
  const WeightedPoseResult wp = estimateAbsolutePoseWeighted(
      px, Xw, semanticPriors(map, query, corrs, classes, options.prior), map.camera, ao,
      {options.prior.max_movable_share});
  AbsolutePoseResult ap = wp.pose;
  return finishPose(map, px, Xw, options, ao, ap, sw.ms());
}

bool reprojectsWithin(const SparseMap& map, const QueryFeatures& query, const Correspondence2D3D& c,
                      const Rigid3& T_cam_world, double bound_px) {
  const cv::Point2f& p = query.features.keypoints[c.query].pt;
  return reprojectionErrorPx(map.camera, T_cam_world, map.landmarks[c.landmark].position,
                             {p.x, p.y}) < bound_px;
}

int poseSupport(const SparseMap& map, const QueryFeatures& query,
                const std::vector<Correspondence2D3D>& corrs, const Rigid3& T_world_cam,
                double bound_px) {
  const Rigid3 T_cam_world = T_world_cam.inverse();
  int n = 0;
  for (const Correspondence2D3D& c : corrs)
    n += reprojectsWithin(map, query, c, T_cam_world, bound_px);
  return n;
}

double movableSupportShare(const SparseMap& map, const QueryFeatures& query,
                           const std::vector<Correspondence2D3D>& corrs, const ClassMasks& classes,
                           const Rigid3& T_world_cam, double bound_px) {
  const Rigid3 T_cam_world = T_world_cam.inverse();
  int support = 0, movable = 0;
  for (const Correspondence2D3D& c : corrs) {
    if (!reprojectsWithin(map, query, c, T_cam_world, bound_px)) continue;
    ++support;
    movable += matchSemantics(query.labels[c.query], map.landmarks[c.landmark].class_id, classes) ==
               MatchSemantics::kMovable;
  }
  return support ? static_cast<double>(movable) / support : 0;
}

void applyPose(const PoseEstimate& pose, LocalizationResult& result) {
  result.success = pose.success;
  result.T_world_cam = pose.T_world_cam;
  result.matches = pose.matches;
  result.inliers = pose.inliers;
  result.rms_px = pose.rms_px;
}

void addPoseTimes(const PoseEstimate& pose, StageTimes& times) {
  times.ransac += pose.ms_ransac;
  times.refinement += pose.ms_refinement;
}

}  // namespace semloc
