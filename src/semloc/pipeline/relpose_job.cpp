#include "semloc/pipeline/relpose_job.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "semloc/evaluation/error_stats.h"
#include "semloc/io/calibration.h"
#include "semloc/io/image.h"
#include "semloc/io/pose_lookup.h"
#include "semloc/report/draw_matches.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

// The ground-truth poses of the pairs: exact name or bare file name (of the image and of the
// pose's name), or (for trajectories) the exact timestamp from an image list (gray.txt beside or
// above the images) or from a numeric file stem.
PoseLookup pairPoses(const fs::path& poses, const fs::path& images_dir) {
  PoseLookup lookup(poses, {.index_bare_pose_names = true, .interpolate = false});
  if (!lookup.isTrajectory()) return lookup;
  for (const fs::path& d : {images_dir, images_dir.parent_path()}) {
    std::error_code ec;
    if (fs::exists(d / "gray.txt", ec)) {
      lookup.addImageList(d / "gray.txt");
      break;
    }
  }
  return lookup;
}

// The pairs with a ground truth and of the given kind.
RelposeGroupStats groupStats(const std::vector<RelposePairRecord>& records, bool rotation_only) {
  std::vector<const TwoViewEvaluation*> group;
  for (const auto& r : records)
    if (r.has_groundtruth && r.eval.rotation_only == rotation_only) group.push_back(&r.eval);
  return relposeGroupStats(group);
}

nlohmann::json groupJson(const RelposeGroupStats& g) {
  auto rate = [&](int n) { return g.pairs ? static_cast<double>(n) / g.pairs : 0.0; };
  return {{"pairs", g.pairs},
          {"estimated", g.estimated},
          {"accurate", g.accurate},
          {"estimated_rate", rate(g.estimated)},
          {"accurate_rate", rate(g.accurate)},
          {"mean_rotation_deg", g.mean_rotation_deg},
          {"median_rotation_deg", g.median_rotation_deg},
          {"mean_heading_deg", g.mean_heading_deg},
          {"median_heading_deg", g.median_heading_deg},
          {"mean_correct_ratio", g.mean_correct_ratio}};
}

std::string sanitize(const std::string& name) {
  std::string s = fs::path(name).stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return s;
}

}  // namespace

nlohmann::json RelposeSummary::toJson() const {
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& r : records) {
    nlohmann::json p = {{"image_a", r.image_a},          {"image_b", r.image_b},
                        {"keypoints_a", r.keypoints_a},  {"keypoints_b", r.keypoints_b},
                        {"matches", r.matches},          {"inliers", r.inliers},
                        {"estimated", r.eval.estimated}, {"ms_features", r.ms_features},
                        {"ms_matching", r.ms_matching},  {"ms_pose", r.ms_pose}};
    if (r.has_groundtruth) {
      p["rotation_only"] = r.eval.rotation_only;
      p["rotation_error_deg"] = r.eval.rotation_deg;
      p["heading_error_deg"] = r.eval.heading_deg;
      p["correct"] = r.eval.num_correct;
      p["correct_ratio"] = r.eval.correct_ratio;
      p["accurate"] = r.eval.accurate;
    }
    pairs.push_back(p);
  }
  nlohmann::json j = {
      {"mode", mode},
      {"camera", camera_source},
      {"matches_source", matches_source},
      {"pairs", records.size()},
      {"estimated", estimated},
      {"estimated_rate", records.empty() ? 0.0 : double(estimated) / records.size()},
      {"mean_matches", mean_matches},
      {"mean_inliers", mean_inliers},
      {"has_groundtruth", has_groundtruth},
      {"per_pair", pairs}};
  if (has_groundtruth) {
    j["translation"] = groupJson(translation);
    j["rotation_only"] = groupJson(rotation_only);
  }
  return j;
}

std::string RelposeSummary::toText() const {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3);
  o << "mode: " << mode << "\n";
  o << "camera: " << camera_source << "\n";
  o << "matches: " << matches_source << "\n";
  o << "pairs: " << records.size() << "  estimated: " << estimated << "\n";
  o << "mean matches: " << std::setprecision(1) << mean_matches
    << "  mean inliers: " << mean_inliers << "\n";
  if (records.size() == 1) {
    const auto& r = records[0];
    o << "keypoints: " << r.keypoints_a << " / " << r.keypoints_b << "  matches: " << r.matches
      << "  inliers: " << r.inliers << "\n";
  }
  if (!has_groundtruth) {
    o << "(no ground-truth poses: errors not computed)\n";
    return o.str();
  }
  for (const auto& [name, g] :
       {std::pair<const char*, const RelposeGroupStats&>{"translation pairs", translation},
        {"rotation-only pairs", rotation_only}}) {
    if (g.pairs == 0) continue;
    o << std::setprecision(3);
    o << name << ": " << g.pairs << "\n";
    o << "  rotation error deg   median " << g.median_rotation_deg << "  mean "
      << g.mean_rotation_deg << "\n";
    if (&g == &translation)
      o << "  heading error deg    median " << g.median_heading_deg << "  mean "
        << g.mean_heading_deg << "\n";
    o << "  mean correct ratio   " << g.mean_correct_ratio << "\n";
    o << "  estimated rate       " << double(g.estimated) / g.pairs << "\n";
    o << "  accurate rate        " << double(g.accurate) / g.pairs << "\n";
  }
  return o.str();
}

