#include "semloc/synth/generator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iomanip>
#include <map>
#include <mutex>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "semloc/features/extractor.h"
#include "semloc/io/completion.h"
#include "semloc/io/trajectory.h"
#include "semloc/semantic/labels.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/image_codec.h"
#include "semloc/util/stopwatch.h"
#include "semloc/version.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

constexpr int64_t kYearNs = 31557600LL * 1000000000LL;
constexpr int64_t kMapStartNs = 1500000000LL * 1000000000LL;

std::string num(double v, int prec = 6) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

void writePng(const fs::path& path, const cv::Mat& img) {
  writeFileAtomic(path, encodePng(img, 1));
}

std::vector<Detection> labelled(const std::vector<GtBox>& gt) {
  std::vector<Detection> out;
  for (const GtBox& g : gt) {
    if (g.class_id < 0) continue;
    Detection d;
    d.class_id = g.class_id;
    d.score = 1.0f;
    d.box = g.box;
    out.push_back(d);
  }
  return out;
}

// Per-frame bookkeeping kept for the dataset files and the statistics.
struct FrameRecord {
  int64_t timestamp_ns = 0;
  Rigid3 pose = Rigid3::Identity();
  std::vector<Detection> gt_gray, gt_raw, det_gray, det_raw;
  std::vector<int> visible;
  bool sampled = false;
  int kp = 0, kp_wall = 0, kp_static = 0, kp_changed = 0, kp_rack = 0, wall_px = 0, px = 0;
  double static_area = 0;                            // share of the gray/ image in static boxes
  std::map<std::string, std::pair<int, int>> kinds;  // kind -> (features, pixels)
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Share of an image of `size` inside the union of the static-class boxes of `boxes`.
double staticAreaShare(const std::vector<Detection>& boxes, cv::Size size,
                       const LabelSet& static_mask) {
  cv::Mat m(size, CV_8U, cv::Scalar(0));
  for (const Detection& d : boxes) {
    if (!static_mask.has(d.class_id)) continue;
    const cv::Rect r(
        cv::Point(static_cast<int>(std::lround(d.box.x)), static_cast<int>(std::lround(d.box.y))),
        cv::Point(static_cast<int>(std::lround(d.box.x + d.box.width)),
                  static_cast<int>(std::lround(d.box.y + d.box.height))));
    m(r & cv::Rect(0, 0, size.width, size.height)).setTo(255);
  }
  return static_cast<double>(cv::countNonZero(m)) / static_cast<double>(m.total());
}

// Changed-pixel ground truth: 128 on changed rack-front regions, 255 on other changed objects.
cv::Mat changedMask(const cv::Mat& ids, const std::set<int>& rack, const std::set<int>& changed) {
  cv::Mat m(ids.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < ids.rows; ++y) {
    const uint16_t* in = ids.ptr<uint16_t>(y);
    uint8_t* o = m.ptr<uint8_t>(y);
    for (int x = 0; x < ids.cols; ++x) {
      if (!in[x]) continue;
      if (rack.count(in[x]))
        o[x] = 128;
      else if (changed.count(in[x]))
        o[x] = 255;
    }
  }
  return m;
}

}  // namespace

