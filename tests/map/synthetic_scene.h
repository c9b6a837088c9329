#pragma once

// A small rendered mapping sequence in the Astrobee dataset layout, with known geometry:
// a textured back wall (z = 2 m), a floor (y = 0.8 m) and a panel in front of the wall
// (z = 1.4 m, labelled "cargo_bag"); a "vent" box on the wall. Real ISS images are the textures.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/geometry/pose.h"
#include "semloc/semantic/detections.h"
#include "support/test_paths.h"

namespace semloc::test {

struct ScenePlane {
  Eigen::Vector3d origin, e1, e2;  // rectangle origin + u e1 + v e2, u in [0, w], v in [0, h]
  double w = 0, h = 0;
  cv::Mat texture;  // covers the rectangle
};

struct SyntheticScene {
  Camera camera;
  std::vector<ScenePlane> planes;  // drawn in order (later ones in front)
  // Labelled 3D rectangles: vent on the wall, cargo bag = the panel.
  struct Box3 {
    int class_id;
    std::vector<Eigen::Vector3d> corners;
  };
  std::vector<Box3> boxes;

  static SyntheticScene make() {
    SyntheticScene s;
    s.camera.model = CameraModel::kPinhole;
    s.camera.width = 640;
    s.camera.height = 480;
    s.camera.fx = s.camera.fy = 500;
    s.camera.cx = 319.5;
    s.camera.cy = 239.5;
    const cv::Mat t0 = cv::imread(issReal("m0000182.jpg").string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat t1 = cv::imread(issReal("m0004000.jpg").string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat t2 = cv::imread(issReal("m0004050.jpg").string(), cv::IMREAD_GRAYSCALE);
    auto plane = [](Eigen::Vector3d o, Eigen::Vector3d e1, Eigen::Vector3d e2, double w, double h,
                    const cv::Mat& tex) {
      ScenePlane p;
      p.origin = o;
      p.e1 = e1;
      p.e2 = e2;
      p.w = w;
      p.h = h;
      p.texture = tex;
      return p;
    };
    s.planes.push_back(plane({-2.2, -1.4, 2.0}, {1, 0, 0}, {0, 1, 0}, 4.4, 2.2, t0));  // wall
    s.planes.push_back(plane({-2.2, 0.8, 1.0}, {1, 0, 0}, {0, 0, 1}, 4.4, 1.0, t1));   // floor
    s.planes.push_back(plane({0.3, -0.6, 1.4}, {1, 0, 0}, {0, 1, 0}, 0.8, 0.7, t2));   // panel
    s.boxes.push_back(
        {1, {{-1.2, -0.8, 2.0}, {-0.2, -0.8, 2.0}, {-1.2, 0.2, 2.0}, {-0.2, 0.2, 2.0}}});
    s.boxes.push_back({6, {{0.3, -0.6, 1.4}, {1.1, -0.6, 1.4}, {0.3, 0.1, 1.4}, {1.1, 0.1, 1.4}}});
    return s;
  }

  // Camera pose of the mapping trajectory at parameter u in [0, 1].
  static Rigid3 pose(double u) {
    const double x = -0.5 + 1.0 * u;
    const double y = 0.05 * std::sin(2 * M_PI * u);
    const double z = 0.1 * std::sin(M_PI * u);
    const double yaw = (4.0 * std::cos(2 * M_PI * u)) * M_PI / 180.0;
    const double pitch = (2.0 * std::sin(3 * M_PI * u)) * M_PI / 180.0;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()));
    return makeRigid(q, {x, y, z});
  }

