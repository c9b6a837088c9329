// `semloc dataset from-bag`: ROS1 bags (written here with the rosbag C++ API, and a real
// Astrobee bag from ../shared) to semloc's dataset layout.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "map/synthetic_scene.h"
#include "semloc/bag/bag_dataset.h"
#include "semloc/io/astrobee_config.h"
#include "semloc/io/trajectory.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/bag_writer.h"
#include "support/cli.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

#define SEMLOC_REQUIRE_BAGS()                                                             \
  do {                                                                                    \
    if (!bagSupport() || !test::bagWriterAvailable())                                     \
      GTEST_SKIP() << "built without ROS bag support (scripts/dev installs "              \
                      "librosbag-storage-dev, libsensor-msgs-dev, libgeometry-msgs-dev)"; \
  } while (0)

fs::path realBag() {
  return test::sharedDir() / "data" / "astrobee-bag" / "2021-04-01_SN003_bumble_sample.bag";
}

// Bumble's nav_cam as its robot config publishes it (astrobee/config/robots/bumble.config).
void writeBumbleConfig(const fs::path& path) {
  writeFileAtomic(path, R"(-- bumblebee config
robot_geometry = {
  nav_cam_transform        = transform(vec3(0.1157+0.002, -0.0422, -0.0826), quat4(0.500, 0.500, 0.500, 0.500) ),
  dock_cam_transform       = transform(vec3(-0.1032-0.0029, -0.0540, -0.0064), quat4(0.500, -0.500, -0.500, 0.500) ),
};
robot_camera_calibrations = {
  nav_cam = {
    distortion_coeff = 0.998693,
    intrinsic_matrix = {
      608.8073, 0.0, 632.53684,
      0.0, 607.61439, 549.08386,
      0.0, 0.0, 1.0
    },
    gain=50,
    exposure=175
  },
  haz_cam = {
    distortion_coeff = {-0.050689743, -1.1461691, -0.001373226, -0.00056427513},
    intrinsic_matrix = {
      215.88697, 0.0, 114.12908,
      0.0, 215.88697, 86.547331,
      0.0, 0.0, 1.0
    },
  },
}
)");
}

