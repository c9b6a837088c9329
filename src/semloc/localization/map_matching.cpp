#include "semloc/localization/map_matching.h"

#include <algorithm>
#include <map>

#include "semloc/estimators/relative_pose.h"
#include "semloc/geometry/pose.h"
#include "semloc/matching/semantic_filter.h"

namespace semloc {

namespace {

cv::Mat descriptorRows(const Features& f, const std::vector<int>& rows) {
  const cv::Mat& d = f.descriptors;
  cv::Mat s(static_cast<int>(rows.size()), d.cols, d.type());
  for (size_t i = 0; i < rows.size(); ++i) d.row(rows[i]).copyTo(s.row(static_cast<int>(i)));
  if (f.binary() || s.type() == CV_32F) return s;
  cv::Mat out;
  s.convertTo(out, CV_32F);
  return out;
}

// Keeps the correspondences consistent with an essential matrix between the map frame and the
// query; drops them all when it has fewer than essential_min_inliers inliers.
void keepEssentialInliers(const MapMatchContext& ctx, CandidateMatches& cm) {
  const Camera& cam = ctx.map.camera;
  const MapFrame& mf = ctx.map.frames[cm.frame];
  std::vector<Eigen::Vector2d> x0, x1;
  for (const Correspondence2D3D& c : cm.corrs) {
    const cv::Point2f& pq = ctx.query.features.keypoints[c.query].pt;
    const cv::Point2f& pm = mf.keypoints[c.map_keypoint].pt;
    x0.push_back(cam.pixelToNormalized({pm.x, pm.y}));
    x1.push_back(cam.pixelToNormalized({pq.x, pq.y}));
  }
  RelativePoseOptions ro;
  ro.threshold_px = ctx.options.essential_px;
  ro.confidence = 0.999;
  ro.max_iterations = 1000;
  ro.refine_rounds = 0;
  ro.seed = ctx.seed;
  const RelativePoseResult rp = estimateRelativePose(x0, x1, cam.meanFocal(), ro);
  if (!rp.success || rp.num_inliers < ctx.options.essential_min_inliers) {
    cm.corrs.clear();
    return;
  }
  std::vector<Correspondence2D3D> kept;
  for (size_t i = 0; i < cm.corrs.size(); ++i)
    if (rp.inliers[i]) kept.push_back(cm.corrs[i]);
  cm.corrs = std::move(kept);
}

}  // namespace

namespace {

QueryRows queryRows(const QueryFeatures& query, const std::vector<int>& rows,
                    const MatcherOptions& options) {
  QueryRows q;
  q.rows = rows;
  q.descriptors = descriptorRows(query.features, rows);
  if (options.mutual && !rows.empty())
    q.reverse = std::make_unique<FrameMatcher>(q.descriptors, query.features.norm, options);
  return q;
}

}  // namespace

QueryMatchSet makeQueryMatchSet(const QueryFeatures& query, const std::vector<int>& rows,
                                bool class_rule, const MatcherOptions& options,
                                const LabelSet& per_class_classes) {
  QueryMatchSet set;
  set.class_rule = class_rule;
  const bool per_class = class_rule && per_class_classes.any();
  if (!per_class) set.all = queryRows(query, rows, options);
  for (const int c : per_class ? per_class_classes.ids() : std::vector<int>{}) {
    std::vector<int> of_class;
    for (const int q : rows)
      if (hasLabel(query.labels[q], c)) of_class.push_back(q);
    if (of_class.empty()) continue;
    set.class_ids.push_back(c);
    set.per_class.push_back(queryRows(query, of_class, options));
  }
  return set;
}

std::vector<Candidate> retrieveCandidates(const SparseMap& map, const cv::Mat& descriptors,
                                          const std::vector<float>& weights,
                                          const LocalizerOptions& options) {
  std::vector<Candidate> out;
  const std::vector<RetrievalResult> ranked =
      map.queryFrames(descriptors, weights, options.candidates);
  for (const RetrievalResult& c : ranked) {
    if (options.neighbourhood_m > 0 && !out.empty() &&
        !viewsNear(map.frames[out.front().frame].T_world_cam, map.frames[c.frame].T_world_cam,
                   options.neighbourhood_m, options.neighbourhood_deg))
      continue;
    out.push_back({c.frame, static_cast<int>(out.size())});
  }
  return out;
}

CandidateMatches matchToMap(const MapMatchContext& ctx, const QueryMatchSet& set,
                            const LandmarkIndex& index, const Candidate& candidate) {
  CandidateMatches cm;
  cm.frame = candidate.frame;
  cm.order = candidate.order;
  const MapFrame& mf = ctx.map.frames[candidate.frame];
  for (const cv::DMatch& m : index.match(set.all.descriptors, set.all.reverse.get())) {
    const int q = set.all.rows[m.queryIdx], k = m.trainIdx;
    const int l = mf.landmark[k];
    if (set.class_rule &&
        !landmarkClassConsistent(ctx.query.labels[q], ctx.map.landmarks[l].class_id))
      continue;
    cm.corrs.push_back({q, l, candidate.frame, k});
  }
  if (ctx.options.essential_check && cm.corrs.size() >= 5) keepEssentialInliers(ctx, cm);
  return cm;
}

CandidateMatches matchToMapPerClass(const MapMatchContext& ctx, const QueryMatchSet& set,
                                    const ClassLandmarkIndexes& index, const Candidate& candidate) {
  // The closest match of each query keypoint over its classes (ties: the lower class id).
  std::map<int, cv::DMatch> best;  // query keypoint -> (map keypoint, distance)
  for (size_t i = 0; i < set.class_ids.size(); ++i) {
    const auto it = std::find(index.class_ids.begin(), index.class_ids.end(), set.class_ids[i]);
    if (it == index.class_ids.end()) continue;
    const LandmarkIndex& li = index.indexes[static_cast<size_t>(it - index.class_ids.begin())];
    const QueryRows& q = set.per_class[i];
    for (const cv::DMatch& m : li.match(q.descriptors, q.reverse.get())) {
      const int query = q.rows[m.queryIdx];
      const auto found = best.find(query);
      if (found == best.end() || m.distance < found->second.distance)
        best[query] = cv::DMatch(query, m.trainIdx, m.distance);
    }
  }
  CandidateMatches cm;
  cm.frame = candidate.frame;
  cm.order = candidate.order;
  const MapFrame& mf = ctx.map.frames[candidate.frame];
  for (const auto& [query, m] : best)  // in query keypoint order, as matchToMap
    cm.corrs.push_back({query, mf.landmark[m.trainIdx], candidate.frame, m.trainIdx});
  if (ctx.options.essential_check && cm.corrs.size() >= 5) keepEssentialInliers(ctx, cm);
  return cm;
}

std::vector<CandidateMatches> matchCandidates(const MapMatchContext& ctx,
                                              const CandidateMatcher& match_one,
                                              const std::vector<Candidate>& candidates) {
  std::vector<CandidateMatches> out;
  std::unordered_set<int> seen;
  const int stop = ctx.options.early_break_landmarks;
  for (const Candidate& c : candidates) {
    out.push_back(match_one(c));
    for (const Correspondence2D3D& m : out.back().corrs) seen.insert(m.landmark);
    if (stop > 0 && static_cast<int>(seen.size()) >= stop) break;
  }
  return out;
}

void aggregateCorrespondences(std::vector<CandidateMatches> candidates,
                              std::vector<Correspondence2D3D>& out, UsedKeys& used) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const CandidateMatches& a, const CandidateMatches& b) {
                     return a.corrs.size() > b.corrs.size();
                   });
  for (const CandidateMatches& cm : candidates)
    for (const Correspondence2D3D& c : cm.corrs)
      if (!used.landmarks.count(c.landmark) && !used.queries.count(c.query)) {
        used.landmarks.insert(c.landmark);
        used.queries.insert(c.query);
        out.push_back(c);
      }
}

}  // namespace semloc
