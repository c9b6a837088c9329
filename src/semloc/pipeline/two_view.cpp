#include "semloc/pipeline/two_view.h"

#include "semloc/estimators/weighted_relative_pose.h"
#include "semloc/matching/semantic_filter.h"
#include "semloc/util/error.h"
#include "semloc/util/stopwatch.h"

namespace semloc {

const std::vector<std::string>& twoViewModeNames() {
  static const std::vector<std::string> names = {"baseline", "pre", "post", "weighted"};
  return names;
}

std::string twoViewModeName(TwoViewMode mode) {
  return twoViewModeNames().at(static_cast<size_t>(mode));
}

TwoViewMode twoViewModeFromName(const std::string& name) {
  const auto& names = twoViewModeNames();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<TwoViewMode>(i);
  std::string expected;
  for (const auto& n : names) expected += (expected.empty() ? "" : ", ") + n;
  throw OptionError("unknown two-view mode '" + name + "' (expected " + expected + ")");
}

void TwoViewOptions::Check() const {
  extractor.Check();
  matcher.Check();
  pose.Check();
  require(correct.epipolar_threshold > 0, "correct-match threshold must be > 0");
  require(accurate_rotation_deg > 0 && accurate_heading_deg > 0, "accuracy bounds must be > 0");
  require(pre_pass_budget >= 1, "pre pass budget must be >= 1");
  prior.Check();
}

namespace {

// Drops keypoints with no label. Detectors refine positions to sub-pixel accuracy, so a keypoint
// detected in a masked pixel can still end up a fraction of a pixel outside its box.
void keepLabelled(Features& f, std::vector<LabelSet>& labels) {
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  std::vector<LabelSet> kept;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (!labels[i]) continue;
    kps.push_back(f.keypoints[i]);
    desc.push_back(f.descriptors.row(static_cast<int>(i)));
    kept.push_back(labels[i]);
  }
  if (desc.empty()) desc = cv::Mat(0, f.descriptors.cols, f.descriptors.type());
  f.keypoints = std::move(kps);
  f.descriptors = desc;
  labels = std::move(kept);
}

// The paper's pre-processing for a learned extractor (ExtractorOptions::masked_input): one
// network pass per class on the image masked to that class's boxes, a fixed number of points per
// pass; each keypoint carries the one class of its pass.
void perClassFeatures(const TwoViewImage& img, const FeatureExtractor& extractor,
                      const LabelSet& class_filter, Features& features,
                      std::vector<LabelSet>& labels) {
  features = Features{};
  features.descriptors = cv::Mat(0, 0, CV_32F);
  labels.clear();
  for (const int c : class_filter.ids()) {
    const cv::Mat mask = maskForClass(img.detections, img.gray.size(), c);
    if (cv::countNonZero(mask) == 0) continue;
    appendPass(extractor.extract(img.gray, mask), c, features, labels);
  }
}

// Features of one image: the `pre` mode detects class by class (extractPerClass, or one network
// pass per class for a learned extractor's masked_input) or inside the union of its boxes (and
// drops keypoints that drifted out of every box); the others use the image's whole-image features
// when given, else extract them. A learned extractor without masked_input runs its network once
// and selects keypoints by the union mask (the network's cost does not shrink with a mask).
void twoViewFeatures(const TwoViewImage& img, const FeatureExtractor& extractor, bool masked,
                     const LabelSet& class_filter, const TwoViewOptions& options,
                     Features& features, std::vector<LabelSet>& labels) {
  if (masked && extractor.options().masked_input)
    return perClassFeatures(img, extractor, class_filter, features, labels);
  if (masked && options.pre_passes != PrePasses::kUnion && !extractor.options().learned()) {
    features = extractPerClass(img.gray, img.detections, class_filter, extractor.options(),
                               options.pre_passes, options.pre_pass_budget, labels);
    return;
  }
  if (const Features* given = masked ? img.masked : img.unmasked)
    features = *given;
  else if (masked)
    features = extractor.extract(img.gray,
                                 maskFromDetections(img.detections, img.gray.size(), class_filter));
  else
    features = extractor.extract(img.gray, cv::Mat());
  labels = labelKeypoints(features.keypoints, img.detections, class_filter);
  if (masked) keepLabelled(features, labels);
}

// The matches of the whole-image features (baseline, post and weighted start from them), from
// the pair's cache when an earlier mode made them. `ms`: what making them took.
std::vector<cv::DMatch> wholeImageMatches(const TwoViewResult& r, const TwoViewOptions& options,
                                          TwoViewPairCache* cache, double& ms) {
  if (cache && cache->whole_matches) {
    ms = cache->ms_whole_matches;
    return *cache->whole_matches;
  }
  const Stopwatch timer;
  auto matches = matchDescriptors(
      r.features0.descriptors, laplacianSigns(r.features0.keypoints, options.extractor.name),
      r.features1.descriptors, laplacianSigns(r.features1.keypoints, options.extractor.name),
      r.features0.norm, options.matcher);
  ms = timer.ms();
  if (cache) {
    cache->whole_matches = matches;
    cache->ms_whole_matches = ms;
  }
  return matches;
}

// The mode's matches: plain (baseline), within each class (pre), or class-consistent after
// matching (post). SURF's Laplacian signs: only same-sign pairs are candidates
// (MatcherOptions::laplacian_sign). Sets r.matches and r.ms_matching.
void twoViewMatches(TwoViewResult& r, const LabelSet& class_filter, const TwoViewOptions& options,
                    TwoViewPairCache* cache) {
  const Stopwatch timer;
  if (options.mode == TwoViewMode::kPre) {
    r.matches = matchWithinClasses(r.features0, r.labels0, r.features1, r.labels1, class_filter,
                                   options.matcher,
                                   laplacianSigns(r.features0.keypoints, options.extractor.name),
                                   laplacianSigns(r.features1.keypoints, options.extractor.name));
    r.ms_matching = timer.ms();
    return;
  }
  double ms_whole = 0;
  r.matches = wholeImageMatches(r, options, cache, ms_whole);
  const Stopwatch filter;
  if (options.mode == TwoViewMode::kPost)
    r.matches = filterClassConsistent(r.matches, r.labels0, r.labels1);
  r.ms_matching = ms_whole + filter.ms();
}

// weighted: the prior of each match from the semantics of its two keypoints.
std::vector<double> matchWeights(const TwoViewResult& r, const ClassSet& classes,
                                 const SemanticPriorOptions& prior) {
  const ClassMasks masks{classes.staticMask(), classes.movableMask()};
  std::vector<double> w;
  w.reserve(r.matches.size());
  for (const auto& m : r.matches)
    w.push_back(
        prior.weight(pairMatchSemantics(r.labels0[m.queryIdx], r.labels1[m.trainIdx], masks)));
  return w;
}

// The labels a mode reads: weighted needs the movable classes too (negative evidence).
LabelSet labelFilter(const ClassSet& classes, const TwoViewOptions& options) {
  if (options.mode == TwoViewMode::kWeighted) return classes.allMask();
  return options.static_only ? classes.staticMask() : classes.allMask();
}

// The matches as normalised coordinates, then the five-point relative pose (weighted: with the
// matches' priors).
void twoViewPose(const TwoViewImage& a, const TwoViewImage& b, const ClassSet& classes,
                 const TwoViewOptions& options, TwoViewResult& r) {
  r.x0.reserve(r.matches.size());
  r.x1.reserve(r.matches.size());
  for (const auto& m : r.matches) {
    const auto& p0 = r.features0.keypoints[m.queryIdx].pt;
    const auto& p1 = r.features1.keypoints[m.trainIdx].pt;
    r.x0.push_back(a.camera.pixelToNormalized({p0.x, p0.y}));
    r.x1.push_back(b.camera.pixelToNormalized({p1.x, p1.y}));
  }
  const double focal = 0.5 * (a.camera.meanFocal() + b.camera.meanFocal());
  if (options.mode != TwoViewMode::kWeighted) {
    r.pose = estimateRelativePose(r.x0, r.x1, focal, options.pose);
    return;
  }
  r.weights = matchWeights(r, classes, options.prior);
  r.pose = estimateRelativePoseWeighted(r.x0, r.x1, r.weights, focal, options.pose);
}

}  // namespace

