#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace semloc {

// A control point of a Hugin panorama project (".pto"): pixel (x0, y0) in image n0 corresponds
// to pixel (x1, y1) in image n1 (lines "c n0 N1 x.. y.. X.. Y.. t0").
struct ControlPoint {
  int image0 = 0, image1 = 1;
  cv::Point2d p0, p1;
};

struct HuginProject {
  std::vector<std::string> images;  // file names of the "i" lines, in order
  std::vector<ControlPoint> control_points;
};

// Throws InputError naming the file and line on malformed control points.
HuginProject readHuginProject(const std::filesystem::path& path);

}  // namespace semloc
