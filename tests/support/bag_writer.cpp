#include "support/bag_writer.h"

#include <stdexcept>

#if SEMLOC_HAVE_ROSBAG
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#endif

namespace semloc::test {

#if SEMLOC_HAVE_ROSBAG

namespace {
ros::Time rosTime(int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(ns));
  return t;
}

template <typename P>
void fillPose(P& p, const BagPoseOut& in) {
  p.position.x = in.t.x();
  p.position.y = in.t.y();
  p.position.z = in.t.z();
  p.orientation.x = in.q.x();
  p.orientation.y = in.q.y();
  p.orientation.z = in.q.z();
  p.orientation.w = in.q.w();
}
}  // namespace

bool bagWriterAvailable() { return true; }

void writeTestBag(const std::string& path, const std::string& image_topic,
                  const std::vector<BagImageOut>& images, const std::string& pose_topic,
                  const std::vector<BagPoseOut>& poses, const std::string& extra_topic) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  for (const auto& im : images) {
    const ros::Time t = rosTime(im.stamp_ns);
    if (im.compressed) {
      sensor_msgs::CompressedImage m;
      m.header.stamp = t;
      m.format = im.encoding;
      m.data = im.data;
      bag.write(image_topic, t, m);
    } else {
      sensor_msgs::Image m;
      m.header.stamp = t;
      m.width = static_cast<uint32_t>(im.width);
      m.height = static_cast<uint32_t>(im.height);
      m.encoding = im.encoding;
      m.step = static_cast<uint32_t>(im.data.size() / static_cast<size_t>(im.height));
      m.data = im.data;
      bag.write(image_topic, t, m);
    }
  }
  for (const auto& p : poses) {
    const ros::Time t = rosTime(p.stamp_ns);
    if (p.with_covariance) {
      geometry_msgs::PoseWithCovarianceStamped m;
      m.header.stamp = t;
      fillPose(m.pose.pose, p);
      bag.write(pose_topic, t, m);
    } else {
      geometry_msgs::PoseStamped m;
      m.header.stamp = t;
      fillPose(m.pose, p);
      bag.write(pose_topic, t, m);
    }
    if (!extra_topic.empty()) {
      geometry_msgs::TwistStamped tw;
      tw.header.stamp = t;
      bag.write(extra_topic, t, tw);
    }
  }
  bag.close();
}

#else

bool bagWriterAvailable() { return false; }
void writeTestBag(const std::string&, const std::string&, const std::vector<BagImageOut>&,
                  const std::string&, const std::vector<BagPoseOut>&, const std::string&) {
  throw std::runtime_error("built without ROS bag support");
}

#endif

}  // namespace semloc::test
