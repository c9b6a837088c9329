#include "semloc/pipeline/hloc_pairs.h"

#include "semloc/util/error.h"

namespace semloc {

HlocPairSource::HlocPairSource(const HlocMatchFiles& files)
    : files_(files), features_(files.features), matches_(files.matches) {}

std::vector<cv::KeyPoint> HlocPairSource::keypoints(const std::string& name, cv::Size size) const {
  const HlocKeypoints kp = features_.keypoints(name);
  const std::string where = files_.features.string() + ": image '" + name + "': ";
  if (kp.image_size && *kp.image_size != size)
    throw InputError(where + "image_size " + std::to_string(kp.image_size->width) + "x" +
                     std::to_string(kp.image_size->height) + " differs from the image's " +
                     std::to_string(size.width) + "x" + std::to_string(size.height));
  std::vector<cv::KeyPoint> out;
  out.reserve(kp.points.size());
  for (size_t i = 0; i < kp.points.size(); ++i) {
    const cv::Point2f& p = kp.points[i];
    if (p.x < -0.5f || p.y < -0.5f || p.x > size.width - 0.5f || p.y > size.height - 0.5f)
      throw InputError(where + "keypoint " + std::to_string(i) + " lies outside the image");
    out.emplace_back(p, 1.0f, -1.0f, kp.scores.empty() ? 0.0f : kp.scores[i]);
  }
  return out;
}

ExternalMatches HlocPairSource::pair(const std::string& name0, const std::string& name1,
                                     cv::Size size0, cv::Size size1) const {
  ExternalMatches e;
  e.keypoints0 = keypoints(name0, size0);
  e.keypoints1 = keypoints(name1, size1);
  e.matches = matches_.matches(name0, name1, e.keypoints0.size(), e.keypoints1.size()).matches;
  return e;
}

}  // namespace semloc
