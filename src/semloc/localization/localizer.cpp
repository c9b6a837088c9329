#include "semloc/localization/localizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>
#include <unordered_set>

#include "semloc/estimators/relative_pose.h"
#include "semloc/semantic/labels.h"
#include "semloc/util/error.h"

namespace semloc {

namespace {

const std::vector<std::string> kModeNames = {"baseline", "semantic", "semantic-fallback",
                                             "exclude-movable"};

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The map features of one frame that a query may match: rows of keypoints with a landmark
// (optionally only landmarks of some classes), their descriptors and a search index built once.
struct FrameIndex {
  std::vector<int> keypoints;  // map keypoint index per row
  cv::Mat descriptors;         // CV_32F (float maps) or CV_8U (binary)
  std::unique_ptr<cv::flann::Index> index;
  bool binary = false;

  void build(const SparseMap& map, const MapFrame& f, bool static_only, uint64_t static_mask,
             const MatcherOptions& mo) {
    binary = map.binaryDescriptors();
    for (int k = 0; k < static_cast<int>(f.size()); ++k) {
      const int l = f.landmark[k];
      if (l < 0) continue;
      const int c = map.landmarks[l].class_id;
      if (static_only && (c < 0 || !((static_mask >> c) & 1u))) continue;
      keypoints.push_back(k);
    }
    if (keypoints.empty()) return;
    cv::Mat d(static_cast<int>(keypoints.size()), f.descriptors.cols, f.descriptors.type());
    for (size_t i = 0; i < keypoints.size(); ++i)
      f.descriptors.row(keypoints[i]).copyTo(d.row(static_cast<int>(i)));
    if (binary) {
      descriptors = d;
      return;
    }
    d.convertTo(descriptors, CV_32F);
    index = buildFloatIndex(descriptors, mo);
  }

