// SURF benchmark: single-thread detect + describe time on the real ISS images (780x620), median
// of N runs, against OpenCV's SIFT on the same images. Usage: bench_surf [RUNS] [SHARED_DIR]
// Times are the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID), which a busy shared machine
// disturbs much less than wall time; the wall-time medians are printed after the table.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "bench_timing.h"
#include "semloc/features/surf/surf.h"

namespace {

using semloc::bench::medianTime;
using semloc::bench::Timing;

size_t runSurf(const semloc::surf::SurfOptions& o, const cv::Mat& gray, const cv::Mat& mask) {
  auto surf = semloc::surf::SurfFeature2D::create(o);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  surf->detectAndCompute(gray, mask, kps, desc);
  return kps.size();
}

}  // namespace

// The benchmark's masks, each covering about 30% of the image.
struct NamedMask {
  const char* name;
  cv::Mat mask;
};

// A centred rectangle of 0.6 x 0.5 of the image: on the ISS images, the textured centre (it holds
// about half of the keypoints).
cv::Mat centre30(const cv::Size& size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  const int w = static_cast<int>(size.width * 0.6), h = static_cast<int>(size.height * 0.5);
  mask(cv::Rect((size.width - w) / 2, (size.height - h) / 2, w, h)).setTo(255);
  return mask;
}

// A band of 0.3 of the width along the left edge.
cv::Mat band30(const cv::Size& size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  mask(cv::Rect(0, 0, static_cast<int>(size.width * 0.3), size.height)).setTo(255);
  return mask;
}

// Five boxes spread over the image, as a detector's static-class boxes (vents, lights,
// handrails) would be: 29% of the area.
cv::Mat boxes30(const cv::Size& size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  const double boxes[5][4] = {{0.05, 0.08, 0.25, 0.20},
                              {0.62, 0.05, 0.30, 0.18},
                              {0.10, 0.55, 0.20, 0.35},
                              {0.40, 0.40, 0.20, 0.25},
                              {0.70, 0.60, 0.22, 0.30}};
  for (const auto& b : boxes)
    mask(cv::Rect(static_cast<int>(b[0] * size.width), static_cast<int>(b[1] * size.height),
                  static_cast<int>(b[2] * size.width), static_cast<int>(b[3] * size.height)))
        .setTo(255);
  return mask;
}

std::vector<NamedMask> masks30(const cv::Size& size) {
  return {{"centre", centre30(size)}, {"band", band30(size)}, {"boxes", boxes30(size)}};
}

size_t detectOnly(const semloc::surf::SurfOptions& o, const cv::Mat& gray, const cv::Mat& mask) {
  semloc::surf::SurfFeature2D f(o);
  std::vector<cv::KeyPoint> kps;
  f.detect(gray, kps, mask);
  return kps.size();
}

// `bench_surf --mask NAME OUT.png IMAGE`: writes one of the masks (for callgrind_counts.sh).
// `bench_surf --run detect|upright-detect|describe IMAGE MASK|none N`: N runs, nothing timed
// (callgrind_counts.sh counts their instructions).
int tool(int argc, char** argv) {
  const std::string mode = argv[1];
  if (mode == "--mask" && argc == 5) {
    const cv::Mat img = cv::imread(argv[4], cv::IMREAD_GRAYSCALE);
    if (img.empty()) return 1;
    for (const auto& m : masks30(img.size()))
      if (m.name == std::string(argv[2])) return cv::imwrite(argv[3], m.mask) ? 0 : 1;
    return 1;
  }
  if (mode == "--run" && argc == 6) {
    const cv::Mat gray = cv::imread(argv[3], cv::IMREAD_GRAYSCALE);
    const cv::Mat mask =
        std::string(argv[4]) == "none" ? cv::Mat() : cv::imread(argv[4], cv::IMREAD_GRAYSCALE);
    if (gray.empty() || (std::string(argv[4]) != "none" && mask.empty())) return 1;
    semloc::surf::SurfOptions o;
    const std::string what = argv[2];
    o.upright = what == "upright-detect";
    for (int r = 0; r < std::atoi(argv[5]); ++r)
      (void)(what == "describe" ? runSurf(o, gray, mask) : detectOnly(o, gray, mask));
    return 0;
  }
  std::fprintf(stderr,
               "usage: bench_surf [RUNS] [SHARED_DIR] | --mask NAME OUT IMAGE | --run ...\n");
  return 2;
}

