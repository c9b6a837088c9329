#include "semloc/localization/weighted_union.h"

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

// The additions matched against every landmark of the first set's candidates, their
// correspondences appended to `uni` (the first set's) for keys not yet used.
std::vector<CandidateMatches> matchAdditions(const MapMatchContext& ctx,
                                             const std::vector<LandmarkIndex>& all_landmarks,
                                             const std::vector<CandidateMatches>& matched,
                                             std::vector<Correspondence2D3D>& uni, UsedKeys& used) {
  const QueryMatchSet additions =
      makeQueryMatchSet(ctx.query, ctx.query.additions, false, ctx.options.matcher);
  const CandidateMatcher match_one = [&](const Candidate& c) {
    return matchToMap(ctx, additions, all_landmarks[c.frame], c);
  };
  std::vector<CandidateMatches> more = matchCandidates(ctx, match_one, candidatesOf(matched));
  aggregateCorrespondences(more, uni, used);
  return more;
}

}  // namespace

std::vector<Correspondence2D3D> weightedUnion(const MapMatchContext& ctx,
                                              const std::vector<LandmarkIndex>& all_landmarks,
                                              const std::vector<Correspondence2D3D>& first,
                                              UsedKeys used, std::vector<CandidateMatches>& matched,
                                              LocalizationResult& result) {
  Stopwatch sw;
  std::vector<Correspondence2D3D> uni = first;
  std::vector<CandidateMatches> more;
  if (!ctx.query.additions.empty()) more = matchAdditions(ctx, all_landmarks, matched, uni, used);
  result.ms.matching += sw.ms();
  const PoseEstimate pose =
      estimatePoseWeighted(ctx.map, ctx.query, uni, ctx.classes, ctx.options, ctx.seed);
  applyPose(pose, result);
  addPoseTimes(pose, result.ms);
  joinAdditions(more, matched);
  return uni;
}

}  // namespace semloc
