#include "semloc/map/map_proto.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "semloc/util/error.h"
#include "semloc/util/json_number.h"

namespace semloc {

namespace {

// The most landmarks a map may hold (docs/ARCHITECTURE.md, "Limits"; the full demo map has
// well under 1e5); the file itself is at most 1 GiB (readFile).
constexpr size_t kMaxMapLandmarks = 10'000'000;

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

bool finite(double v) { return std::isfinite(v); }

void toProto(const Camera& c, proto::CameraData* p) {
  p->set_model(cameraModelName(c.model));
  p->set_width(c.width);
  p->set_height(c.height);
  p->set_fx(c.fx);
  p->set_fy(c.fy);
  p->set_cx(c.cx);
  p->set_cy(c.cy);
  if (c.model == CameraModel::kRadTan)
    for (double v : c.radtan) p->add_radtan(v);
  p->set_w(c.w);
}

Camera fromProto(const proto::CameraData& p, const std::string& source) {
  Camera c;
  try {
    c.model = cameraModelFromName(p.model());
  } catch (const InputError&) {
    fail(source, "camera: unknown model '" + p.model().substr(0, 32) + "'");
  }
  c.width = p.width();
  c.height = p.height();
  c.fx = p.fx();
  c.fy = p.fy();
  c.cx = p.cx();
  c.cy = p.cy();
  c.w = p.w();
  if (c.model == CameraModel::kRadTan) {
    if (p.radtan_size() != 5) fail(source, "camera: radtan needs 5 coefficients");
    for (int i = 0; i < 5; ++i) c.radtan[i] = p.radtan(i);
  } else if (p.radtan_size() != 0) {
    fail(source, "camera: distortion coefficients for a " + p.model() + " camera");
  }
  try {
    c.Check();
  } catch (const OptionError& e) {
    fail(source, std::string("camera: ") + e.what());
  }
  return c;
}

void toProto(const Rigid3& T, proto::Pose* p) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) p->add_m(T.matrix()(r, c));
}

Rigid3 fromProto(const proto::Pose& p, const std::string& where) {
  if (p.m_size() != 12) throw InputError(where + ": pose needs 12 values");
  Rigid3 T = Rigid3::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      const double v = p.m(r * 4 + c);
      if (!finite(v)) throw InputError(where + ": pose not finite");
      T.matrix()(r, c) = v;
    }
  if (!isValidRigid(T, 1e-6)) throw InputError(where + ": pose rotation not orthonormal");
  return T;
}

int descriptorBytesOf(const SparseMap& m) {
  for (const auto& f : m.frames)
    if (!f.descriptors.empty()) return f.descriptorBytes();
  return m.vocabulary.empty() ? 0 : m.vocabulary.descriptorBytes();
}

// Float descriptors that are all integers in [0, 255] (SIFT's) are stored one byte each.
void descriptorsToProto(const cv::Mat& d, int bytes, bool binary, proto::Frame* pf) {
  bool u8 = !binary && !d.empty();
  for (int r = 0; u8 && r < d.rows; ++r)
    for (int c = 0; u8 && c < d.cols; ++c) {
      const float v = d.at<float>(r, c);
      u8 = v >= 0 && v <= 255 && v == std::floor(v);
    }
  if (u8) {
    std::string blob(d.total(), '\0');
    for (int r = 0; r < d.rows; ++r)
      for (int c = 0; c < d.cols; ++c)
        blob[static_cast<size_t>(r) * d.cols + c] =
            static_cast<char>(static_cast<uint8_t>(d.at<float>(r, c)));
    pf->set_descriptors(std::move(blob));
    pf->set_descriptors_u8(true);
  } else {
    std::string blob(static_cast<size_t>(d.rows) * bytes, '\0');
    for (int r = 0; r < d.rows; ++r)
      std::memcpy(blob.data() + static_cast<size_t>(r) * bytes, d.ptr(r), bytes);
    pf->set_descriptors(std::move(blob));
  }
}

void toProto(const MapFrame& f, bool binary, proto::Frame* pf) {
  pf->set_name(f.name);
  pf->set_timestamp_ns(f.timestamp_ns);
  toProto(f.T_world_cam, pf->mutable_t_world_cam());
  auto* k = pf->mutable_keypoints();
  for (const auto& kp : f.keypoints) {
    k->add_x(kp.pt.x);
    k->add_y(kp.pt.y);
    k->add_size(kp.size);
    k->add_angle(kp.angle);
    k->add_response(kp.response);
    k->add_octave(kp.octave);
  }
  descriptorsToProto(f.descriptors, f.descriptorBytes(), binary, pf);
  size_t words = 1;
  for (const LabelSet& l : f.labels) {
    pf->add_labels(l.low());
    words = std::max(words, l.words());
  }
  if (words > 1) {  // class ids >= 64 (format version 2)
    pf->set_label_words_per_keypoint(static_cast<uint32_t>(words - 1));
    for (const LabelSet& l : f.labels)
      for (size_t w = 1; w < words; ++w) pf->add_label_words(l.word(w));
  }
  for (int l : f.landmark) pf->add_landmark(l);
}