std::string RealismStats::toText() const {
  std::ostringstream s;
  s << "realism statistics (SIFT on " << frames << " sampled gray/ frames):\n"
    << "  features per frame                  " << num(features_per_frame, 1) << "\n"
    << "  features per megapixel              " << num(features_per_mpix, 0);
  if (real_features_per_mpix > 0)
    s << "  (real ISS images: " << num(real_features_per_mpix, 0) << ")";
  s << "\n"
    << "  on walls / on objects, per megapx   " << num(wall_features_per_mpix, 0) << " / "
    << num(object_features_per_mpix, 0) << "\n"
    << "  share on module walls               " << num(100 * wall_share, 1) << " %\n"
    << "  share inside static-class boxes     " << num(100 * static_box_share, 1)
    << " %  (target 15-45 %)\n";
  if (heavy_frames > 0)
    s << "  share on changed objects (heavy)    " << num(100 * changed_share_heavy, 1)
      << " %  over " << heavy_frames << " frames (target >= 15 %)\n";
  s << "  static-box area, median (lowest seq) " << num(100 * static_area_share, 1) << " % ("
    << num(100 * static_area_share_min_sequence, 1) << " % " << static_area_min_sequence
    << ")  (target 15-35 %, no sequence below 8 %)\n";
  if (!query_level.empty())
    s << "  " << query_level << " frames, median share on changed rack fronts / objects  "
      << num(100 * changed_rack_share, 1) << " % / " << num(100 * changed_object_share, 1)
      << " %  (target heavy >= 35 %, light 10-25 %); on unchanged rack fronts "
      << num(100 * unchanged_rack_share, 1) << " %\n";
  if (!kind_features_per_mpix.empty()) {
    s << "  features per megapixel by kind     ";
    for (const auto& [k, v] : kind_features_per_mpix) s << " " << k << " " << num(v, 0);
    s << "\n";
  }
  for (const auto& [k, l] : look_alike)
    s << "  look-alikeness " << std::left << std::setw(9) << k << std::right
      << "           same instance " << num(100 * l.same, 1) << " %, other instance "
      << num(100 * l.different, 1) << " %  (" << l.instances << " instances)\n";
  if (!moved_object_sequence.empty())
    s << "  moved object vs map: homography     " << moved_object_inliers << " inliers ("
      << moved_object_name << " in " << moved_object_sequence << ")\n";
  return s.str();
}

nlohmann::json RealismStats::toJson() const {
  nlohmann::json la = nlohmann::json::object();
  for (const auto& [k, l] : look_alike) la[k] = l.toJson();
  return {{"frames", frames},
          {"features_per_frame", features_per_frame},
          {"features_per_mpix", features_per_mpix},
          {"real_features_per_mpix", real_features_per_mpix},
          {"wall_features_per_mpix", wall_features_per_mpix},
          {"object_features_per_mpix", object_features_per_mpix},
          {"wall_share", wall_share},
          {"static_box_share", static_box_share},
          {"changed_share_heavy", changed_share_heavy},
          {"heavy_frames", heavy_frames},
          {"moved_object_inliers", moved_object_inliers},
          {"moved_object_sequence", moved_object_sequence},
          {"moved_object_name", moved_object_name},
          {"static_area_share", static_area_share},
          {"static_area_share_min_sequence", static_area_share_min_sequence},
          {"static_area_min_sequence", static_area_min_sequence},
          {"query_level", query_level},
          {"changed_rack_share", changed_rack_share},
          {"changed_object_share", changed_object_share},
          {"unchanged_rack_share", unchanged_rack_share},
          {"kind_features_per_mpix", kind_features_per_mpix},
          {"look_alike", la}};
}

std::string SynthSummary::toText() const {
  std::ostringstream s;
  s << "synth: wrote " << sequences << " sequences, " << frames << " frames to " << out_dir.string()
    << " in " << num(total_seconds, 1) << " s (rendering and writing " << num(render_seconds, 1)
    << " s, " << num(frames / std::max(1e-9, render_seconds), 1) << " frames/s)\n";
  if (stats.frames > 0) s << stats.toText();
  return s.str();
}

SynthGenerator::SynthGenerator(const SynthOptions& options) : opt_(options) {
  opt_.Check();
  gt_options.Check();
  detector.Check();
  textures_ = std::make_unique<TextureFactory>(resolveSynthTextureDir(opt_.texture_dir));
  world_ = std::make_unique<SynthWorld>(buildSynthWorld(opt_.seed, *textures_));
  raw_cam_ = Camera::astrobeeNavCam();
  if (opt_.width != raw_cam_.width) raw_cam_ = raw_cam_.scaled(opt_.width, opt_.height);
  gray_cam_ = rectifiedCamera(raw_cam_);
  paths_.push_back(mapSurveyPath(*world_, opt_.map_frames, opt_.seed));
  sessions_.push_back(makeMapSession(*world_, opt_.seed));
  const auto& names = synthSequenceNames();
  for (const std::string& name : opt_.sequences) {
    const uint64_t idx =
        static_cast<uint64_t>(std::find(names.begin(), names.end(), name) - names.begin());
    paths_.push_back(querySequencePath(*world_, name, opt_.frames, opt_.seed));
    sessions_.push_back(makeQuerySession(*world_, *textures_, paths_.back(), opt_.changes,
                                         mixSeed(opt_.seed, 0x5E55, idx)));
  }
  renderer_ = std::make_unique<Renderer>(*world_, raw_cam_);
  rectifier_ = std::make_unique<Rectifier>(raw_cam_, gray_cam_);
}

