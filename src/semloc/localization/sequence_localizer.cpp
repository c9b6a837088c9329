#include "semloc/localization/sequence_localizer.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <iomanip>
#include <mutex>
#include <sstream>

#include "semloc/geometry/pose.h"
#include "semloc/io/image.h"
#include "semloc/io/trajectory.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/random.h"
#include "semloc/util/statistics.h"
#include "semloc/util/stopwatch.h"

namespace semloc {

Trajectory SequenceLocalization::trajectory() const {
  Trajectory t;
  for (const auto& f : frames)
    if (f.result.success) t.push_back({f.timestamp_ns, f.result.T_world_cam});
  return t;
}

std::string SequenceLocalization::framesCsv(bool timings) const {
  std::ostringstream o;
  o << "timestamp_ns,key,success,keypoints,candidates,matches,inliers,rms_px,match_set,error_m,"
       "error_deg";
  const bool detection = timings && hasDetectionTimes();
  if (timings) o << ",ms_features,ms_retrieval,ms_matching,ms_ransac,ms_refinement,ms_total";
  if (detection) o << ",ms_detection";
  o << "\n";
  for (const auto& f : frames) {
    const auto& r = f.result;
    o << f.timestamp_ns << "," << f.key << "," << (r.success ? 1 : 0) << "," << r.keypoints << ","
      << r.candidates << "," << r.matches << "," << r.inliers << "," << std::fixed
      << std::setprecision(4) << r.rms_px << "," << r.match_set << ",";
    if (f.error_m >= 0)
      o << std::setprecision(5) << f.error_m << "," << f.error_deg;
    else
      o << ",";
    if (timings)
      o << std::setprecision(3) << "," << r.ms.features << "," << r.ms.retrieval << ","
        << r.ms.matching << "," << r.ms.ransac << "," << r.ms.refinement << "," << r.ms.total;
    if (detection) {
      o << ",";
      if (f.ms_detection >= 0) o << f.ms_detection;
    }
    o << "\n";
    o.unsetf(std::ios::fixed);
  }
  return o.str();
}

bool SequenceLocalization::hasDetectionTimes() const {
  return std::any_of(frames.begin(), frames.end(),
                     [](const FrameLocalization& f) { return f.ms_detection >= 0; });
}

void SequenceLocalization::setDetectionTimes(
    const std::vector<std::pair<std::string, double>>& ms_by_key) {
  for (const auto& [key, ms] : ms_by_key)
    for (auto& f : frames)
      if (f.key == key) f.ms_detection = ms;
}

nlohmann::json LocalizationSummary::toJson() const {
  return {{"frames", frames},
          {"localized", localized},
          {"with_groundtruth", with_groundtruth},
          {"within_bounds", within_bounds},
          {"confidently_wrong", confidently_wrong},
          {"success_rate", success_rate},
          {"median_error_m", median_error_m},
          {"median_error_deg", median_error_deg},
          {"median_total_ms", median_total_ms}};
}

std::string LocalizationSummary::toText() const {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << "frames " << frames << ", localized " << localized
    << ", within 0.3 m / 5 deg " << within_bounds << "/" << with_groundtruth << " ("
    << 100.0 * success_rate << "%), confidently wrong " << confidently_wrong << "\n"
    << std::setprecision(4) << "median error " << median_error_m << " m, " << median_error_deg
    << " deg; median " << std::setprecision(1) << median_total_ms << " ms per frame\n";
  return o.str();
}

LocalizationSummary summarize(const SequenceLocalization& s, double bound_m, double bound_deg) {
  LocalizationSummary out;
  std::vector<double> em, ed, ms;
  for (const auto& f : s.frames) {
    ++out.frames;
    ms.push_back(f.result.ms.total);
    if (f.result.success) ++out.localized;
    if (!f.has_groundtruth) continue;
    ++out.with_groundtruth;
    if (!f.result.success) continue;
    em.push_back(f.error_m);
    ed.push_back(f.error_deg);
    if (f.error_m <= bound_m && f.error_deg <= bound_deg)
      ++out.within_bounds;
    else
      ++out.confidently_wrong;
  }
  out.success_rate = out.with_groundtruth ? double(out.within_bounds) / out.with_groundtruth : 0;
  out.median_error_m = median(em);
  out.median_error_deg = median(ed);
  out.median_total_ms = median(ms);
  return out;
}

SequenceLocalization localizeSequence(const Localizer& localizer, const SequenceData& sequence,
                                      const DetectionSet* detections, int threads,
                                      const LocalizeProgress& progress) {
  require(threads >= 0, "localize: threads must be >= 0 (0 = all cores)");
  const Stopwatch wall;
  SequenceLocalization out;
  const size_t n = sequence.frames.size();
  out.frames.resize(n);
  std::atomic<size_t> done{0};
  std::mutex progress_mutex;
  const uint64_t base_seed = localizer.options().seed;
  auto one = [&](size_t i) {
    const SequenceFrame& sf = sequence.frames[i];
    FrameLocalization& fl = out.frames[i];
    fl.timestamp_ns = sf.timestamp_ns;
    fl.key = sf.key;
    const cv::Mat gray = loadGray(sf.image);
    static const std::vector<Detection> kNone;
    const std::vector<Detection>& dets = detections ? detections->find(sf.key) : kNone;
    fl.result = localizer.localize(gray, dets, mixSeed(base_seed, i));
    if (sf.T_world_cam) {
      fl.has_groundtruth = true;
      if (fl.result.inliers >= 4) {
        const Rigid3& gt = *sf.T_world_cam;
        const Rigid3& est = fl.result.T_world_cam;
        fl.error_m = (gt.translation() - est.translation()).norm();
        fl.error_deg = rotationErrorDeg(gt.linear(), est.linear());
      }
    }
    const size_t d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(d, n);
    }
  };
  if (threads == 1) {
    for (size_t i = 0; i < n; ++i) one(i);
  } else {
    tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
    arena.execute([&] { tbb::parallel_for(size_t{0}, n, [&](size_t i) { one(i); }); });
  }
  out.wall_seconds = wall.seconds();
  return out;
}

void writeLocalization(const std::filesystem::path& out_dir, const SequenceLocalization& s,
                       const nlohmann::json& settings) {
  std::filesystem::create_directories(out_dir);
  writeTrajectory(out_dir / "trajectory.txt", s.trajectory());
  writeFileAtomic(out_dir / "frames.csv", s.framesCsv(true));
  nlohmann::json j = {{"settings", settings}, {"wall_seconds", s.wall_seconds}};
  const LocalizationSummary sum = summarize(s);
  if (sum.with_groundtruth > 0) j["summary"] = sum.toJson();
  writeFileAtomic(out_dir / "summary.json", j.dump(2) + "\n");
}

}  // namespace semloc
