#include "semloc/map/map_builder.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <sstream>

#include "semloc/geometry/epipolar.h"
#include "semloc/io/calibration.h"
#include "semloc/io/image.h"
#include "semloc/io/trajectory.h"
#include "semloc/semantic/labels.h"
#include "semloc/util/error.h"
#include "semloc/util/random.h"

namespace fs = std::filesystem;

namespace semloc {

namespace {

bool isImageFile(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".pgm" || e == ".bmp" || e == ".tif" ||
         e == ".tiff";
}

std::optional<int64_t> stemTimestamp(const fs::path& p) {
  const std::string s = p.stem().string();
  if (s.empty() ||
      !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
    return std::nullopt;
  try {
    return parseTimestamp(s);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

std::optional<Rigid3> interpolate(const Trajectory& traj, int64_t t) {
  auto it = std::lower_bound(traj.begin(), traj.end(), t,
                             [](const StampedPose& p, int64_t v) { return p.timestamp_ns < v; });
  if (it != traj.end() && it->timestamp_ns == t) return it->T_world_cam;
  if (it == traj.begin() || it == traj.end()) return std::nullopt;
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double s = static_cast<double>(t - a.timestamp_ns) /
                   static_cast<double>(b.timestamp_ns - a.timestamp_ns);
  const Eigen::Quaterniond qa(a.T_world_cam.linear()), qb(b.T_world_cam.linear());
  const Eigen::Vector3d p = (1 - s) * a.T_world_cam.translation() + s * b.T_world_cam.translation();
  return makeRigid(qa.slerp(s, qb).normalized(), p);
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b)
      parent[b] = a;
    else
      parent[a] = b;
  }
};

Rigid3 perturb(const Rigid3& T, double sigma_m, double sigma_rad, SplitMix64& rng) {
  const Eigen::Vector3d dt(rng.normal(), rng.normal(), rng.normal());
  const Eigen::Vector3d dr(rng.normal(), rng.normal(), rng.normal());
  Rigid3 out = T;
  out.translation() += sigma_m * dt;
  const Eigen::Vector3d w = sigma_rad * dr;
  if (w.norm() > 0)
    out.linear() = (T.linear() * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix());
  return out;
}

}  // namespace

MapSequence loadMapSequence(const SequenceSource& src) {
  MapSequence seq;
  // Image list.
  fs::path list_file;
  std::vector<std::pair<int64_t, std::string>> listed;  // (timestamp, name)
  fs::path base = src.dir;
  bool from_list = false;
  if (!src.images) {
    list_file = src.dir / "gray.txt";
    if (!fs::exists(list_file))
      throw InputError(src.dir.string() +
                       ": no gray.txt (dataset layout); give the images, poses "
                       "and camera explicitly");
    from_list = true;
  } else if (fs::is_directory(*src.images)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(*src.images))
      if (e.is_regular_file() && isImageFile(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw InputError(src.images->string() + ": no images");
    base = *src.images;
    for (size_t i = 0; i < files.size(); ++i)
      listed.emplace_back(stemTimestamp(files[i]).value_or(static_cast<int64_t>(i)),
                          files[i].filename().string());
  } else {
    list_file = *src.images;
    from_list = true;
  }
  if (from_list) {
    listed = readImageList(list_file);
    base = list_file.parent_path();
    if (listed.empty()) throw InputError(list_file.string() + ": no images listed");
  }
  for (const auto& [t, name] : listed) {
    SequenceImage im;
    im.name = name;
    im.timestamp_ns = t;
    im.path = base / name;
    seq.images.push_back(std::move(im));
  }
  // Poses.
  const fs::path poses = src.poses ? *src.poses : src.dir / "groundtruth.txt";
  if (!fs::exists(poses)) throw InputError(poses.string() + ": pose file not found");
  if (looksLikeTrajectory(poses)) {
    Trajectory traj = readTrajectory(poses);
    std::sort(traj.begin(), traj.end(), [](const StampedPose& a, const StampedPose& b) {
      return a.timestamp_ns < b.timestamp_ns;
    });
    for (auto& im : seq.images) {
      const auto T = interpolate(traj, im.timestamp_ns);
      if (!T)
        throw InputError(poses.string() + ": no pose at or around the time of image '" + im.name +
                         "' (" + std::to_string(im.timestamp_ns) + ")");
      im.T_world_cam = *T;
    }
  } else {
    const auto named = readNamedPoses(poses);
    for (auto& im : seq.images) {
      auto it = named.find(im.name);
      if (it == named.end()) it = named.find(fs::path(im.name).filename().string());
      if (it == named.end())
        throw InputError(poses.string() + ": no pose for image '" + im.name + "'");
      im.T_world_cam = it->second;
    }
  }
  // Camera.
  const cv::Size size = imageSize(seq.images.front().path);
  const auto cam = resolveCamera(src.camera, seq.images.front().path.parent_path(), size);
  if (!cam)
    throw InputError(seq.images.front().path.parent_path().string() +
                     ": no calibration found (give a camera file)");
  seq.camera = cam->width == size.width && cam->height == size.height
                   ? *cam
                   : cam->scaled(size.width, size.height);
  seq.camera_source =
      src.camera ? src.camera->string()
                 : findCalibration(seq.images.front().path.parent_path()).value_or("").string();
  // Detections.
  fs::path det = src.detections ? *src.detections : src.dir / "detections.json";
  if (src.detections || fs::exists(det)) {
    seq.detections = loadDetections(det);
    seq.detections_source = det.string();
  }
  return seq;
}

void MapBuildOptions::Check() const {
  extractor.Check();
  matcher.Check();
  bundle.Check();
  vocabulary.Check();
  require(keyframe_min_baseline_m >= 0 && keyframe_min_rotation_deg >= 0,
          "keyframe thresholds must be >= 0");
  require(temporal_neighbours >= 0 && retrieval_candidates >= 0, "pair counts must be >= 0");
  require(temporal_neighbours + retrieval_candidates > 0,
          "no pairs: temporal neighbours and retrieval candidates both 0");
  require(epipolar_threshold_px > 0, "epipolar threshold must be > 0");
  require(min_track_length >= 2, "minimum track length must be >= 2");
  require(min_triangulation_angle_deg >= 0 && min_triangulation_angle_deg < 90,
          "triangulation angle must be in [0, 90)");
  require(max_reprojection_error_px > 0, "reprojection threshold must be > 0");
  require(keep == "all" || keep == "static", "keep must be all or static");
  require(threads >= 0, "threads must be >= 0 (0 = all cores)");
  require(pose_noise_cm >= 0 && pose_noise_deg >= 0 && std::isfinite(pose_noise_cm) &&
              std::isfinite(pose_noise_deg),
          "pose noise must be finite and >= 0");
}

nlohmann::json MapBuildOptions::toJson() const {
  return {
      {"extractor", extractor.toJson()},
      {"matcher", {{"ratio", matcher.ratio}, {"mutual", matcher.mutual}, {"seed", matcher.seed}}},
      {"keyframe_min_baseline_m", keyframe_min_baseline_m},
      {"keyframe_min_rotation_deg", keyframe_min_rotation_deg},
      {"temporal_neighbours", temporal_neighbours},
      {"retrieval_candidates", retrieval_candidates},
      {"epipolar_threshold_px", epipolar_threshold_px},
      {"min_track_length", min_track_length},
      {"min_triangulation_angle_deg", min_triangulation_angle_deg},
      {"max_reprojection_error_px", max_reprojection_error_px},
      {"bundle",
       {{"refine_poses", bundle.refine_poses},
        {"loss", bundle.loss},
        {"loss_scale_px", bundle.loss_scale_px},
        {"max_iterations", bundle.max_iterations}}},
      {"vocabulary",
       {{"branching", vocabulary.branching},
        {"depth", vocabulary.depth},
        {"seed", vocabulary.seed}}},
      {"keep", keep},
      {"pose_noise_cm", pose_noise_cm},
      {"pose_noise_deg", pose_noise_deg},
      {"seed", seed}};
}

nlohmann::json MapBuildStats::toJson() const {
  nlohmann::json t = nlohmann::json::array();
  for (const auto& s : timings) t.push_back({{"stage", s.stage}, {"seconds", s.seconds}});
  return {{"images", images},
          {"keyframes", keyframes},
          {"pairs", pairs},
          {"temporal_pairs", temporal_pairs},
          {"retrieval_pairs", retrieval_pairs},
          {"keypoints", keypoints},
          {"matches", matches},
          {"verified_matches", verified_matches},
          {"tracks", tracks},
          {"tracks_inconsistent", tracks_inconsistent},
          {"tracks_short", tracks_short},
          {"rejected_angle", rejected_angle},
          {"rejected_reprojection", rejected_reprojection},
          {"rejected_cheirality", rejected_cheirality},
          {"landmarks_all", landmarks_all},
          {"landmarks", landmarks},
          {"observations", observations},
          {"median_reprojection_px_before_ba", median_reprojection_px_before_ba},
          {"median_reprojection_px", median_reprojection_px},
          {"median_triangulation_angle_deg", median_triangulation_angle_deg},
          {"bundle",
           {{"initial_rms_px", bundle.initial_rms_px},
            {"final_rms_px", bundle.final_rms_px},
            {"iterations", bundle.iterations},
            {"solver", bundle.solver}}},
          {"timings", t},
          {"total_seconds", total_seconds}};
}

std::string MapBuildStats::toText() const {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3);
  o << "images " << images << ", keyframes " << keyframes << ", keypoints " << keypoints << "\n"
    << "pairs " << pairs << " (" << temporal_pairs << " temporal, " << retrieval_pairs
    << " from retrieval)\n"
    << "matches " << matches << ", verified " << verified_matches << "\n"
    << "tracks " << tracks << " (dropped: " << tracks_inconsistent << " inconsistent, "
    << tracks_short << " short)\n"
    << "rejected: " << rejected_angle << " small angle, " << rejected_reprojection
    << " reprojection, " << rejected_cheirality << " behind a camera\n"
    << "landmarks " << landmarks_all << " triangulated, " << landmarks << " kept, " << observations
    << " observations\n"
    << "median reprojection error " << median_reprojection_px_before_ba << " px before BA, "
    << median_reprojection_px << " px after (rms " << bundle.initial_rms_px << " -> "
    << bundle.final_rms_px << ", " << bundle.iterations << " iterations, " << bundle.solver << ")\n"
    << "median triangulation angle " << median_triangulation_angle_deg << " deg\n"
    << "timings:\n";
  for (const auto& t : timings)
    o << "  " << std::left << std::setw(14) << t.stage << t.seconds << " s\n";
  o << "  " << std::left << std::setw(14) << "total" << total_seconds << " s\n";
  return o.str();
}

MapBuildResult buildMap(const MapSequence& seq, const MapBuildOptions& options,
                        const VocabularyTree* given_vocabulary, const BuildProgress& progress) {
  options.Check();
  if (seq.images.empty()) throw InputError("mapping sequence has no images");
  if (options.keep == "static" && !seq.detections)
    throw InputError("--keep static needs detections, and the sequence has none");
  const auto t_total = std::chrono::steady_clock::now();
  MapBuildResult result;
  MapBuildStats& st = result.stats;
  SparseMap& map = result.map;
  std::mutex report_mutex;
  auto report = [&](const std::string& stage, size_t done, size_t total) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(report_mutex);
    progress(stage, done, total);
  };
  // One more item of a parallel stage done: counts and reports under one lock (so the reported
  // counts increase).
  auto advance = [&](const std::string& stage, size_t* done, size_t total) {
    std::lock_guard<std::mutex> lock(report_mutex);
    ++*done;
    if (progress) progress(stage, *done, total);
  };
  // Runs body(i) for i in [0, n) on the worker threads; every body writes only its own slot.
  tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
  auto parallel = [&](size_t n, auto&& body) {
    arena.execute([&] { tbb::parallel_for(size_t{0}, n, [&](size_t i) { body(i); }); });
  };
  auto timed = [&](const std::string& stage, auto&& fn) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    st.timings.push_back({stage, seconds(t0)});
  };
  st.images = static_cast<int>(seq.images.size());
  const Camera& camera = seq.camera;
  const double focal = camera.meanFocal();