std::string RelposeSummary::toCsv() const {
  std::ostringstream o;
  o << std::setprecision(9);
  o << "image_a,image_b,keypoints_a,keypoints_b,matches,inliers,estimated,rotation_only,"
       "rotation_error_deg,heading_error_deg,correct,correct_ratio,accurate,ms_features,"
       "ms_matching,ms_pose\n";
  for (const auto& r : records) {
    o << r.image_a << ',' << r.image_b << ',' << r.keypoints_a << ',' << r.keypoints_b << ','
      << r.matches << ',' << r.inliers << ',' << int(r.eval.estimated) << ',';
    if (r.has_groundtruth) {
      o << int(r.eval.rotation_only) << ',';
      if (r.eval.estimated)
        o << r.eval.rotation_deg << ',' << r.eval.heading_deg << ',';
      else
        o << "nan,nan,";
      o << r.eval.num_correct << ',' << r.eval.correct_ratio << ',' << int(r.eval.accurate);
    } else {
      o << ",,,,,";
    }
    o << ',' << r.ms_features << ',' << r.ms_matching << ',' << r.ms_pose << '\n';
  }
  return o.str();
}

namespace {

// The job's classes and detections: a detections file, a folder of YOLO label files, or none
// (baseline only).
struct JobDetections {
  ClassSet classes = ClassSet::defaultIss();
  DetectionSet detections;
  bool yolo = false;
};

JobDetections loadJobDetections(const RelposeJob& job) {
  JobDetections d;
  if (job.classes) d.classes = loadClassSet(*job.classes);
  d.detections.classes = d.classes;
  std::error_code ec;
  d.yolo = job.detections && fs::is_directory(*job.detections, ec);
  if (job.detections && !d.yolo) {
    d.detections = loadDetections(*job.detections, job.classes ? &d.classes : nullptr);
    d.classes = d.detections.classes;
  } else if (!d.yolo && job.options.mode != TwoViewMode::kBaseline) {
    throw InputError("relpose: mode '" + twoViewModeName(job.options.mode) +
                     "' needs detections (--detections FILE)");
  }
  return d;
}

// Loads the pairs' images with their camera (resolved once, from the first image) and
// detections, keeping the last few (images are often shared between pairs).
class PairImages {
 public:
  PairImages(const RelposeJob& job, const JobDetections& detections, RelposeSummary& summary)
      : job_(job), det_(detections), summary_(summary) {}

  const TwoViewImage& load(const std::string& name) {
    if (auto it = cache_.find(name); it != cache_.end()) return it->second;
    TwoViewImage img;
    img.gray = loadGray(job_.images_dir / name);
    if (!camera_) camera_ = jobCamera(img.gray.size());
    if (img.gray.cols != camera_->width || img.gray.rows != camera_->height)
      throw InputError((job_.images_dir / name).string() + ": image size differs from the camera");
    img.camera = *camera_;
    img.detections = detectionsOf(name, img.gray.size());
    if (cache_.size() > 64) cache_.clear();
    return cache_.emplace(name, std::move(img)).first->second;
  }

 private:
  // The job's camera file, else one found beside the images, else a pinhole assumed from the
  // size (summary.camera_source says which).
  Camera jobCamera(cv::Size size) {
    if (auto cam = resolveCamera(job_.camera, job_.images_dir, size)) {
      summary_.camera_source =
          job_.camera ? job_.camera->string() : findCalibration(job_.images_dir)->string();
      return *cam;
    }
    const Camera cam = assumedCamera(size);
    std::ostringstream s;
    s << "assumed pinhole fx=fy=" << std::setprecision(5) << cam.fx
      << " (nav_cam focal scaled to the width; pass --camera for real errors)";
    summary_.camera_source = s.str();
    return cam;
  }

  std::vector<Detection> detectionsOf(const std::string& name, cv::Size size) const {
    if (det_.yolo) {
      // A folder of YOLO label files, <stem>.txt per image; no file means no objects.
      const fs::path labels = *job_.detections / (fs::path(name).stem().string() + ".txt");
      std::error_code ec;
      if (!fs::exists(labels, ec)) return {};
      return clipDetections(readYoloLabels(labels, size, det_.classes), size, name);
    }
    if (!job_.detections) return {};
    if (!det_.detections.contains(name))
      throw InputError(job_.detections->string() + ": no entry for image '" + name + "'");
    return clipDetections(det_.detections.find(name), size, name);
  }