bool preSharesNetworkPass(const ExtractorOptions& extractor) {
  return extractor.learned() && !extractor.masked_input;
}

cv::Mat preUnionMask(const TwoViewImage& img, const ClassSet& classes,
                     const TwoViewOptions& options) {
  TwoViewOptions pre = options;
  pre.mode = TwoViewMode::kPre;
  return maskFromDetections(img.detections, img.gray.size(), labelFilter(classes, pre));
}

TwoViewResult runTwoView(const TwoViewImage& a, const TwoViewImage& b, const ClassSet& classes,
                         const TwoViewOptions& options, TwoViewPairCache* cache) {
  options.Check();
  const LabelSet class_filter = labelFilter(classes, options);
  const auto extractor = createExtractor(options.extractor);
  const bool masked = options.mode == TwoViewMode::kPre;
  TwoViewResult r;
  Stopwatch timer;
  twoViewFeatures(a, *extractor, masked, class_filter, options, r.features0, r.labels0);
  twoViewFeatures(b, *extractor, masked, class_filter, options, r.features1, r.labels1);
  r.ms_features = timer.lapMs();
  twoViewMatches(r, class_filter, options, cache);
  timer.restart();
  twoViewPose(a, b, classes, options, r);
  r.ms_pose = timer.ms();
  return r;
}