  // 1. Poses (optionally perturbed) and keyframes.
  std::vector<int> keyframes;
  std::vector<Rigid3> poses;  // T_world_cam per keyframe
  timed("keyframes", [&] {
    SplitMix64 rng(options.seed ^ 0x5eed0001ull);
    std::vector<Rigid3> all;
    for (const auto& im : seq.images)
      all.push_back(options.pose_noise_cm > 0 || options.pose_noise_deg > 0
                        ? perturb(im.T_world_cam, options.pose_noise_cm / 100.0,
                                  options.pose_noise_deg * M_PI / 180.0, rng)
                        : im.T_world_cam);
    for (size_t i = 0; i < all.size(); ++i) {
      const double min_b = options.keyframe_min_baseline_m,
                   min_r = options.keyframe_min_rotation_deg;
      if (!keyframes.empty() && (min_b > 0 || min_r > 0)) {
        // A threshold of 0 is unused; a frame is a keyframe once it passes any used one.
        const Rigid3& last = all[keyframes.back()];
        const double baseline = (all[i].translation() - last.translation()).norm();
        const double rot = rotationErrorDeg(all[i].linear(), last.linear());
        if (!((min_b > 0 && baseline >= min_b) || (min_r > 0 && rot >= min_r))) continue;
      }
      keyframes.push_back(static_cast<int>(i));
    }
    for (int k : keyframes) poses.push_back(all[k]);
  });
  const size_t nk = keyframes.size();
  st.keyframes = static_cast<int>(nk);

