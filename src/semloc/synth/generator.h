#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/synth/detector_noise.h"
#include "semloc/synth/lookalike.h"
#include "semloc/synth/renderer.h"
#include "semloc/synth/sessions.h"
#include "semloc/synth/synth_options.h"
#include "semloc/synth/trajectories.h"

namespace semloc {

// One rendered frame: the raw (FOV-distorted) image as the camera sees it, the undistorted
// `gray/` image, their object-id images and ground-truth boxes.
struct SynthFrame {
  int64_t timestamp_ns = 0;
  Rigid3 T_world_cam = Rigid3::Identity();
  cv::Mat raw, gray;                   // CV_8U
  cv::Mat ids_raw, ids_gray;           // CV_16U, 0 = module wall
  std::vector<GtBox> gt_raw, gt_gray;  // includes unlabelled stowage (class -1)
  std::vector<int> visible;            // raw visible pixels per object id
};

// Realism statistics of a generated dataset (SIFT features on sampled `gray/` frames).
struct RealismStats {
  int frames = 0;  // sampled frames
  double features_per_frame = 0;
  double features_per_mpix = 0;         // synthetic gray/ frames
  double wall_features_per_mpix = 0;    // features on walls per megapixel of wall
  double object_features_per_mpix = 0;  // features on objects per megapixel of objects
  double real_features_per_mpix = 0;    // the real ISS images the walls are made of (0 = none)
  double wall_share = 0;                // features on module walls (no object)
  double static_box_share = 0;          // features inside ground-truth boxes of static classes
  double changed_share_heavy = 0;       // mean over heavy query frames: features on changed objects
  int heavy_frames = 0;
  // Query frames (all of them): median share of the image inside the union of static-class
  // boxes, and the lowest per-sequence median.
  double static_area_share = 0, static_area_share_min_sequence = 0;
  std::string static_area_min_sequence;
  // Sampled query frames of the change level (median): features on changed rack-front regions,
  // features on changed (moved, added, flipped) objects, features on rack fronts left as in
  // year 0.
  std::string query_level;
  double changed_rack_share = 0, changed_object_share = 0, unchanged_rack_share = 0;
  std::map<std::string, double> kind_features_per_mpix;  // "wall" and each object kind
  std::map<std::string, LookAlike> look_alike;           // static kinds of the year-0 scene
  int moved_object_inliers = 0;  // best homography inlier count on a moved object vs the map
  std::string moved_object_sequence, moved_object_name;
  std::string toText() const;
  nlohmann::json toJson() const;
};

struct SynthSummary {
  std::filesystem::path out_dir;
  int sequences = 0, frames = 0;
  double render_seconds = 0, total_seconds = 0;
  RealismStats stats;
  std::string toText() const;
};

// The generator: builds the world, the sessions and the camera paths from the options; renders
// frames on demand and writes the dataset.
class SynthGenerator {
 public:
  explicit SynthGenerator(const SynthOptions& options);
  ~SynthGenerator();

  const SynthOptions& options() const { return opt_; }
  const SynthWorld& world() const { return *world_; }
  const Camera& rawCamera() const { return raw_cam_; }
  const Camera& grayCamera() const { return gray_cam_; }
  // Session 0 is the year-0 map survey; then one per query sequence, in options order.
  size_t sessionCount() const { return sessions_.size(); }
  const Session& session(size_t i) const { return sessions_.at(i); }
  const SequencePath& path(size_t i) const { return paths_.at(i); }
  int64_t timestamp(size_t session, int frame) const;

  // Renders frame `frame` of session `session` (noise and blur included).
  SynthFrame renderFrame(size_t session, int frame) const;
  // Renders with an explicit state/lighting/pose (tests: compare sessions at one pose).
  SynthFrame renderWith(const SceneState& state, const Lighting& lighting, const Rigid3& pose,
                        uint64_t noise_seed) const;

  // Writes the dataset (layout in docs/DATASET.md) and computes the realism statistics.
  SynthSummary write(const std::filesystem::path& out_dir,
                     const std::function<void(size_t, size_t)>& progress = {}) const;

  nlohmann::json sceneJson() const;
  GtBoxOptions gt_options;
  DetectorNoiseOptions detector;

 private:
  SynthOptions opt_;
  std::unique_ptr<TextureFactory> textures_;
  std::unique_ptr<SynthWorld> world_;
  Camera raw_cam_, gray_cam_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<Rectifier> rectifier_;
  std::vector<Session> sessions_;
  std::vector<SequencePath> paths_;
};

// Runs `semloc synth`: SynthGenerator(options).write(out_dir).
SynthSummary generateSynthDataset(const SynthOptions& options, const std::filesystem::path& out_dir,
                                  const std::function<void(size_t, size_t)>& progress = {});

}  // namespace semloc
