#include "semloc/map/colmap_db_map.h"

#include <cmath>
#include <map>

#include "semloc/map/colmap_map.h"
#include "semloc/map/image_pairs.h"
#include "semloc/map/landmark_labels.h"
#include "semloc/semantic/labels.h"
#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

void ColmapDatabaseImportOptions::Check() const {
  vocabulary.Check();
  require(max_mismatch_px > 0, "database keypoint mismatch bound must be > 0");
}

nlohmann::json ColmapDatabaseImportStats::toJson() const {
  return {
      {"images", images},       {"keypoints", keypoints},       {"model_points", model_points},
      {"landmarks", landmarks}, {"observations", observations}, {"dropped_points", dropped_points}};
}

namespace {

// One model image as a map frame from its database entry: keypoints (COLMAP's corner convention
// shifted to semloc's), scale and orientation when stored, descriptors converted to OpenCV's
// SIFT; checked against the model's 2D points.
MapFrame databaseFrame(const ColmapImage& im, const ColmapDbImage& db, const std::string& src,
                       const ColmapDatabaseImportOptions& options) {
  const std::string where = src + ": image '" + im.name + "'";
  if (db.descriptors.empty()) throw InputError(where + " has no descriptors");
  if (db.descriptors.cols != 128)
    throw InputError(where + ": descriptors are " + std::to_string(db.descriptors.cols) +
                     "-d, expected COLMAP's 128-d SIFT");
  if (static_cast<size_t>(db.keypoints.rows) != im.points.size())
    throw InputError(where + ": " + std::to_string(db.keypoints.rows) +
                     " keypoints, the model's "
                     "image has " +
                     std::to_string(im.points.size()) +
                     " 2D points (a database of another model?)");
  MapFrame f;
  f.name = im.name;
  f.timestamp_ns = colmapImageTimestamp(im.name, im.id);
  f.T_world_cam = makeRigid(im.q_cam_world.normalized(), im.t_cam_world).inverse();
  for (int r = 0; r < db.keypoints.rows; ++r) {
    const float* k = db.keypoints.ptr<float>(r);
    const ColmapPoint2D& p = im.points[static_cast<size_t>(r)];
    if (std::hypot(p.x - k[0], p.y - k[1]) > options.max_mismatch_px)
      throw InputError(where + ": keypoint " + std::to_string(r) +
                       " lies away from the model's 2D point (a database of another model?)");
    float size = 1.0f, angle = -1.0f;
    if (db.keypoints.cols == 4) {
      size = 2.0f * k[2];  // scale (sigma) -> OpenCV's diameter-like size, as a rough hint
      angle = static_cast<float>(k[3] * 180.0 / CV_PI);
    } else if (db.keypoints.cols == 6) {
      size = 2.0f * static_cast<float>(std::sqrt(std::abs(k[2] * k[5] - k[3] * k[4])));
      angle = static_cast<float>(std::atan2(k[4], k[2]) * 180.0 / CV_PI);
    }
    f.keypoints.emplace_back(k[0] - 0.5f, k[1] - 0.5f, size, angle);
  }
  f.descriptors = siftDescriptorsFromColmap(db.descriptors, options.normalization);
  f.landmark.assign(f.size(), -1);
  return f;
}

}  // namespace

ColmapDatabaseImportResult mapFromColmapDatabase(const ColmapModel& model,
                                                 const fs::path& database_path,
                                                 const ColmapDatabaseImportOptions& options,
                                                 const std::optional<DetectionSet>& detections) {
  options.Check();
  const std::string src = database_path.string();
  const auto db = readColmapDatabase(database_path);
  ColmapDatabaseImportResult r;
  SparseMap& map = r.map;
  ColmapDatabaseImportStats& st = r.stats;
  map.camera = colmapModelCamera(model, "COLMAP model");
  map.extractor = ExtractorOptions{};
  map.extractor.name = "sift";
  map.descriptor_norm = cv::NORM_L2;
  if (detections) map.classes = detections->classes;
  std::map<uint32_t, int> frame_of;
  for (const auto& [id, im] : model.images) {
    const auto it = db.find(im.name);
    if (it == db.end()) throw InputError(src + ": no image '" + im.name + "' of the model");
    MapFrame f = databaseFrame(im, it->second, src, options);
    const cv::Size size(map.camera.width, map.camera.height);
    f.labels = detections ? labelKeypoints(f.keypoints,
                                           clipDetections(detections->find(im.name), size, im.name))
                          : std::vector<LabelSet>(f.size(), LabelSet{});
    st.keypoints += f.size();
    frame_of[id] = static_cast<int>(map.frames.size());
    map.frames.push_back(std::move(f));
  }
  if (map.frames.empty()) throw InputError("COLMAP model: no images");
  st.images = map.frames.size();
  st.model_points = model.points.size();
  for (const auto& [pid, p] : model.points) {
    Landmark l;
    l.position = p.xyz;
    l.reprojection_error = static_cast<float>(p.error);
    for (const auto& t : p.track) {
      const auto it = frame_of.find(t.image_id);
      if (it == frame_of.end() || t.point2d_idx >= map.frames[it->second].size()) continue;
      l.observations.push_back({it->second, static_cast<int>(t.point2d_idx)});
    }
    if (l.observations.size() < 2) {
      ++st.dropped_points;
      continue;
    }
    st.observations += l.observations.size();
    map.landmarks.push_back(std::move(l));
  }
  st.landmarks = map.landmarks.size();
  linkLandmarks(map.frames, map.landmarks);
  labelLandmarks(map.frames, map.landmarks);
  map.vocabulary = trainVocabulary(map.frames, false, options.vocabulary, nullptr);
  map.rebuildDatabase();
  map.build = {{"source", "colmap-database"},
               {"database", src},
               {"normalization", colmapSiftNormalizationName(options.normalization)},
               {"stats", st.toJson()}};
  map.validate("map from COLMAP database " + src);
  return r;
}

size_t writeMapColmapDatabase(const SparseMap& map, const ColmapModel& model, const fs::path& path,
                              ColmapSiftNormalization normalization) {
  constexpr size_t kSpan = 3;
  std::map<uint32_t, cv::Mat> descriptors;
  if (map.extractor.name == "sift")
    for (size_t f = 0; f < map.frames.size(); ++f)
      if (map.frames[f].descriptors.cols == 128 && map.frames[f].descriptors.type() == CV_32F)
        descriptors[static_cast<uint32_t>(f + 1)] =
            siftDescriptorsToColmap(map.frames[f].descriptors, normalization);
  std::map<std::pair<int, int>, ColmapDbMatches> pairs;
  for (const auto& l : map.landmarks)
    for (size_t n = 0; n < l.observations.size() * kSpan; ++n) {
      const size_t i = n / kSpan, j = i + 1 + n % kSpan;  // each observation with the next kSpan
      if (j >= l.observations.size()) continue;
      Observation a = l.observations[i], b = l.observations[j];
      if (a.frame == b.frame) continue;
      if (a.frame > b.frame) std::swap(a, b);  // one entry per unordered pair
      ColmapDbMatches& m = pairs[{a.frame, b.frame}];
      m.image0 = static_cast<uint32_t>(a.frame + 1);
      m.image1 = static_cast<uint32_t>(b.frame + 1);
      m.matches.push_back({static_cast<uint32_t>(a.keypoint), static_cast<uint32_t>(b.keypoint)});
    }
  std::vector<ColmapDbMatches> matches;
  for (auto& [k, m] : pairs) matches.push_back(std::move(m));
  writeColmapDatabase(path, model, descriptors, matches);
  return matches.size();
}

}  // namespace semloc