  // Ratio-test matches of query rows against this frame: (query row, index row).
  std::vector<std::pair<int, int>> match(const cv::Mat& query, const MatcherOptions& mo) const {
    std::vector<std::pair<int, int>> out;
    if (query.rows == 0 || descriptors.rows < 2) return out;
    if (binary) {
      cv::BFMatcher bf(cv::NORM_HAMMING);
      std::vector<std::vector<cv::DMatch>> knn;
      bf.knnMatch(query, descriptors, knn, 2);
      for (int i = 0; i < query.rows; ++i)
        if (knn[i].size() == 2 && knn[i][0].distance < mo.ratio * knn[i][1].distance)
          out.emplace_back(i, knn[i][0].trainIdx);
      return out;
    }
    cv::Mat idx(query.rows, 2, CV_32S), dist(query.rows, 2, CV_32F);
    index->knnSearch(query, idx, dist, 2, cv::flann::SearchParams(mo.flann_checks));
    for (int i = 0; i < query.rows; ++i) {
      const int j0 = idx.at<int>(i, 0), j1 = idx.at<int>(i, 1);
      if (j0 < 0 || j1 < 0 || j0 >= descriptors.rows) continue;
      const double d0 = std::sqrt(std::max(0.f, dist.at<float>(i, 0)));
      const double d1 = std::sqrt(std::max(0.f, dist.at<float>(i, 1)));
      if (d0 < mo.ratio * d1) out.emplace_back(i, j0);
    }
    return out;
  }
};

// A 2D-3D correspondence: query keypoint, landmark, and the map keypoint it came through.
struct Corr {
  int query = -1, landmark = -1, frame = -1, map_keypoint = -1;
};

struct CandidateMatches {
  int frame = -1;
  int order = 0;  // retrieval rank
  std::vector<Corr> corrs;
};

bool binaryNorm(int norm) { return norm == cv::NORM_HAMMING || norm == cv::NORM_HAMMING2; }

cv::Mat rowsOf(const cv::Mat& d, const std::vector<int>& rows, bool to_float) {
  cv::Mat s(static_cast<int>(rows.size()), d.cols, d.type());
  for (size_t i = 0; i < rows.size(); ++i) d.row(rows[i]).copyTo(s.row(static_cast<int>(i)));
  if (!to_float || s.type() == CV_32F) return s;
  cv::Mat f;
  s.convertTo(f, CV_32F);
  return f;
}

}  // namespace

std::string localizationModeName(LocalizationMode mode) {
  return kModeNames.at(static_cast<size_t>(mode));
}

LocalizationMode localizationModeFromName(const std::string& name) {
  for (size_t i = 0; i < kModeNames.size(); ++i)
    if (kModeNames[i] == name) return static_cast<LocalizationMode>(i);
  throw OptionError("unknown localization mode '" + name +
                    "' (baseline | semantic | semantic-fallback | exclude-movable)");
}

const std::vector<std::string>& localizationModeNames() { return kModeNames; }

void LocalizerOptions::Check() const {
  require(candidates >= 1, "localizer: candidates must be >= 1");
  matcher.Check();
  require(early_break_landmarks >= 0, "localizer: early_break_landmarks must be >= 0 (0 = off)");
  require(neighbourhood_m >= 0 && neighbourhood_deg >= 0,
          "localizer: neighbourhood_m and neighbourhood_deg must be >= 0");
  require(essential_px > 0, "localizer: essential_px must be > 0");
  require(essential_min_inliers >= 5, "localizer: essential_min_inliers must be >= 5");
  ransac.Check();
  require(min_inliers >= 4, "localizer: min_inliers must be >= 4 (P3P needs four points)");
  require(fallback_inliers >= min_inliers, "localizer: fallback_inliers must be >= min_inliers");
  require(fallback_agreement >= 0 && fallback_agreement <= 1,
          "localizer: fallback_agreement must be in [0, 1] (0 = off)");
}

nlohmann::json LocalizerOptions::toJson() const {
  return {{"mode", localizationModeName(mode)},
          {"candidates", candidates},
          {"ratio", matcher.ratio},
          {"flann_trees", matcher.flann_trees},
          {"flann_checks", matcher.flann_checks},
          {"early_break_landmarks", early_break_landmarks},
          {"neighbourhood_m", neighbourhood_m},
          {"neighbourhood_deg", neighbourhood_deg},
          {"essential_check", essential_check},
          {"essential_px", essential_px},
          {"ransac_inlier_px", ransac.inlier_px},
          {"ransac_max_iterations", ransac.max_iterations},
          {"ransac_confidence", ransac.confidence},
          {"refine", ransac.refine},
          {"cauchy_px", ransac.cauchy_px},
          {"min_inliers", min_inliers},
          {"fallback_inliers", fallback_inliers},
          {"fallback_agreement", fallback_agreement},
          {"seed", seed}};
}

struct Localizer::Impl {
  std::unique_ptr<FeatureExtractor> extractor;
  std::vector<FrameIndex> all;     // landmarks of every class (baseline, exclude, fallback)
  std::vector<FrameIndex> statik;  // landmarks of static classes (semantic, fallback)
  uint64_t static_mask = 0, movable_mask = 0;
};

Localizer::Localizer(const SparseMap& map, const LocalizerOptions& options)
    : map_(map), options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
  requireMapExtractor(map_, map_.extractor, options_.force_extractor);
  require(!map_.vocabulary.empty(), "localizer: the map has no vocabulary (retrieval needs one)");
  impl_->extractor = createExtractor(map_.extractor);
  impl_->static_mask = map_.classes.staticMask();
  impl_->movable_mask = map_.classes.movableMask();
  const LocalizationMode m = options_.mode;
  const bool need_all = m != LocalizationMode::kSemantic;
  const bool need_static =
      m == LocalizationMode::kSemantic || m == LocalizationMode::kSemanticFallback;
  if (need_all) impl_->all.resize(map_.frames.size());
  if (need_static) impl_->statik.resize(map_.frames.size());
  for (size_t f = 0; f < map_.frames.size(); ++f) {
    if (need_all) impl_->all[f].build(map_, map_.frames[f], false, 0, options_.matcher);
    if (need_static)
      impl_->statik[f].build(map_, map_.frames[f], true, impl_->static_mask, options_.matcher);
  }
}

Localizer::~Localizer() = default;

