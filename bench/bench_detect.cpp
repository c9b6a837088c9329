// The detector stage (issue 16): FastestDet and the ISS model's inference per 640x480 image on
// one core, images per second through detectImages with 1 and 2 workers, and the class-label
// cost of matching with 8 vs 80 classes (the LabelSet inline word vs its heap words), beside the
// 64-bit mask that LabelSet replaced. FastestDet from ../shared/models, the ISS model from
// models/ (each skipped when absent).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "semloc/detection/detect_images.h"
#include "semloc/features/extractor.h"
#include "semloc/matching/semantic_filter.h"
#include "semloc/semantic/labels.h"

namespace {

namespace fs = std::filesystem;
using namespace semloc;

const fs::path kModels = fs::path(SEMLOC_SHARED_DIR) / "models";

DetectorOptions fastestDet() {
  DetectorOptions o;
  o.model = kModels / "fastestdet_coco_352.onnx";
  o.card = fs::path(SEMLOC_SOURCE_DIR) / "models" / "fastestdet_coco_352.json";
  return o;
}

cv::Mat image640() {
  cv::Mat img = cv::imread((kModels / "fastestdet_sample.jpg").string(), cv::IMREAD_COLOR);
  cv::resize(img, img, {640, 480});
  return img;
}

void BM_FastestDetOneCore(benchmark::State& state) {
  if (!fs::exists(fastestDet().model)) return state.SkipWithError("FastestDet not found");
  cv::setNumThreads(1);
  Detector d(fastestDet());
  const cv::Mat img = image640();
  size_t boxes = 0;
  for (auto _ : state) boxes += d.detect(img).size();
  state.counters["boxes"] = static_cast<double>(boxes) / state.iterations();
}
BENCHMARK(BM_FastestDetOneCore)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The ISS detector semloc trains (models/iss_detector_416x288.onnx) on a 640x480 image.
void BM_IssDetectorOneCore(benchmark::State& state) {
  DetectorOptions o;
  o.model = fs::path(SEMLOC_SOURCE_DIR) / "models" / "iss_detector_416x288.onnx";
  if (!fs::exists(o.model)) return state.SkipWithError("ISS detector not found");
  cv::setNumThreads(1);
  Detector d(o);
  const cv::Mat img = image640();
  size_t boxes = 0;
  for (auto _ : state) boxes += d.detect(img).size();
  state.counters["boxes"] = static_cast<double>(boxes) / state.iterations();
}
BENCHMARK(BM_IssDetectorOneCore)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// detectImages over 16 640x480 images (written once to a temporary folder): images per second.
void BM_DetectImagesThreads(benchmark::State& state) {
  if (!fs::exists(fastestDet().model)) return state.SkipWithError("FastestDet not found");
  cv::setNumThreads(1);
  const fs::path dir = fs::temp_directory_path() / "semloc_bench_detect";
  fs::create_directories(dir);
  const cv::Mat img = image640();
  std::vector<DetectImage> images;
  for (int i = 0; i < 16; ++i) {
    const fs::path p = dir / (std::to_string(i) + ".png");
    if (!fs::exists(p)) cv::imwrite(p.string(), img);
    images.push_back({p.filename().string(), p});
  }
  DetectorOptions o = fastestDet();
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(detectImages(o, images));
  state.counters["images_per_s"] =
      benchmark::Counter(16.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DetectImagesThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Labels of 2000 keypoints per image from `classes` classes (ids spread over 0..classes-1), one
// to three per keypoint, and 5000 candidate matches.
struct LabelWorld {
  std::vector<LabelSet> l0, l1;
  std::vector<uint64_t> m0, m1;  // the same as 64-bit masks (ids folded mod 64: timing only)
  std::vector<cv::DMatch> matches;
  explicit LabelWorld(int classes) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> cls(0, classes - 1), kp(0, 1999), many(1, 3);
    for (auto* l : {&l0, &l1}) {
      auto& m = l == &l0 ? m0 : m1;
      for (int i = 0; i < 2000; ++i) {
        LabelSet s;
        uint64_t w = 0;
        for (int k = many(rng); k > 0; --k) {
          const int c = cls(rng);
          s.set(c);
          w |= uint64_t{1} << (c % 64);
        }
        l->push_back(s);
        m.push_back(w);
      }
    }
    for (int i = 0; i < 5000; ++i) matches.push_back({kp(rng), kp(rng), 1.f});
  }
};

void BM_FilterClassConsistent(benchmark::State& state) {
  const LabelWorld w(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(filterClassConsistent(w.matches, w.l0, w.l1));
}
BENCHMARK(BM_FilterClassConsistent)->Arg(8)->Arg(80)->Unit(benchmark::kMicrosecond);

// The same filter on plain 64-bit masks: the code LabelSet replaced (8 classes only).
void BM_FilterClassConsistentMask64(benchmark::State& state) {
  const LabelWorld w(8);
  for (auto _ : state) {
    std::vector<cv::DMatch> out;
    for (const auto& m : w.matches)
      if ((w.m0.at(m.queryIdx) & w.m1.at(m.trainIdx)) != 0) out.push_back(m);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_FilterClassConsistentMask64)->Unit(benchmark::kMicrosecond);

// Pre-filter matching (matchWithinClasses) of 2000 x 2000 random 64-D float descriptors.
void BM_MatchWithinClasses(benchmark::State& state) {
  const int classes = static_cast<int>(state.range(0));
  const LabelWorld w(classes);
  Features f0, f1;
  for (Features* f : {&f0, &f1}) {
    f->descriptors.create(2000, 64, CV_32F);
    cv::randu(f->descriptors, 0, 1);
    f->norm = cv::NORM_L2;
  }
  f1.descriptors.rowRange(0, 1000) = f0.descriptors.rowRange(0, 1000) * 1.0;
  LabelSet all;
  for (int c = 0; c < classes; ++c) all.set(c);
  MatcherOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(matchWithinClasses(f0, w.l0, f1, w.l1, all, o));
}
BENCHMARK(BM_MatchWithinClasses)->Arg(8)->Arg(80)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