  const RelposeJob& job_;
  const JobDetections& det_;
  RelposeSummary& summary_;
  std::map<std::string, TwoViewImage> cache_;
  std::optional<Camera> camera_;
};

RelposePairRecord pairRecord(const std::string& name_a, const std::string& name_b,
                             const TwoViewResult& res) {
  RelposePairRecord rec;
  rec.image_a = name_a;
  rec.image_b = name_b;
  rec.keypoints_a = static_cast<int>(res.features0.size());
  rec.keypoints_b = static_cast<int>(res.features1.size());
  rec.matches = static_cast<int>(res.matches.size());
  rec.inliers = res.pose.num_inliers;
  rec.eval.estimated = res.pose.success;
  rec.ms_features = res.ms_features;
  rec.ms_matching = res.ms_matching;
  rec.ms_pose = res.ms_pose;
  return rec;
}

void drawPair(const RelposeJob& job, const TwoViewImage& a, const TwoViewImage& b,
              const std::string& name_a, const std::string& name_b, const TwoViewResult& res,
              const ClassSet& classes) {
  const cv::Mat canvas =
      drawMatches(a.gray, res.features0.keypoints, a.detections, b.gray, res.features1.keypoints,
                  b.detections, res.matches, res.pose.inliers, classes);
  writeImageAtomic(job.out_dir / "draw" / (sanitize(name_a) + "__" + sanitize(name_b) + ".png"),
                   canvas);
}

// Means over the pairs, and (with ground truth) the statistics of translation and
// rotation-only pairs.
void summarizeRecords(RelposeSummary& summary) {
  std::vector<double> m, inl;
  for (const auto& r : summary.records) {
    m.push_back(r.matches);
    inl.push_back(r.inliers);
    summary.estimated += r.eval.estimated;
  }
  summary.mean_matches = ErrorStats::of(m).mean;
  summary.mean_inliers = ErrorStats::of(inl).mean;
  if (summary.has_groundtruth) {
    summary.translation = groupStats(summary.records, false);
    summary.rotation_only = groupStats(summary.records, true);
  }
}

}  // namespace

RelposeSummary runRelposeJob(const RelposeJob& job,
                             const std::function<void(size_t, size_t)>& progress) {
  job.options.Check();
  if (job.hloc && job.options.mode == TwoViewMode::kPre)
    throw OptionError(
        "relpose: mode 'pre' extracts semloc's own features inside the boxes; "
        "hloc's matches run in baseline or post");
  if (job.pairs.empty()) throw InputError("relpose: no pairs given");
  std::error_code ec;
  if (!fs::is_directory(job.images_dir, ec))
    throw InputError(job.images_dir.string() + ": no such image folder");
  const JobDetections det = loadJobDetections(job);
  std::optional<PoseLookup> poses;
  if (job.poses) poses.emplace(pairPoses(*job.poses, job.images_dir));

  std::optional<HlocPairSource> hloc;
  if (job.hloc) hloc.emplace(*job.hloc);

  RelposeSummary summary;
  summary.mode = twoViewModeName(job.options.mode);
  summary.matches_source =
      job.hloc ? "hloc " + job.hloc->features.string() + " " + job.hloc->matches.string()
               : "semloc " + job.options.extractor.name;
  PairImages images(job, det, summary);
  size_t done = 0;
  for (const auto& [name_a, name_b] : job.pairs) {
    const TwoViewImage a = images.load(name_a);
    const TwoViewImage& b = images.load(name_b);
    const TwoViewResult res =
        hloc ? runTwoViewExternal(a, b, hloc->pair(name_a, name_b, a.gray.size(), b.gray.size()),
                                  det.classes, job.options)
             : runTwoView(a, b, det.classes, job.options);
    RelposePairRecord rec = pairRecord(name_a, name_b, res);
    if (poses) {
      const auto Ta = poses->find(name_a), Tb = poses->find(name_b);
      if (!Ta || !Tb)
        throw InputError(poses->source() + ": no pose for image '" + (Ta ? name_b : name_a) + "'");
      rec.has_groundtruth = true;
      rec.eval = evaluateTwoView(res, b.camera, relativePose(*Ta, *Tb), job.options);
    }
    if (job.draw) drawPair(job, a, b, name_a, name_b, res, det.classes);
    summary.records.push_back(rec);
    if (progress) progress(++done, job.pairs.size());
  }
  summary.has_groundtruth = poses.has_value();
  summarizeRecords(summary);
  writeFileAtomic(job.out_dir / "pairs.csv", summary.toCsv());
  writeFileAtomic(job.out_dir / "summary.json", summary.toJson().dump(2) + "\n");
  return summary;
}

}  // namespace semloc