  // 2. Features and labels.
  map.camera = camera;
  map.extractor = options.extractor;
  map.classes = seq.detections ? seq.detections->classes : ClassSet::defaultIss();
  map.frames.resize(nk);
  std::vector<std::vector<Eigen::Vector2d>> normalized(nk);
  timed("features", [&] {
    const auto extractor = createExtractor(options.extractor);  // stateless: shared by threads
    size_t done = 0;
    std::vector<size_t> counts(nk, 0);
    std::vector<int> norms(nk, cv::NORM_L2);
    parallel(nk, [&](size_t k) {
      const auto& im = seq.images[keyframes[k]];
      const cv::Mat gray = loadGray(im.path);
      if (gray.cols != camera.width || gray.rows != camera.height)
        throw InputError(im.path.string() + ": image size differs from the camera's");
      // --keep static is the paper's map: features detected only inside static-class boxes
      // (masking before detection, so a dynamic threshold spends its budget there).
      std::vector<Detection> boxes;
      if (seq.detections)
        boxes = clipDetections(seq.detections->find(im.name), gray.size(), im.name);
      const cv::Mat mask = options.keep == "static"
                               ? maskFromDetections(boxes, gray.size(), map.classes.staticMask())
                               : cv::Mat();
      Features f = extractor->extract(gray, mask);
      MapFrame& fr = map.frames[k];
      fr.name = im.name;
      fr.timestamp_ns = im.timestamp_ns;
      fr.T_world_cam = poses[k];
      fr.keypoints = std::move(f.keypoints);
      fr.descriptors = f.descriptors;
      norms[k] = f.norm;
      if (seq.detections) {
        fr.labels = labelKeypoints(fr.keypoints, boxes);
      } else {
        fr.labels.assign(fr.keypoints.size(), 0);
      }
      fr.landmark.assign(fr.keypoints.size(), -1);
      normalized[k].reserve(fr.size());
      for (const auto& kp : fr.keypoints)
        normalized[k].push_back(camera.pixelToNormalized({kp.pt.x, kp.pt.y}));
      counts[k] = fr.size();
      advance("features", &done, nk);
    });
    for (size_t k = 0; k < nk; ++k) st.keypoints += counts[k];
    if (nk > 0) map.descriptor_norm = norms[0];
  });
  const bool binary = map.binaryDescriptors();

