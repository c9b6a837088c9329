#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "semloc/camera/camera.h"
#include "semloc/io/calibration.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

Camera radtanCamera() {
  Camera c;
  c.model = CameraModel::kRadTan;
  c.width = 752;
  c.height = 480;
  c.fx = 458.654;
  c.fy = 457.296;
  c.cx = 367.215;
  c.cy = 248.375;
  c.radtan = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0};
  return c;
}

Camera pinholeCamera() {
  Camera c = Camera::astrobeeNavCam().pinhole();
  return c;
}

// project(unproject(p)) == p over a grid covering the whole image, for each model.
void expectRoundTrip(const Camera& cam) {
  double worst = 0;
  for (int v = 0; v <= cam.height; v += 8) {
    for (int u = 0; u <= cam.width; u += 8) {
      const Eigen::Vector2d p(u - 0.5, v - 0.5);
      const Eigen::Vector3d ray = cam.unproject(p);
      ASSERT_TRUE(ray.allFinite()) << p.transpose();
      const Eigen::Vector2d q = cam.project(ray * 2.5);
      worst = std::max(worst, (q - p).norm());
    }
  }
  EXPECT_LT(worst, 1e-9) << cameraModelName(cam.model);
}

TEST(Camera, RoundTripPinhole) { expectRoundTrip(pinholeCamera()); }
TEST(Camera, RoundTripRadTan) { expectRoundTrip(radtanCamera()); }
TEST(Camera, RoundTripFov) { expectRoundTrip(Camera::astrobeeNavCam()); }
TEST(Camera, RoundTripFovScaled) { expectRoundTrip(Camera::astrobeeNavCam().scaled(640, 480)); }

TEST(Camera, FovFormulaValues) {
  const Camera c = Camera::astrobeeNavCam();
  const double w = c.w;
  for (double r_u : {0.1, 0.5, 1.0, 1.7}) {
    const Eigen::Vector2d d = c.distort(Eigen::Vector2d(r_u, 0));
    const double expected = std::atan(2 * r_u * std::tan(w / 2)) / w;
    EXPECT_NEAR(d.x(), expected, 1e-15);
    // Inverse: r_u = tan(r_d w) / (2 tan(w/2)).
    EXPECT_NEAR(c.undistort(d).x(), std::tan(expected * w) / (2 * std::tan(w / 2)), 1e-12);
  }
  // Hand-computed value: w = 0.998693, r_u = 1 -> r_d = atan(2 tan(0.4993465)) / 0.998693.
  EXPECT_NEAR(c.distort(Eigen::Vector2d(0, 1)).y(), 0.8299335192285263, 1e-12);
  // Distortion is radial: direction kept.
  const Eigen::Vector2d u(0.6, -0.8);
  const Eigen::Vector2d d = c.distort(u);
  EXPECT_NEAR(d.normalized().dot(u.normalized()), 1.0, 1e-12);
  EXPECT_LT(d.norm(), u.norm());  // barrel
}

TEST(Camera, DefaultNavCamParameters) {
  const Camera c = Camera::astrobeeNavCam();
  EXPECT_EQ(c.width, 1280);
  EXPECT_EQ(c.height, 960);
  EXPECT_DOUBLE_EQ(c.fx, 608.8073);
  EXPECT_DOUBLE_EQ(c.fy, 607.61439);
  EXPECT_DOUBLE_EQ(c.cx, 632.53684);
  EXPECT_DOUBLE_EQ(c.cy, 549.08386);
  EXPECT_DOUBLE_EQ(c.w, 0.998693);
}

TEST(Camera, ScaledKeepsFieldOfView) {
  const Camera a = Camera::astrobeeNavCam();
  const Camera b = a.scaled(640, 480);
  const Eigen::Vector3d ray = a.unproject({100.0, 800.0});
  const Eigen::Vector2d pb = b.project(ray);
  EXPECT_NEAR(pb.x(), (100.0 + 0.5) / 2 - 0.5, 1e-9);
  EXPECT_NEAR(pb.y(), (800.0 + 0.5) / 2 - 0.5, 1e-9);
}

TEST(Camera, FileRoundTripJsonAndYaml) {
  test::TempDir tmp;
  const Camera c = radtanCamera();
  saveCamera(tmp / "cam.json", c);
  const Camera j = loadCamera(tmp / "cam.json");
  EXPECT_EQ(j.model, CameraModel::kRadTan);
  EXPECT_DOUBLE_EQ(j.fx, c.fx);
  EXPECT_DOUBLE_EQ(j.radtan[0], c.radtan[0]);
  {
    std::ofstream y(tmp / "cam.yaml");
    y << "model: fov\nwidth: 1280\nheight: 960\nfx: 608.8073\nfy: 607.61439\n"
         "cx: 632.53684\ncy: 549.08386\nw: 0.998693\n";
  }
  const Camera f = loadCamera(tmp / "cam.yaml");
  EXPECT_EQ(f.model, CameraModel::kFov);
  EXPECT_DOUBLE_EQ(f.w, 0.998693);
  EXPECT_EQ(f.width, 1280);
}

TEST(Camera, AstrobeeCalibrationFiles) {
  test::TempDir tmp;
  {
    std::ofstream d(tmp / "distorted_calib.txt");
    d << "608.8073 607.61439 632.53684 549.08386 0.998693\n";
    std::ofstream u(tmp / "undistorted_calib.txt");
    u << "608.8073 607.61439 639.5 439.5\n";
  }
  const Camera d = loadAstrobeeCalibration(tmp / "distorted_calib.txt", 1280, 960);
  EXPECT_EQ(d.model, CameraModel::kFov);
  EXPECT_DOUBLE_EQ(d.w, 0.998693);
  const Camera u = loadAstrobeeCalibration(tmp / "undistorted_calib.txt", 1280, 880);
  EXPECT_EQ(u.model, CameraModel::kPinhole);
  std::filesystem::create_directories(tmp / "gray_raw");
  std::filesystem::create_directories(tmp / "gray");
  EXPECT_EQ(findCalibration(tmp / "gray_raw")->filename(), "distorted_calib.txt");
  EXPECT_EQ(findCalibration(tmp / "gray")->filename(), "undistorted_calib.txt");
}

TEST(Camera, BadFilesAreInputErrors) {
  test::TempDir tmp;
  EXPECT_THROW(loadCamera(tmp / "missing.json"), InputError);
  {
    std::ofstream(tmp / "bad.json") << "{\"model\": \"fisheye9\", \"width\": 10}";
    std::ofstream(tmp / "nan.txt") << "608 nan 632 549";
    std::ofstream(tmp / "short.txt") << "608 607";
  }
  EXPECT_THROW(loadCamera(tmp / "bad.json"), InputError);
  EXPECT_THROW(loadAstrobeeCalibration(tmp / "nan.txt", 10, 10), InputError);
  EXPECT_THROW(loadAstrobeeCalibration(tmp / "short.txt", 10, 10), InputError);
}

}  // namespace
}  // namespace semloc
