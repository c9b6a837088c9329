#pragma once

// Helpers shared by the SURF tests: reading the reference CSVs and pairing keypoints.
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_paths.h"

namespace semloc::test {

struct RefFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // CV_32F
};

// Reads a gzipped reference CSV (x,y,size,angle,response,octave,laplacian,d0..).
inline RefFeatures readReferenceCsv(const std::filesystem::path& path) {
  RefFeatures out;
  const std::string cmd = "gzip -dc '" + path.string() + "'";
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return out;
  std::string text;
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  pclose(f);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<float>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<float> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stof(cell));
    rows.push_back(std::move(v));
  }
  if (rows.empty()) return out;
  const int dims = static_cast<int>(rows[0].size()) - 7;
  out.descriptors.create(static_cast<int>(rows.size()), dims, CV_32F);
  for (size_t r = 0; r < rows.size(); ++r) {
    const auto& v = rows[r];
    cv::KeyPoint kp(v[0], v[1], v[2], v[3], v[4], static_cast<int>(v[5]), static_cast<int>(v[6]));
    out.keypoints.push_back(kp);
    for (int d = 0; d < dims; ++d) out.descriptors.at<float>(static_cast<int>(r), d) = v[7 + d];
  }
  return out;
}

inline double medianOf(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct Fidelity {
  double found = 0;        // share of reference keypoints paired
  double position = 0;     // median px
  double orientation = 0;  // median deg
  double descriptor = 0;   // median L2
  double laplacian = 0;    // share of pairs with the same sign
  double orientation_p90 = 0, descriptor_p90 = 0;
  size_t ref = 0, ours = 0;
};

// Pairs each reference keypoint with the nearest of ours within 1 px whose size is within 20%.
inline Fidelity compareToReference(const RefFeatures& ref, const std::vector<cv::KeyPoint>& kps,
                                   const cv::Mat& desc) {
  Fidelity f;
  f.ref = ref.keypoints.size();
  f.ours = kps.size();
  // Grid of our keypoints by integer position for speed.
  std::vector<double> dpos, dang, ddesc;
  size_t same_sign = 0;
  for (size_t r = 0; r < ref.keypoints.size(); ++r) {
    const auto& a = ref.keypoints[r];
    int best = -1;
    double bestd = 1.0;
    for (size_t k = 0; k < kps.size(); ++k) {
      const auto& b = kps[k];
      const double dx = a.pt.x - b.pt.x, dy = a.pt.y - b.pt.y;
      if (std::abs(dx) > 1 || std::abs(dy) > 1) continue;
      const double d = std::sqrt(dx * dx + dy * dy);
      if (d > 1.0 || std::abs(b.size - a.size) > 0.2 * a.size) continue;
      if (d <= bestd) {
        bestd = d;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) continue;
    const auto& b = kps[best];
    dpos.push_back(bestd);
    double da = std::fmod(std::abs(a.angle - b.angle), 360.0);
    if (da > 180) da = 360 - da;
    dang.push_back(da);
    if (!desc.empty() && desc.cols == ref.descriptors.cols)
      ddesc.push_back(cv::norm(ref.descriptors.row(static_cast<int>(r)), desc.row(best)));
    same_sign += a.class_id == b.class_id;
  }
  f.found = f.ref ? static_cast<double>(dpos.size()) / f.ref : 0;
  f.position = medianOf(dpos);
  f.orientation = medianOf(dang);
  f.descriptor = medianOf(ddesc);
  auto p90 = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(0.9 * static_cast<double>(v.size())))];
  };
  f.orientation_p90 = p90(dang);
  f.descriptor_p90 = p90(ddesc);
  f.laplacian = dpos.empty() ? 0 : static_cast<double>(same_sign) / dpos.size();
  return f;
}

inline std::filesystem::path surfReference(const std::string& name) {
  return sharedDir() / "data" / "surf-reference" / name;
}

}  // namespace semloc::test
