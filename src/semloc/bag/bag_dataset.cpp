#include "semloc/bag/bag_dataset.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "semloc/io/pose_lookup.h"
#include "semloc/io/trajectory.h"
#include "semloc/synth/renderer.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/image_codec.h"

namespace semloc {

namespace fs = std::filesystem;

void BagImportOptions::Check() const {
  require(every >= 1, "--every must be >= 1");
  require(std::isfinite(start_s) && std::isfinite(end_s) && start_s >= 0 && end_s >= 0,
          "--start and --end must be finite seconds >= 0");
  require(end_s == 0 || end_s > start_s, "--end must be after --start");
  require(!image_topic.empty() || !default_image_topics.empty(), "no image topic");
}

nlohmann::json BagImportStats::toJson() const {
  nlohmann::json skip = nlohmann::json::array();
  for (const auto& t : skipped)
    skip.push_back({{"topic", t.topic}, {"type", t.datatype}, {"messages", t.messages}});
  return {{"image_topic", image_topic},
          {"pose_topic", pose_topic},
          {"bags", bags},
          {"images_seen", images_seen},
          {"frames", frames},
          {"poses", poses},
          {"frames_with_pose", frames_with_pose},
          {"camera_scaled", camera_scaled},
          {"skipped_topics", skip}};
}

namespace {

// The grey image of a message. Throws InputError naming `where`.
cv::Mat decodeImage(const BagImage& im, const std::string& where) {
  if (im.compressed) {
    std::string f = im.encoding;
    std::transform(f.begin(), f.end(), f.begin(), [](unsigned char c) { return std::tolower(c); });
    if (f.find("jpeg") == std::string::npos && f.find("jpg") == std::string::npos &&
        f.find("png") == std::string::npos)
      throw InputError(where + ": unknown compressed format '" + im.encoding + "' (jpeg or png)");
    const cv::Mat g =
        decodeImage(std::string_view(reinterpret_cast<const char*>(im.data.data()), im.data.size()),
                    DecodeColor::kGray);
    if (g.empty()) throw InputError(where + ": compressed image does not decode");
    return g;
  }
  static const std::map<std::string, std::pair<int, int>> kinds = {
      {"mono8", {1, -1}},
      {"8UC1", {1, -1}},
      {"bgr8", {3, cv::COLOR_BGR2GRAY}},
      {"rgb8", {3, cv::COLOR_RGB2GRAY}},
      {"bgra8", {4, cv::COLOR_BGRA2GRAY}},
      {"rgba8", {4, cv::COLOR_RGBA2GRAY}}};
  const auto k = kinds.find(im.encoding);
  if (k == kinds.end())
    throw InputError(where + ": unknown encoding '" + im.encoding +
                     "' (mono8, bgr8, rgb8, bgra8, rgba8)");
  const auto [channels, code] = k->second;
  if (im.width == 0 || im.height == 0 || im.step < im.width * static_cast<uint32_t>(channels) ||
      im.data.size() < static_cast<size_t>(im.step) * im.height)
    throw InputError(where + ": image data shorter than its size (" + std::to_string(im.width) +
                     "x" + std::to_string(im.height) + ", step " + std::to_string(im.step) + ")");
  const cv::Mat m(static_cast<int>(im.height), static_cast<int>(im.width), CV_8UC(channels),
                  const_cast<uint8_t*>(im.data.data()), im.step);
  cv::Mat g;
  if (code < 0) {
    g = m.clone();
  } else {
    cv::cvtColor(m, g, code);
  }
  return g;
}

// The camera for images of `size`: the given one, its size taken or scaled.
Camera cameraFor(const Camera& given, cv::Size size, bool& scaled, const std::string& where) {
  if (given.width == 0 && given.height == 0) {
    Camera c = given;
    c.width = size.width;
    c.height = size.height;
    return c;
  }
  if (given.width == size.width && given.height == size.height) return given;
  if (std::abs(static_cast<double>(given.width) * size.height -
               static_cast<double>(given.height) * size.width) > given.width) {
    throw InputError(where + ": image size " + std::to_string(size.width) + "x" +
                     std::to_string(size.height) + " does not fit the camera's " +
                     std::to_string(given.width) + "x" + std::to_string(given.height));
  }
  scaled = true;
  return given.scaled(size.width, size.height);
}

std::string num(double v) {
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

// The chosen image topic: given, else the first default one any bag has.
std::string pickImageTopic(const std::vector<std::pair<fs::path, BagSummary>>& bags,
                           const BagImportOptions& o) {
  std::set<std::string> present;
  for (const auto& [p, s] : bags)
    for (const auto& t : s.topics) present.insert(t.topic);
  auto list = [&] {
    std::string all;
    for (const auto& t : present) all += (all.empty() ? "" : ", ") + t;
    return all.empty() ? std::string("none") : all;
  };
  const std::string where = bags.size() == 1 ? bags[0].first.string() : "the bags";
  if (!o.image_topic.empty()) {
    if (!present.count(o.image_topic))
      throw InputError(where + ": no topic " + o.image_topic + " (topics: " + list() + ")");
    return o.image_topic;
  }
  for (const auto& t : o.default_image_topics)
    if (present.count(t)) return t;
  std::string defaults;
  for (const auto& t : o.default_image_topics) defaults += (defaults.empty() ? "" : ", ") + t;
  throw InputError(where + ": none of the image topics " + defaults + " (topics: " + list() +
                   "; choose one with --image-topic)");
}

struct Frame {
  int64_t stamp_ns = 0;
  std::string name;
};

// Writes the images of every bag into `tmp`; returns the frames and the poses.
std::vector<Frame> writeImages(const std::vector<std::pair<fs::path, BagSummary>>& bags,
                               const fs::path& tmp, const Camera& camera, const BagImportOptions& o,
                               int64_t t0, Trajectory& poses, BagImportStats& st,
                               const std::function<void(size_t, size_t)>& progress) {
  const int64_t begin = t0 + static_cast<int64_t>(std::llround(o.start_s * 1e9));
  const int64_t end = o.end_s == 0 ? std::numeric_limits<int64_t>::max()
                                   : t0 + static_cast<int64_t>(std::llround(o.end_s * 1e9));
  size_t total = 0;
  for (const auto& [p, s] : bags)
    for (const auto& t : s.topics)
      if (t.topic == st.image_topic) total += t.messages;
  std::unique_ptr<Rectifier> rect;
  std::vector<Frame> frames;
  std::set<int64_t> stamps;
  for (const auto& [path, s] : bags) {
    const std::string where = path.string() + ": " + st.image_topic;
    const int64_t margin = 1000000000;  // poses a second beyond the window, for interpolation
    readBagMessages(
        path, st.image_topic, st.pose_topic, begin - margin,
        end == std::numeric_limits<int64_t>::max() ? end : end + margin,
        [&](BagImage&& im) {
          if (progress) progress(st.images_seen + 1, total);
          // (bag time is within the margin; the window itself holds by header stamp)
          if (im.stamp_ns < begin || im.stamp_ns > end) return;
          if (st.images_seen++ % static_cast<size_t>(o.every) != 0) return;
          if (!stamps.insert(im.stamp_ns).second) return;  // a repeated stamp: the first kept
          const std::string at = where + " at " + std::to_string(im.stamp_ns);
          const cv::Mat gray = decodeImage(im, at);
          if (!rect) {
            const Camera raw = cameraFor(camera, gray.size(), st.camera_scaled, at);
            rect = std::make_unique<Rectifier>(raw, rectifiedCamera(raw));
          } else if (gray.cols != rect->raw().width || gray.rows != rect->raw().height) {
            throw InputError(at + ": image size differs from the first image's");
          }
          const std::string name = std::to_string(im.stamp_ns) + ".png";
          writeImageAtomic(tmp / "gray_raw" / name, gray);
          writeImageAtomic(tmp / "gray" / name, rect->rectifyImage(gray));
          frames.push_back({im.stamp_ns, "gray/" + name});
        },
        [&](const BagPose& p) {
          poses.push_back({p.stamp_ns, p.pose});
        });
  }
  if (frames.empty())
    throw InputError("no image on " + st.image_topic + " in the window of the bags");
  const Camera& raw = rect->raw();
  const Camera& gray = rect->rectified();
  saveCamera(tmp / "camera_raw.json", raw);
  saveCamera(tmp / "camera.json", gray);
  if (raw.model == CameraModel::kFov)
    writeFileAtomic(tmp / "distorted_calib.txt", num(raw.fx) + " " + num(raw.fy) + " " +
                                                     num(raw.cx) + " " + num(raw.cy) + " " +
                                                     num(raw.w) + "\n");
  writeFileAtomic(tmp / "undistorted_calib.txt", num(gray.fx) + " " + num(gray.fy) + " " +
                                                     num(gray.cx) + " " + num(gray.cy) + "\n");
  return frames;
}

}  // namespace

BagImportStats importBags(const std::vector<fs::path>& paths, const fs::path& out,
                          const Camera& camera, const Rigid3& T_body_cam, const BagImportOptions& o,
                          const std::function<void(size_t, size_t)>& progress) {
  o.Check();
  if (paths.empty()) throw InputError("no bag given");
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)))
    throw InputError(out.string() + ": exists and is not an empty folder");
  std::vector<std::pair<fs::path, BagSummary>> bags;
  for (const auto& p : paths) bags.emplace_back(p, readBagSummary(p));
  std::stable_sort(bags.begin(), bags.end(), [](const auto& a, const auto& b) {
    return a.second.begin_ns < b.second.begin_ns;
  });
  BagImportStats st;
  st.bags = bags.size();
  st.image_topic = pickImageTopic(bags, o);
  st.pose_topic = o.pose_topic;
  std::map<std::string, BagTopic> skipped;
  bool pose_found = o.pose_topic.empty();
  for (const auto& [p, s] : bags)
    for (const auto& t : s.topics) {
      if (t.topic == st.pose_topic) pose_found = true;
      if (t.topic == st.image_topic || t.topic == st.pose_topic) continue;
      auto& k = skipped[t.topic];
      k.topic = t.topic;
      k.datatype = t.datatype;
      k.messages += t.messages;
    }
  if (!pose_found) throw InputError("the bags have no topic " + o.pose_topic);
  for (auto& [n, t] : skipped) st.skipped.push_back(t);
  const fs::path tmp = out.string() + ".partial";
  fs::remove_all(tmp);
  try {
    Trajectory poses;
    std::vector<Frame> frames =
        writeImages(bags, tmp, camera, o, bags.front().second.begin_ns, poses, st, progress);
    std::sort(frames.begin(), frames.end(),
              [](const Frame& a, const Frame& b) { return a.stamp_ns < b.stamp_ns; });
    std::stable_sort(poses.begin(), poses.end(), [](const StampedPose& a, const StampedPose& b) {
      return a.timestamp_ns < b.timestamp_ns;
    });
    st.frames = frames.size();
    st.poses = poses.size();
    std::string list;
    Trajectory gt;
    for (const auto& f : frames) {
      list += std::to_string(f.stamp_ns) + " " + f.name + "\n";
      if (const auto T = interpolatePose(poses, f.stamp_ns))
        gt.push_back({f.stamp_ns, *T * T_body_cam});
    }
    st.frames_with_pose = gt.size();
    writeFileAtomic(tmp / "gray.txt", list);
    if (!o.pose_topic.empty()) writeTrajectory(tmp / "groundtruth.txt", gt);
    writeFileAtomic(tmp / "import.json", st.toJson().dump(2) + "\n");
    if (fs::exists(out)) fs::remove(out);  // the empty folder
    fs::rename(tmp, out);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return st;
}

}  // namespace semloc