SynthGenerator::~SynthGenerator() = default;

int64_t SynthGenerator::timestamp(size_t session, int frame) const {
  const int64_t dt = static_cast<int64_t>(std::llround(1e9 / opt_.rate_hz));
  int64_t t0 = kMapStartNs;
  if (session > 0)
    t0 += sessions_[session].year * kYearNs + static_cast<int64_t>(session) * 3600LL * 1000000000LL;
  return t0 + frame * dt;
}

SynthFrame SynthGenerator::renderWith(const SceneState& state, const Lighting& lighting,
                                      const Rigid3& pose, uint64_t noise_seed) const {
  SynthFrame f;
  f.T_world_cam = pose;
  RenderOutput r = renderer_->render(state, pose, lighting);
  f.ids_raw = r.ids;
  f.visible = r.visible;
  cv::Mat radiance = r.radiance;
  f.raw = applySensorNoise(radiance, opt_.noise_sigma, noise_seed);
  f.gray = rectifier_->rectifyImage(f.raw);
  f.ids_gray = rectifier_->rectifyIds(f.ids_raw);
  f.gt_raw = groundTruthBoxes(f.ids_raw, state, r.visible, r.unoccluded, gt_options);
  f.gt_gray = groundTruthBoxes(f.ids_gray, state, r.visible, r.unoccluded, gt_options);
  return f;
}

SynthFrame SynthGenerator::renderFrame(size_t si, int frame) const {
  const Session& s = sessions_.at(si);
  const SequencePath& p = paths_.at(si);
  const uint64_t noise_seed = mixSeed(opt_.seed, 0x401CE, si, static_cast<uint64_t>(frame));
  const Rigid3 pose = p.pose(frame);
  SynthFrame f;
  if (opt_.motion_blur_samples <= 1) {
    f = renderWith(s.state, s.lighting, pose, noise_seed);
  } else {
    // Average the radiance over sub-poses inside the exposure (ending at the frame time).
    const int n = opt_.motion_blur_samples;
    const double span = opt_.exposure_s * opt_.rate_hz;  // in frames
    cv::Mat acc;
    RenderOutput last;
    for (int k = 0; k < n; ++k) {
      const double fr = frame - span * (n - 1 - k) / (n - 1);
      last = renderer_->render(s.state, p.pose(fr), s.lighting);
      if (acc.empty())
        acc = last.radiance.clone();
      else
        acc += last.radiance;
    }
    acc /= n;
    f.T_world_cam = pose;
    f.ids_raw = last.ids;
    f.visible = last.visible;
    f.raw = applySensorNoise(acc, opt_.noise_sigma, noise_seed);
    f.gray = rectifier_->rectifyImage(f.raw);
    f.ids_gray = rectifier_->rectifyIds(f.ids_raw);
    f.gt_raw = groundTruthBoxes(f.ids_raw, s.state, last.visible, last.unoccluded, gt_options);
    f.gt_gray = groundTruthBoxes(f.ids_gray, s.state, last.visible, last.unoccluded, gt_options);
  }
  f.timestamp_ns = timestamp(si, frame);
  return f;
}

