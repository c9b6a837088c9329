#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "semloc/localization/localization_mode.h"
#include "semloc/localization/localization_result.h"
#include "semloc/localization/localizer_options.h"
#include "semloc/map/sparse_map.h"
#include "semloc/semantic/detections.h"

namespace semloc {

struct QueryFeatures;

// Localizer's second constructor: the map frames' descriptors are released as the indexes are
// built (cmd_localize; half the descriptor memory).
struct ReleaseMapDescriptors {};

// The relocalizer: one loaded map, read-only; localize() is const and safe to call from many
// threads at once (every random choice is seeded by the `seed` argument). Its stages, in order
// (docs/ARCHITECTURE.md): extractQueryFeatures, retrieveCandidates, matchCandidates (matchToMap
// per candidate) + aggregateCorrespondences, estimatePose or weightedUnion, pictureMatches;
// semantic-fallback runs retrieval to pose a second time with the baseline's strategy.
// What the mode changes at each stage is its ModeStrategy, decided once here.
class Localizer {
 public:
  // Keeps a reference to `map` (it must outlive the localizer). Builds the matching indexes of
  // every map frame once. Throws OptionError on bad options or extractor settings that differ
  // from the map's (unless force_extractor).
  Localizer(const SparseMap& map, const LocalizerOptions& options);
  // The same, and each map frame's descriptors are released once the last of its indexes is
  // built: the indexes hold their own copies and localize() reads no other, so the map's copy and
  // the indexes' are never all in memory at once. Same results. Afterwards the map has no
  // descriptors: do not give it to another Localizer or rebuild its retrieval database.
  Localizer(SparseMap& map, const LocalizerOptions& options, ReleaseMapDescriptors);
  ~Localizer();
  Localizer(const Localizer&) = delete;
  Localizer& operator=(const Localizer&) = delete;

  // Localizes an 8-bit grayscale image of the map's camera (same size) with its detections.
  LocalizationResult localize(const cv::Mat& gray, const std::vector<Detection>& detections) const {
    return localize(gray, detections, options_.seed);
  }
  LocalizationResult localize(const cv::Mat& gray, const std::vector<Detection>& detections,
                              uint64_t seed) const;

  const LocalizerOptions& options() const { return options_; }
  const SparseMap& map() const { return map_; }

  struct Impl;

 private:
  // Retrieval, matching and pose of one strategy on the query's features, into r. Returns the
  // share of the pose's support that is movable (movableSupportShare) when the fallback's
  // negative evidence needs it, else 0.
  double localizeAttempt(const QueryFeatures& query, const ModeStrategy& mode, uint64_t seed,
                         LocalizationResult& r) const;
  // semantic-fallback: the baseline's attempt on the same features; its result replaces r when
  // it has more inliers, unless it is mostly movable (LocalizerOptions::prior's
  // max_movable_share), or r is and it is not. The stage times add up.
  void secondAttempt(const QueryFeatures& query, uint64_t seed, double first_movable,
                     LocalizationResult& r) const;

  Localizer(const SparseMap& map, const LocalizerOptions& options, SparseMap* release);
  // The matching indexes the mode needs, over every map frame (release: as the constructor's).
  void buildIndexes(SparseMap* release);

  const SparseMap& map_;
  LocalizerOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semloc
