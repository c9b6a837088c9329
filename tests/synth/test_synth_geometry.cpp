// Geometry: a point on a wall renders where the camera model projects it, in the raw (FOV)
// image and in the undistorted gray/ image.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "semloc/synth/generator.h"
#include "semloc/synth/renderer.h"
#include "semloc/synth/trajectories.h"

namespace semloc {
namespace {

// Darkness-weighted centroid of a small dark marker on a bright background near `guess`.
cv::Point2d markerCentroid(const cv::Mat& img8, const Eigen::Vector2d& guess, int r) {
  double sw = 0, sx = 0, sy = 0;
  const int gx = static_cast<int>(std::lround(guess.x())),
            gy = static_cast<int>(std::lround(guess.y()));
  for (int y = std::max(0, gy - r); y <= std::min(img8.rows - 1, gy + r); ++y)
    for (int x = std::max(0, gx - r); x <= std::min(img8.cols - 1, gx + r); ++x) {
      const double w = std::max(0.0, 200.0 - img8.at<uint8_t>(y, x));
      sw += w;
      sx += w * x;
      sy += w * y;
    }
  return sw > 0 ? cv::Point2d(sx / sw, sy / sw) : cv::Point2d(-1, -1);
}

TEST(SynthGeometry, WallPointRendersWhereTheCameraProjectsIt) {
  SynthWorld world = buildSynthWorld(3, TextureFactory(""));
  const int white = world.addTexture(cv::Mat(8, 8, CV_8U, cv::Scalar(200)));
  const int black = world.addTexture(cv::Mat(8, 8, CV_8U, cv::Scalar(0)));
  for (auto& wall : world.walls)
    for (int& t : wall.panel_textures) t = white;
  // A 1.5 cm black square flush on the port wall at (u, v) = (5, 1.0).
  SceneState state;
  SceneObject marker;
  marker.id = 1;
  marker.kind = "sign";
  BoxPart p;
  p.half = {0.0075, 0.0075, 0.0005};
  p.center = {0, 0, -0.0005};
  p.tex_front = black;
  p.tex_side = black;
  marker.parts.push_back(p);
  marker.pose = world.wallFrame(0, 5.0, 1.0);
  state.objects.push_back(marker);
  const Eigen::Vector3d X = world.wallPoint(0, 5.0, 1.0) - Eigen::Vector3d(0, 0.001, 0);

  Lighting flat;
  flat.ambient = 1.0;
  flat.light_strength = 0;
  flat.vignetting = 0;
  const Camera raw = Camera::astrobeeNavCam().scaled(640, 480);
  const Camera gray = rectifiedCamera(raw);
  const Renderer renderer(world, raw);
  const Rectifier rect(raw, gray);
  int checked_raw = 0, checked_gray = 0;
  // Frontal, oblique, and views that put the point near the image border (strong distortion).
  for (const Eigen::Vector3d& target :
       {Eigen::Vector3d(5.0, 1.05, 0.0), Eigen::Vector3d(5.5, 1.05, 0.3),
        Eigen::Vector3d(4.3, 1.05, -0.2), Eigen::Vector3d(5.0, 1.05, 0.55),
        Eigen::Vector3d(5.8, 1.05, 0.0)}) {
    for (double dist : {0.6, 1.0, 1.5}) {
      const Rigid3 T =
          lookAt(Eigen::Vector3d(5.0, 1.05 - dist, 0.05), target, Eigen::Vector3d::UnitZ(), 0.2);
      const RenderOutput out = renderer.render(state, T, flat);
      cv::Mat img8;
      out.radiance.convertTo(img8, CV_8U);
      const Eigen::Vector3d Xc = T.inverse() * X;
      const Eigen::Vector2d p_raw = raw.project(Xc);
      const int r = static_cast<int>(std::ceil(0.0075 * 1.6 * raw.fx / Xc.z())) + 3;
      if (p_raw.x() > r && p_raw.y() > r && p_raw.x() < raw.width - r &&
          p_raw.y() < raw.height - r) {
        const cv::Point2d c = markerCentroid(img8, p_raw, r);
        EXPECT_NEAR(c.x, p_raw.x(), 0.5) << "raw, target " << target.transpose() << " d " << dist;
        EXPECT_NEAR(c.y, p_raw.y(), 0.5) << "raw, target " << target.transpose() << " d " << dist;
        ++checked_raw;
      }
      const cv::Mat g = rect.rectifyImage(img8);
      const Eigen::Vector2d p_gray = gray.project(Xc);
      if (p_gray.x() > r && p_gray.y() > r && p_gray.x() < gray.width - r &&
          p_gray.y() < gray.height - r) {
        const cv::Point2d c = markerCentroid(g, p_gray, r + 2);
        EXPECT_NEAR(c.x, p_gray.x(), 0.5) << "gray, target " << target.transpose() << " d " << dist;
        EXPECT_NEAR(c.y, p_gray.y(), 0.5) << "gray, target " << target.transpose() << " d " << dist;
        ++checked_gray;
      }
    }
  }
  EXPECT_GE(checked_raw, 10);
  EXPECT_GE(checked_gray, 8);
}

TEST(SynthGeometry, RectifiedCameraMatchesTheDatasetLayout) {
  const Camera full = rectifiedCamera(Camera::astrobeeNavCam());
  EXPECT_EQ(full.width, 1280);
  EXPECT_EQ(full.height, 880);
  EXPECT_DOUBLE_EQ(full.cx, 639.5);
  EXPECT_DOUBLE_EQ(full.cy, 439.5);
  EXPECT_DOUBLE_EQ(full.fx, Camera::astrobeeNavCam().fx);
  const Camera half = rectifiedCamera(Camera::astrobeeNavCam().scaled(640, 480));
  EXPECT_EQ(half.width, 640);
  EXPECT_EQ(half.height, 440);
  EXPECT_NEAR(half.fx, Camera::astrobeeNavCam().fx / 2, 1e-9);
}

TEST(SynthGeometry, TrajectoriesStayInsideTheModule) {
  SynthWorld world = buildSynthWorld(1, TextureFactory(""));
  std::vector<SequencePath> paths = {mapSurveyPath(world, 200, 1)};
  for (const auto& name : synthSequenceNames())
    paths.push_back(querySequencePath(world, name, 40, 1));
  for (const auto& p : paths) {
    for (int f = 0; f < p.frames; ++f) {
      const Rigid3 T = p.pose(f);
      EXPECT_TRUE(isValidRigid(T)) << p.name;
      const Eigen::Vector3d c = T.translation();
      EXPECT_GT(c.x(), 0.3) << p.name;
      EXPECT_LT(c.x(), world.length - 0.3) << p.name;
      EXPECT_LT(std::abs(c.y()), world.width / 2 - 0.3) << p.name;
      EXPECT_LT(std::abs(c.z()), world.height / 2 - 0.3) << p.name;
    }
  }
}

}  // namespace
}  // namespace semloc