nlohmann::json SynthGenerator::sceneJson() const {
  nlohmann::json j = world_->toJson();
  j["generator"] = {
      {"name", "semloc synth"}, {"version", kSynthGeneratorVersion}, {"semloc_version", kVersion}};
  j["settings"] = opt_.toJson();
  j["textures"]["real_image_files"] = textures_->realImageNames();
  j["cameras"] = {{"raw", cameraToJson(raw_cam_)}, {"gray", cameraToJson(gray_cam_)}};
  j["ground_truth_boxes"] = {{"min_visible_fraction", gt_options.min_visible_fraction},
                             {"min_area_fraction", gt_options.min_area_fraction}};
  j["detector_noise"] = detector.toJson();
  nlohmann::json seqs = nlohmann::json::array();
  for (size_t i = 0; i < sessions_.size(); ++i) {
    const Session& s = sessions_[i];
    seqs.push_back({{"name", s.name},
                    {"year", s.year},
                    {"changes", changeLevelName(s.level)},
                    {"frames", paths_[i].frames},
                    {"first_timestamp_ns", timestamp(i, 0)},
                    {"focus_wall", world_->walls[paths_[i].focus_wall].name},
                    {"focus_uv", {paths_[i].focus_uv.x(), paths_[i].focus_uv.y()}},
                    {"changed_objects", s.changes.size()}});
  }
  j["sequences"] = seqs;
  return j;
}