void toProto(const Landmark& l, proto::Landmark* pl) {
  pl->set_x(l.position.x());
  pl->set_y(l.position.y());
  pl->set_z(l.position.z());
  pl->set_class_id(l.class_id);
  pl->set_vote_share(l.vote_share);
  pl->set_reprojection_error(l.reprojection_error);
  for (const auto& o : l.observations) {
    pl->add_observations(static_cast<uint32_t>(o.frame));
    pl->add_observations(static_cast<uint32_t>(o.keypoint));
  }
}

// The extractor settings; one not built into this semloc (e.g. surf) is kept by name for
// information.
ExtractorOptions extractorFromJson(const std::string& text, const std::string& source) {
  try {
    return ExtractorOptions::fromJson(nlohmann::json::parse(text));
  } catch (const std::exception& e) {
    try {
      const auto j = nlohmann::json::parse(text);
      if (!j.is_object() || !j.contains("name") || !j["name"].is_string()) throw;
      ExtractorOptions x;
      x.name = j["name"].get<std::string>();
      x.max_features = jsonIntOr(j, "max_features", 0, "max_features");
      x.threshold = j.value("threshold", -1.0);
      x.upright = j.value("upright", false);
      x.extended = j.value("extended", false);
      x.dynamic_min = jsonIntOr(j, "dynamic_min", 0, "dynamic_min");
      x.dynamic_max = jsonIntOr(j, "dynamic_max", 0, "dynamic_max");
      return x;
    } catch (const std::exception&) {
      fail(source, std::string("bad extractor settings: ") + e.what());
    }
  }
}

MapFrame frameFromProto(const proto::Frame& pf, bool binary, int bytes, const std::string& where) {
  MapFrame f;
  f.name = pf.name();
  f.timestamp_ns = pf.timestamp_ns();
  f.T_world_cam = fromProto(pf.t_world_cam(), where);
  const auto& k = pf.keypoints();
  const int n = k.x_size();
  if (k.y_size() != n || k.size_size() != n || k.angle_size() != n || k.response_size() != n ||
      k.octave_size() != n)
    throw InputError(where + ": keypoint arrays of different sizes");
  if (pf.labels_size() != n || pf.landmark_size() != n)
    throw InputError(where + ": label/landmark arrays do not match the keypoint count");
  if (pf.descriptors_u8() && binary)
    throw InputError(where + ": byte-coded descriptors in a binary-descriptor map");
  const size_t row_bytes =
      pf.descriptors_u8() ? static_cast<size_t>(bytes / 4) : static_cast<size_t>(bytes);
  if (pf.descriptors().size() != static_cast<size_t>(n) * row_bytes)
    throw InputError(where + ": descriptor bytes do not match the keypoint count");
  f.keypoints.resize(n);
  for (int i = 0; i < n; ++i) {
    auto& kp = f.keypoints[i];
    kp.pt = {k.x(i), k.y(i)};
    kp.size = k.size(i);
    kp.angle = k.angle(i);
    kp.response = k.response(i);
    kp.octave = k.octave(i);
    if (!finite(kp.pt.x) || !finite(kp.pt.y) || !finite(kp.size) || !finite(kp.angle) ||
        !finite(kp.response))
      throw InputError(where + ": keypoint " + std::to_string(i) + " not finite");
  }
  if (n > 0) {
    f.descriptors = binary ? cv::Mat(n, bytes, CV_8U) : cv::Mat(n, bytes / 4, CV_32F);
    if (pf.descriptors_u8()) {
      const auto* src = reinterpret_cast<const uint8_t*>(pf.descriptors().data());
      float* dst = f.descriptors.ptr<float>(0);
      for (size_t i = 0; i < pf.descriptors().size(); ++i) dst[i] = static_cast<float>(src[i]);
    } else {
      std::memcpy(f.descriptors.data, pf.descriptors().data(), pf.descriptors().size());
    }
  }
  const size_t extra = pf.label_words_per_keypoint();
  if (extra > static_cast<size_t>(kMaxClassId / 64) ||
      static_cast<size_t>(pf.label_words_size()) != extra * static_cast<size_t>(n))
    throw InputError(where + ": label words do not match the keypoint count");
  f.labels.assign(pf.labels().begin(), pf.labels().end());
  if (extra > 0) {
    std::vector<uint64_t> words(extra + 1);
    for (int i = 0; i < n; ++i) {
      words[0] = pf.labels(i);
      for (size_t w = 0; w < extra; ++w) words[w + 1] = pf.label_words(i * extra + w);
      f.labels[i] = LabelSet::fromWords(words);
    }
  }
  f.landmark.assign(pf.landmark().begin(), pf.landmark().end());
  return f;
}

