#include "semloc/map/colmap_map.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <utility>

#include "semloc/map/image_pairs.h"
#include "semloc/map/landmark_labels.h"
#include "semloc/map/map_features.h"
#include "semloc/util/error.h"
#include "semloc/util/statistics.h"

namespace semloc {

namespace fs = std::filesystem;

ColmapModel mapToColmap(const SparseMap& map) {
  ColmapModel m;
  m.cameras[1] = cameraToColmap(map.camera, 1);
  for (size_t fi = 0; fi < map.frames.size(); ++fi) {
    const MapFrame& f = map.frames[fi];
    ColmapImage im;
    im.id = static_cast<uint32_t>(fi + 1);
    const Rigid3 T_cw = f.T_world_cam.inverse();
    im.q_cam_world = Eigen::Quaterniond(T_cw.linear());
    im.t_cam_world = T_cw.translation();
    im.camera_id = 1;
    im.name = f.name;
    for (size_t k = 0; k < f.size(); ++k)
      im.points.push_back({f.keypoints[k].pt.x + 0.5, f.keypoints[k].pt.y + 0.5,
                           f.landmark[k] >= 0 ? f.landmark[k] + 1 : -1});
    m.images[im.id] = std::move(im);
  }
  for (size_t li = 0; li < map.landmarks.size(); ++li) {
    const Landmark& l = map.landmarks[li];
    ColmapPoint3D p;
    p.id = li + 1;
    p.xyz = l.position;
    p.error = l.reprojection_error;
    for (const auto& o : l.observations)
      p.track.push_back({static_cast<uint32_t>(o.frame + 1), static_cast<uint32_t>(o.keypoint)});
    m.points[p.id] = std::move(p);
  }
  return m;
}

void ColmapImportOptions::Check() const {
  extractor.Check();
  vocabulary.Check();
  require(max_distance_px > 0, "association distance must be > 0");
  require(threads >= 0, "threads must be >= 0 (0 = all cores)");
}

nlohmann::json ColmapImportOptions::toJson() const {
  return {{"extractor", extractor.toJson()},
          {"max_distance_px", max_distance_px},
          {"vocabulary",
           {{"branching", vocabulary.branching},
            {"depth", vocabulary.depth},
            {"seed", vocabulary.seed}}}};
}

nlohmann::json ColmapImportStats::toJson() const {
  return {{"images", images},
          {"model_points", model_points},
          {"model_observations", model_observations},
          {"keypoints", keypoints},
          {"associated", associated},
          {"landmarks", landmarks},
          {"dropped_points", dropped_points},
          {"median_distance_px", median_distance_px}};
}

Camera colmapModelCamera(const ColmapModel& model, const std::string& source) {
  if (model.cameras.empty()) throw InputError(source + ": the model has no camera");
  const ColmapCamera& first = model.cameras.begin()->second;
  for (const auto& [id, c] : model.cameras)
    if (c.model != first.model || c.width != first.width || c.height != first.height ||
        c.params != first.params)
      throw InputError(source + ": cameras " + std::to_string(first.id) + " and " +
                       std::to_string(id) + " differ; a semloc map has one camera");
  return cameraFromColmap(first, source);
}

int64_t colmapImageTimestamp(const std::string& name, uint32_t id) {
  const std::string stem = fs::path(name).stem().string();
  int64_t t = 0;
  const auto r = std::from_chars(stem.data(), stem.data() + stem.size(), t);
  if (stem.empty() || stem[0] == '-' || r.ec != std::errc() || r.ptr != stem.data() + stem.size())
    return id;
  return t;
}

namespace {

// The mapping sequence of the model's images (in image id order) and their poses.
MapSequence modelSequence(const ColmapModel& model, const fs::path& images_dir,
                          const std::string& source) {
  MapSequence seq;
  seq.camera = colmapModelCamera(model, source);
  seq.camera_source = source;
  for (const auto& [id, im] : model.images) {
    SequenceImage s;
    s.name = im.name;
    s.path = images_dir / im.name;
    if (!fs::is_regular_file(s.path))
      throw InputError(s.path.string() + ": missing image (image " + std::to_string(id) + " of " +
                       source + ")");
    s.timestamp_ns = colmapImageTimestamp(im.name, id);
    s.T_world_cam = makeRigid(im.q_cam_world.normalized(), im.t_cam_world).inverse();
    seq.images.push_back(std::move(s));
  }
  if (seq.images.empty()) throw InputError(source + ": the model has no images");
  return seq;
}

struct Association {
  int keypoint = -1;
  double distance = 0;
};

// The keypoint of each model point observed in image `im` (frame `f`): the nearest within
// `max_px` of the point's reprojection, each keypoint kept for its nearest point only.
std::map<uint64_t, Association> associate(const ColmapModel& model, const ColmapImage& im,
                                          const MapFrame& f, const Camera& camera, double max_px) {
  std::set<uint64_t> ids;
  for (const auto& p : im.points)
    if (p.point3d_id >= 0) ids.insert(static_cast<uint64_t>(p.point3d_id));
  const Rigid3 T_cw = f.T_world_cam.inverse();
  std::map<uint64_t, Association> out;
  std::vector<std::pair<double, uint64_t>> owner(f.size(), {max_px * max_px, 0});
  std::vector<bool> owned(f.size(), false);
  for (uint64_t id : ids) {
    const Eigen::Vector3d pc = T_cw * model.points.at(id).xyz;
    if (pc.z() <= 1e-9) continue;
    const Eigen::Vector2d px = camera.project(pc);
    int best = -1;
    double best_d2 = max_px * max_px;
    for (size_t k = 0; k < f.size(); ++k) {
      const double dx = f.keypoints[k].pt.x - px.x(), dy = f.keypoints[k].pt.y - px.y();
      const double d2 = dx * dx + dy * dy;
      if (d2 <= best_d2) {
        best_d2 = d2;
        best = static_cast<int>(k);
      }
    }
    if (best < 0 || (owned[best] && owner[best].first <= best_d2)) continue;
    if (owned[best]) out.erase(owner[best].second);
    owned[best] = true;
    owner[best] = {best_d2, id};
    out[id] = {best, std::sqrt(best_d2)};
  }
  return out;
}

}  // namespace

ColmapImportResult mapFromColmap(const ColmapModel& model, const fs::path& images_dir,
                                 const ColmapImportOptions& options,
                                 const std::optional<DetectionSet>& detections,
                                 const BuildProgress& progress) {
  options.Check();
  const std::string source = "COLMAP model";
  MapSequence seq = modelSequence(model, images_dir, source);
  seq.detections = detections;
  Keyframes kf;
  for (size_t i = 0; i < seq.images.size(); ++i) {
    kf.image.push_back(static_cast<int>(i));
    kf.T_world_cam.push_back(seq.images[i].T_world_cam);
  }
  ColmapImportResult r;
  SparseMap& map = r.map;
  ColmapImportStats& st = r.stats;
  if (detections) map.classes = detections->classes;
  const BuildRun run(options.threads, progress);
  MapFeatures mf = extractFeatures(seq, kf, options.extractor, false, map.classes, run);
  map.camera = seq.camera;
  map.extractor = options.extractor;
  map.descriptor_norm = mf.descriptor_norm;
  map.frames = std::move(mf.frames);
  st.images = map.frames.size();
  st.keypoints = mf.keypoints;
  st.model_points = model.points.size();
  // Observations per model point, in frame order.
  std::map<uint64_t, std::vector<std::pair<Observation, double>>> obs;
  size_t fi = 0;
  for (const auto& [id, im] : model.images) {
    for (const auto& p : im.points) st.model_observations += p.point3d_id >= 0;
    for (const auto& [pid, a] :
         associate(model, im, map.frames[fi], map.camera, options.max_distance_px))
      obs[pid].push_back({{static_cast<int>(fi), a.keypoint}, a.distance});
    ++fi;
  }
  std::vector<double> distances;
  for (const auto& [pid, p] : model.points) {
    const auto it = obs.find(pid);
    if (it == obs.end() || it->second.size() < 2) {
      ++st.dropped_points;
      continue;
    }
    Landmark l;
    l.position = p.xyz;
    double sum = 0;
    for (const auto& [o, d] : it->second) {
      l.observations.push_back(o);
      sum += d;
      distances.push_back(d);
    }
    l.reprojection_error = static_cast<float>(sum / static_cast<double>(it->second.size()));
    map.landmarks.push_back(std::move(l));
  }
  st.associated = distances.size();
  st.landmarks = map.landmarks.size();
  if (!distances.empty()) st.median_distance_px = median(distances);
  linkLandmarks(map.frames, map.landmarks);
  labelLandmarks(map.frames, map.landmarks);
  map.vocabulary =
      trainVocabulary(map.frames, map.binaryDescriptors(), options.vocabulary, nullptr);
  map.rebuildDatabase();
  map.build = {{"source", "colmap"}, {"options", options.toJson()}, {"stats", st.toJson()}};
  map.validate("map from " + source);
  return r;
}

}  // namespace semloc
