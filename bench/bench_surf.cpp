// SURF benchmark: single-thread detect + describe time on the real ISS images (780x620), median
// of N runs, against OpenCV's SIFT on the same images. Usage: bench_surf [RUNS] [SHARED_DIR]
// Times are the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID), which a busy shared machine
// disturbs much less than wall time; the wall-time medians are printed after the table.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "semloc/features/surf/surf.h"

namespace {

struct Timing {
  double ms = 0;       // median thread CPU time
  double wall_ms = 0;  // median wall time
  size_t keypoints = 0;
};

double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

Timing medianTime(int runs, const std::function<size_t()>& f) {
  std::vector<double> t, w;
  size_t n = f();  // warm-up (first-call allocations)
  for (int r = 0; r < runs; ++r) {
    const double c0 = cpuMs();
    const auto a = std::chrono::steady_clock::now();
    n = f();
    const auto b = std::chrono::steady_clock::now();
    t.push_back(cpuMs() - c0);
    w.push_back(std::chrono::duration<double, std::milli>(b - a).count());
  }
  std::sort(t.begin(), t.end());
  std::sort(w.begin(), w.end());
  return {t[t.size() / 2], w[w.size() / 2], n};
}

size_t runSurf(const semloc::surf::SurfOptions& o, const cv::Mat& gray, const cv::Mat& mask) {
  auto surf = semloc::surf::SurfFeature2D::create(o);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  surf->detectAndCompute(gray, mask, kps, desc);
  return kps.size();
}

}  // namespace

// The benchmark's 30% mask: a centred rectangle of 0.6 x 0.5 of the image.
cv::Mat mask30(const cv::Size& size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  const int w = static_cast<int>(size.width * 0.6), h = static_cast<int>(size.height * 0.5);
  mask(cv::Rect((size.width - w) / 2, (size.height - h) / 2, w, h)).setTo(255);
  return mask;
}

// A second 30% mask whose keypoint share is closer to its area share: a band of 0.3 of the
// width along the left edge (one long border, so little dilation).
cv::Mat band30(const cv::Size& size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  mask(cv::Rect(0, 0, static_cast<int>(size.width * 0.3), size.height)).setTo(255);
  return mask;
}

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--write-mask") {  // for callgrind_counts.sh
    const cv::Mat img = cv::imread(argv[3], cv::IMREAD_GRAYSCALE);
    return img.empty() || !cv::imwrite(argv[2], mask30(img.size())) ? 1 : 0;
  }
  const int runs = argc > 1 ? std::atoi(argv[1]) : 15;
  const std::filesystem::path shared = argc > 2 ? argv[2] : SEMLOC_SHARED_DIR;
  cv::setNumThreads(1);
  const std::vector<std::string> images = {"m0000182.jpg", "m0000210.jpg", "m0004025.jpg"};
  std::printf("Single thread, median of %d runs (after one warm-up run)\n\n", runs);
  std::printf("| image | configuration | keypoints | CPU ms | wall ms |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const auto& name : images) {
    const cv::Mat gray =
        cv::imread((shared / "data" / "iss-real" / name).string(), cv::IMREAD_GRAYSCALE);
    if (gray.empty()) {
      std::fprintf(stderr, "cannot read %s\n", name.c_str());
      return 1;
    }
    const cv::Mat mask = mask30(gray.size());
    const cv::Mat band = band30(gray.size());

    semloc::surf::SurfOptions fixed;
    semloc::surf::SurfOptions upright;
    upright.upright = true;
    semloc::surf::SurfOptions dynamic;
    dynamic.mode = semloc::surf::ThresholdMode::kOnePass;
    auto detectOnly = [&](const cv::Mat& m) {
      semloc::surf::SurfFeature2D f(fixed);
      std::vector<cv::KeyPoint> kps;
      f.detect(gray, kps, m);
      return kps.size();
    };
    struct Row {
      const char* label;
      Timing t;
    };
    std::vector<Row> rows;
    rows.push_back({"SURF h400 detect+describe",
                    medianTime(runs, [&] { return runSurf(fixed, gray, cv::Mat()); })});
    rows.push_back({"SURF h400 upright detect+describe",
                    medianTime(runs, [&] { return runSurf(upright, gray, cv::Mat()); })});
    rows.push_back({"SURF dynamic 1000..5000 (one-pass) detect+describe",
                    medianTime(runs, [&] { return runSurf(dynamic, gray, cv::Mat()); })});
    rows.push_back({"SURF h400, 30% mask, detect+describe",
                    medianTime(runs, [&] { return runSurf(fixed, gray, mask); })});
    rows.push_back(
        {"SURF h400 detect only", medianTime(runs, [&] { return detectOnly(cv::Mat()); })});
    rows.push_back(
        {"SURF h400, 30% mask, detect only", medianTime(runs, [&] { return detectOnly(mask); })});
    rows.push_back({"SURF h400, 30% left band, detect+describe",
                    medianTime(runs, [&] { return runSurf(fixed, gray, band); })});
    rows.push_back({"SURF h400, 30% left band, detect only",
                    medianTime(runs, [&] { return detectOnly(band); })});
    rows.push_back({"OpenCV SIFT detect+describe", medianTime(runs, [&] {
                      auto sift = cv::SIFT::create();
                      std::vector<cv::KeyPoint> kps;
                      cv::Mat desc;
                      sift->detectAndCompute(gray, cv::noArray(), kps, desc);
                      return kps.size();
                    })});
    for (const auto& r : rows)
      std::printf("| %s | %s | %zu | %.1f | %.1f |\n", name.c_str(), r.label, r.t.keypoints, r.t.ms,
                  r.t.wall_ms);
    std::printf("| %s | SURF / SIFT (CPU) | | %.2f | |\n", name.c_str(),
                rows[0].t.ms / rows.back().t.ms);
    std::printf("| %s | masked / unmasked detect only (CPU) | | %.2f | |\n", name.c_str(),
                rows[5].t.ms / rows[4].t.ms);
    std::printf("| %s | masked / unmasked detect+describe (CPU) | | %.2f | |\n", name.c_str(),
                rows[3].t.ms / rows[0].t.ms);
    std::printf(
        "| %s | left band / unmasked detect only, detect+describe (CPU) | | %.2f, %.2f | |\n",
        name.c_str(), rows[7].t.ms / rows[4].t.ms, rows[6].t.ms / rows[0].t.ms);
  }
  return 0;
}
