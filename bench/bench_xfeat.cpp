// XFeat benchmark: per image at 640x480 on one core, the network, keypoint extraction and
// descriptor sampling; matching per pair (the image against its mild homography warp) for top-1024
// and top-4096 by mutual nearest neighbours, brute force and FLANN; SURF (h400, ratio 0.7) on the
// same images in the same run, and the ratios. Usage: bench_xfeat [RUNS] [SHARED_DIR]
// Times are medians of RUNS runs of the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID; the
// network runs on that thread alone, threads = 1) and of wall time.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "bench_timing.h"
#include "semloc/features/surf/surf_extractor.h"
#include "semloc/features/xfeat/xfeat_extractor.h"
#include "semloc/matching/matcher.h"

namespace {

using namespace semloc;

using semloc::bench::medianTime;
using semloc::bench::Timing;

void row(const std::string& image, const std::string& what, const Timing& t, double surf_ms) {
  std::printf("| %s | %s | %zu | %.1f | %.1f | %s |\n", image.c_str(), what.c_str(), t.count, t.ms,
              t.wall_ms,
              surf_ms > 0 ? (std::to_string(t.ms / surf_ms).substr(0, 5) + "x").c_str() : "");
}

cv::Mat mildWarp(const cv::Mat& gray) {
  const double c = std::cos(10 * CV_PI / 180) * 0.8, s = std::sin(10 * CV_PI / 180) * 0.8;
  const double cx = gray.cols / 2.0, cy = gray.rows / 2.0;
  cv::Mat T = (cv::Mat_<double>(3, 3) << 1, 0, cx, 0, 1, cy, 0, 0, 1);
  cv::Mat Ti = (cv::Mat_<double>(3, 3) << 1, 0, -cx, 0, 1, -cy, 0, 0, 1);
  cv::Mat A = (cv::Mat_<double>(3, 3) << c, -s, 0, s, c, 0, 1e-4, 0.5e-4, 1);
  cv::Mat out;
  cv::warpPerspective(gray, out, T * A * Ti, gray.size());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 7;
  const std::filesystem::path shared = argc > 2 ? argv[2] : SEMLOC_SHARED_DIR;
  const auto model = shared / "models" / xfeat::kModelFileName;
  ExtractorOptions so;
  so.name = "surf";
  so.threshold = 400;
  const SurfExtractor surf(so);
  const XFeatExtractor x4096(ExtractorOptions::xfeat(4096, model.string()), 1);
  const XFeatExtractor x1024(ExtractorOptions::xfeat(1024, model.string()), 1);
  const auto& net = x4096.xfeat().model();
  std::printf("| image | stage | keypoints / matches | CPU ms | wall ms | / SURF |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const char* name : {"m0000182.jpg", "m0004000.jpg", "m0004033.jpg"}) {
    cv::Mat gray = cv::imread((shared / "data" / "iss-real" / name).string(), cv::IMREAD_GRAYSCALE);
    if (gray.empty()) {
      std::fprintf(stderr, "bench_xfeat: cannot read %s\n", name);
      return 2;
    }
    cv::resize(gray, gray, {xfeat::kInputWidth, xfeat::kInputHeight}, 0, 0, cv::INTER_AREA);
    const Timing t_surf = medianTime(runs, [&] { return surf.extract(gray).size(); });
    row(name, "SURF h400 detect+describe", t_surf, t_surf.ms);
    xfeat::NetworkOutput out;
    const Timing t_net = medianTime(runs, [&] {
      out = net.run(gray, 1);
      return size_t{0};
    });
    std::vector<xfeat::Keypoint> kps;
    const Timing t_kp = medianTime(runs, [&] {
      kps = xfeat::detectKeypoints(out, cv::Mat(), {});
      return kps.size();
    });
    std::vector<cv::Point2f> px;
    for (const auto& k : kps) px.push_back(k.pt);
    const Timing t_desc = medianTime(
        runs, [&] { return static_cast<size_t>(xfeat::sampleDescriptors(out, px).rows); });
    const Timing t_all = medianTime(runs, [&] { return x4096.extract(gray).size(); });
    row(name, "XFeat network (forward pass)", t_net, t_surf.ms);
    row(name, "XFeat keypoints (heat map, NMS, top-4096)", t_kp, t_surf.ms);
    row(name, "XFeat descriptor sampling (4096)", t_desc, t_surf.ms);
    row(name, "XFeat extract, top-4096 (all stages)", t_all, t_surf.ms);

    // Matching per pair: the image against its mild homography warp.
    const cv::Mat warped = mildWarp(gray);
    const Features s0 = surf.extract(gray), s1 = surf.extract(warped);
    const auto g0 = laplacianSigns(s0.keypoints, "surf"), g1 = laplacianSigns(s1.keypoints, "surf");
    const MatcherOptions ratio;
    const Timing m_surf = medianTime(runs, [&] {
      return matchDescriptors(s0.descriptors, g0, s1.descriptors, g1, s0.norm, ratio).size();
    });
    row(name, "match SURF (ratio 0.7, FLANN, " + std::to_string(s0.size()) + " kp)", m_surf,
        m_surf.ms);
    for (const XFeatExtractor* x : {&x1024, &x4096}) {
      const Features f0 = x->extract(gray), f1 = x->extract(warped);
      for (bool brute : {true, false}) {
        MatcherOptions m = MatcherOptions::mutualNearest();
        m.brute_force = brute;
        const Timing t = medianTime(runs, [&] {
          return matchDescriptors(f0.descriptors, f1.descriptors, f0.norm, m).size();
        });
        row(name,
            "match XFeat top-" + std::to_string(x->options().max_features) + " mutual NN, " +
                (brute ? "brute force" : "FLANN"),
            t, m_surf.ms);
      }
    }
  }
  return 0;
}
