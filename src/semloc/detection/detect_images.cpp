#include "semloc/detection/detect_images.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/image_codec.h"
#include "semloc/util/stopwatch.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

bool isImageFile(const fs::path& p) {
  static const std::set<std::string> kExt = {".png", ".jpg",  ".jpeg", ".bmp",
                                             ".tif", ".tiff", ".pgm",  ".ppm"};
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return kExt.count(e) > 0;
}

void addFolder(const fs::path& dir, const std::string& prefix, std::vector<DetectImage>& out) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && isImageFile(e.path()))
      out.push_back({prefix + e.path().filename().string(), e.path()});
}

std::vector<DetectImage> readList(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read the image list");
  std::vector<DetectImage> out;
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    const auto e = line.find_last_not_of(" \t\r");
    const std::string key = line.substr(b, e - b + 1);
    const fs::path p = fs::path(key).is_absolute() ? fs::path(key) : file.parent_path() / key;
    out.push_back({key, p});
  }
  return out;
}

}  // namespace

std::vector<DetectImage> listDetectImages(const fs::path& input) {
  std::vector<DetectImage> out;
  if (fs::is_directory(input)) {
    if (fs::is_directory(input / "gray")) {
      addFolder(input / "gray", "gray/", out);
      if (fs::is_directory(input / "gray_raw")) addFolder(input / "gray_raw", "gray_raw/", out);
    } else {
      addFolder(input, "", out);
    }
    std::sort(out.begin(), out.end(),
              [](const DetectImage& a, const DetectImage& b) { return a.key < b.key; });
  } else if (fs::is_regular_file(input)) {
    out = readList(input);
  } else {
    throw InputError(input.string() + ": no such folder or image list");
  }
  if (out.empty()) throw InputError(input.string() + ": no images");
  return out;
}

cv::Mat readDetectImage(const fs::path& path) {
  const cv::Mat m = decodeImage(readFile(path), DecodeColor::kAny);
  if (m.empty())
    throw InputError(path.string() + ": not a readable image (corrupt, or neither PNG nor JPEG)");
  return m;
}

double DetectRun::medianMs() const {
  if (ms.empty()) return 0;
  std::vector<double> v = ms;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

DetectionSet toClassSet(const DetectionSet& detections, const ClassSet& to) {
  DetectionSet out;
  out.classes = to;
  out.meta = detections.meta;
  for (const auto& [key, dets] : detections.images) {
    auto& list = out.images[key];
    for (const Detection& d : dets) {
      const SemanticClass* from = detections.classes.findById(d.class_id);
      const SemanticClass* c = from ? to.findByName(from->name) : nullptr;
      if (!c) continue;
      Detection m = d;
      m.class_id = c->id;
      list.push_back(m);
    }
  }
  return out;
}

DetectRun detectImages(const DetectorOptions& options, const std::vector<DetectImage>& images,
                       const DetectProgress& progress) {
  const Stopwatch wall;
  options.Check();
  const int workers = std::max(1, std::min<int>(options.threads, static_cast<int>(images.size())));
  std::vector<Detector> detectors;
  detectors.emplace_back(options);
  for (int w = 1; w < workers; ++w) detectors.emplace_back(options);
  std::vector<std::vector<Detection>> found(images.size());
  DetectRun run;
  run.ms.assign(images.size(), 0);
  std::atomic<size_t> next{0};
  std::mutex mu;
  size_t done = 0;
  std::exception_ptr error;
  auto work = [&](Detector& d) {
    for (size_t i; (i = next.fetch_add(1)) < images.size();) {
      try {
        const Stopwatch timer;
        found[i] = d.detect(readDetectImage(images[i].path));
        run.ms[i] = timer.ms();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next = images.size();
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (progress) progress(done, images.size());
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.emplace_back(work, std::ref(detectors[w]));
  work(detectors[0]);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);

  const Detector& d0 = detectors[0];
  DetectionSet& set = run.detections;
  set.classes = d0.card().classes;
  set.meta = {{"detector", d0.card().name},
              {"decoder", decoderFamilyName(d0.card().decoder)},
              {"model", d0.options().model.filename().string()},
              {"card", d0.card().source.filename().string()},
              {"score", d0.minScore()},
              {"nms", options.nms},
              {"class_agnostic_nms", options.class_agnostic}};
  for (size_t i = 0; i < images.size(); ++i) set.images[images[i].key] = std::move(found[i]);
  run.wall_seconds = wall.ms() / 1000.0;
  return run;
}

}  // namespace semloc
