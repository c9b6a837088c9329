#include <gtest/gtest.h>

#include <fstream>

#include "semloc/io/colmap_model.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

// Two images, two points, one camera.
ColmapModel smallModel() {
  ColmapModel m;
  m.cameras[3] = {3, "SIMPLE_RADIAL", 640, 480, {500, 320, 240, -0.01}};
  ColmapImage a;
  a.id = 1;
  a.q_cam_world = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  a.t_cam_world = {0.1, -0.2, 1.0 / 3.0};
  a.camera_id = 3;
  a.name = "gray/1.png";
  a.points = {{10.5, 20.25, 7}, {30, 40, -1}, {50.125, 60, 9}};
  ColmapImage b = a;
  b.id = 2;
  b.name = "gray/2.png";
  b.points = {{11, 21, 7}, {51, 61, 9}};
  m.images[1] = a;
  m.images[2] = b;
  m.points[7] = {7, {1, 2, 3}, {10, 20, 30}, 0.5, {{1, 0}, {2, 0}}};
  m.points[9] = {9, {-1, 0.1, 4.0 / 3.0}, {1, 2, 3}, 0.25, {{1, 2}, {2, 1}}};
  return m;
}

void expectSame(const ColmapModel& a, const ColmapModel& b) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (const auto& [id, c] : a.cameras) {
    const auto& d = b.cameras.at(id);
    EXPECT_EQ(c.model, d.model);
    EXPECT_EQ(c.width, d.width);
    EXPECT_EQ(c.height, d.height);
    EXPECT_EQ(c.params, d.params);
  }
  ASSERT_EQ(a.images.size(), b.images.size());
  for (const auto& [id, im] : a.images) {
    const auto& jm = b.images.at(id);
    EXPECT_EQ(im.name, jm.name);
    EXPECT_EQ(im.camera_id, jm.camera_id);
    EXPECT_EQ(im.q_cam_world.coeffs(), jm.q_cam_world.coeffs());
    EXPECT_EQ(im.t_cam_world, jm.t_cam_world);
    ASSERT_EQ(im.points.size(), jm.points.size());
    for (size_t k = 0; k < im.points.size(); ++k) {
      EXPECT_EQ(im.points[k].x, jm.points[k].x);
      EXPECT_EQ(im.points[k].y, jm.points[k].y);
      EXPECT_EQ(im.points[k].point3d_id, jm.points[k].point3d_id);
    }
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (const auto& [id, p] : a.points) {
    const auto& q = b.points.at(id);
    EXPECT_EQ(p.xyz, q.xyz);
    EXPECT_EQ(p.rgb, q.rgb);
    EXPECT_EQ(p.error, q.error);
    ASSERT_EQ(p.track.size(), q.track.size());
    for (size_t k = 0; k < p.track.size(); ++k) {
      EXPECT_EQ(p.track[k].image_id, q.track[k].image_id);
      EXPECT_EQ(p.track[k].point2d_idx, q.track[k].point2d_idx);
    }
  }
}

TEST(ColmapModel, TextAndBinaryRoundTripsAreExact) {
  test::TempDir tmp;
  const ColmapModel m = smallModel();
  writeColmapText(tmp.path() / "txt", m);
  writeColmapBinary(tmp.path() / "bin", m);
  expectSame(m, readColmapModel(tmp.path() / "txt"));
  expectSame(m, readColmapModel(tmp.path() / "bin"));
  // An image without 2D points has an empty POINTS2D line, which must still be read.
  ColmapModel empty = m;
  empty.images[2].points.clear();
  empty.points[7].track = {{1, 0}};
  empty.points[9].track = {{1, 2}};
  writeColmapText(tmp.path() / "empty", empty);
  expectSame(empty, readColmapModel(tmp.path() / "empty"));
}