  // 3. Vocabulary and database.
  timed("vocabulary", [&] {
    if (given_vocabulary) {
      if ((given_vocabulary->type() == DescriptorType::kBinary) != binary)
        throw InputError("the vocabulary's descriptor type does not match the extractor's");
      map.vocabulary = *given_vocabulary;
    } else {
      std::vector<cv::Mat> d;
      for (const auto& f : map.frames) d.push_back(f.descriptors);
      VocabularyOptions vo = options.vocabulary;
      map.vocabulary =
          VocabularyTree::train(d, binary ? DescriptorType::kBinary : DescriptorType::kFloat, vo);
    }
    map.rebuildDatabase();
  });

  // 4. Pairs.
  std::set<std::pair<int, int>> pairs;
  timed("pairs", [&] {
    for (size_t a = 0; a < nk; ++a)
      for (size_t b = a + 1; b <= a + static_cast<size_t>(options.temporal_neighbours) && b < nk;
           ++b)
        pairs.insert({static_cast<int>(a), static_cast<int>(b)});
    st.temporal_pairs = static_cast<int>(pairs.size());
    if (options.retrieval_candidates > 0) {
      for (size_t a = 0; a < nk; ++a) {
        for (const auto& r :
             map.database.query(map.database.vectors()[a], options.retrieval_candidates + 1)) {
          if (r.frame == static_cast<int>(a)) continue;
          pairs.insert({std::min<int>(a, r.frame), std::max<int>(a, r.frame)});
        }
      }
    }
    st.pairs = static_cast<int>(pairs.size());
    st.retrieval_pairs = st.pairs - st.temporal_pairs;
  });

