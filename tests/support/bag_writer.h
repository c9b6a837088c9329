#pragma once

// Writes small ROS1 bags with the rosbag C++ API for the from-bag tests (plain C++17: the
// source that includes ROS's message headers is compiled as C++17).
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace semloc::test {

struct BagImageOut {
  int64_t stamp_ns = 0;
  int width = 0, height = 0;
  std::string encoding;       // raw: mono8, bgr8, ... (data row-major, no padding)
  std::vector<uint8_t> data;  // compressed: the encoded bytes, `encoding` = format
  bool compressed = false;
};

struct BagPoseOut {
  int64_t stamp_ns = 0;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  bool with_covariance = false;
};

// True when the tests were built with ROS bag support.
bool bagWriterAvailable();

// Writes `path` with the images on `image_topic`, the poses on `pose_topic` and, when
// `extra_topic` is set, one std_msgs-free extra message type (geometry_msgs/TwistStamped) the
// importer must skip. Messages are recorded at their stamps.
void writeTestBag(const std::string& path, const std::string& image_topic,
                  const std::vector<BagImageOut>& images, const std::string& pose_topic,
                  const std::vector<BagPoseOut>& poses, const std::string& extra_topic = "");

}  // namespace semloc::test
