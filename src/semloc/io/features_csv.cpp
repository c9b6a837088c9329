#include "semloc/io/features_csv.h"

#include <cstdio>

namespace semloc {

std::string featuresToCsv(const Features& f) {
  std::string out = "x,y,size,angle,response,octave,laplacian";
  const int dims = f.descriptors.empty() ? 0 : f.descriptors.cols;
  for (int d = 0; d < dims; ++d) out += ",d" + std::to_string(d);
  out += "\n";
  char buf[64];
  for (size_t k = 0; k < f.keypoints.size(); ++k) {
    const cv::KeyPoint& kp = f.keypoints[k];
    std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f,%.3f,%.4f,%d,%d", kp.pt.x, kp.pt.y, kp.size,
                  kp.angle, kp.response, kp.octave, kp.class_id);
    out += buf;
    const int row = static_cast<int>(k);
    for (int d = 0; d < dims && row < f.descriptors.rows; ++d) {
      if (f.descriptors.type() == CV_32F)
        std::snprintf(buf, sizeof buf, ",%.5f", f.descriptors.at<float>(row, d));
      else
        std::snprintf(buf, sizeof buf, ",%d", static_cast<int>(f.descriptors.at<uint8_t>(row, d)));
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace semloc
