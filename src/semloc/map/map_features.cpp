#include "semloc/map/map_features.h"

#include "semloc/features/extractor.h"
#include "semloc/io/image.h"
#include "semloc/semantic/labels.h"
#include "semloc/util/error.h"

namespace semloc {

MapFeatures extractFeatures(const MapSequence& seq, const Keyframes& keyframes,
                            const ExtractorOptions& options, bool keep_static,
                            const ClassSet& classes, const BuildRun& run) {
  const size_t nk = keyframes.size();
  const Camera& camera = seq.camera;
  MapFeatures out;
  out.frames.resize(nk);
  out.normalized.resize(nk);
  const auto extractor = createExtractor(options);  // stateless: shared by threads
  size_t done = 0;
  std::vector<int> norms(nk, cv::NORM_L2);
  run.parallel(nk, [&](size_t k) {
    const auto& im = seq.images[keyframes.image[k]];
    const cv::Mat gray = loadGray(im.path);
    if (gray.cols != camera.width || gray.rows != camera.height)
      throw InputError(im.path.string() + ": image size differs from the camera's");
    std::vector<Detection> boxes;
    if (seq.detections) boxes = clipDetections(seq.detections->find(im.name), gray.size(), im.name);
    const cv::Mat mask =
        keep_static ? maskFromDetections(boxes, gray.size(), classes.staticMask()) : cv::Mat();
    Features f = extractor->extract(gray, mask);
    MapFrame& fr = out.frames[k];
    fr.name = im.name;
    fr.timestamp_ns = im.timestamp_ns;
    fr.T_world_cam = keyframes.T_world_cam[k];
    fr.keypoints = std::move(f.keypoints);
    fr.descriptors = f.descriptors;
    norms[k] = f.norm;
    if (seq.detections) {
      fr.labels = labelKeypoints(fr.keypoints, boxes);
    } else {
      fr.labels.assign(fr.keypoints.size(), 0);
    }
    fr.landmark.assign(fr.keypoints.size(), -1);
    out.normalized[k].reserve(fr.size());
    for (const auto& kp : fr.keypoints)
      out.normalized[k].push_back(camera.pixelToNormalized({kp.pt.x, kp.pt.y}));
    run.advance("features", &done, nk);
  });
  for (const auto& fr : out.frames) out.keypoints += fr.size();
  if (nk > 0) out.descriptor_norm = norms[0];
  return out;
}

}  // namespace semloc
