#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "semloc/semantic/detections.h"
#include "semloc/synth/scene.h"

namespace semloc {

// A ground-truth box: the extent of an object's visible pixels in an object-id image.
struct GtBox {
  int object_id = 0;
  int class_id = -1;            // -1: unlabelled clutter (kept for the detector's false positives)
  cv::Rect2f box;               // continuous pixel coordinates, clipped to [0, w] x [0, h]
  int pixels = 0;               // visible pixels
  double visible_fraction = 0;  // visible / unoccluded pixels (in the raw image)
};

struct GtBoxOptions {
  double min_visible_fraction = 0.25;  // dropped below (mostly occluded objects)
  double min_area_fraction = 0.0004;   // dropped below this share of the image
  void Check() const;
};

// Boxes of the objects visible in `ids` (CV_16U). `visible`/`unoccluded` are the renderer's
// per-id counts of the raw image (give the visible fraction). Sorted by object id.
std::vector<GtBox> groundTruthBoxes(const cv::Mat& ids, const SceneState& state,
                                    const std::vector<int>& visible,
                                    const std::vector<int>& unoccluded, const GtBoxOptions& opt);

// Seeded model of an imperfect object detector (what detections.json holds).
struct DetectorNoiseOptions {
  double miss_rate = 0.1;            // of fully visible objects
  double miss_rate_occluded = 0.35;  // added, scaled by (1 - visible fraction)
  double small_miss_rate = 0.3;      // added for boxes below 1% of the image
  double jitter = 0.06;              // box edge noise, fraction of the box size (sigma)
  double confusion_rate = 0.05;      // class swapped for another of the set
  double clutter_confusion = 0.3;    // unlabelled stowage detected as a cargo bag
  double false_positives = 0.2;      // random boxes per frame (Poisson mean)
  void Check() const;
  nlohmann::json toJson() const;
};

// Detections for one image from its ground truth. Decisions are seeded per (frame_seed, object)
// so that the same frame's raw and undistorted images get the same misses and confusions.
std::vector<Detection> noisyDetections(const std::vector<GtBox>& gt, cv::Size size,
                                       const ClassSet& classes, const DetectorNoiseOptions& opt,
                                       uint64_t frame_seed);

}  // namespace semloc