TwoViewResult runTwoViewExternal(const TwoViewImage& a, const TwoViewImage& b,
                                 const ExternalMatches& external, const ClassSet& classes,
                                 const TwoViewOptions& options) {
  options.Check();
  if (options.mode == TwoViewMode::kPre)
    throw OptionError(
        "two-view mode 'pre' detects features inside the boxes with semloc's extractor; "
        "external matches run in 'baseline', 'post' or 'weighted'");
  const int n0 = static_cast<int>(external.keypoints0.size());
  const int n1 = static_cast<int>(external.keypoints1.size());
  for (const auto& m : external.matches)
    require(m.queryIdx >= 0 && m.queryIdx < n0 && m.trainIdx >= 0 && m.trainIdx < n1,
            "external match out of range");
  const LabelSet class_filter = labelFilter(classes, options);
  TwoViewResult r;
  Stopwatch timer;
  r.features0.keypoints = external.keypoints0;
  r.features1.keypoints = external.keypoints1;
  r.labels0 = labelKeypoints(r.features0.keypoints, a.detections, class_filter);
  r.labels1 = labelKeypoints(r.features1.keypoints, b.detections, class_filter);
  r.matches = options.mode == TwoViewMode::kPost
                  ? filterClassConsistent(external.matches, r.labels0, r.labels1)
                  : external.matches;
  timer.lapMs();
  twoViewPose(a, b, classes, options, r);
  r.ms_pose = timer.ms();
  return r;
}

TwoViewEvaluation evaluateTwoView(const TwoViewResult& result, const Camera& camera_b,
                                  const Rigid3& T_c1_c0, const TwoViewOptions& options) {
  TwoViewEvaluation e;
  const auto correct = correctMatches(result.x0, result.x1, camera_b, T_c1_c0, options.correct);
  e.rotation_only = correct.rotation_only;
  e.num_correct = correct.num_correct;
  e.correct_ratio = correct.ratio();
  e.estimated = result.pose.success;
  if (e.estimated) {
    const auto err = relativePoseErrors(result.pose.R, result.pose.t, T_c1_c0);
    e.rotation_deg = err.rotation_deg;
    // A rotation-only estimate of a pair with a baseline has no heading: count it as the worst.
    e.heading_deg = e.rotation_only ? 0.0 : (result.pose.rotation_only ? 90.0 : err.heading_deg);
    e.accurate = e.rotation_deg < options.accurate_rotation_deg &&
                 (e.rotation_only || e.heading_deg < options.accurate_heading_deg);
  }
  return e;
}

}  // namespace semloc
