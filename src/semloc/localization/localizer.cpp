#include "semloc/localization/localizer.h"

#include <optional>

#include "semloc/localization/landmark_index.h"
#include "semloc/localization/map_matching.h"
#include "semloc/localization/picture_matches.h"
#include "semloc/localization/query_features.h"
#include "semloc/localization/query_pose.h"
#include "semloc/localization/weighted_union.h"
#include "semloc/map/astrobee_map.h"
#include "semloc/util/error.h"
#include "semloc/util/stopwatch.h"

namespace semloc {

namespace {

void checkQueryImage(const cv::Mat& gray, const Camera& cam) {
  require(!gray.empty() && gray.type() == CV_8U, "localize: needs an 8-bit grayscale image");
  if (gray.cols != cam.width || gray.rows != cam.height)
    throw InputError("localize: image is " + std::to_string(gray.cols) + "x" +
                     std::to_string(gray.rows) + " but the map's camera is " +
                     std::to_string(cam.width) + "x" + std::to_string(cam.height));
}

}  // namespace

struct Localizer::Impl {
  ModeStrategy strategy;
  ClassMasks classes;
  std::unique_ptr<FeatureExtractor> extractor;
  // semantic-fallback: the baseline's strategy, tried when the first attempt has fewer than
  // fallback_inliers inliers.
  std::optional<ModeStrategy> second;
  // Every landmark (baseline, the weighted modes); for exclude-movable (non_movable_landmarks)
  // every landmark not of a movable class.
  std::vector<LandmarkIndex> all_landmarks;
  std::vector<LandmarkIndex> static_landmarks;  // static classes (semantic, pooled ratio test)
  std::vector<ClassLandmarkIndexes> static_per_class;  // the same, one index per class
  bool per_class = false;  // static first sets are matched class by class

  const std::vector<LandmarkIndex>& indexesFor(const ModeStrategy& mode) const {
    return mode.static_landmarks ? static_landmarks : all_landmarks;
  }
};

Localizer::Localizer(const SparseMap& map, const LocalizerOptions& options)
    : Localizer(map, options, nullptr) {}

Localizer::Localizer(SparseMap& map, const LocalizerOptions& options, ReleaseMapDescriptors)
    : Localizer(map, options, &map) {}

Localizer::Localizer(const SparseMap& map, const LocalizerOptions& options, SparseMap* release)
    : map_(map), options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
  requireReproducibleFeatures(map_, "localizer: map");
  requireMapExtractor(map_, map_.extractor, options_.force_extractor);
  require(!map_.vocabulary.empty(), "localizer: the map has no vocabulary (retrieval needs one)");
  impl_->strategy = modeStrategy(options_.mode);
  if (impl_->strategy.fallback) impl_->second = modeStrategy(LocalizationMode::kBaseline);
  impl_->classes = {map_.classes.staticMask(), map_.classes.movableMask()};
  ExtractorOptions extractor = map_.extractor;
  if (!options_.model.empty()) extractor.model = options_.model;
  impl_->extractor = createExtractor(extractor);
  buildIndexes(release);
}

void Localizer::buildIndexes(SparseMap* release) {
  Impl& m = *impl_;
  m.per_class = m.strategy.static_landmarks && options_.per_class_ratio;
  const bool statics = m.per_class || m.strategy.needsStaticLandmarks();
  // The last pass over the frames releases each frame's descriptors after its index.
  FrameIndexed released;
  if (release) released = [release](int f) { release->frames[f].descriptors.release(); };
  if (m.strategy.needsAllLandmarks()) {
    const bool drop_movable = m.strategy.non_movable_landmarks && !options_.movable_landmarks;
    m.all_landmarks = buildLandmarkIndexes(map_, std::nullopt, options_.matcher,
                                           drop_movable ? m.classes.movable : 0,
                                           statics ? FrameIndexed{} : released);
  }
  if (m.per_class)
    m.static_per_class =
        buildClassLandmarkIndexes(map_, m.classes.statik, options_.matcher, released);
  else if (m.strategy.needsStaticLandmarks())
    m.static_landmarks =
        buildLandmarkIndexes(map_, m.classes.statik, options_.matcher, {}, released);
}

Localizer::~Localizer() = default;

