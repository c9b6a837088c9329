#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/bag/bag_reader.h"
#include "semloc/camera/camera.h"
#include "semloc/geometry/pose.h"

namespace semloc {

struct BagImportOptions {
  // The image topic; empty: the first of default_image_topics that the bags hold.
  std::string image_topic;
  std::vector<std::string> default_image_topics = {"/hw/cam_nav",
                                                   "/mgt/img_sampler/nav_cam/image_record"};
  // Ground truth (geometry_msgs/PoseStamped or PoseWithCovarianceStamped); empty: none.
  std::string pose_topic;
  int every = 1;  // keep every N-th image of the window
  // The window, in seconds after the first message of the earliest bag (end 0: to the end).
  double start_s = 0, end_s = 0;

  void Check() const;  // throws OptionError
};

struct BagImportStats {
  std::string image_topic, pose_topic;
  size_t bags = 0, images_seen = 0, frames = 0, poses = 0, frames_with_pose = 0;
  bool camera_scaled = false;     // the camera was scaled to the images' size
  std::vector<BagTopic> skipped;  // topics not read (all bags)
  nlohmann::json toJson() const;
};

// Writes semloc's dataset layout (as `semloc synth` does, docs/DATASET.md) from ROS1 bags,
// concatenated in time order: gray_raw/<stamp>.png (the images as recorded, grey),
// distorted_calib.txt (FOV cameras; camera_raw.json for any model), gray/<stamp>.png rectified to
// rectifiedCamera(camera) with undistorted_calib.txt, gray.txt, and with a pose topic
// groundtruth.txt: the pose topic interpolated at each image stamp, times T_body_cam (the
// camera's pose in the pose topic's frame; identity when the topic holds camera poses). Images
// outside the poses' time span get no ground-truth line. `camera` is the raw (distorted) camera;
// a size of 0 x 0 takes the images', another size of the same aspect ratio is scaled.
// Raw images: mono8, bgr8, rgb8, bgra8, rgba8; compressed: jpeg, png. Everything is written
// into `out`.partial and renamed to `out` at the end, so an error leaves nothing behind; `out`
// must not exist or be an empty folder. Throws InputError naming the bag and the problem (no
// such topic, truncated bag, unknown encoding, undecodable image, no image in the window).
BagImportStats importBags(const std::vector<std::filesystem::path>& bags,
                          const std::filesystem::path& out, const Camera& camera,
                          const Rigid3& T_body_cam, const BagImportOptions& options,
                          const std::function<void(size_t, size_t)>& progress = {});

}  // namespace semloc
