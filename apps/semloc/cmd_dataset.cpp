// `semloc dataset from-bag`: ROS1 bags to semloc's dataset layout.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "semloc/bag/bag_dataset.h"
#include "semloc/camera/camera.h"
#include "semloc/io/astrobee_config.h"
#include "semloc/util/stopwatch.h"

namespace semloc::cli {

namespace {

struct FromBagArgs {
  std::vector<std::filesystem::path> bags;
  std::filesystem::path out;
  std::optional<std::filesystem::path> camera, robot_config;
  std::string robot_camera = "nav_cam";
  BagImportOptions o;
};

// The raw camera and its pose in the body frame: --camera, else --robot-config, else Bumble's
// nav_cam (with no body-to-camera transform: the poses are then taken as camera poses).
std::pair<Camera, Rigid3> bagCamera(const FromBagArgs& a, std::string& source) {
  if (a.camera) {
    source = a.camera->string();
    // An Astrobee calibration holds no size: it is the nav_cam's full 1280x960 (scaled to
    // smaller images of the same aspect ratio).
    Camera c = a.camera->extension() == ".txt" ? loadAstrobeeCalibration(*a.camera, 1280, 960)
                                               : loadCamera(*a.camera);
    return {c, Rigid3::Identity()};
  }
  if (a.robot_config) {
    const AstrobeeRobotCamera rc = loadAstrobeeRobotCamera(*a.robot_config, a.robot_camera);
    source = a.robot_config->string() + " (" + a.robot_camera +
             (rc.has_transform ? ", with its body-to-camera transform)" : ")");
    return {rc.camera, rc.T_body_cam};
  }
  source = "Astrobee Bumble nav_cam (built in; give --camera or --robot-config for another)";
  return {Camera::astrobeeNavCam(), Rigid3::Identity()};
}

void runFromBag(const FromBagArgs& a) {
  std::string source;
  const auto [camera, T_body_cam] = bagCamera(a, source);
  const Stopwatch t;
  const BagImportStats st =
      importBags(a.bags, a.out, camera, T_body_cam, a.o, terminalProgress("from-bag"));
  const double s = t.seconds();
  std::cout << "image topic " << st.image_topic << ": " << st.frames << " frames of "
            << st.images_seen << " images in the window (" << st.bags << " bag"
            << (st.bags == 1 ? "" : "s") << ")\n"
            << "camera " << source << (st.camera_scaled ? ", scaled to the images" : "") << "\n";
  if (!st.pose_topic.empty())
    std::cout << "pose topic " << st.pose_topic << ": " << st.poses << " poses, "
              << st.frames_with_pose << " of " << st.frames << " frames with ground truth\n";
  std::cout << "skipped " << st.skipped.size() << " topics:";
  for (const auto& k : st.skipped)
    std::cout << "\n  " << k.topic << " (" << k.datatype << ", " << k.messages << ")";
  std::cout << "\nwrote " << a.out.string() << " in " << s << " s ("
            << (s > 0 ? static_cast<double>(st.frames) / s : 0.0) << " frames/s)\n";
}

}  // namespace

void registerDataset(CLI::App& app) {
  auto* ds = app.add_subcommand("dataset", "Datasets from other formats");
  ds->require_subcommand(1);
  auto a = std::make_shared<FromBagArgs>();
  auto* cmd = ds->add_subcommand("from-bag", "ROS1 bags to semloc's dataset layout");
  cmd->add_option("BAG", a->bags, "ROS1 bags (concatenated in time order)")->required();
  cmd->add_option("--out", a->out, "Dataset folder to write (must not exist, or be empty)")
      ->required();
  cmd->add_option("--image-topic", a->o.image_topic,
                  "Image topic (sensor_msgs/Image or CompressedImage; default: the first of " +
                      joinList(a->o.default_image_topics) + " present)");
  cmd->add_option("--pose-topic", a->o.pose_topic,
                  "Ground-truth topic (geometry_msgs/PoseStamped or PoseWithCovarianceStamped)");
  cmd->add_option("--every", a->o.every, "Keep every N-th image")->capture_default_str();
  cmd->add_option("--start", a->o.start_s, "Window start, seconds after the first message")
      ->capture_default_str();
  cmd->add_option("--end", a->o.end_s, "Window end, seconds after the first message (0 = end)")
      ->capture_default_str();
  addPathOption(cmd, "--camera", a->camera,
                "Raw camera: semloc camera JSON/YAML or Astrobee distorted_calib.txt");
  addPathOption(cmd, "--robot-config", a->robot_config,
                "Astrobee robot config (config/robots/<robot>.config): camera and body transform");
  cmd->add_option("--robot-camera", a->robot_camera, "Camera of the robot config")
      ->capture_default_str();
  cmd->callback([a] { runFromBag(*a); });
}

}  // namespace semloc::cli