  // 5. Matching and verification against the known poses.
  std::vector<size_t> offset(nk + 1, 0);
  for (size_t k = 0; k < nk; ++k) offset[k + 1] = offset[k] + map.frames[k].size();
  UnionFind uf(offset[nk]);
  timed("matching", [&] {
    const double f2 = focal * focal;
    const double thr = 2.0 * options.epipolar_threshold_px * options.epipolar_threshold_px / f2;
    const std::vector<std::pair<int, int>> pair_list(pairs.begin(), pairs.end());
    // One matcher index per frame, built once (the index matchDescriptors would build for that
    // frame as the train side: the matches are those of matchDescriptors), pairs in parallel.
    // With SURF, the Laplacian signs restrict candidates to pairs of the same sign.
    std::vector<int> needed(nk, options.matcher.mutual ? 1 : 0);
    for (const auto& [a, b] : pair_list) needed[b] = 1;
    std::vector<std::vector<int8_t>> signs(nk);
    std::vector<std::unique_ptr<FrameMatcher>> index(nk);
    parallel(nk, [&](size_t k) {
      signs[k] = laplacianSigns(map.frames[k].keypoints, options.extractor.name);
      if (needed[k] && map.frames[k].size() >= 2)
        index[k] = std::make_unique<FrameMatcher>(map.frames[k].descriptors, map.descriptor_norm,
                                                  options.matcher, signs[k]);
    });
    std::vector<std::vector<cv::DMatch>> verified(pair_list.size());
    std::vector<size_t> raw(pair_list.size(), 0);
    size_t done = 0;
    parallel(pair_list.size(), [&](size_t p) {
      const auto [a, b] = pair_list[p];
      const auto& fa = map.frames[a];
      if (fa.size() >= 2 && index[b]) {
        const auto matches = index[b]->match(fa.descriptors, signs[a], index[a].get());
        raw[p] = matches.size();
        const Rigid3 T_b_a = relativePose(poses[a], poses[b]);
        const Eigen::Matrix3d E = essentialFromPose(T_b_a.linear(), T_b_a.translation());
        for (const auto& m : matches)
          if (symmetricEpipolarSq(E, normalized[a][m.queryIdx], normalized[b][m.trainIdx]) <= thr)
            verified[p].push_back(m);
      }
      advance("matching", &done, pair_list.size());
    });
    for (size_t p = 0; p < pair_list.size(); ++p) {
      const auto [a, b] = pair_list[p];
      st.matches += raw[p];
      st.verified_matches += verified[p].size();
      for (const auto& m : verified[p])
        uf.unite(static_cast<uint32_t>(offset[a] + m.queryIdx),
                 static_cast<uint32_t>(offset[b] + m.trainIdx));
    }
  });