int main(int argc, char** argv) {
  if (argc > 1 && argv[1][0] == '-') return tool(argc, argv);
  const int runs = argc > 1 ? std::atoi(argv[1]) : 15;
  const std::filesystem::path shared = argc > 2 ? argv[2] : SEMLOC_SHARED_DIR;
  cv::setNumThreads(1);
  const std::vector<std::string> images = {"m0000182.jpg", "m0000210.jpg", "m0004025.jpg"};
  std::printf("Single thread, median of %d runs (after one warm-up run)\n\n", runs);
  std::printf("| image | configuration | keypoints | CPU ms | wall ms |\n");
  std::printf("|---|---|---|---|---|\n");
  struct MaskRow {
    std::string image, mask;
    double area = 0, share = 0;      // mask area, share of the unmasked keypoints
    double detect = 0, upright = 0;  // masked / unmasked CPU time
    double full = 0;                 // detect+describe, masked / unmasked
  };
  std::vector<MaskRow> mask_rows;
  for (const auto& name : images) {
    const cv::Mat gray =
        cv::imread((shared / "data" / "iss-real" / name).string(), cv::IMREAD_GRAYSCALE);
    if (gray.empty()) {
      std::fprintf(stderr, "cannot read %s\n", name.c_str());
      return 1;
    }
    semloc::surf::SurfOptions fixed;
    semloc::surf::SurfOptions upright;
    upright.upright = true;
    semloc::surf::SurfOptions dynamic;
    dynamic.mode = semloc::surf::ThresholdMode::kOnePass;
    struct Row {
      std::string label;
      Timing t;
    };
    std::vector<Row> rows;
    auto add = [&](const std::string& label, const std::function<size_t()>& f) {
      rows.push_back({label, medianTime(runs, f)});
      return rows.back().t;
    };
    const Timing full = add("SURF h400 detect+describe", [&] { return runSurf(fixed, gray, {}); });
    add("SURF h400 upright detect+describe", [&] { return runSurf(upright, gray, {}); });
    add("SURF dynamic 1000..5000 (one-pass) detect+describe",
        [&] { return runSurf(dynamic, gray, {}); });
    const Timing det = add("SURF h400 detect only", [&] { return detectOnly(fixed, gray, {}); });
    const Timing up =
        add("SURF h400 upright detect only", [&] { return detectOnly(upright, gray, {}); });
    for (const auto& m : masks30(gray.size())) {
      const std::string tag = std::string("SURF h400, 30% ") + m.name + " mask, ";
      MaskRow mr{name, m.name};
      mr.area = cv::countNonZero(m.mask) / static_cast<double>(m.mask.total());
      const Timing f = add(tag + "detect+describe", [&] { return runSurf(fixed, gray, m.mask); });
      const Timing d = add(tag + "detect only", [&] { return detectOnly(fixed, gray, m.mask); });
      const Timing u =
          add(tag + "upright detect only", [&] { return detectOnly(upright, gray, m.mask); });
      mr.share = static_cast<double>(d.count) / static_cast<double>(det.count);
      mr.detect = d.ms / det.ms;
      mr.upright = u.ms / up.ms;
      mr.full = f.ms / full.ms;
      mask_rows.push_back(mr);
    }
    const Timing sift = add("OpenCV SIFT detect+describe", [&] {
      auto detector = cv::SIFT::create();
      std::vector<cv::KeyPoint> kps;
      cv::Mat desc;
      detector->detectAndCompute(gray, cv::noArray(), kps, desc);
      return kps.size();
    });
    for (const auto& r : rows)
      std::printf("| %s | %s | %zu | %.1f | %.1f |\n", name.c_str(), r.label.c_str(), r.t.count,
                  r.t.ms, r.t.wall_ms);
    std::printf("| %s | SURF / SIFT (CPU) | | %.2f | |\n", name.c_str(), full.ms / sift.ms);
  }
  std::printf("\nMasked / unmasked CPU time, per 30%% mask\n\n");
  std::printf(
      "| image | mask | area | keypoints kept | detect | upright detect | detect+describe |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& r : mask_rows)
    std::printf("| %s | %s | %.0f%% | %.0f%% | %.2f | %.2f | %.2f |\n", r.image.c_str(),
                r.mask.c_str(), 100 * r.area, 100 * r.share, r.detect, r.upright, r.full);
  return 0;
}