SynthSummary SynthGenerator::write(const fs::path& out,
                                   const std::function<void(size_t, size_t)>& progress) const {
  const Stopwatch timer;
  fs::create_directories(out);
  clearCompletion(out);
  struct Job {
    size_t session;
    int frame;
  };
  std::vector<Job> jobs;
  std::vector<std::vector<FrameRecord>> records(sessions_.size());
  for (size_t s = 0; s < sessions_.size(); ++s) {
    records[s].resize(paths_[s].frames);
    const int n = paths_[s].frames;
    const int k = opt_.stats_frames;
    for (int f = 0; f < n; ++f) jobs.push_back({s, f});
    for (int i = 0; i < std::min(k, n); ++i) {
      const int f = k >= n ? i : static_cast<int>((i + 0.5) * n / k);
      records[s][f].sampled = true;
    }
  }
  std::unique_ptr<FeatureExtractor> sift;
  if (opt_.stats_frames > 0) {
    ExtractorOptions eo;
    eo.name = "sift";
    sift = createExtractor(eo);
  }
  const ClassSet& classes = world_->classes;
  const LabelSet static_mask = classes.staticMask();
  std::vector<std::set<int>> changed(sessions_.size()), rack(sessions_.size());
  std::vector<std::map<int, std::string>> kind_of(sessions_.size());
  for (size_t s = 0; s < sessions_.size(); ++s) {
    changed[s] = sessions_[s].changedIds();
    rack[s] = sessions_[s].rackChangeIds();
    for (const SceneObject& o : sessions_[s].state.objects) kind_of[s][o.id] = o.kind;
  }

  std::atomic<size_t> next{0};
  std::mutex mu;
  size_t done = 0;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const size_t j = next.fetch_add(1);
      if (j >= jobs.size()) return;
      try {
        const Job job = jobs[j];
        const SynthFrame f = renderFrame(job.session, job.frame);
        const fs::path dir = out / sessions_[job.session].name;
        const std::string name = std::to_string(f.timestamp_ns) + ".png";
        writePng(dir / "gray" / name, f.gray);
        writePng(dir / "gray_raw" / name, f.raw);
        if (opt_.changed_masks) {
          writePng(dir / "changed" / name,
                   changedMask(f.ids_gray, rack[job.session], changed[job.session]));
          writePng(dir / "changed_raw" / name,
                   changedMask(f.ids_raw, rack[job.session], changed[job.session]));
        }
        FrameRecord& r = records[job.session][job.frame];
        r.timestamp_ns = f.timestamp_ns;
        r.pose = f.T_world_cam;
        r.visible = f.visible;
        r.gt_gray = labelled(f.gt_gray);
        r.gt_raw = labelled(f.gt_raw);
        const uint64_t det_seed =
            mixSeed(opt_.seed, 0xDE7EC7, job.session, static_cast<uint64_t>(job.frame));
        r.det_gray = noisyDetections(f.gt_gray, f.gray.size(), classes, detector, det_seed);
        r.det_raw = noisyDetections(f.gt_raw, f.raw.size(), classes, detector, det_seed);
        r.static_area = staticAreaShare(r.gt_gray, f.gray.size(), static_mask);
        if (r.sampled && sift) {
          const auto& kinds = kind_of[job.session];
          auto kindAt = [&](int id) {
            if (id == 0) return std::string("wall");
            const auto it = kinds.find(id);
            return it == kinds.end() ? std::string("wall") : it->second;
          };
          auto rack_overlay = [&](int id) {
            const auto it = kinds.find(id);
            return it != kinds.end() && it->second == "rack_change";
          };
          for (int y = 0; y < f.ids_gray.rows; ++y) {
            const uint16_t* row = f.ids_gray.ptr<uint16_t>(y);
            int x = 0;
            while (x < f.ids_gray.cols) {  // runs of one id
              int e = x;
              while (e < f.ids_gray.cols && row[e] == row[x]) ++e;
              r.kinds[kindAt(row[x])].second += e - x;
              x = e;
            }
          }
          const Features feats = sift->extract(f.gray);
          r.kp = static_cast<int>(feats.size());
          r.px = static_cast<int>(f.ids_gray.total());
          r.wall_px = r.kinds["wall"].second + r.kinds["rack_change"].second;
          for (const cv::KeyPoint& k : feats.keypoints) {
            const int x = std::clamp(static_cast<int>(std::lround(k.pt.x)), 0, f.gray.cols - 1);
            const int y = std::clamp(static_cast<int>(std::lround(k.pt.y)), 0, f.gray.rows - 1);
            const int id = f.ids_gray.at<uint16_t>(y, x);
            if (id == 0 || rack_overlay(id)) ++r.kp_wall;  // rack fronts, changed or not
            if (labelsAt(k.pt, r.gt_gray, static_mask).any()) ++r.kp_static;
            if (rack[job.session].count(id))
              ++r.kp_rack;
            else if (changed[job.session].count(id))
              ++r.kp_changed;
            ++r.kinds[kindAt(id)].first;
          }
        }
        std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (progress) progress(done, jobs.size());
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next = jobs.size();
        return;
      }
    }
  };
  const int nthreads = opt_.threads > 0
                           ? opt_.threads
                           : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < nthreads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  const double render_seconds = timer.seconds();

  // Per-sequence files.
  for (size_t s = 0; s < sessions_.size(); ++s) {
    const fs::path dir = out / sessions_[s].name;
    std::string list;
    Trajectory traj;
    DetectionSet gt, det;
    gt.meta = {{"kind", "ground truth"},
               {"generator", "semloc synth"},
               {"generator_version", kSynthGeneratorVersion},
               {"min_visible_fraction", gt_options.min_visible_fraction},
               {"min_area_fraction", gt_options.min_area_fraction}};
    det.meta = {{"kind", "simulated detector"},
                {"generator", "semloc synth"},
                {"generator_version", kSynthGeneratorVersion},
                {"seed", opt_.seed},
                {"rates", detector.toJson()}};
    for (const FrameRecord& r : records[s]) {
      const std::string name = std::to_string(r.timestamp_ns) + ".png";
      list += std::to_string(r.timestamp_ns) + " gray/" + name + "\n";
      traj.push_back({r.timestamp_ns, r.pose});
      gt.images["gray/" + name] = r.gt_gray;
      gt.images["gray_raw/" + name] = r.gt_raw;
      det.images["gray/" + name] = r.det_gray;
      det.images["gray_raw/" + name] = r.det_raw;
    }
    writeFileAtomic(dir / "gray.txt", list);
    writeTrajectory(dir / "groundtruth.txt", traj);
    writeFileAtomic(dir / "distorted_calib.txt", num(raw_cam_.fx) + " " + num(raw_cam_.fy) + " " +
                                                     num(raw_cam_.cx) + " " + num(raw_cam_.cy) +
                                                     " " + num(raw_cam_.w) + "\n");
    writeFileAtomic(dir / "undistorted_calib.txt", num(gray_cam_.fx) + " " + num(gray_cam_.fy) +
                                                       " " + num(gray_cam_.cx) + " " +
                                                       num(gray_cam_.cy) + "\n");
    saveDetections(dir / "detections_gt.json", gt);
    saveDetections(dir / "detections.json", det);
    writeFileAtomic(dir / "changes.json", sessions_[s].changesJson().dump(2) + "\n");
  }
  writeFileAtomic(out / "scene.json", sceneJson().dump(2) + "\n");

  // Realism statistics.
  SynthSummary summary;
  summary.out_dir = out;
  summary.sequences = static_cast<int>(sessions_.size());
  summary.frames = static_cast<int>(jobs.size());
  RealismStats& st = summary.stats;
  {
    std::vector<double> all;
    st.static_area_share_min_sequence = 1;
    for (size_t s = 1; s < sessions_.size(); ++s) {
      std::vector<double> seq;
      for (const FrameRecord& r : records[s]) seq.push_back(r.static_area);
      all.insert(all.end(), seq.begin(), seq.end());
      const double m = median(seq);
      if (m < st.static_area_share_min_sequence) {
        st.static_area_share_min_sequence = m;
        st.static_area_min_sequence = sessions_[s].name;
      }
    }
    st.static_area_share = median(all);
    if (sessions_.size() < 2) st.static_area_share_min_sequence = 0;
  }
  if (sift) {
    long kp = 0, wall = 0, stat = 0;
    double wall_px = 0, obj_px = 0;
    double changed_sum = 0;
    std::vector<double> rack_shares, object_shares, unchanged_shares;
    std::map<std::string, double> kind_kp, kind_px;
    for (size_t s = 0; s < sessions_.size(); ++s)
      for (const FrameRecord& r : records[s]) {
        if (!r.sampled) continue;
        ++st.frames;
        kp += r.kp;
        wall += r.kp_wall;
        stat += r.kp_static;
        wall_px += r.wall_px;
        obj_px += r.px - r.wall_px;
        if (s > 0 && sessions_[s].level == ChangeLevel::kHeavy && r.kp > 0) {
          changed_sum += static_cast<double>(r.kp_changed + r.kp_rack) / r.kp;
          ++st.heavy_frames;
        }
        if (s > 0 && sessions_[s].level != ChangeLevel::kNone && r.kp > 0) {
          rack_shares.push_back(static_cast<double>(r.kp_rack) / r.kp);
          object_shares.push_back(static_cast<double>(r.kp_changed) / r.kp);
          const auto year0 = r.kinds.find("wall");  // rack fronts as in year 0
          unchanged_shares.push_back(
              year0 == r.kinds.end() ? 0.0 : static_cast<double>(year0->second.first) / r.kp);
        }
        for (const auto& [k, v] : r.kinds) {
          kind_kp[k] += v.first;
          kind_px[k] += v.second;
        }
      }
    st.query_level = sessions_.size() > 1 && sessions_[1].level != ChangeLevel::kNone
                         ? changeLevelName(sessions_[1].level)
                         : "";
    st.changed_rack_share = median(rack_shares);
    st.changed_object_share = median(object_shares);
    st.unchanged_rack_share = median(unchanged_shares);
    for (const auto& [k, px] : kind_px)
      if (px > 20000) st.kind_features_per_mpix[k] = kind_kp[k] / (px * 1e-6);
    st.look_alike = lookAlikeness(*world_, world_->year0, *sift);
    st.features_per_frame = st.frames ? static_cast<double>(kp) / st.frames : 0;
    st.features_per_mpix = st.features_per_frame / (gray_cam_.width * gray_cam_.height * 1e-6);
    {
      long real_kp = 0;
      double real_px = 0;
      for (const cv::Mat& img : textures_->realImages()) {
        real_kp += static_cast<long>(sift->extract(img).size());
        real_px += static_cast<double>(img.total());
      }
      st.real_features_per_mpix = real_px > 0 ? real_kp / (real_px * 1e-6) : 0;
    }
    st.wall_share = kp ? static_cast<double>(wall) / kp : 0;
    st.wall_features_per_mpix = wall_px > 0 ? wall / (wall_px * 1e-6) : 0;
    st.object_features_per_mpix = obj_px > 0 ? (kp - wall) / (obj_px * 1e-6) : 0;
    st.static_box_share = kp ? static_cast<double>(stat) / kp : 0;
    st.changed_share_heavy = st.heavy_frames ? changed_sum / st.heavy_frames : 0;
    // A moved object seen by the map at its old place: match the query frame that sees it best
    // against the map frame that saw it best, keep matches on the object, fit a homography.
    cv::BFMatcher matcher(cv::NORM_L2);
    std::map<int, std::pair<SynthFrame, Features>> map_cache;
    for (size_t s = 1; s < sessions_.size(); ++s) {
      if (sessions_[s].level != ChangeLevel::kHeavy) continue;
      int tried = 0;
      for (const ObjectChange& c : sessions_[s].changes) {
        // The first moves of a session are the objects moved into its view.
        if (c.change != "moved" || c.class_id < 0 || tried >= 2) continue;
        ++tried;
        auto best = [&](size_t sess) {
          int bf = -1, bv = 0;
          for (size_t f = 0; f < records[sess].size(); ++f) {
            const auto& v = records[sess][f].visible;
            if (c.id < static_cast<int>(v.size()) && v[c.id] > bv)
              bv = v[c.id], bf = static_cast<int>(f);
          }
          return bf;
        };
        const int qf = best(s), mf = best(0);
        if (qf < 0 || mf < 0) continue;
        const SynthFrame q = renderFrame(s, qf);
        const Features fq = sift->extract(q.gray);
        if (!map_cache.count(mf)) {
          SynthFrame m = renderFrame(0, mf);
          Features feats = sift->extract(m.gray);
          map_cache.emplace(mf, std::make_pair(std::move(m), std::move(feats)));
        }
        const Features& fm = map_cache.at(mf).second;
        if (fq.size() < 8 || fm.size() < 8) continue;
        std::vector<std::vector<cv::DMatch>> knn;
        matcher.knnMatch(fq.descriptors, fm.descriptors, knn, 2);
        std::vector<cv::Point2f> pq, pm;
        for (const auto& k : knn) {
          if (k.size() < 2 || k[0].distance > 0.8f * k[1].distance) continue;
          const cv::Point2f a = fq.keypoints[k[0].queryIdx].pt;
          const int x = std::clamp(static_cast<int>(std::lround(a.x)), 0, q.gray.cols - 1);
          const int y = std::clamp(static_cast<int>(std::lround(a.y)), 0, q.gray.rows - 1);
          if (q.ids_gray.at<uint16_t>(y, x) != c.id) continue;
          pq.push_back(a);
          pm.push_back(fm.keypoints[k[0].trainIdx].pt);
        }
        if (pq.size() < 8) continue;
        cv::Mat inl;
        const cv::Mat H = cv::findHomography(pq, pm, cv::RANSAC, 3.0, inl, 2000, 0.995);
        if (H.empty()) continue;
        const int n = cv::countNonZero(inl);
        if (n > st.moved_object_inliers) {
          st.moved_object_inliers = n;
          st.moved_object_sequence = sessions_[s].name;
          st.moved_object_name = c.name;
        }
      }
    }
    writeFileAtomic(out / "realism.json", st.toJson().dump(2) + "\n");
  }
  summary.render_seconds = render_seconds;
  summary.total_seconds = timer.seconds();
  nlohmann::json settings = opt_.toJson();
  settings.erase("threads");  // the files do not depend on it
  markComplete(out, {{"written_by", "semloc synth"}, {"settings", settings}});
  return summary;
}

SynthSummary generateSynthDataset(const SynthOptions& options, const fs::path& out_dir,
                                  const std::function<void(size_t, size_t)>& progress) {
  return SynthGenerator(options).write(out_dir, progress);
}

}  // namespace semloc