TEST(AstrobeeConfig, ReadsBumblesNavCam) {
  test::TempDir tmp;
  writeBumbleConfig(tmp / "bumble.config");
  const AstrobeeRobotCamera nav = loadAstrobeeRobotCamera(tmp / "bumble.config");
  const Camera ref = Camera::astrobeeNavCam();
  EXPECT_EQ(nav.camera.model, CameraModel::kFov);
  EXPECT_DOUBLE_EQ(nav.camera.fx, ref.fx);
  EXPECT_DOUBLE_EQ(nav.camera.cy, ref.cy);
  EXPECT_DOUBLE_EQ(nav.camera.w, ref.w);
  ASSERT_TRUE(nav.has_transform);
  EXPECT_NEAR(nav.T_body_cam.translation().x(), 0.1177, 1e-12);
  // The camera's z axis (optical) is the body's x (forward).
  EXPECT_NEAR(
      (nav.T_body_cam.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 0,
      1e-12);
  const AstrobeeRobotCamera haz = loadAstrobeeRobotCamera(tmp / "bumble.config", "haz_cam");
  EXPECT_EQ(haz.camera.model, CameraModel::kRadTan);
  EXPECT_DOUBLE_EQ(haz.camera.radtan[1], -1.1461691);
  EXPECT_FALSE(haz.has_transform);
  EXPECT_THROW(loadAstrobeeRobotCamera(tmp / "bumble.config", "sci_cam"), InputError);
}

TEST(BagImport, RealAstrobeeBagWithTheDefaults) {
  SEMLOC_REQUIRE_BAGS();
  if (!fs::exists(realBag())) GTEST_SKIP() << realBag() << " not found; skipping real-bag test";
  test::TempDir tmp;
  writeBumbleConfig(tmp / "bumble.config");
  const fs::path out = tmp / "bumble";
  const auto r = test::runCli("dataset from-bag " + realBag().string() + " --out " + out.string() +
                              " --robot-config " + (tmp / "bumble.config").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("/mgt/img_sampler/nav_cam/image_record: 1 frames"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("/loc/pose (geometry_msgs/PoseStamped"), std::string::npos);  // skipped
  EXPECT_NE(r.output.find("ff_msgs/EkfState"), std::string::npos);
  const auto list = readImageList(out / "gray.txt");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].first / 1000000, 1617291812977);
  const cv::Mat raw = cv::imread(
      (out / "gray_raw" / (std::to_string(list[0].first) + ".png")).string(), cv::IMREAD_UNCHANGED);
  const cv::Mat gray = cv::imread((out / list[0].second).string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(raw.size(), cv::Size(1280, 960));
  EXPECT_EQ(gray.size(), cv::Size(1280, 880));
  EXPECT_GT(cv::mean(raw)[0], 10);  // a real image, not a blank one
  const Camera calib = loadAstrobeeCalibration(out / "distorted_calib.txt", 1280, 960);
  EXPECT_NEAR(calib.w, Camera::astrobeeNavCam().w, 1e-9);
  EXPECT_TRUE(fs::exists(out / "undistorted_calib.txt"));
  EXPECT_FALSE(fs::exists(out / "groundtruth.txt"));  // no --pose-topic
}

cv::Mat bgr(const cv::Mat& gray) {
  cv::Mat c;
  cv::cvtColor(gray, c, cv::COLOR_GRAY2BGR);
  return c;
}

// Bags of the synthetic scene: frames before `split` raw in bag `a` (mono8 and bgr8 in turn),
// the others png-compressed in bag `b` (a topic holds one message type per bag); poses at the
// image stamps and half-way between, in the bag of their frame; one more topic to skip.
struct SceneBag {
  test::SyntheticScene scene = test::SyntheticScene::make();
  std::vector<cv::Mat> images;
  std::vector<int64_t> stamps;
  std::vector<Rigid3> poses;

  void write(const fs::path& a, const fs::path& b, int n, int split) {
    std::vector<test::BagImageOut> ims[2];
    std::vector<test::BagPoseOut> ps[2];
    for (int i = 0; i < n; ++i) {
      const int k = i < split ? 0 : 1;
      const int64_t t = 1617291812000000000 + static_cast<int64_t>(i) * 250000000;
      const Rigid3 T = scene.pose(static_cast<double>(i) / (n - 1));
      const cv::Mat g = scene.render(T);
      images.push_back(g);
      stamps.push_back(t);
      poses.push_back(T);
      test::BagImageOut im;
      im.stamp_ns = t;
      im.width = g.cols;
      im.height = g.rows;
      if (k == 1) {
        std::vector<uint8_t> png;
        cv::imencode(".png", g, png);
        im.compressed = true;
        im.encoding = "mono8; png compressed ";
        im.data = png;
      } else {
        const cv::Mat m = i % 2 == 0 ? g : bgr(g);
        im.encoding = i % 2 == 0 ? "mono8" : "bgr8";
        im.data.assign(m.data, m.data + m.total() * m.elemSize());
      }
      ims[k].push_back(im);
      for (double half : {0.0, 0.5}) {
        if (half > 0 && i + 1 == n) break;
        const Rigid3 P = scene.pose((i + half) / (n - 1));
        ps[k].push_back({t + static_cast<int64_t>(half * 250000000), P.translation(),
                         Eigen::Quaterniond(P.linear()), false});
      }
    }
    test::writeTestBag(a.string(), "/hw/cam_nav", ims[0], "/truth", ps[0], "/loc/twist");
    if (!b.empty()) test::writeTestBag(b.string(), "/hw/cam_nav", ims[1], "/truth", ps[1]);
  }
};

TEST(BagImport, WrittenBagImportsBuildsAMapAndLocalizes) {
  SEMLOC_REQUIRE_BAGS();
  SEMLOC_REQUIRE_SHARED();
  test::TempDir tmp;
  SceneBag sb;
  const int n = 12;
  sb.write(tmp / "a.bag", tmp / "b.bag", n, 8);
  saveCamera(tmp / "cam.json", sb.scene.camera);
  BagImportOptions o;
  o.pose_topic = "/truth";
  const BagImportStats st = importBags({tmp / "b.bag", tmp / "a.bag"}, tmp / "all", sb.scene.camera,
                                       Rigid3::Identity(), o);
  EXPECT_EQ(st.image_topic, "/hw/cam_nav");
  EXPECT_EQ(st.frames, static_cast<size_t>(n));
  EXPECT_EQ(st.frames_with_pose, static_cast<size_t>(n));
  EXPECT_EQ(st.bags, 2u);
  ASSERT_EQ(st.skipped.size(), 1u);
  EXPECT_EQ(st.skipped[0].topic, "/loc/twist");
  // Raw (mono8, bgr8) and compressed images come back exactly; poses at the image stamps.
  const auto list = readImageList(tmp / "all" / "gray.txt");
  ASSERT_EQ(list.size(), static_cast<size_t>(n));
  const Trajectory gt = readTrajectory(tmp / "all" / "groundtruth.txt");
  ASSERT_EQ(gt.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(list[i].first, sb.stamps[i]);
    const cv::Mat raw =
        cv::imread((tmp / "all" / "gray_raw" / (std::to_string(sb.stamps[i]) + ".png")).string(),
                   cv::IMREAD_UNCHANGED);
    ASSERT_EQ(raw.type(), CV_8UC1);
    EXPECT_EQ(cv::norm(raw, sb.images[i], cv::NORM_INF), 0) << i;
    EXPECT_LT((gt[i].T_world_cam.matrix() - sb.poses[i].matrix()).norm(), 1e-9);
  }
  // The CLI: every second frame for the map, all of them to localize.
  auto r = test::runCli("dataset from-bag " + (tmp / "a.bag").string() + " " +
                        (tmp / "b.bag").string() + " --out " + (tmp / "map").string() +
                        " --pose-topic /truth --every 2 --camera " + (tmp / "cam.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("6 frames of 12"), std::string::npos) << r.output;
  r = test::runCli("map build " + (tmp / "map").string() + " -o " + (tmp / "m.map").string() +
                   " --features orb --max-features 800 --depth 3");
  ASSERT_EQ(r.code, 0) << r.output;
  r = test::runCli("localize --map " + (tmp / "m.map").string() + " --sequence " +
                   (tmp / "all").string() + " --mode baseline --out " + (tmp / "loc").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(readFile(tmp / "loc" / "summary.json"));
  EXPECT_GE(summary["summary"]["success_rate"].get<double>(), 0.8) << summary.dump();
}

TEST(BagImport, BadInputsFailCleanly) {
  SEMLOC_REQUIRE_BAGS();
  test::TempDir tmp;
  SceneBag sb;
  sb.scene.planes.clear();  // blank frames: no texture needed
  sb.write(tmp / "ok.bag", "", 3, 3);
  const Camera cam = sb.scene.camera;
  auto expectError = [&](const std::vector<fs::path>& bags, const BagImportOptions& o,
                         const std::string& expect) {
    const fs::path out = tmp / "out";
    try {
      importBags(bags, out, cam, Rigid3::Identity(), o);
      ADD_FAILURE() << "no error, expected '" << expect << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(tmp / "out.partial"));
  };
  BagImportOptions o;
  o.image_topic = "/nope";
  expectError({tmp / "ok.bag"}, o, "no topic /nope");
  o = {};
  o.default_image_topics = {"/mgt/img_sampler/nav_cam/image_record"};
  expectError({tmp / "ok.bag"}, o, "none of the image topics");
  o = {};
  o.pose_topic = "/gone";
  expectError({tmp / "ok.bag"}, o, "no topic /gone");
  // Truncated: the first half of the bag.
  const std::string bytes = readFile(tmp / "ok.bag");
  writeFileAtomic(tmp / "cut.bag", bytes.substr(0, bytes.size() / 2));
  expectError({tmp / "cut.bag"}, {}, "cut.bag");
  writeFileAtomic(tmp / "junk.bag", "not a bag at all");
  expectError({tmp / "junk.bag"}, {}, "junk.bag");
  expectError({tmp / "missing.bag"}, {}, "missing.bag");
  // An unknown encoding, after a good image (nothing half-written either).
  std::vector<test::BagImageOut> ims(2);
  for (int i = 0; i < 2; ++i) {
    ims[i].stamp_ns = 1000000000 + i;
    ims[i].width = 4;
    ims[i].height = 2;
    ims[i].encoding = i == 0 ? "mono8" : "yuv422";
    ims[i].data.assign(i == 0 ? 8 : 16, 7);
  }
  test::writeTestBag((tmp / "enc.bag").string(), "/hw/cam_nav", ims, "/p", {});
  expectError({tmp / "enc.bag"}, {}, "unknown encoding 'yuv422'");
  // The CLI: exit 2 and the bag named.
  const auto r = test::runCli("dataset from-bag " + (tmp / "cut.bag").string() + " --out " +
                              (tmp / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("cut.bag"), std::string::npos) << r.output;
}

// Not part of the suite: writes the benchmark bag of docs/RESULTS.md (issue 17).
//   SEMLOC_BAG_OUT=/tmp/scene.bag SEMLOC_BAG_FRAMES=200 build/tests/semloc_tests
//     --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_WriteBenchmarkBag'
TEST(BagImport, DISABLED_WriteBenchmarkBag) {
  SEMLOC_REQUIRE_BAGS();
  SEMLOC_REQUIRE_SHARED();
  const char* out = std::getenv("SEMLOC_BAG_OUT");
  const char* frames = std::getenv("SEMLOC_BAG_FRAMES");
  ASSERT_NE(out, nullptr) << "set SEMLOC_BAG_OUT";
  SceneBag sb;
  sb.write(out, "", frames ? std::atoi(frames) : 200, 1 << 30);
  saveCamera(std::string(out) + ".camera.json", sb.scene.camera);
}

}  // namespace
}  // namespace semloc
