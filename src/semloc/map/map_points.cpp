#include "semloc/map/map_points.h"

#include <cmath>
#include <utility>

#include "semloc/util/statistics.h"

namespace semloc {

KeyframeViews keyframeViews(const std::vector<Rigid3>& poses,
                            std::vector<std::vector<Eigen::Vector2d>> normalized, double focal) {
  const size_t nk = poses.size();
  KeyframeViews v;
  v.focal = focal;
  v.T_cam_world.resize(nk);
  v.centres.resize(nk);
  for (size_t k = 0; k < nk; ++k) {
    v.T_cam_world[k] = poses[k].inverse();
    v.centres[k] = poses[k].translation();
  }
  v.normalized = std::move(normalized);
  return v;
}

TriangulationOutcome triangulateTrack(Track obs, const KeyframeViews& views,
                                      const PointCheckOptions& options, Eigen::Vector3d& X,
                                      Track& kept) {
  const double max_err = options.max_reprojection_error_px / views.focal;
  while (obs.size() >= 2) {
    std::vector<Rigid3> Ts;
    std::vector<Eigen::Vector2d> xs;
    std::vector<Eigen::Vector3d> cs;
    for (const auto& o : obs) {
      Ts.push_back(views.T_cam_world[o.frame]);
      xs.push_back(views.normalized[o.frame][o.keypoint]);
      cs.push_back(views.centres[o.frame]);
    }
    const auto X0 = triangulateLinear(Ts, xs);
    if (!X0) return TriangulationOutcome::kCheirality;
    X = refinePoint(Ts, xs, *X0);
    if (maxTriangulationAngleDeg(cs, X) < options.min_triangulation_angle_deg)
      return TriangulationOutcome::kSmallAngle;
    size_t worst = 0;
    double worst_e = -1;
    for (size_t i = 0; i < obs.size(); ++i) {
      const double e = reprojectionError(Ts[i], xs[i], X);
      if (e > worst_e) {
        worst_e = e;
        worst = i;
      }
    }
    if (worst_e <= max_err) {
      kept = std::move(obs);
      return TriangulationOutcome::kOk;
    }
    if (!std::isfinite(worst_e) && obs.size() == 2) return TriangulationOutcome::kCheirality;
    obs.erase(obs.begin() + static_cast<long>(worst));
  }
  return TriangulationOutcome::kReprojection;
}

TriangulatedPoints triangulate(const std::vector<Track>& tracks, const KeyframeViews& views,
                               const PointCheckOptions& options, const BuildRun& run) {
  TriangulatedPoints out;
  for (size_t t = 0; t < tracks.size(); ++t) {
    Eigen::Vector3d X;
    Track kept;
    switch (triangulateTrack(tracks[t], views, options, X, kept)) {
      case TriangulationOutcome::kOk:
        out.points.push_back(X);
        out.observations.push_back(std::move(kept));
        break;
      case TriangulationOutcome::kSmallAngle:
        ++out.rejected_angle;
        break;
      case TriangulationOutcome::kReprojection:
        ++out.rejected_reprojection;
        break;
      case TriangulationOutcome::kCheirality:
        ++out.rejected_cheirality;
        break;
    }
    if ((t + 1) % 256 == 0 || t + 1 == tracks.size())
      run.report("triangulation", t + 1, tracks.size());
  }
  return out;
}

BundleResult bundleAdjustMap(KeyframeViews& views, TriangulatedPoints& pts,
                             std::vector<MapFrame>& frames, const BundleAdjustOptions& options) {
  std::vector<BundleObservation> bo;
  std::vector<double> errs;
  for (size_t p = 0; p < pts.points.size(); ++p)
    for (const auto& o : pts.observations[p]) {
      const Eigen::Vector2d& x = views.normalized[o.frame][o.keypoint];
      bo.push_back({o.frame, static_cast<int>(p), x});
      errs.push_back(views.focal * reprojectionError(views.T_cam_world[o.frame], x, pts.points[p]));
    }
  BundleResult r;
  r.median_reprojection_px_before = median(errs);
  r.report = bundleAdjust(views.T_cam_world, pts.points, bo, views.focal, options);
  if (options.refine_poses)
    for (size_t k = 0; k < frames.size(); ++k)
      frames[k].T_world_cam = views.T_cam_world[k].inverse();
  return r;
}

CheckedLandmarks checkLandmarks(const TriangulatedPoints& pts, const KeyframeViews& views,
                                const PointCheckOptions& options) {
  CheckedLandmarks out;
  std::vector<Eigen::Vector3d> centres(views.T_cam_world.size());
  for (size_t k = 0; k < centres.size(); ++k)
    centres[k] = views.T_cam_world[k].inverse().translation();
  for (size_t p = 0; p < pts.points.size(); ++p) {
    Landmark l;
    l.position = pts.points[p];
    double sum = 0;
    std::vector<double> e;
    std::vector<Eigen::Vector3d> cs;
    for (const auto& o : pts.observations[p]) {
      const double err =
          views.focal * reprojectionError(views.T_cam_world[o.frame],
                                          views.normalized[o.frame][o.keypoint], pts.points[p]);
      if (!(err <= options.max_reprojection_error_px)) continue;
      l.observations.push_back(o);
      e.push_back(err);
      cs.push_back(centres[o.frame]);
      sum += err;
    }
    if (l.observations.size() < 2 ||
        maxTriangulationAngleDeg(cs, l.position) < options.min_triangulation_angle_deg) {
      ++out.rejected;
      continue;
    }
    out.angles_deg.push_back(maxTriangulationAngleDeg(cs, l.position));
    out.errors_px.insert(out.errors_px.end(), e.begin(), e.end());
    l.reprojection_error = static_cast<float>(sum / l.observations.size());
    out.landmarks.push_back(std::move(l));
  }
  return out;
}

}  // namespace semloc
