#include "semloc/localization/semantic_fallback.h"

#include "semloc/localization/query_pose.h"
#include "semloc/util/stopwatch.h"

namespace semloc {

namespace {

// The same candidates, in the same order, as the first match set reached.
std::vector<Candidate> candidatesOf(const std::vector<CandidateMatches>& matched) {
  std::vector<Candidate> out;
  for (const CandidateMatches& cm : matched) out.push_back({cm.frame, cm.order});
  return out;
}

// Adds the fallback's matches to the first match set's, candidate by candidate.
void joinAdditions(const std::vector<CandidateMatches>& more,
                   std::vector<CandidateMatches>& matched) {
  for (size_t i = 0; i < more.size(); ++i)
    if (matched[i].frame == more[i].frame)
      matched[i].corrs.insert(matched[i].corrs.end(), more[i].corrs.begin(), more[i].corrs.end());
}

}  // namespace

void semanticFallback(const MapMatchContext& ctx, const std::vector<LandmarkIndex>& all_landmarks,
                      const std::vector<Correspondence2D3D>& semantic, UsedKeys used,
                      std::vector<CandidateMatches>& matched, LocalizationResult& result) {
  const LocalizerOptions& o = ctx.options;
  const bool below = result.inliers < o.fallback_inliers;
  const bool verify = !below && o.fallback_agreement > 0;
  if (!(below || verify) || ctx.query.additions.empty()) return;
  Stopwatch sw;
  const QueryMatchSet additions =
      makeQueryMatchSet(ctx.query, ctx.query.additions, false, o.matcher);
  const CandidateMatcher match_one = [&](const Candidate& c) {
    return matchToMap(ctx, additions, all_landmarks[c.frame], c);
  };
  const std::vector<CandidateMatches> more = matchCandidates(ctx, match_one, candidatesOf(matched));
  std::vector<Correspondence2D3D> uni = semantic;
  aggregateCorrespondences(more, uni, used);
  result.ms.matching += sw.ms();
  if (uni.size() <= semantic.size()) return;
  const PoseEstimate u = estimatePose(ctx.map, ctx.query, uni, o, ctx.seed);
  addPoseTimes(u, result.ms);
  bool take_union = below;
  if (verify) {
    const int support =
        poseSupport(ctx.map, ctx.query, uni, result.T_world_cam, o.ransac.inlier_px);
    take_union = support < o.fallback_agreement * u.inliers;
  }
  if (!take_union) return;
  applyPose(u, result);
  result.match_set = "semantic+unlabelled";
  joinAdditions(more, matched);
}

}  // namespace semloc