  // 6. Tracks.
  std::vector<std::vector<Observation>> tracks;
  timed("tracks", [&] {
    std::map<uint32_t, size_t> root_track;
    std::vector<std::vector<Observation>> all;
    for (size_t k = 0; k < nk; ++k) {
      for (size_t i = 0; i < map.frames[k].size(); ++i) {
        const uint32_t id = static_cast<uint32_t>(offset[k] + i);
        const uint32_t r = uf.find(id);
        auto [it, inserted] = root_track.emplace(r, all.size());
        if (inserted) all.emplace_back();
        all[it->second].push_back({static_cast<int>(k), static_cast<int>(i)});
      }
    }
    for (auto& t : all) {
      if (t.size() < 2) continue;  // unmatched keypoint
      ++st.tracks;
      bool dup = false;
      for (size_t i = 1; i < t.size(); ++i) dup |= t[i].frame == t[i - 1].frame;  // sorted by frame
      if (dup) {
        ++st.tracks_inconsistent;
        continue;
      }
      if (t.size() < static_cast<size_t>(options.min_track_length)) {
        ++st.tracks_short;
        continue;
      }
      tracks.push_back(std::move(t));
    }
  });

  // 7. Triangulation (linear, then nonlinear), with angle and reprojection checks.
  std::vector<Rigid3> T_cam_world(nk);
  std::vector<Eigen::Vector3d> centres(nk);
  for (size_t k = 0; k < nk; ++k) {
    T_cam_world[k] = poses[k].inverse();
    centres[k] = poses[k].translation();
  }
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<Observation>> point_obs;
  std::vector<double> angles;
  const double max_err = options.max_reprojection_error_px / focal;
  auto triangulateTrack = [&](std::vector<Observation> obs, Eigen::Vector3d& X) -> int {
    // Returns 0 on success, 1 angle, 2 reprojection, 3 cheirality. Drops the worst
    // observation while the reprojection test fails and two or more remain.
    while (obs.size() >= 2) {
      std::vector<Rigid3> Ts;
      std::vector<Eigen::Vector2d> xs;
      std::vector<Eigen::Vector3d> cs;
      for (const auto& o : obs) {
        Ts.push_back(T_cam_world[o.frame]);
        xs.push_back(normalized[o.frame][o.keypoint]);
        cs.push_back(centres[o.frame]);
      }
      const auto X0 = triangulateLinear(Ts, xs);
      if (!X0) return 3;
      X = refinePoint(Ts, xs, *X0);
      if (maxTriangulationAngleDeg(cs, X) < options.min_triangulation_angle_deg) return 1;
      size_t worst = 0;
      double worst_e = -1;
      for (size_t i = 0; i < obs.size(); ++i) {
        const double e = reprojectionError(Ts[i], xs[i], X);
        if (e > worst_e) {
          worst_e = e;
          worst = i;
        }
      }
      if (worst_e <= max_err) {
        point_obs.push_back(obs);
        return 0;
      }
      if (!std::isfinite(worst_e) && obs.size() == 2) return 3;
      obs.erase(obs.begin() + static_cast<long>(worst));
    }
    return 2;
  };
  timed("triangulation", [&] {
    for (size_t t = 0; t < tracks.size(); ++t) {
      Eigen::Vector3d X;
      const int r = triangulateTrack(tracks[t], X);
      if (r == 1) ++st.rejected_angle;
      if (r == 2) ++st.rejected_reprojection;
      if (r == 3) ++st.rejected_cheirality;
      if (r == 0) points.push_back(X);
      if ((t + 1) % 256 == 0 || t + 1 == tracks.size())
        report("triangulation", t + 1, tracks.size());
    }
  });

