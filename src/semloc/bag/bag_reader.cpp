#include "semloc/bag/bag_reader.h"

#include "semloc/util/error.h"

#if SEMLOC_HAVE_ROSBAG
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <Eigen/Geometry>
#include <map>
#endif

namespace semloc {

namespace fs = std::filesystem;

#if SEMLOC_HAVE_ROSBAG

namespace {

int64_t nanoseconds(const ros::Time& t) {
  return static_cast<int64_t>(t.sec) * 1000000000 + static_cast<int64_t>(t.nsec);
}

void openBag(rosbag::Bag& bag, const fs::path& path) {
  if (!fs::is_regular_file(path)) throw InputError(path.string() + ": no such bag");
  try {
    bag.open(path.string(), rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": not a readable ROS1 bag (" + e.what() + ")");
  }
}

Rigid3 poseOf(const geometry_msgs::Pose& p) {
  const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  return makeRigid(q.norm() > 0 ? q.normalized() : Eigen::Quaterniond::Identity(),
                   {p.position.x, p.position.y, p.position.z});
}

int64_t stampOr(const ros::Time& stamp, const ros::Time& bag_time) {
  return stamp.isZero() ? nanoseconds(bag_time) : nanoseconds(stamp);
}

template <typename T>
boost::shared_ptr<T> instantiate(const rosbag::MessageInstance& m, const fs::path& path) {
  auto msg = m.instantiate<T>();
  if (!msg)
    throw InputError(path.string() + ": topic " + m.getTopic() + " holds " + m.getDataType() +
                     " messages whose definition differs from this build's");
  return msg;
}

BagImage imageOf(const rosbag::MessageInstance& m, const fs::path& path) {
  BagImage im;
  if (m.getDataType() == "sensor_msgs/Image") {
    const auto msg = instantiate<sensor_msgs::Image>(m, path);
    im.stamp_ns = stampOr(msg->header.stamp, m.getTime());
    im.encoding = msg->encoding;
    im.width = msg->width;
    im.height = msg->height;
    im.step = msg->step;
    im.data = msg->data;
  } else if (m.getDataType() == "sensor_msgs/CompressedImage") {
    const auto msg = instantiate<sensor_msgs::CompressedImage>(m, path);
    im.stamp_ns = stampOr(msg->header.stamp, m.getTime());
    im.compressed = true;
    im.encoding = msg->format;
    im.data = msg->data;
  } else {
    throw InputError(path.string() + ": image topic " + m.getTopic() + " holds " + m.getDataType() +
                     " (expected sensor_msgs/Image or CompressedImage)");
  }
  return im;
}

BagPose poseOf(const rosbag::MessageInstance& m, const fs::path& path) {
  if (m.getDataType() == "geometry_msgs/PoseStamped") {
    const auto msg = instantiate<geometry_msgs::PoseStamped>(m, path);
    return {stampOr(msg->header.stamp, m.getTime()), poseOf(msg->pose)};
  }
  if (m.getDataType() == "geometry_msgs/PoseWithCovarianceStamped") {
    const auto msg = instantiate<geometry_msgs::PoseWithCovarianceStamped>(m, path);
    return {stampOr(msg->header.stamp, m.getTime()), poseOf(msg->pose.pose)};
  }
  throw InputError(path.string() + ": pose topic " + m.getTopic() + " holds " + m.getDataType() +
                   " (expected geometry_msgs/PoseStamped or PoseWithCovarianceStamped)");
}

ros::Time rosTime(int64_t ns) {
  if (ns <= 0) return ros::TIME_MIN;
  if (ns >= nanoseconds(ros::TIME_MAX)) return ros::TIME_MAX;
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(ns));
  return t;
}

}  // namespace

bool bagSupport() { return true; }

BagSummary readBagSummary(const fs::path& path) {
  rosbag::Bag bag;
  openBag(bag, path);
  BagSummary s;
  try {
    rosbag::View view(bag);
    std::map<std::string, BagTopic> topics;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      auto& t = topics[c->topic];
      t.topic = c->topic;
      t.datatype = c->datatype;
    }
    for (auto& [name, t] : topics) {
      rosbag::View one(bag, rosbag::TopicQuery(name));
      t.messages = one.size();
      s.topics.push_back(t);
    }
    if (view.size() > 0) {
      s.begin_ns = nanoseconds(view.getBeginTime());
      s.end_ns = nanoseconds(view.getEndTime());
    }
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": corrupt ROS1 bag (" + e.what() + ")");
  }
  return s;
}

void readBagMessages(const fs::path& path, const std::string& image_topic,
                     const std::string& pose_topic, int64_t begin_ns, int64_t end_ns,
                     const std::function<void(BagImage&&)>& on_image,
                     const std::function<void(const BagPose&)>& on_pose) {
  rosbag::Bag bag;
  openBag(bag, path);
  std::vector<std::string> topics{image_topic};
  if (!pose_topic.empty()) topics.push_back(pose_topic);
  try {
    rosbag::View view(bag, rosbag::TopicQuery(topics), rosTime(begin_ns), rosTime(end_ns));
    for (const rosbag::MessageInstance& m : view) {
      if (m.getTopic() == image_topic) {
        on_image(imageOf(m, path));
      } else {
        on_pose(poseOf(m, path));
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": corrupt ROS1 bag (" + e.what() + ")");
  }
}

#else  // !SEMLOC_HAVE_ROSBAG

namespace {
[[noreturn]] void noSupport(const fs::path& path) {
  throw InputError(path.string() +
                   ": semloc was built without ROS bag support (install librosbag-storage-dev, "
                   "libsensor-msgs-dev and libgeometry-msgs-dev, then rebuild)");
}
}  // namespace

bool bagSupport() { return false; }
BagSummary readBagSummary(const fs::path& path) { noSupport(path); }
void readBagMessages(const fs::path& path, const std::string&, const std::string&, int64_t, int64_t,
                     const std::function<void(BagImage&&)>&,
                     const std::function<void(const BagPose&)>&) {
  noSupport(path);
}

#endif

}  // namespace semloc
