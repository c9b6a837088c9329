#include "semloc/localization/localizer.h"

#include "semloc/localization/landmark_index.h"
#include "semloc/localization/map_matching.h"
#include "semloc/localization/picture_matches.h"
#include "semloc/localization/query_features.h"
#include "semloc/localization/query_pose.h"
#include "semloc/localization/semantic_fallback.h"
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
  // Every landmark (baseline); for modes with non_movable_landmarks every landmark not of a
  // movable class (exclude-movable, the fallback's additions).
  std::vector<LandmarkIndex> all_landmarks;
  std::vector<LandmarkIndex> static_landmarks;  // static classes (semantic, fallback), pooled
  std::vector<ClassLandmarkIndexes> static_per_class;  // the same, one index per class
  bool per_class = false;  // the first match set is matched class by class

  const std::vector<LandmarkIndex>& firstSetIndexes() const {
    return strategy.static_landmarks ? static_landmarks : all_landmarks;
  }
};

Localizer::Localizer(const SparseMap& map, const LocalizerOptions& options)
    : map_(map), options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
  requireReproducibleFeatures(map_, "localizer: map");
  requireMapExtractor(map_, map_.extractor, options_.force_extractor);
  require(!map_.vocabulary.empty(), "localizer: the map has no vocabulary (retrieval needs one)");
  impl_->strategy = modeStrategy(options_.mode);
  impl_->classes = {map_.classes.staticMask(), map_.classes.movableMask()};
  ExtractorOptions extractor = map_.extractor;
  if (!options_.model.empty()) extractor.model = options_.model;
  impl_->extractor = createExtractor(extractor);
  if (impl_->strategy.needsAllLandmarks()) {
    const bool drop_movable = impl_->strategy.non_movable_landmarks && !options_.movable_landmarks;
    impl_->all_landmarks = buildLandmarkIndexes(map_, std::nullopt, options_.matcher,
                                                drop_movable ? impl_->classes.movable : 0);
  }
  impl_->per_class = impl_->strategy.static_landmarks && options_.per_class_ratio;
  if (impl_->per_class)
    impl_->static_per_class =
        buildClassLandmarkIndexes(map_, impl_->classes.statik, options_.matcher);
  else if (impl_->strategy.needsStaticLandmarks())
    impl_->static_landmarks = buildLandmarkIndexes(map_, impl_->classes.statik, options_.matcher);
}

Localizer::~Localizer() = default;

LocalizationResult Localizer::localize(const cv::Mat& gray,
                                       const std::vector<Detection>& detections_in,
                                       uint64_t seed) const {
  const Stopwatch total;
  Stopwatch stage;
  LocalizationResult r;
  checkQueryImage(gray, map_.camera);
  const ModeStrategy& mode = impl_->strategy;
  const std::vector<Detection> detections =
      detections_in.empty() ? detections_in : clipDetections(detections_in, gray.size(), "query");
  const QueryFeatures query =
      extractQueryFeatures(gray, detections, *impl_->extractor, mode, impl_->classes);
  r.keypoints = static_cast<int>(query.features.size());
  if (options_.keep_matches) r.query_keypoints = query.features.keypoints;
  r.ms.features = stage.lapMs();
  if (!query.anyToMatch()) {
    r.ms.total = total.ms();
    return r;
  }
  require(query.features.binary() == map_.binaryDescriptors(),
          "localize: query descriptors and map descriptors are of different types");

  // Retrieval uses every keypoint the mode's mask let through.
  const std::vector<Candidate> candidates =
      retrieveCandidates(map_, query.features.descriptors, options_);
  r.ms.retrieval = stage.lapMs();

  const MapMatchContext ctx{map_, query, options_, seed};
  const QueryMatchSet first =
      makeQueryMatchSet(query, query.primary, mode.static_landmarks, options_.matcher,
                        impl_->per_class ? impl_->classes.statik : 0);
  const CandidateMatcher match_one = [&](const Candidate& c) {
    if (impl_->per_class)
      return matchToMapPerClass(ctx, first, impl_->static_per_class[c.frame], c);
    return matchToMap(ctx, first, impl_->firstSetIndexes()[c.frame], c);
  };
  std::vector<CandidateMatches> matched = matchCandidates(ctx, match_one, candidates);
  r.candidates = static_cast<int>(matched.size());
  std::vector<Correspondence2D3D> corrs;
  UsedKeys used;
  aggregateCorrespondences(matched, corrs, used);
  r.ms.matching = stage.lapMs();

  const PoseEstimate pose = estimatePose(map_, query, corrs, options_, seed);
  applyPose(pose, r);
  addPoseTimes(pose, r.ms);
  r.match_set = mode.match_set;
  if (mode.fallback) semanticFallback(ctx, impl_->all_landmarks, corrs, used, matched, r);
  if (options_.keep_matches) pictureMatches(ctx, matched, r);
  r.ms.total = total.ms();
  return r;
}

}  // namespace semloc
