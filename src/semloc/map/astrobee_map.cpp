#include "semloc/map/astrobee_map.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <utility>

#include "semloc/map/image_pairs.h"
#include "semloc/map/landmark_labels.h"
#include "semloc/util/error.h"
#include "semloc/util/json_number.h"
#include "semloc/util/statistics.h"

namespace semloc {

namespace {

constexpr const char* kForeignPrefix = "astrobee-";

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool allDigits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

// A frame's timestamp from its file stem: an integer as is, "SECONDS.FRACTION" (Astrobee's
// image names) as nanoseconds, else the frame index.
int64_t stemTimestamp(const std::string& name, size_t index) {
  const std::string stem = std::filesystem::path(name).stem().string();
  const size_t dot = stem.find('.');
  const std::string whole = stem.substr(0, dot);
  std::string frac = dot == std::string::npos ? "" : stem.substr(dot + 1);
  if (!allDigits(whole) || whole.size() > 18 || (dot != std::string::npos && !allDigits(frac)))
    return static_cast<int64_t>(index);
  const int64_t w = std::stoll(whole);
  if (dot == std::string::npos) return w;
  if (whole.size() > 10 || w > 9'000'000'000) return static_cast<int64_t>(index);  // int64 ns
  frac = (frac + "000000000").substr(0, 9);
  return w * 1000000000 + std::stoll(frac);
}

Rigid3 poseFromAstrobee(const Eigen::Matrix<double, 3, 4>& T, const std::string& where) {
  const Eigen::Matrix3d R = T.leftCols<3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    throw InputError(where + ": pose rotation is not a rotation");
  Rigid3 T_cw = Rigid3::Identity();
  T_cw.linear() = R;
  T_cw.translation() = T.col(3);
  return T_cw.inverse();
}

MapFrame frameFromAstrobee(const AstrobeeFrame& a, size_t index, const Camera& camera, int depth,
                           const std::string& where) {
  MapFrame f;
  f.name = a.name ? *a.name : "frame" + std::to_string(index);
  f.timestamp_ns = stemTimestamp(f.name, index);
  if (!a.cam_t_world) throw InputError(where + ": no pose (a map of detected features only?)");
  f.T_world_cam = poseFromAstrobee(*a.cam_t_world, where);
  for (size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d px = astrobeeToPixel(camera, a.points[i]);
    cv::KeyPoint kp(static_cast<float>(px.x()), static_cast<float>(px.y()), 0.f);
    if (!a.scale.empty() && !std::isnan(a.scale[i])) kp.size = a.scale[i];
    if (!a.orientation.empty() && !std::isnan(a.orientation[i])) kp.angle = a.orientation[i];
    f.keypoints.push_back(kp);
  }
  if (a.size() > 0) {
    if (depth == CV_32F) {
      f.descriptors.create(a.descriptors.rows, a.descriptors.cols / 4, CV_32F);
      for (int r = 0; r < a.descriptors.rows; ++r)
        std::memcpy(f.descriptors.ptr(r), a.descriptors.ptr(r),
                    static_cast<size_t>(a.descriptors.cols));
    } else {
      f.descriptors = a.descriptors.clone();
    }
  }
  f.labels.assign(f.size(), LabelSet{});
  f.landmark.assign(f.size(), -1);
  return f;
}

double observationError(const SparseMap& map, const Landmark& l, const Observation& o) {
  const MapFrame& f = map.frames[o.frame];
  const Eigen::Vector3d pc = f.T_world_cam.inverse() * l.position;
  if (pc.z() <= 1e-12) return 1e9;
  const Eigen::Vector2d px = map.camera.project(pc);
  const cv::Point2f& k = f.keypoints[o.keypoint].pt;
  return (px - Eigen::Vector2d(k.x, k.y)).norm();
}

// Landmarks from the Astrobee matches; each keypoint observes one landmark at most.
void landmarksFromAstrobee(const AstrobeeMap& a, SparseMap& map, AstrobeeImportStats& st,
                           std::vector<double>& errors) {
  std::set<std::pair<int, int>> taken;
  for (const AstrobeeLandmark& al : a.landmarks) {
    Landmark l;
    l.position = al.position;
    for (const AstrobeeMatch& m : al.matches) {
      if (!taken.insert({m.frame, m.feature}).second) {
        ++st.dropped_matches;
        continue;
      }
      l.observations.push_back({m.frame, m.feature});
    }
    if (l.observations.empty()) {
      ++st.dropped_landmarks;
      continue;
    }
    double sum = 0;
    for (const Observation& o : l.observations) {
      const double e = observationError(map, l, o);
      errors.push_back(e);
      sum += e;
    }
    l.reprojection_error = static_cast<float>(sum / static_cast<double>(l.observations.size()));
    st.observations += l.observations.size();
    map.landmarks.push_back(std::move(l));
  }
}

std::string vocabularyFate(const AstrobeeMap& a) {
  if (!a.vocab_db || *a.vocab_db == AstrobeeMap::kNone) return "none in the file";
  if (a.vocabulary)
    return "dropped: DBoW2 BINARYDB (" + std::to_string(a.vocabulary->nodes.size()) + " nodes, " +
           std::to_string(a.vocabulary->words.size()) + " words) is not semloc's vocabulary format";
  return "none (vocab_db " + std::to_string(*a.vocab_db) + ", which Astrobee does not store)";
}

nlohmann::json astrobeeInfo(const AstrobeeMap& a, const std::string& source) {
  nlohmann::json j = {
      {"file", source},
      {"detector", a.detector},
      {"descriptor_depth", a.descriptor_depth},
      {"histogram_equalization", a.histogram_equalization},
      {"undistorted_size", {a.camera.undistorted_width, a.camera.undistorted_height}}};
  if (a.vocab_db) j["vocab_db"] = *a.vocab_db;
  if (a.orgbrisk_threshold) j["orgbrisk_threshold"] = *a.orgbrisk_threshold;
  if (a.descriptor_name) j["descriptor_name"] = *a.descriptor_name;
  return j;
}

// Astrobee's SURF (OpenCV's, 64 floats; 128 when extended) as semloc's SURF extractor with
// Astrobee's dynamic threshold. Throws InputError for descriptors of another kind.
ExtractorOptions surfExtractorOf(const AstrobeeMap& a, const std::string& source) {
  ExtractorOptions x = ExtractorOptions::surfDynamic();
  const int bytes = a.descriptorBytes();
  if (a.descriptor_depth != CV_32F || (bytes != 0 && bytes != 256 && bytes != 512))
    throw InputError(source + ": a SURF map with descriptors of " + std::to_string(bytes) +
                     " bytes of depth " + std::to_string(a.descriptor_depth) +
                     " (SURF's are 64 or 128 floats, depth 5)");
  x.extended = bytes == 512;
  return x;
}

}  // namespace

Eigen::Vector2d pixelToAstrobee(const Camera& camera, const Eigen::Vector2d& pixel) {
  const Eigen::Vector2d n = camera.pixelToNormalized(pixel);
  return {camera.fx * n.x(), camera.fy * n.y()};
}

Eigen::Vector2d astrobeeToPixel(const Camera& camera, const Eigen::Vector2d& centred) {
  return camera.normalizedToPixel({centred.x() / camera.fx, centred.y() / camera.fy});
}

Camera cameraFromAstrobee(const AstrobeeCamera& a, const std::string& source) {
  Camera c;
  c.width = a.width;
  c.height = a.height;
  c.fx = a.fx;
  c.fy = a.fy;
  c.cx = a.cx;
  c.cy = a.cy;
  const auto& d = a.distortion;
  if (d.size() == 1) {
    c.model = CameraModel::kFov;
    c.w = d[0];
  } else if (d.size() == 4 || d.size() == 5) {
    c.model = CameraModel::kRadTan;
    for (size_t i = 0; i < d.size(); ++i) c.radtan[i] = d[i];
  } else if (!d.empty()) {
    throw InputError(source + ": camera distortion of " + std::to_string(d.size()) +
                     " values (Astrobee has 0, 1, 4 or 5)");
  }
  try {
    c.Check();
  } catch (const OptionError& e) {
    throw InputError(source + ": camera: " + e.what());
  }
  return c;
}

AstrobeeCamera cameraToAstrobee(const Camera& c) {
  AstrobeeCamera a;
  a.fx = c.fx;
  a.fy = c.fy;
  a.cx = c.cx;
  a.cy = c.cy;
  a.width = a.undistorted_width = c.width;
  a.height = a.undistorted_height = c.height;
  if (c.model == CameraModel::kFov) a.distortion = {c.w};
  if (c.model == CameraModel::kRadTan) a.distortion.assign(c.radtan.begin(), c.radtan.end());
  return a;
}

std::string astrobeeExtractorName(const std::string& detector) {
  return kForeignPrefix + lower(detector);
}

std::string foreignAstrobeeDetector(const SparseMap& map) {
  if (map.extractor.name.rfind(kForeignPrefix, 0) != 0) return "";
  const auto it = map.build.find("astrobee");
  if (it != map.build.end() && it->is_object() && it->contains("detector") &&
      (*it)["detector"].is_string())
    return (*it)["detector"].get<std::string>();
  return map.extractor.name.substr(std::string(kForeignPrefix).size());
}

void requireReproducibleFeatures(const SparseMap& map, const std::string& source) {
  const std::string d = foreignAstrobeeDetector(map);
  if (d.empty()) return;
  throw InputError(source + ": the map's features are Astrobee's " + d +
                   " detector, which semloc cannot reproduce (its query features would not match "
                   "the map's descriptors); localize against a SURF map (Astrobee's or semloc's)");
}

void AstrobeeImportOptions::Check() const { vocabulary.Check(); }

nlohmann::json AstrobeeImportOptions::toJson() const {
  return {{"vocabulary",
           {{"branching", vocabulary.branching},
            {"depth", vocabulary.depth},
            {"seed", vocabulary.seed}}}};
}

nlohmann::json AstrobeeImportStats::toJson() const {
  return {{"frames", frames},
          {"features", features},
          {"landmarks", landmarks},
          {"observations", observations},
          {"dropped_matches", dropped_matches},
          {"dropped_landmarks", dropped_landmarks},
          {"median_reprojection_px", median_reprojection_px},
          {"vocabulary", vocabulary}};
}

AstrobeeImportResult mapFromAstrobee(const AstrobeeMap& a, const AstrobeeImportOptions& options,
                                     const std::string& source) {
  options.Check();
  if (a.descriptor_depth != CV_32F && a.descriptor_depth != CV_8U)
    throw InputError(source + ": descriptor depth " + std::to_string(a.descriptor_depth) +
                     " is neither float (CV_32F, SURF) nor binary (CV_8U)");
  AstrobeeImportResult r;
  SparseMap& map = r.map;
  AstrobeeImportStats& st = r.stats;
  map.camera = cameraFromAstrobee(a.camera, source);
  if (a.detector == "SURF") {
    map.extractor = surfExtractorOf(a, source);
  } else {
    map.extractor = ExtractorOptions{};
    map.extractor.name = astrobeeExtractorName(a.detector);
  }
  map.descriptor_norm = a.descriptor_depth == CV_32F ? cv::NORM_L2 : cv::NORM_HAMMING;
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const std::string where = source + ": frame " + std::to_string(i);
    map.frames.push_back(frameFromAstrobee(a.frames[i], i, map.camera, a.descriptor_depth, where));
    st.features += map.frames.back().size();
  }
  st.frames = map.frames.size();
  std::vector<double> errors;
  landmarksFromAstrobee(a, map, st, errors);
  st.landmarks = map.landmarks.size();
  if (!errors.empty()) st.median_reprojection_px = median(errors);
  st.vocabulary = vocabularyFate(a);
  linkLandmarks(map.frames, map.landmarks);
  labelLandmarks(map.frames, map.landmarks);
  map.vocabulary =
      trainVocabulary(map.frames, map.binaryDescriptors(), options.vocabulary, nullptr);
  map.rebuildDatabase();
  map.build = {{"source", "astrobee"},
               {"astrobee", astrobeeInfo(a, source)},
               {"options", options.toJson()},
               {"stats", st.toJson()}};
  map.validate("map from " + source);
  return r;
}

namespace {

// Astrobee's detector name for the map's features; throws InputError when Astrobee has none.
std::string astrobeeDetectorOf(const SparseMap& map, const std::string& source) {
  const std::string foreign = foreignAstrobeeDetector(map);
  if (!foreign.empty()) return foreign;
  const ExtractorOptions& x = map.extractor;
  if (x.name == "surf" && !x.upright && !map.binaryDescriptors()) return "SURF";
  throw InputError(source + ": the map's features are semloc's '" + x.name +
                   (x.name == "surf" ? "' (upright)" : "'") +
                   "; Astrobee's tools read maps of SURF (oriented), ORGBRISK or TEBLID "
                   "features only");
}

AstrobeeFrame frameToAstrobee(const MapFrame& f, const Camera& camera) {
  AstrobeeFrame a;
  a.name = f.name;
  bool any_size = false, any_angle = false;
  for (const auto& k : f.keypoints) {
    any_size = any_size || k.size > 0;
    any_angle = any_angle || k.angle >= 0;
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const auto& k : f.keypoints) {
    a.points.push_back(pixelToAstrobee(camera, {k.pt.x, k.pt.y}));
    if (any_size) a.scale.push_back(k.size > 0 ? k.size : nan);
    if (any_angle) a.orientation.push_back(k.angle >= 0 ? k.angle : nan);
  }
  if (f.size() > 0) {
    const int bytes = f.descriptorBytes();
    a.descriptors.create(static_cast<int>(f.size()), bytes, CV_8U);
    for (int r = 0; r < a.descriptors.rows; ++r)
      std::memcpy(a.descriptors.ptr(r), f.descriptors.ptr(r), static_cast<size_t>(bytes));
  }
  const Rigid3 T_cw = f.T_world_cam.inverse();
  Eigen::Matrix<double, 3, 4> T;
  T.leftCols<3>() = T_cw.linear();
  T.col(3) = T_cw.translation();
  a.cam_t_world = T;
  return a;
}

// What an imported map's build record kept of its Astrobee header (astrobeeInfo).
void restoreAstrobeeInfo(const nlohmann::json& j, AstrobeeMap& a, const std::string& source) {
  try {
    // Integers through jsonInt: nlohmann's get<int>() casts 1e20 unchecked (undefined behaviour).
    const std::string what = source + ": Astrobee record ";
    a.histogram_equalization =
        jsonIntOr(j, "histogram_equalization", 2, what + "histogram_equalization");
    if (j.contains("undistorted_size") && j["undistorted_size"].is_array() &&
        j["undistorted_size"].size() == 2) {
      a.camera.undistorted_width = jsonInt(j["undistorted_size"][0], what + "width", 0);
      a.camera.undistorted_height = jsonInt(j["undistorted_size"][1], what + "height", 0);
    }
    if (j.contains("orgbrisk_threshold"))
      a.orgbrisk_threshold = jsonInt(j["orgbrisk_threshold"], what + "orgbrisk_threshold");
    if (j.contains("descriptor_name")) a.descriptor_name = j["descriptor_name"].get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": bad Astrobee record in the map's build settings: " + e.what());
  }
}

}  // namespace

int astrobeeHistogramEqualization(const SparseMap& map) {
  const auto it = map.build.find("astrobee");
  if (it == map.build.end() || !it->is_object()) return -1;
  const auto h = it->find("histogram_equalization");
  return h != it->end() && h->is_number_integer() ? h->get<int>() : -1;
}

AstrobeeMap mapToAstrobee(const SparseMap& map, const std::string& source) {
  AstrobeeMap a;
  a.detector = astrobeeDetectorOf(map, source);
  a.descriptor_depth = map.binaryDescriptors() ? CV_8U : CV_32F;
  a.camera = cameraToAstrobee(map.camera);
  a.histogram_equalization = 0;  // semloc extracts from the images as they are
  const auto it = map.build.find("astrobee");
  if (it != map.build.end() && it->is_object()) restoreAstrobeeInfo(*it, a, source);
  for (const MapFrame& f : map.frames) a.frames.push_back(frameToAstrobee(f, map.camera));
  for (const Landmark& l : map.landmarks) {
    AstrobeeLandmark al;
    al.position = l.position;
    for (const Observation& o : l.observations) al.matches.push_back({o.frame, o.keypoint});
    a.landmarks.push_back(std::move(al));
  }
  return a;
}

}  // namespace semloc