LocalizationResult Localizer::localize(const cv::Mat& gray,
                                       const std::vector<Detection>& detections_in,
                                       uint64_t seed) const {
  const auto t_start = Clock::now();
  LocalizationResult r;
  require(!gray.empty() && gray.type() == CV_8U, "localize: needs an 8-bit grayscale image");
  const Camera& cam = map_.camera;
  if (gray.cols != cam.width || gray.rows != cam.height)
    throw InputError("localize: image is " + std::to_string(gray.cols) + "x" +
                     std::to_string(gray.rows) + " but the map's camera is " +
                     std::to_string(cam.width) + "x" + std::to_string(cam.height));
  const LocalizationMode mode = options_.mode;
  const uint64_t smask = impl_->static_mask, mmask = impl_->movable_mask;
  const bool semantic_first =
      mode == LocalizationMode::kSemantic || mode == LocalizationMode::kSemanticFallback;

  // ---- features inside the mode's mask ----
  auto t0 = Clock::now();
  const std::vector<Detection> detections =
      detections_in.empty() ? detections_in : clipDetections(detections_in, gray.size(), "query");
  cv::Mat mask;
  if (mode == LocalizationMode::kSemantic) {
    mask = maskFromDetections(detections, gray.size(), smask);
  } else if (mode == LocalizationMode::kExcludeMovable) {
    mask = ~maskFromDetections(detections, gray.size(), mmask);
  } else if (mode == LocalizationMode::kSemanticFallback) {
    mask = maskFromDetections(detections, gray.size(), smask) |
           ~maskFromDetections(detections, gray.size(), mmask);
  }
  Features feats;
  if (mask.empty() || cv::countNonZero(mask) > 0) feats = impl_->extractor->extract(gray, mask);
  const std::vector<LabelSet> labels = labelKeypoints(feats.keypoints, detections);
  r.keypoints = static_cast<int>(feats.size());
  if (options_.keep_matches) r.query_keypoints = feats.keypoints;
  // Query rows of the first match set, and of the fallback's additions.
  std::vector<int> primary, extra;
  for (int i = 0; i < static_cast<int>(feats.size()); ++i) {
    const LabelSet l = labels[i];
    switch (mode) {
      case LocalizationMode::kBaseline:
        primary.push_back(i);
        break;
      case LocalizationMode::kExcludeMovable:
        if (!(l & mmask)) primary.push_back(i);
        break;
      case LocalizationMode::kSemantic:
      case LocalizationMode::kSemanticFallback:
        if (l & smask)
          primary.push_back(i);
        else if (l == 0)
          extra.push_back(i);
        break;
    }
  }
  r.ms.features = msSince(t0);
  if (feats.size() == 0 || primary.size() + extra.size() == 0) {
    r.ms.total = msSince(t_start);
    return r;
  }
  require(binaryNorm(feats.norm) == map_.binaryDescriptors(),
          "localize: query descriptors and map descriptors are of different types");

  // ---- retrieval ----
  t0 = Clock::now();
  const cv::Mat primary_desc = rowsOf(feats.descriptors, primary, !feats.binary());
  // Retrieval uses every keypoint the mode's mask let through.
  const std::vector<RetrievalResult> all_cands =
      map_.queryFrames(feats.descriptors, options_.candidates);
  r.ms.retrieval = msSince(t0);

  // ---- 2D-3D matching ----
  t0 = Clock::now();
  const std::vector<FrameIndex>& primary_index = semantic_first ? impl_->statik : impl_->all;
  auto matchCandidate = [&](int frame, int order, const cv::Mat& qdesc,
                            const std::vector<int>& qrows, const FrameIndex& fi, bool class_check) {
    CandidateMatches cm;
    cm.frame = frame;
    cm.order = order;
    const MapFrame& mf = map_.frames[frame];
    for (const auto& [qi, row] : fi.match(qdesc, options_.matcher)) {
      const int q = qrows[qi], k = fi.keypoints[row];
      const int l = mf.landmark[k];
      if (class_check) {
        const int c = map_.landmarks[l].class_id;
        if (c < 0 || !hasLabel(labels[q], c)) continue;
      }
      cm.corrs.push_back({q, l, frame, k});
    }
    if (options_.essential_check && cm.corrs.size() >= 5) {
      std::vector<Eigen::Vector2d> x0, x1;
      for (const Corr& c : cm.corrs) {
        const cv::Point2f& pq = feats.keypoints[c.query].pt;
        const cv::Point2f& pm = mf.keypoints[c.map_keypoint].pt;
        x0.push_back(cam.pixelToNormalized({pm.x, pm.y}));
        x1.push_back(cam.pixelToNormalized({pq.x, pq.y}));
      }
      RelativePoseOptions ro;
      ro.threshold_px = options_.essential_px;
      ro.confidence = 0.999;
      ro.max_iterations = 1000;
      ro.refine_rounds = 0;
      ro.seed = seed;
      const RelativePoseResult rp = estimateRelativePose(x0, x1, cam.meanFocal(), ro);
      if (!rp.success || rp.num_inliers < options_.essential_min_inliers) {
        cm.corrs.clear();
      } else {
        std::vector<Corr> kept;
        for (size_t i = 0; i < cm.corrs.size(); ++i)
          if (rp.inliers[i]) kept.push_back(cm.corrs[i]);
        cm.corrs = std::move(kept);
      }
    }
    return cm;
  };
  std::vector<CandidateMatches> matched;
  std::vector<RetrievalResult> cands;
  for (const RetrievalResult& c : all_cands) {
    if (options_.neighbourhood_m > 0 && !cands.empty()) {
      if (!viewsNear(map_.frames[cands.front().frame].T_world_cam, map_.frames[c.frame].T_world_cam,
                     options_.neighbourhood_m, options_.neighbourhood_deg))
        continue;
    }
    cands.push_back(c);
  }
  {
    std::unordered_set<int> seen;
    for (size_t ci = 0; ci < cands.size(); ++ci) {
      matched.push_back(matchCandidate(cands[ci].frame, static_cast<int>(ci), primary_desc, primary,
                                       primary_index[cands[ci].frame], semantic_first));
      for (const Corr& c : matched.back().corrs) seen.insert(c.landmark);
      if (options_.early_break_landmarks > 0 &&
          static_cast<int>(seen.size()) >= options_.early_break_landmarks)
        break;
    }
  }
  r.candidates = static_cast<int>(matched.size());
  // Candidates ranked by their landmark matches (ties: retrieval order); each landmark and each
  // query keypoint used once, from the best-ranked candidate that has it.
  auto aggregate = [](std::vector<CandidateMatches> cms, std::vector<Corr>& out,
                      std::unordered_set<int>& used_l, std::unordered_set<int>& used_q) {
    std::stable_sort(cms.begin(), cms.end(),
                     [](const CandidateMatches& a, const CandidateMatches& b) {
                       return a.corrs.size() > b.corrs.size();
                     });
    for (const auto& cm : cms)
      for (const Corr& c : cm.corrs)
        if (!used_l.count(c.landmark) && !used_q.count(c.query)) {
          used_l.insert(c.landmark);
          used_q.insert(c.query);
          out.push_back(c);
        }
  };
  std::vector<Corr> corrs;
  std::unordered_set<int> used_l, used_q;
  aggregate(matched, corrs, used_l, used_q);
  r.ms.matching = msSince(t0);

  // ---- P3P RANSAC, then refinement (timed apart) ----
  auto solve = [&](const std::vector<Corr>& cs, LocalizationResult& out) {
    std::vector<Eigen::Vector2d> px(cs.size());
    std::vector<Eigen::Vector3d> Xw(cs.size());
    for (size_t i = 0; i < cs.size(); ++i) {
      const cv::Point2f& p = feats.keypoints[cs[i].query].pt;
      px[i] = {p.x, p.y};
      Xw[i] = map_.landmarks[cs[i].landmark].position;
    }
    out.matches = static_cast<int>(cs.size());
    auto ta = Clock::now();
    AbsolutePoseOptions ao = options_.ransac;
    ao.seed = seed;
    ao.refine = false;
    AbsolutePoseResult ap = estimateAbsolutePose(px, Xw, cam, ao);
    out.ms.ransac += msSince(ta);
    ta = Clock::now();
    if (ap.num_inliers >= 4 && options_.ransac.refine) {
      std::vector<Eigen::Vector2d> xn;
      std::vector<Eigen::Vector3d> Xi;
      for (size_t i = 0; i < cs.size(); ++i)
        if (ap.inliers[i]) {
          xn.push_back(cam.pixelToNormalized(px[i]));
          Xi.push_back(Xw[i]);
        }
      Rigid3 T = ap.T_cam_world;
      if (refineAbsolutePose(xn, Xi, cam.meanFocal(), ao.cauchy_px, ao.refine_iterations, T)) {
        int count = 0;
        for (size_t i = 0; i < cs.size(); ++i)
          count += reprojectionErrorPx(cam, T, Xw[i], px[i]) < ao.inlier_px;
        if (count >= ap.num_inliers * 0.9) {  // keep the refined pose unless it loses support
          ap.T_cam_world = T;
          ap.num_inliers = count;
          for (size_t i = 0; i < cs.size(); ++i)
            ap.inliers[i] = reprojectionErrorPx(cam, T, Xw[i], px[i]) < ao.inlier_px;
        }
      }
    }
    double sq = 0;
    for (size_t i = 0; i < cs.size(); ++i)
      if (ap.num_inliers >= 4 && ap.inliers[i]) {
        const double e = reprojectionErrorPx(cam, ap.T_cam_world, Xw[i], px[i]);
        sq += e * e;
      }
    out.ms.refinement += msSince(ta);
    out.inliers = ap.num_inliers >= 4 ? ap.num_inliers : 0;
    out.rms_px = out.inliers ? std::sqrt(sq / out.inliers) : 0;
    out.T_world_cam = out.inliers ? ap.T_cam_world.inverse() : Rigid3::Identity();
    out.success = out.inliers >= options_.min_inliers;
  };

  switch (mode) {
    case LocalizationMode::kBaseline:
      r.match_set = "all";
      break;
    case LocalizationMode::kExcludeMovable:
      r.match_set = "non-movable";
      break;
    default:
      r.match_set = "semantic";
  }
  solve(corrs, r);

  // semantic-fallback: with fewer than T semantic inliers, add the unlabelled keypoints; with
  // T or more, check the semantic pose against the same evidence (see the options).
  const bool below = r.inliers < options_.fallback_inliers;
  const bool verify = !below && options_.fallback_agreement > 0;
  if (mode == LocalizationMode::kSemanticFallback && (below || verify) && !extra.empty()) {
    // Add matches of unlabelled keypoints (outside every box, so outside movable ones) against
    // all landmarks of the same candidates, and re-run RANSAC on the union.
    t0 = Clock::now();
    const cv::Mat extra_desc = rowsOf(feats.descriptors, extra, !feats.binary());
    // The same candidates in the same order, with the same early stop on the additions'
    // distinct landmarks.
    std::vector<CandidateMatches> more;
    std::unordered_set<int> seen_more;
    for (const CandidateMatches& cm : matched) {
      more.push_back(
          matchCandidate(cm.frame, cm.order, extra_desc, extra, impl_->all[cm.frame], false));
      for (const Corr& c : more.back().corrs) seen_more.insert(c.landmark);
      if (options_.early_break_landmarks > 0 &&
          static_cast<int>(seen_more.size()) >= options_.early_break_landmarks)
        break;
    }
    // The union: the semantic correspondences first, then the additions.
    std::vector<Corr> uni = corrs;
    aggregate(more, uni, used_l, used_q);
    r.ms.matching += msSince(t0);
    if (uni.size() > corrs.size()) {
      LocalizationResult u;
      solve(uni, u);
      r.ms.ransac += u.ms.ransac;
      r.ms.refinement += u.ms.refinement;
      bool take_union = below;
      if (verify) {
        // The semantic pose stands when it explains at least `fallback_agreement` of the
        // support the union's own pose finds among the union's correspondences; otherwise
        // it contradicts the rest of the image (look-alike objects elsewhere) and the union's
        // pose is taken.
        const Rigid3 T = r.T_world_cam.inverse();
        int support = 0;
        for (const Corr& c : uni) {
          const cv::Point2f& p = feats.keypoints[c.query].pt;
          support += reprojectionErrorPx(cam, T, map_.landmarks[c.landmark].position, {p.x, p.y}) <
                     options_.ransac.inlier_px;
        }
        take_union = support < options_.fallback_agreement * u.inliers;
      }
      if (take_union) {
        u.ms = r.ms;
        r = std::move(u);
        r.keypoints = static_cast<int>(feats.size());
        r.candidates = static_cast<int>(matched.size());
        if (options_.keep_matches) r.query_keypoints = feats.keypoints;
        r.match_set = "semantic+unlabelled";
        for (size_t i = 0; i < more.size(); ++i)
          if (matched[i].frame == more[i].frame)
            matched[i].corrs.insert(matched[i].corrs.end(), more[i].corrs.begin(),
                                    more[i].corrs.end());
      }
    }
  }
  if (options_.keep_matches) {
    // The candidate with the most correspondences consistent with the final pose, and all of
    // its matches (each query keypoint once per candidate, so a map keypoint may repeat only
    // through different query keypoints).
    const bool posed = r.inliers >= 4;
    const Rigid3 T_cam_world = r.T_world_cam.inverse();
    auto isInlier = [&](const Corr& c) {
      const cv::Point2f& p = feats.keypoints[c.query].pt;
      return posed && reprojectionErrorPx(cam, T_cam_world, map_.landmarks[c.landmark].position,
                                          {p.x, p.y}) < options_.ransac.inlier_px;
    };
    int best = -1, best_in = -1;
    for (size_t i = 0; i < matched.size(); ++i) {
      int in = 0;
      for (const Corr& c : matched[i].corrs) in += isInlier(c);
      const size_t n = matched[i].corrs.size();
      if (n > 0 && (in > best_in || (in == best_in && n > matched[best].corrs.size()))) {
        best = static_cast<int>(i);
        best_in = in;
      }
    }
    if (best >= 0) {
      r.best_frame = matched[best].frame;
      for (const Corr& c : matched[best].corrs)
        r.frame_matches.push_back({c.query, c.map_keypoint, isInlier(c)});
      std::stable_sort(r.frame_matches.begin(), r.frame_matches.end(),
                       [](const FrameMatch& a, const FrameMatch& b) { return a.query < b.query; });
    }
  }
  r.ms.total = msSince(t_start);
  return r;
}

}  // namespace semloc
