#include "semloc/map/image_pairs.h"

#include <algorithm>
#include <memory>
#include <set>

#include "semloc/geometry/epipolar.h"
#include "semloc/util/error.h"

namespace semloc {

VocabularyTree trainVocabulary(const std::vector<MapFrame>& frames, bool binary,
                               const VocabularyOptions& options, const VocabularyTree* given) {
  if (given) {
    if ((given->type() == DescriptorType::kBinary) != binary)
      throw InputError("the vocabulary's descriptor type does not match the extractor's");
    return *given;
  }
  std::vector<cv::Mat> d;
  for (const auto& f : frames) d.push_back(f.descriptors);
  VocabularyOptions vo = options;
  return VocabularyTree::train(d, binary ? DescriptorType::kBinary : DescriptorType::kFloat, vo);
}

ImagePairs selectPairs(const RetrievalDatabase& database, size_t nk, int temporal_neighbours,
                       int retrieval_candidates) {
  std::set<std::pair<int, int>> pairs;
  for (size_t a = 0; a < nk; ++a)
    for (size_t b = a + 1; b <= a + static_cast<size_t>(temporal_neighbours) && b < nk; ++b)
      pairs.insert({static_cast<int>(a), static_cast<int>(b)});
  ImagePairs out;
  out.temporal = static_cast<int>(pairs.size());
  if (retrieval_candidates > 0) {
    for (size_t a = 0; a < nk; ++a) {
      for (const auto& r : database.query(database.vectors()[a], retrieval_candidates + 1)) {
        if (r.frame == static_cast<int>(a)) continue;
        pairs.insert({std::min<int>(a, r.frame), std::max<int>(a, r.frame)});
      }
    }
  }
  out.pairs.assign(pairs.begin(), pairs.end());
  return out;
}

std::vector<PairMatches> matchAndVerify(const std::vector<MapFrame>& frames,
                                        const std::vector<std::vector<Eigen::Vector2d>>& normalized,
                                        const std::vector<Rigid3>& poses,
                                        const ImagePairs& image_pairs,
                                        const PairMatchOptions& options, const BuildRun& run) {
  const auto& pair_list = image_pairs.pairs;
  const size_t nk = frames.size();
  const double f2 = options.focal * options.focal;
  const double thr = 2.0 * options.epipolar_threshold_px * options.epipolar_threshold_px / f2;
  // One matcher index per frame, built once (the index matchDescriptors would build for that
  // frame as the train side: the matches are those of matchDescriptors), pairs in parallel.
  std::vector<int> needed(nk, options.matcher.mutual ? 1 : 0);
  for (const auto& [a, b] : pair_list) needed[b] = 1;
  std::vector<std::vector<int8_t>> signs(nk);
  std::vector<std::unique_ptr<FrameMatcher>> index(nk);
  run.parallel(nk, [&](size_t k) {
    signs[k] = laplacianSigns(frames[k].keypoints, options.extractor_name);
    if (needed[k] && frames[k].size() >= 2)
      index[k] = std::make_unique<FrameMatcher>(frames[k].descriptors, options.descriptor_norm,
                                                options.matcher, signs[k]);
  });
  std::vector<PairMatches> out(pair_list.size());
  size_t done = 0;
  run.parallel(pair_list.size(), [&](size_t p) {
    const auto [a, b] = pair_list[p];
    out[p].a = a;
    out[p].b = b;
    const auto& fa = frames[a];
    if (fa.size() >= 2 && index[b]) {
      const auto matches = index[b]->match(fa.descriptors, signs[a], index[a].get());
      out[p].raw = matches.size();
      const Rigid3 T_b_a = relativePose(poses[a], poses[b]);
      const Eigen::Matrix3d E = essentialFromPose(T_b_a.linear(), T_b_a.translation());
      for (const auto& m : matches)
        if (symmetricEpipolarSq(E, normalized[a][m.queryIdx], normalized[b][m.trainIdx]) <= thr)
          out[p].verified.push_back(m);
    }
    run.advance("matching", &done, pair_list.size());
  });
  return out;
}

}  // namespace semloc
