#include "semloc/map/sparse_map.h"

#include <cmath>
#include <string>

#include "semloc/util/error.h"

namespace semloc {

size_t SparseMap::numObservations() const {
  size_t n = 0;
  for (const auto& l : landmarks) n += l.observations.size();
  return n;
}

std::vector<RetrievalResult> SparseMap::queryFrames(const cv::Mat& descriptors, int k) const {
  if (vocabulary.empty()) throw InputError("map has no vocabulary");
  return database.query(vocabulary.transform(descriptors), k);
}

std::vector<RetrievalResult> SparseMap::queryFrames(const cv::Mat& descriptors,
                                                    const std::vector<float>& weights,
                                                    int k) const {
  if (weights.empty()) return queryFrames(descriptors, k);
  if (vocabulary.empty()) throw InputError("map has no vocabulary");
  return database.query(vocabulary.transform(descriptors, weights), k);
}

void SparseMap::rebuildDatabase() {
  database.reset(vocabulary.numWords());
  if (vocabulary.empty()) return;
  for (const auto& f : frames) database.add(vocabulary.transform(f.descriptors));
}

std::map<int, size_t> SparseMap::landmarksPerClass() const {
  std::map<int, size_t> c;
  for (const auto& l : landmarks) ++c[l.class_id];
  return c;
}

size_t SparseMap::memoryBytes() const {
  size_t b = sizeof(SparseMap);
  for (const auto& f : frames) {
    b += sizeof(MapFrame) + f.name.capacity();
    b += f.keypoints.capacity() * sizeof(cv::KeyPoint);
    b += f.descriptors.total() * f.descriptors.elemSize();
    b += f.labels.capacity() * sizeof(LabelSet) + f.landmark.capacity() * sizeof(int);
  }
  for (const auto& l : landmarks)
    b += sizeof(Landmark) + l.observations.capacity() * sizeof(Observation);
  b += vocabulary.centroids().total() * vocabulary.centroids().elemSize();
  b += vocabulary.nodes().size() * (sizeof(VocabularyTree::Node) + sizeof(int));
  b += vocabulary.idf().size() * sizeof(float);
  for (const auto& v : database.vectors())
    b += v.words.capacity() * sizeof(uint32_t) + v.values.capacity() * sizeof(float) +
         v.size() * 8 /* inverted-index entry */ + sizeof(BowVector);
  return b;
}

namespace {

// Throws InputError "<source>: <what>".
class MapChecker {
 public:
  MapChecker(const SparseMap& map, const std::string& source) : m_(map), source_(source) {}

  [[noreturn]] void bad(const std::string& what) const { throw InputError(source_ + ": " + what); }

  // A frame's pose, array sizes, descriptors and keypoints; `bytes` the descriptor width of the
  // frames so far (-1 none), updated.
  void frame(size_t fi, int& bytes) const {
    const auto& f = m_.frames[fi];
    const std::string where = "frame " + std::to_string(fi) + " ('" + f.name.substr(0, 64) + "')";
    if (!isValidRigid(f.T_world_cam, 1e-5)) bad(where + ": invalid pose");
    const size_t n = f.keypoints.size();
    if (f.labels.size() != n || f.landmark.size() != n)
      bad(where + ": per-keypoint array sizes differ");
    if (static_cast<size_t>(f.descriptors.rows) != n && !(n == 0 && f.descriptors.empty()))
      bad(where + ": descriptor rows do not match keypoints");
    if (n > 0) descriptors(f, where, bytes);
    keypoints(f, where);
  }

  void descriptors(const MapFrame& f, const std::string& where, int& bytes) const {
    const bool binary = m_.binaryDescriptors();
    if (f.descriptors.type() != (binary ? CV_8U : CV_32F))
      bad(where + ": descriptor type does not match the norm");
    const int b = f.descriptorBytes();
    if (bytes >= 0 && b != bytes) bad(where + ": descriptor width differs between frames");
    bytes = b;
    if (!binary) {
      for (int r = 0; r < f.descriptors.rows; ++r)
        for (int c = 0; c < f.descriptors.cols; ++c)
          if (!std::isfinite(f.descriptors.at<float>(r, c))) bad(where + ": descriptor not finite");
    }
  }

