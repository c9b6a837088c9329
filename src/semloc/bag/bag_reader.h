#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "semloc/geometry/pose.h"

namespace semloc {

// ROS1 bags through Debian's librosbag_storage (sensor_msgs, geometry_msgs). semloc is built
// with it when the packages are there (scripts/dev installs them); otherwise every function
// below throws InputError saying so.
bool bagSupport();

struct BagTopic {
  std::string topic, datatype;
  uint32_t messages = 0;
};

struct BagSummary {
  std::vector<BagTopic> topics;      // by topic name
  int64_t begin_ns = 0, end_ns = 0;  // bag (receive) times of the first and last message
};

// One image message: raw (sensor_msgs/Image: encoding, step, data) or compressed
// (sensor_msgs/CompressedImage: format, data).
struct BagImage {
  int64_t stamp_ns = 0;  // header stamp (the bag time when the stamp is 0)
  bool compressed = false;
  std::string encoding;  // raw: mono8, bgr8, ...; compressed: the format string
  uint32_t width = 0, height = 0, step = 0;
  std::vector<uint8_t> data;
};

struct BagPose {
  int64_t stamp_ns = 0;
  Rigid3 pose = Rigid3::Identity();  // the message's pose (frame of its header)
};

// The topics of a bag. Throws InputError naming the bag (missing, truncated, not a bag).
BagSummary readBagSummary(const std::filesystem::path& bag);

// Calls on_image for each message of `image_topic` (sensor_msgs/Image or CompressedImage) and
// on_pose for each of `pose_topic` (geometry_msgs/PoseStamped or PoseWithCovarianceStamped; empty:
// none), in bag time order, for bag times in [begin_ns, end_ns]. Other topics are not decoded.
// Throws InputError naming the bag and the topic (other message type, truncated data).
void readBagMessages(const std::filesystem::path& bag, const std::string& image_topic,
                     const std::string& pose_topic, int64_t begin_ns, int64_t end_ns,
                     const std::function<void(BagImage&&)>& on_image,
                     const std::function<void(const BagPose&)>& on_pose);

}  // namespace semloc