LocalizationResult Localizer::localize(const cv::Mat& gray,
                                       const std::vector<Detection>& detections_in,
                                       uint64_t seed) const {
  const Stopwatch total;
  Stopwatch stage;
  LocalizationResult r;
  checkQueryImage(gray, map_.camera);
  const std::vector<Detection> detections =
      detections_in.empty() ? detections_in : clipDetections(detections_in, gray.size(), "query");
  const QueryFeatures query =
      extractQueryFeatures(gray, detections, *impl_->extractor, impl_->strategy, impl_->classes);
  r.keypoints = static_cast<int>(query.features.size());
  if (options_.keep_matches) r.query_keypoints = query.features.keypoints;
  r.ms.features = stage.lapMs();
  if (query.anyToMatch()) {
    require(query.features.binary() == map_.binaryDescriptors(),
            "localize: query descriptors and map descriptors are of different types");
    const double movable_share = localizeAttempt(query, impl_->strategy, seed, r);
    if (impl_->second && r.inliers < options_.fallback_inliers)
      secondAttempt(query, seed, movable_share, r);
  }
  r.ms.total = total.ms();
  return r;
}

double Localizer::localizeAttempt(const QueryFeatures& query, const ModeStrategy& mode,
                                  uint64_t seed, LocalizationResult& r) const {
  Stopwatch stage;
  const std::vector<Candidate> candidates = retrieveCandidates(
      map_, query.features.descriptors,
      retrievalWeights(query, mode, impl_->classes, options_.prior.retrieval_movable_weight),
      options_);
  r.ms.retrieval += stage.lapMs();

  const MapMatchContext ctx{map_, query, options_, seed, impl_->classes};
  const bool per_class = mode.static_landmarks && impl_->per_class;
  const QueryMatchSet first =
      makeQueryMatchSet(query, query.primary, mode.static_landmarks, options_.matcher,
                        per_class ? impl_->classes.statik : 0);
  const CandidateMatcher match_one = [&](const Candidate& c) {
    if (per_class) return matchToMapPerClass(ctx, first, impl_->static_per_class[c.frame], c);
    return matchToMap(ctx, first, impl_->indexesFor(mode)[c.frame], c);
  };
  std::vector<CandidateMatches> matched = matchCandidates(ctx, match_one, candidates);
  r.candidates = static_cast<int>(matched.size());
  std::vector<Correspondence2D3D> corrs;
  UsedKeys used;
  aggregateCorrespondences(matched, corrs, used);
  r.ms.matching += stage.lapMs();

  r.match_set = mode.match_set;
  if (mode.weighted) {
    corrs = weightedUnion(ctx, impl_->all_landmarks, corrs, used, matched, r);
  } else {
    const PoseEstimate pose = estimatePose(map_, query, corrs, options_, seed);
    applyPose(pose, r);
    addPoseTimes(pose, r.ms);
  }
  if (options_.keep_matches) pictureMatches(ctx, matched, r);
  // Only the fallback's choice reads the share, and only with negative evidence on.
  if (!impl_->second || options_.prior.max_movable_share >= 1 || !r.inliers) return 0.0;
  return movableSupportShare(map_, query, corrs, impl_->classes, r.T_world_cam,
                             options_.ransac.inlier_px);
}

void Localizer::secondAttempt(const QueryFeatures& query, uint64_t seed, double first_movable,
                              LocalizationResult& r) const {
  QueryFeatures q = query;
  splitMatchSets(impl_->second->primary, impl_->classes, q);
  LocalizationResult second;
  second.keypoints = r.keypoints;
  second.query_keypoints = r.query_keypoints;
  const double second_movable = localizeAttempt(q, *impl_->second, seed, second);
  StageTimes times = r.ms;
  times.retrieval += second.ms.retrieval;
  times.matching += second.ms.matching;
  times.ransac += second.ms.ransac;
  times.refinement += second.ms.refinement;
  // Negative evidence applies to both poses: one mostly supported by movable objects is not
  // taken over the other.
  const double max_share = options_.prior.max_movable_share;
  const bool first_ok = !mostlyMovable(first_movable, max_share);
  const bool second_ok = !mostlyMovable(second_movable, max_share);
  if (second_ok && (second.inliers > r.inliers || !first_ok)) r = std::move(second);
  r.ms = times;
}

}  // namespace semloc
