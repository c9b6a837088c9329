#include "support/synthetic_pairs.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "semloc/camera/camera.h"
#include "semloc/geometry/pose.h"
#include "semloc/io/image.h"
#include "semloc/io/trajectory.h"
#include "semloc/semantic/detections.h"
#include "semloc/util/atomic_file.h"
#include "support/test_paths.h"

namespace semloc::test {

namespace {

constexpr double kPixelsPerMetre = 160.0;

cv::Mat texture(const std::string& name, uint32_t seed) {
  if (haveShared()) return loadGray(issReal(name));
  std::mt19937 rng(seed);
  cv::Mat t(620, 780, CV_32F);
  cv::randn(t, 0, 1);
  cv::GaussianBlur(t, t, {0, 0}, 2.0);
  cv::Mat out;
  cv::normalize(t, out, 0, 255, cv::NORM_MINMAX, CV_8U);
  return out;
}

double sample(const cv::Mat& tex, double u, double v) {
  // Bilinear, wrapping.
  const int w = tex.cols, h = tex.rows;
  u = std::fmod(std::fmod(u, w) + w, w);
  v = std::fmod(std::fmod(v, h) + h, h);
  const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
  const int x1 = (x0 + 1) % w, y1 = (y0 + 1) % h;
  const double fx = u - x0, fy = v - y0;
  return (1 - fy) * ((1 - fx) * tex.at<uchar>(y0, x0) + fx * tex.at<uchar>(y0, x1)) +
         fy * ((1 - fx) * tex.at<uchar>(y1, x0) + fx * tex.at<uchar>(y1, x1));
}

// A rectangle on a wall: wall 0 is z = 3 (coordinates x, y), wall 1 is x = 1.5 (z, y).
struct Patch {
  int wall;
  double a0, a1, b0, b1;  // along-wall coordinate range, y range
  int class_id;           // -1: no class
};

struct Frame {
  Rigid3 T_world_cam;
  bool bag_moved;
};

}  // namespace

void writeSyntheticPairs(const std::filesystem::path& dir) {
  const cv::Mat wall_tex[2] = {texture("m0004000.jpg", 1), texture("m0004025.jpg", 2)};
  const cv::Mat bag_tex = texture("m0000189.jpg", 3);
  const cv::Mat object_tex = texture("m0000210.jpg", 4);
  Camera cam = Camera::astrobeeNavCam().scaled(640, 480).pinhole();
  cam.cx = 319.5;
  cam.cy = 239.5;
  // Static objects with a texture of their own (grilles, panels).
  const std::vector<Patch> objects = {
      {0, -1.0, -0.2, -0.9, -0.2, 1},  // vent
      {0, 0.2, 1.1, 0.3, 0.7, 2},      // light
      {1, 1.2, 2.6, -0.35, -0.15, 0},  // handrail
  };
  const Patch bag_a = {0, -2.2, -1.3, 0.0, 0.9, 6}, bag_b = {0, -1.7, -0.8, 0.0, 0.9, 6};

  std::vector<Frame> frames;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.25 + 0.03 * i, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.02 * (i % 2), Eigen::Vector3d::UnitX()));
    frames.push_back({makeRigid(q, Eigen::Vector3d(-0.8 + 0.15 * i, 0.05 * i, -0.2)), i % 2 == 1});
  }
  {
    // Rotation-only partner of frame 0.
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.33, Eigen::Vector3d::UnitY()));
    frames.push_back({makeRigid(q, frames[0].T_world_cam.translation()), false});
  }

  DetectionSet dets;
  std::ostringstream poses;
  poses.precision(17);
  for (size_t f = 0; f < frames.size(); ++f) {
    const Rigid3& T = frames[f].T_world_cam;
    const Patch& bag = frames[f].bag_moved ? bag_b : bag_a;
    cv::Mat img(cam.height, cam.width, CV_8U);
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        const Eigen::Vector3d d = T.linear() * cam.unproject({double(u), double(v)});
        const Eigen::Vector3d o = T.translation();
        // Intersections with both walls; the nearer valid one is seen.
        double best = 1e9, value = 40;
        const double t0 = (3.0 - o.z()) / d.z();
        if (t0 > 0) {
          const Eigen::Vector3d p = o + t0 * d;
          if (p.x() <= 1.5) {
            best = t0;
            double a = p.x(), b = p.y();
            value = sample(wall_tex[0], a * kPixelsPerMetre + 400, b * kPixelsPerMetre + 300);
            for (const auto& ob : objects)
              if (ob.wall == 0 && a >= ob.a0 && a <= ob.a1 && b >= ob.b0 && b <= ob.b1)
                value = sample(object_tex, (a - ob.a0) * 300 + 60 * ob.class_id,
                               (b - ob.b0) * 300 + 40 * ob.class_id);
            if (a >= bag.a0 && a <= bag.a1 && b >= bag.b0 && b <= bag.b1)
              value = sample(bag_tex, (a - bag.a0) * 400 + 100, (b - bag.b0) * 400 + 50);
          }
        }
        const double t1 = (1.5 - o.x()) / d.x();
        if (t1 > 0 && t1 < best) {
          const Eigen::Vector3d p = o + t1 * d;
          if (p.z() <= 3.0) {
            const double a = p.z(), b = p.y();
            value = sample(wall_tex[1], a * kPixelsPerMetre + 100, b * kPixelsPerMetre + 300);
            for (const auto& ob : objects)
              if (ob.wall == 1 && a >= ob.a0 && a <= ob.a1 && b >= ob.b0 && b <= ob.b1)
                value = sample(object_tex, (a - ob.a0) * 300 + 400, (b - ob.b0) * 300 + 300);
          }
        }
        img.at<uchar>(v, u) = cv::saturate_cast<uchar>(value);
      }
    }
    const std::string name = std::to_string(f) + ".png";
    writeImageAtomic(dir / "images" / name, img);

    // Boxes: bounding boxes of the projected patch corners (all patches are in view).
    std::vector<Detection> list;
    std::vector<Patch> all = objects;
    all.push_back(bag);
    for (const auto& ob : all) {
      double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
      for (double a : {ob.a0, ob.a1})
        for (double b : {ob.b0, ob.b1}) {
          const Eigen::Vector3d Xw =
              ob.wall == 0 ? Eigen::Vector3d(a, b, 3.0) : Eigen::Vector3d(1.5, b, a);
          const Eigen::Vector2d p = cam.project(T.inverse() * Xw);
          x0 = std::min(x0, p.x());
          y0 = std::min(y0, p.y());
          x1 = std::max(x1, p.x());
          y1 = std::max(y1, p.y());
        }
      const cv::Rect2f box(static_cast<float>(x0), static_cast<float>(y0),
                           static_cast<float>(x1 - x0), static_cast<float>(y1 - y0));
      list.push_back({ob.class_id, 0.9f, box});
    }
    dets.images[name] = clipDetections(list, {cam.width, cam.height}, name);
    const Eigen::Quaterniond q(T.linear());
    poses << name << ' ' << T.translation().x() << ' ' << T.translation().y() << ' '
          << T.translation().z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w()
          << '\n';
  }
  saveDetections(dir / "detections.json", dets);
  saveCamera(dir / "camera.json", cam);
  writeFileAtomic(dir / "poses.txt", poses.str());
  writeFileAtomic(dir / "pairs.txt",
                  "0.png 1.png\n1.png 2.png\n2.png 3.png\n3.png 4.png\n"
                  "0.png 2.png\n0.png 5.png\n");
}

}  // namespace semloc::test