Landmark landmarkFromProto(const proto::Landmark& pl, int li, const std::string& source) {
  Landmark l;
  l.position = {pl.x(), pl.y(), pl.z()};
  l.class_id = pl.class_id();
  l.vote_share = pl.vote_share();
  l.reprojection_error = pl.reprojection_error();
  if (pl.observations_size() % 2 != 0)
    fail(source, "landmark " + std::to_string(li) + ": odd observation array");
  for (int i = 0; i + 1 < pl.observations_size(); i += 2) {
    const uint32_t a = pl.observations(i), b = pl.observations(i + 1);
    if (a > static_cast<uint32_t>(INT32_MAX) || b > static_cast<uint32_t>(INT32_MAX))
      fail(source, "landmark " + std::to_string(li) + ": observation index out of range");
    l.observations.push_back({static_cast<int>(a), static_cast<int>(b)});
  }
  return l;
}

// The descriptor norm, type and width; throws unless they agree.
void descriptorFormatFromProto(const proto::MapData& p, const std::string& source, SparseMap& m,
                               int& bytes) {
  if (p.descriptor_type() != 0 && p.descriptor_type() != 1)
    fail(source, "unknown descriptor type " + std::to_string(p.descriptor_type()));
  const bool binary = p.descriptor_type() == 1;
  m.descriptor_norm = p.descriptor_norm();
  if (binary ? (m.descriptor_norm != cv::NORM_HAMMING && m.descriptor_norm != cv::NORM_HAMMING2)
             : (m.descriptor_norm != cv::NORM_L2 && m.descriptor_norm != cv::NORM_L1))
    fail(source, "descriptor norm does not match the descriptor type");
  bytes = p.descriptor_bytes();
  if (bytes < 0 || bytes > 4096 || (!binary && bytes % 4 != 0))
    fail(source, "bad descriptor width " + std::to_string(bytes));
}

ClassSet classesFromProto(const proto::MapData& p, const std::string& source) {
  std::vector<SemanticClass> cl;
  for (const auto& c : p.classes()) cl.push_back({c.name(), c.id(), c.is_static()});
  try {
    return ClassSet(std::move(cl));
  } catch (const InputError& e) {
    fail(source, std::string("classes: ") + e.what());
  }
}

// The vocabulary and the retrieval database (one vector per frame).
void retrievalFromProto(const proto::MapData& p, const std::string& source, SparseMap& m) {
  m.vocabulary = semloc::fromProto(p.vocabulary(), source);
  if (m.vocabulary.empty()) {
    if (p.database().frames_size() != 0) fail(source, "database without a vocabulary");
    return;
  }
  m.database.reset(m.vocabulary.numWords());
  if (static_cast<size_t>(p.database().frames_size()) != m.frames.size())
    fail(source, "database has " + std::to_string(p.database().frames_size()) + " vectors for " +
                     std::to_string(m.frames.size()) + " frames");
  for (const auto& pv : p.database().frames()) {
    if (pv.word_size() != pv.value_size()) fail(source, "database: word/value sizes differ");
    BowVector v;
    v.words.assign(pv.word().begin(), pv.word().end());
    v.values.assign(pv.value().begin(), pv.value().end());
    try {
      m.database.add(std::move(v));
    } catch (const InputError& e) {
      fail(source, std::string("database: ") + e.what());
    }
  }
}

}  // namespace

void toProto(const VocabularyTree& v, proto::VocabularyData* p) {
  if (v.empty()) return;
  p->set_branching(v.branching());
  p->set_depth(v.depth());
  p->set_descriptor_type(static_cast<int>(v.type()));
  p->set_descriptor_bytes(v.descriptorBytes());
  for (const auto& n : v.nodes()) {
    p->add_parent(n.parent);
    p->add_word(n.word);
  }
  const cv::Mat& c = v.centroids();
  std::string blob(static_cast<size_t>(c.rows) * v.descriptorBytes(), '\0');
  for (int r = 0; r < c.rows; ++r)
    std::memcpy(blob.data() + static_cast<size_t>(r) * v.descriptorBytes(), c.ptr(r),
                v.descriptorBytes());
  p->set_centroids(std::move(blob));
  for (float x : v.idf()) p->add_idf(x);
  p->set_seed(v.seed());
  p->set_training_images(v.trainingImages());
  p->set_training_descriptors(v.trainingDescriptors());
}

