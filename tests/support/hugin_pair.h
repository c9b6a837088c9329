#pragma once

// The real ISS pair with hand-checked Hugin control points: both images, the homography fitted to
// the control points and their convex hull, and the agreement of a two-view result with it.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "semloc/io/calibration.h"
#include "semloc/io/hugin_pto.h"
#include "semloc/io/image.h"
#include "semloc/pipeline/two_view.h"
#include "support/test_paths.h"

namespace semloc::test {

struct HuginPair {
  HuginProject project;
  cv::Mat H;                      // image 0 -> image 1, fitted to every control point
  std::vector<cv::Point2f> hull;  // convex hull of the control points in image 0
  TwoViewImage a, b;              // the two images, with the assumed camera

  struct Agreement {
    int inside = 0;  // matches whose image-0 keypoint lies inside the hull
    int agree = 0;   // of those, matches within `px` of the homography's transfer
    double share() const { return inside ? static_cast<double>(agree) / inside : 0.0; }
  };
  Agreement agreement(const TwoViewResult& r, double px = 8.0) const {
    Agreement g;
    for (const auto& m : r.matches) {
      const cv::Point2f q0 = r.features0.keypoints[m.queryIdx].pt;
      if (cv::pointPolygonTest(hull, q0, false) < 0) continue;
      ++g.inside;
      std::vector<cv::Point2f> src = {q0}, dst;
      cv::perspectiveTransform(src, dst, H);
      g.agree += cv::norm(dst[0] - r.features1.keypoints[m.trainIdx].pt) < px;
    }
    return g;
  }
};

// Loads the pair of `pto` (in ../shared/data/iss-real). H is empty when the fit fails.
inline HuginPair loadHuginPair(const std::string& pto = "m0000182-m0000210.pto") {
  HuginPair p;
  p.project = readHuginProject(issReal(pto));
  std::vector<cv::Point2f> p0, p1;
  for (const auto& cp : p.project.control_points) {
    p0.emplace_back(cp.p0);
    p1.emplace_back(cp.p1);
  }
  if (p.project.images.size() != 2 || p0.size() < 4) return p;
  p.H = cv::findHomography(p0, p1, 0);
  cv::convexHull(p0, p.hull);
  p.a.gray = loadGray(issReal(p.project.images[0]));
  p.b.gray = loadGray(issReal(p.project.images[1]));
  p.a.camera = p.b.camera = assumedCamera(p.a.gray.size());
  return p;
}

}  // namespace semloc::test