std::string expectInputError(const fs::path& dir) {
  try {
    readColmapModel(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << dir;
  return {};
}

TEST(ColmapModel, BadFilesNameTheFileAndTheProblem) {
  test::TempDir tmp;
  const ColmapModel m = smallModel();
  const fs::path txt = tmp.path() / "txt", bin = tmp.path() / "bin";
  writeColmapText(txt, m);
  writeColmapBinary(bin, m);
  // Truncated text: the last image has no POINTS2D line; a point line cut in its track.
  std::string images = readFile(txt / "images.txt");
  writeFileAtomic(txt / "images.txt", images.substr(0, images.rfind('\n', images.size() - 2)));
  EXPECT_NE(expectInputError(txt).find("images.txt:"), std::string::npos);
  writeColmapText(txt, m);
  std::string points = readFile(txt / "points3D.txt");
  writeFileAtomic(txt / "points3D.txt", points.substr(0, points.size() - 3));
  EXPECT_NE(expectInputError(txt).find("points3D.txt"), std::string::npos);
  // A reference to a missing camera.
  writeColmapText(txt, m);
  writeFileAtomic(txt / "cameras.txt", "4 PINHOLE 640 480 500 500 320 240\n");
  EXPECT_NE(expectInputError(txt).find("camera 3 is not in the model"), std::string::npos);
  // A number that is not one.
  writeFileAtomic(txt / "cameras.txt", "3 PINHOLE 640 480 500 nan 320 240\n");
  EXPECT_NE(expectInputError(txt).find("not a finite number"), std::string::npos);
  // Truncated binary files, at every cut of images.bin.
  const std::string bytes = readFile(bin / "images.bin");
  for (size_t cut : {size_t{3}, size_t{20}, bytes.size() / 2, bytes.size() - 1}) {
    writeFileAtomic(bin / "images.bin", bytes.substr(0, cut));
    EXPECT_NE(expectInputError(bin).find("images.bin"), std::string::npos) << cut;
  }
  writeFileAtomic(bin / "images.bin", bytes);
  std::string cams = readFile(bin / "cameras.bin");
  cams[12] = 42;  // model id
  writeFileAtomic(bin / "cameras.bin", cams);
  EXPECT_NE(expectInputError(bin).find("unknown camera model id 42"), std::string::npos);
  EXPECT_NE(expectInputError(tmp.path() / "none").find("not a folder"), std::string::npos);
  fs::create_directories(tmp.path() / "half");
  writeFileAtomic(tmp.path() / "half" / "cameras.txt", "");
  EXPECT_NE(expectInputError(tmp.path() / "half").find("no images.txt"), std::string::npos);
}

TEST(ColmapModel, CamerasConvertWithTheHalfPixelShift) {
  const Camera c = cameraFromColmap(
      {1, "OPENCV", 640, 480, {500, 501, 320, 240, 0.1, -0.02, 0.001, 0.002}}, "m");
  EXPECT_EQ(c.model, CameraModel::kRadTan);
  EXPECT_DOUBLE_EQ(c.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.cy, 239.5);
  EXPECT_DOUBLE_EQ(c.radtan[3], 0.002);
  const ColmapCamera back = cameraToColmap(c, 1);
  EXPECT_EQ(back.model, "OPENCV");
  EXPECT_EQ(back.params, (std::vector<double>{500, 501, 320, 240, 0.1, -0.02, 0.001, 0.002}));
  const Camera r = cameraFromColmap({1, "SIMPLE_RADIAL", 640, 480, {500, 320, 240, -0.05}}, "m");
  EXPECT_EQ(r.model, CameraModel::kRadTan);
  EXPECT_DOUBLE_EQ(r.fy, 500);
  EXPECT_DOUBLE_EQ(r.radtan[0], -0.05);
  const Camera p = cameraFromColmap({1, "PINHOLE", 640, 480, {500, 400, 320, 240}}, "m");
  EXPECT_EQ(p.model, CameraModel::kPinhole);
  EXPECT_EQ(cameraToColmap(p, 1).model, "PINHOLE");
  const Camera nav = Camera::astrobeeNavCam();
  const Camera nav_back = cameraFromColmap(cameraToColmap(nav, 1), "m");
  EXPECT_EQ(nav_back.model, CameraModel::kFov);
  EXPECT_NEAR(nav_back.cx, nav.cx, 1e-12);
  EXPECT_DOUBLE_EQ(nav_back.w, nav.w);
  for (const char* model : {"OPENCV_FISHEYE", "THIN_PRISM_FISHEYE", "FANCY"}) {
    try {
      cameraFromColmap(
          {1, model, 640, 480,
           std::vector<double>(
               static_cast<size_t>(std::string(model) == "FANCY" ? 2 : colmapModelParams(model)),
               0.1)},
          "m");
      ADD_FAILURE() << model;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(model), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace semloc