VocabularyTree fromProto(const proto::VocabularyData& p, const std::string& source) {
  if (p.parent_size() == 0) return {};
  if (p.descriptor_type() != 0 && p.descriptor_type() != 1)
    fail(source, "vocabulary: unknown descriptor type");
  const auto type = static_cast<DescriptorType>(p.descriptor_type());
  const int bytes = p.descriptor_bytes();
  if (bytes <= 0 || bytes > 4096 || (type == DescriptorType::kFloat && bytes % 4 != 0))
    fail(source, "vocabulary: bad descriptor width");
  const size_t n = static_cast<size_t>(p.parent_size());
  if (p.centroids().size() != n * static_cast<size_t>(bytes))
    fail(source, "vocabulary: centroid bytes do not match the node count");
  cv::Mat c = type == DescriptorType::kFloat ? cv::Mat(static_cast<int>(n), bytes / 4, CV_32F)
                                             : cv::Mat(static_cast<int>(n), bytes, CV_8U);
  for (size_t r = 0; r < n; ++r)
    std::memcpy(c.ptr(static_cast<int>(r)), p.centroids().data() + r * bytes, bytes);
  VocabularyTree t = VocabularyTree::fromParts(
      p.branching(), p.depth(), type, bytes, {p.parent().begin(), p.parent().end()}, c,
      {p.word().begin(), p.word().end()}, {p.idf().begin(), p.idf().end()}, source);
  if (p.training_images() < 0 || p.training_descriptors() < 0)
    fail(source, "vocabulary: negative training counts");
  t.setTrainingInfo(p.seed(), p.training_images(), p.training_descriptors());
  return t;
}

void toProto(const SparseMap& m, proto::MapData* p) {
  toProto(m.camera, p->mutable_camera());
  p->set_extractor_json(m.extractor.toJson().dump());
  const bool binary = m.binaryDescriptors();
  p->set_descriptor_type(binary ? 1 : 0);
  p->set_descriptor_bytes(descriptorBytesOf(m));
  p->set_descriptor_norm(m.descriptor_norm);
  for (const auto& c : m.classes.classes()) {
    auto* pc = p->add_classes();
    pc->set_name(c.name);
    pc->set_id(c.id);
    pc->set_is_static(c.is_static);
  }
  for (const auto& f : m.frames) toProto(f, binary, p->add_frames());
  for (const auto& l : m.landmarks) toProto(l, p->add_landmarks());
  toProto(m.vocabulary, p->mutable_vocabulary());
  for (const auto& v : m.database.vectors()) {
    auto* pv = p->mutable_database()->add_frames();
    for (size_t i = 0; i < v.size(); ++i) {
      pv->add_word(v.words[i]);
      pv->add_value(v.values[i]);
    }
  }
  p->set_build_json(m.build.dump());
  p->set_keep(m.keep);
}

MapDescriptorFormat descriptorFormatFromProto(const proto::MapData& p, const std::string& source) {
  SparseMap m;
  MapDescriptorFormat f;
  descriptorFormatFromProto(p, source, m, f.bytes);
  f.binary = m.binaryDescriptors();
  return f;
}

MapFrame frameFromProto(const proto::Frame& pf, const MapDescriptorFormat& format,
                        const std::string& where) {
  return frameFromProto(pf, format.binary, format.bytes, where);
}

SparseMap fromProto(const proto::MapData& p, const std::string& source) {
  const MapDescriptorFormat format = descriptorFormatFromProto(p, source);
  std::vector<MapFrame> frames;
  frames.reserve(p.frames_size());
  for (int fi = 0; fi < p.frames_size(); ++fi)
    frames.push_back(
        frameFromProto(p.frames(fi), format, source + ": frame " + std::to_string(fi)));
  return fromProto(p, std::move(frames), source);
}

SparseMap fromProto(const proto::MapData& p, std::vector<MapFrame> frames,
                    const std::string& source) {
  SparseMap m;
  m.camera = fromProto(p.camera(), source);
  m.extractor = extractorFromJson(p.extractor_json(), source);
  int bytes = 0;
  descriptorFormatFromProto(p, source, m, bytes);
  m.classes = classesFromProto(p, source);
  m.frames = std::move(frames);
  if (static_cast<size_t>(p.landmarks_size()) > kMaxMapLandmarks)
    fail(source, std::to_string(p.landmarks_size()) + " landmarks, more than the " +
                     std::to_string(kMaxMapLandmarks) + " semloc loads");
  m.landmarks.reserve(p.landmarks_size());
  for (int li = 0; li < p.landmarks_size(); ++li)
    m.landmarks.push_back(landmarkFromProto(p.landmarks(li), li, source));
  retrievalFromProto(p, source, m);
  try {
    m.build = nlohmann::json::parse(p.build_json().empty() ? "{}" : p.build_json());
  } catch (const std::exception&) {
    fail(source, "build settings are not JSON");
  }
  m.keep = p.keep();
  m.validate(source);
  return m;
}

}  // namespace semloc