  void keypoints(const MapFrame& f, const std::string& where) const {
    const LabelSet class_bits = m_.classes.allMask();
    for (size_t i = 0; i < f.keypoints.size(); ++i) {
      const auto& kp = f.keypoints[i];
      if (!std::isfinite(kp.pt.x) || !std::isfinite(kp.pt.y) || kp.pt.x < -1 || kp.pt.y < -1 ||
          kp.pt.x > m_.camera.width + 1 || kp.pt.y > m_.camera.height + 1)
        bad(where + ": keypoint " + std::to_string(i) + " outside the image");
      if (f.labels[i].minus(class_bits).any())
        bad(where + ": keypoint " + std::to_string(i) + " has an unknown class");
      const int l = f.landmark[i];
      if (l < -1 || l >= static_cast<int>(m_.landmarks.size()))
        bad(where + ": keypoint " + std::to_string(i) + ": landmark index out of range");
    }
  }

  // A landmark's numbers and observations; returns its number of observations.
  size_t landmark(size_t li) const {
    const auto& l = m_.landmarks[li];
    const std::string where = "landmark " + std::to_string(li);
    if (!l.position.allFinite()) bad(where + ": position not finite");
    if (l.class_id != -1 && m_.classes.findById(l.class_id) == nullptr)
      bad(where + ": unknown class");
    if (!std::isfinite(l.vote_share) || l.vote_share < 0 || l.vote_share > 1)
      bad(where + ": vote share out of [0, 1]");
    if (!std::isfinite(l.reprojection_error) || l.reprojection_error < 0)
      bad(where + ": reprojection error not finite and >= 0");
    if (l.observations.size() < 2) bad(where + ": fewer than two observations");
    for (const auto& o : l.observations) {
      if (o.frame < 0 || o.frame >= static_cast<int>(m_.frames.size()))
        bad(where + ": observation frame out of range");
      const auto& f = m_.frames[o.frame];
      if (o.keypoint < 0 || o.keypoint >= static_cast<int>(f.size()))
        bad(where + ": observation keypoint out of range");
      if (f.landmark[o.keypoint] != static_cast<int>(li))
        bad(where + ": observation and keypoint disagree");
    }
    return l.observations.size();
  }

  // The vocabulary and database against the map's descriptors (`bytes` wide, -1 unknown).
  void vocabulary(int bytes) const {
    if (m_.vocabulary.empty()) return;
    if (bytes >= 0 && m_.vocabulary.descriptorBytes() != bytes)
      bad("vocabulary descriptor width does not match the map's");
    if ((m_.vocabulary.type() == DescriptorType::kBinary) != m_.binaryDescriptors())
      bad("vocabulary descriptor type does not match the map's");
    if (m_.database.size() != m_.frames.size()) bad("database size differs from the frame count");
    if (m_.database.numWords() != m_.vocabulary.numWords())
      bad("database word count differs from the vocabulary's");
  }

 private:
  const SparseMap& m_;
  const std::string& source_;
};

}  // namespace

void SparseMap::validate(const std::string& source) const {
  const MapChecker check(*this, source);
  try {
    camera.Check();
  } catch (const OptionError& e) {
    check.bad(std::string("camera: ") + e.what());
  }
  if (keep != "all" && keep != "static" && keep != "movable")
    check.bad("unknown keep mode '" + keep.substr(0, 32) + "'");
  int bytes = -1;
  for (size_t fi = 0; fi < frames.size(); ++fi) check.frame(fi, bytes);
  size_t linked = 0;
  for (size_t li = 0; li < landmarks.size(); ++li) linked += check.landmark(li);
  size_t kp_linked = 0;
  for (const auto& f : frames)
    for (int l : f.landmark) kp_linked += l >= 0;
  if (kp_linked != linked) check.bad("keypoint->landmark links do not match the observations");
  check.vocabulary(bytes);
}

void requireMapExtractor(const SparseMap& map, const ExtractorOptions& options, bool force) {
  if (force || map.extractor.toJson() == options.toJson()) return;
  throw OptionError("extractor settings " + options.toJson().dump() + " differ from the map's " +
                    map.extractor.toJson().dump() + " (force to override)");
}

}  // namespace semloc