  cv::Mat render(const Rigid3& T_world_cam) const {
    const Rigid3 T_cw = T_world_cam.inverse();
    const Eigen::Matrix3d K = camera.K();
    cv::Mat out(camera.height, camera.width, CV_8U, cv::Scalar(40));
    for (const auto& p : planes) {
      const double su = p.w / p.texture.cols, sv = p.h / p.texture.rows;
      Eigen::Matrix3d M;
      M.col(0) = T_cw.linear() * p.e1 * su;
      M.col(1) = T_cw.linear() * p.e2 * sv;
      M.col(2) = T_cw * p.origin;
      const Eigen::Matrix3d H = K * M;
      cv::Mat Hc(3, 3, CV_64F);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Hc.at<double>(r, c) = H(r, c);
      cv::Mat warped, mask;
      cv::warpPerspective(p.texture, warped, Hc, out.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
      cv::warpPerspective(cv::Mat(p.texture.size(), CV_8U, cv::Scalar(255)), mask, Hc, out.size(),
                          cv::INTER_NEAREST, cv::BORDER_CONSTANT);
      warped.copyTo(out, mask);
    }
    return out;
  }

  std::vector<Detection> detections(const Rigid3& T_world_cam) const {
    std::vector<Detection> d;
    const Rigid3 T_cw = T_world_cam.inverse();
    for (const auto& b : boxes) {
      float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
      for (const auto& c : b.corners) {
        const Eigen::Vector2d px = camera.project(T_cw * c);
        x0 = std::min(x0, static_cast<float>(px.x()));
        y0 = std::min(y0, static_cast<float>(px.y()));
        x1 = std::max(x1, static_cast<float>(px.x()));
        y1 = std::max(y1, static_cast<float>(px.y()));
      }
      x0 = std::max(x0, 0.f);
      y0 = std::max(y0, 0.f);
      x1 = std::min(x1, static_cast<float>(camera.width));
      y1 = std::min(y1, static_cast<float>(camera.height));
      if (x1 <= x0 + 1 || y1 <= y0 + 1) continue;
      Detection det;
      det.class_id = b.class_id;
      det.score = 0.9f;
      det.box = cv::Rect2f(x0, y0, x1 - x0, y1 - y0);
      d.push_back(det);
    }
    return d;
  }

  // Distance from a point to the nearest visible surface rectangle.
  double distanceToSurface(const Eigen::Vector3d& X) const {
    double best = 1e9;
    for (const auto& p : planes) {
      const Eigen::Vector3d d = X - p.origin;
      const double u = std::clamp(d.dot(p.e1), 0.0, p.w), v = std::clamp(d.dot(p.e2), 0.0, p.h);
      best = std::min(best, (X - (p.origin + u * p.e1 + v * p.e2)).norm());
    }
    return best;
  }

  // Ground-truth class of a point: 1 (vent) inside the vent rectangle, 6 (cargo bag) on the
  // panel, -1 elsewhere; `margin` shrinks the regions.
  static int trueClass(const Eigen::Vector3d& X, double margin) {
    if (std::abs(X.z() - 2.0) < 0.05 && X.x() > -1.2 + margin && X.x() < -0.2 - margin &&
        X.y() > -0.8 + margin && X.y() < 0.2 - margin)
      return 1;
    if (std::abs(X.z() - 1.4) < 0.05 && X.x() > 0.3 + margin && X.x() < 1.1 - margin &&
        X.y() > -0.6 + margin && X.y() < 0.1 - margin)
      return 6;
    return -1;
  }
  static bool outsideBoxes(const Eigen::Vector3d& X, double margin) {
    const bool near_vent = std::abs(X.z() - 2.0) < 0.05 && X.x() > -1.2 - margin &&
                           X.x() < -0.2 + margin && X.y() > -0.8 - margin && X.y() < 0.2 + margin;
    const bool near_panel =
        X.z() < 1.5 || (X.x() > 0.3 - margin - 0.5 && X.x() < 1.1 + margin + 0.5 &&
                        X.y() > -0.6 - margin - 0.3 && X.y() < 0.1 + margin + 0.3);
    return !near_vent && !near_panel;
  }

  // Writes the sequence: gray/<ts>.png, gray.txt, groundtruth.txt, undistorted_calib.txt,
  // detections.json. Frame i is at parameter i / (n - 1).
  void write(const std::filesystem::path& dir, int n) const {
    std::filesystem::create_directories(dir / "gray");
    std::ofstream list(dir / "gray.txt"), gt(dir / "groundtruth.txt"),
        calib(dir / "undistorted_calib.txt");
    calib << camera.fx << " " << camera.fy << " " << camera.cx << " " << camera.cy << "\n";
    DetectionSet dets;
    gt << std::setprecision(17);
    for (int i = 0; i < n; ++i) {
      const int64_t ts = 1561133532000000000 + static_cast<int64_t>(i) * 200000000;
      const std::string name = "gray/" + std::to_string(ts) + ".png";
      const Rigid3 T = pose(static_cast<double>(i) / (n - 1));
      cv::imwrite((dir / name).string(), render(T));
      list << ts << " " << name << "\n";
      const Eigen::Quaterniond q(T.linear());
      gt << ts << " " << T.translation().x() << " " << T.translation().y() << " "
         << T.translation().z() << " " << q.x() << " " << q.y() << " " << q.z() << " " << q.w()
         << "\n";
      dets.images[name] = detections(T);
    }
    saveDetections(dir / "detections.json", dets);
  }
};

}  // namespace semloc::test