  // 8. Bundle adjustment.
  timed("bundle", [&] {
    std::vector<BundleObservation> bo;
    std::vector<double> errs;
    for (size_t p = 0; p < points.size(); ++p)
      for (const auto& o : point_obs[p]) {
        bo.push_back({o.frame, static_cast<int>(p), normalized[o.frame][o.keypoint]});
        errs.push_back(focal * reprojectionError(T_cam_world[o.frame],
                                                 normalized[o.frame][o.keypoint], points[p]));
      }
    st.median_reprojection_px_before_ba = median(errs);
    st.bundle = bundleAdjust(T_cam_world, points, bo, focal, options.bundle);
    if (options.bundle.refine_poses)
      for (size_t k = 0; k < nk; ++k) map.frames[k].T_world_cam = T_cam_world[k].inverse();
  });

  // 9. Landmarks: post-BA check, semantics (majority vote) and links.
  timed("landmarks", [&] {
    std::vector<double> errs;
    for (size_t k = 0; k < nk; ++k) centres[k] = T_cam_world[k].inverse().translation();
    for (size_t p = 0; p < points.size(); ++p) {
      Landmark l;
      l.position = points[p];
      double sum = 0;
      std::vector<double> e;
      std::vector<Eigen::Vector3d> cs;
      for (const auto& o : point_obs[p]) {
        const double err = focal * reprojectionError(T_cam_world[o.frame],
                                                     normalized[o.frame][o.keypoint], points[p]);
        if (!(err <= options.max_reprojection_error_px)) continue;
        l.observations.push_back(o);
        e.push_back(err);
        cs.push_back(centres[o.frame]);
        sum += err;
      }
      if (l.observations.size() < 2 ||
          maxTriangulationAngleDeg(cs, l.position) < options.min_triangulation_angle_deg) {
        ++st.rejected_reprojection;
        continue;
      }
      angles.push_back(maxTriangulationAngleDeg(cs, l.position));
      errs.insert(errs.end(), e.begin(), e.end());
      l.reprojection_error = static_cast<float>(sum / l.observations.size());
      // Votes: every class of every observation's label set; unlabelled observations vote none.
      std::map<int, int> votes;
      for (const auto& o : l.observations) {
        const LabelSet s = map.frames[o.frame].labels[o.keypoint];
        if (s == 0) ++votes[-1];
        for (int c = 0; c <= kMaxClassId; ++c)
          if (hasLabel(s, c)) ++votes[c];
      }
      int best = -1, best_n = -1;
      for (const auto& [c, n] : votes)  // ascending class id: a labelled class wins ties over none
        if (n > best_n || (n == best_n && best == -1)) {
          best = c;
          best_n = n;
        }
      l.class_id = best;
      l.vote_share = static_cast<float>(best_n) / static_cast<float>(l.observations.size());
      const int id = static_cast<int>(map.landmarks.size());
      for (const auto& o : l.observations) map.frames[o.frame].landmark[o.keypoint] = id;
      map.landmarks.push_back(std::move(l));
    }
    st.median_reprojection_px = median(errs);
    st.median_triangulation_angle_deg = median(angles);
    st.landmarks_all = map.landmarks.size();
  });

  // 10. Semantic pruning.
  if (options.keep == "static") {
    timed("prune", [&] { map = pruneMap(map, map.classes.staticMask(), "static"); });
  }
  st.landmarks = map.landmarks.size();
  st.observations = map.numObservations();
  st.total_seconds = seconds(t_total);
  map.build = {{"options", options.toJson()},
               {"camera_source", seq.camera_source},
               {"detections_source", seq.detections_source},
               {"stats", st.toJson()}};
  // Timings are not part of the map so that the same inputs give the same file.
  map.build["stats"].erase("timings");
  map.build["stats"].erase("total_seconds");
  map.validate("built map");
  return result;
}

}  // namespace semloc
