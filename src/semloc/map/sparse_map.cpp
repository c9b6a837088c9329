#include "semloc/map/sparse_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "semloc/map/map.pb.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace {

constexpr const char* kMapMagic = "semloc-map";
constexpr const char* kVocabMagic = "semloc-vocabulary";

uint64_t fnv1a64(const std::string& s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

bool finite(double v) { return std::isfinite(v); }

// ---- envelope ----
std::string wrap(const std::string& magic, const std::string& kind, std::string payload) {
  proto::MapFile f;
  f.set_magic(magic);
  f.set_version(kMapFormatVersion);
  f.set_kind(kind);
  f.set_checksum(fnv1a64(payload));
  f.set_payload(std::move(payload));
  std::string out;
  if (!f.SerializeToString(&out)) throw InputError("cannot serialize " + kind);
  return out;
}

std::string unwrap(const std::string& bytes, const std::string& magic, const std::string& kind,
                   const std::string& source) {
  proto::MapFile f;
  if (bytes.empty()) fail(source, "empty file");
  if (!f.ParseFromString(bytes))
    fail(source, "not a semloc " + kind + " file (cannot parse; truncated?)");
  if (f.magic() != magic)
    fail(source, "not a semloc " + kind + " file (magic '" + f.magic().substr(0, 32) + "')");
  if (f.version() != kMapFormatVersion)
    fail(source, "unsupported format version " + std::to_string(f.version()) +
                     " (this semloc reads version " + std::to_string(kMapFormatVersion) + ")");
  if (f.kind() != kind)
    fail(source, "holds a '" + f.kind().substr(0, 32) + "', expected a " + kind);
  if (fnv1a64(f.payload()) != f.checksum()) fail(source, "checksum mismatch (file corrupt)");
  return std::move(*f.mutable_payload());
}

// ---- camera ----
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

int descriptorBytes(const cv::Mat& d) { return static_cast<int>(d.cols * d.elemSize()); }

int descriptorBytesOf(const SparseMap& m) {
  for (const auto& f : m.frames)
    if (!f.descriptors.empty()) return descriptorBytes(f.descriptors);
  return m.vocabulary.empty() ? 0 : m.vocabulary.descriptorBytes();
}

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
  for (const auto& f : m.frames) {
    auto* pf = p->add_frames();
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
    const int bytes = descriptorBytes(f.descriptors);
    std::string blob(static_cast<size_t>(f.descriptors.rows) * bytes, '\0');
    for (int r = 0; r < f.descriptors.rows; ++r)
      std::memcpy(blob.data() + static_cast<size_t>(r) * bytes, f.descriptors.ptr(r), bytes);
    pf->set_descriptors(std::move(blob));
    for (LabelSet l : f.labels) pf->add_labels(l);
    for (int l : f.landmark) pf->add_landmark(l);
  }
  for (const auto& l : m.landmarks) {
    auto* pl = p->add_landmarks();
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

SparseMap fromProto(const proto::MapData& p, const std::string& source) {
  SparseMap m;
  m.camera = fromProto(p.camera(), source);
  try {
    m.extractor = ExtractorOptions::fromJson(nlohmann::json::parse(p.extractor_json()));
  } catch (const std::exception& e) {
    // An extractor not built into this semloc (e.g. surf) is kept by name for information.
    try {
      const auto j = nlohmann::json::parse(p.extractor_json());
      if (!j.is_object() || !j.contains("name") || !j["name"].is_string()) throw;
      m.extractor.name = j["name"].get<std::string>();
      m.extractor.max_features = j.value("max_features", 0);
      m.extractor.threshold = j.value("threshold", -1.0);
      m.extractor.upright = j.value("upright", false);
      m.extractor.extended = j.value("extended", false);
      m.extractor.dynamic_min = j.value("dynamic_min", 0);
      m.extractor.dynamic_max = j.value("dynamic_max", 0);
    } catch (const std::exception&) {
      fail(source, std::string("bad extractor settings: ") + e.what());
    }
  }
  if (p.descriptor_type() != 0 && p.descriptor_type() != 1)
    fail(source, "unknown descriptor type " + std::to_string(p.descriptor_type()));
  const bool binary = p.descriptor_type() == 1;
  m.descriptor_norm = p.descriptor_norm();
  if (binary ? (m.descriptor_norm != cv::NORM_HAMMING && m.descriptor_norm != cv::NORM_HAMMING2)
             : (m.descriptor_norm != cv::NORM_L2 && m.descriptor_norm != cv::NORM_L1))
    fail(source, "descriptor norm does not match the descriptor type");
  const int bytes = p.descriptor_bytes();
  if (bytes < 0 || bytes > 4096 || (!binary && bytes % 4 != 0))
    fail(source, "bad descriptor width " + std::to_string(bytes));
  {
    std::vector<SemanticClass> cl;
    for (const auto& c : p.classes()) cl.push_back({c.name(), c.id(), c.is_static()});
    try {
      m.classes = ClassSet(std::move(cl));
    } catch (const InputError& e) {
      fail(source, std::string("classes: ") + e.what());
    }
  }
  m.frames.reserve(p.frames_size());
  for (int fi = 0; fi < p.frames_size(); ++fi) {
    const auto& pf = p.frames(fi);
    const std::string where = source + ": frame " + std::to_string(fi);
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
    if (pf.descriptors().size() != static_cast<size_t>(n) * bytes)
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
      std::memcpy(f.descriptors.data, pf.descriptors().data(), pf.descriptors().size());
    }
    f.labels.assign(pf.labels().begin(), pf.labels().end());
    f.landmark.assign(pf.landmark().begin(), pf.landmark().end());
    m.frames.push_back(std::move(f));
  }
  m.landmarks.reserve(p.landmarks_size());
  for (int li = 0; li < p.landmarks_size(); ++li) {
    const auto& pl = p.landmarks(li);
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
    m.landmarks.push_back(std::move(l));
  }
  m.vocabulary = fromProto(p.vocabulary(), source);
  if (!m.vocabulary.empty()) {
    m.database.reset(m.vocabulary.numWords());
    if (p.database().frames_size() != p.frames_size())
      fail(source, "database has " + std::to_string(p.database().frames_size()) + " vectors for " +
                       std::to_string(p.frames_size()) + " frames");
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
  } else if (p.database().frames_size() != 0) {
    fail(source, "database without a vocabulary");
  }
  try {
    m.build = nlohmann::json::parse(p.build_json().empty() ? "{}" : p.build_json());
  } catch (const std::exception&) {
    fail(source, "build settings are not JSON");
  }
  m.keep = p.keep();
  m.validate(source);
  return m;
}

}  // namespace

nlohmann::json MapSectionBytes::toJson() const {
  return {{"header", header},       {"frame_meta", frame_meta},
          {"keypoints", keypoints}, {"descriptors", descriptors},
          {"labels", labels},       {"keypoint_landmarks", keypoint_landmarks},
          {"landmarks", landmarks}, {"vocabulary", vocabulary},
          {"database", database},   {"total", total}};
}

size_t SparseMap::numObservations() const {
  size_t n = 0;
  for (const auto& l : landmarks) n += l.observations.size();
  return n;
}

std::vector<RetrievalResult> SparseMap::queryFrames(const cv::Mat& descriptors, int k) const {
  if (vocabulary.empty()) throw InputError("map has no vocabulary");
  return database.query(vocabulary.transform(descriptors), k);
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

void SparseMap::validate(const std::string& source) const {
  auto bad = [&](const std::string& what) { fail(source, what); };
  try {
    camera.Check();
  } catch (const OptionError& e) {
    bad(std::string("camera: ") + e.what());
  }
  if (keep != "all" && keep != "static" && keep != "movable")
    bad("unknown keep mode '" + keep.substr(0, 32) + "'");
  const bool binary = binaryDescriptors();
  int bytes = -1;
  const uint64_t class_bits = classes.allMask();
  for (size_t fi = 0; fi < frames.size(); ++fi) {
    const auto& f = frames[fi];
    const std::string where = "frame " + std::to_string(fi) + " ('" + f.name.substr(0, 64) + "')";
    if (!isValidRigid(f.T_world_cam, 1e-5)) bad(where + ": invalid pose");
    const size_t n = f.keypoints.size();
    if (f.labels.size() != n || f.landmark.size() != n)
      bad(where + ": per-keypoint array sizes differ");
    if (static_cast<size_t>(f.descriptors.rows) != n && !(n == 0 && f.descriptors.empty()))
      bad(where + ": descriptor rows do not match keypoints");
    if (n > 0) {
      if (f.descriptors.type() != (binary ? CV_8U : CV_32F))
        bad(where + ": descriptor type does not match the norm");
      const int b = descriptorBytes(f.descriptors);
      if (bytes >= 0 && b != bytes) bad(where + ": descriptor width differs between frames");
      bytes = b;
      if (!binary) {
        for (int r = 0; r < f.descriptors.rows; ++r)
          for (int c = 0; c < f.descriptors.cols; ++c)
            if (!std::isfinite(f.descriptors.at<float>(r, c)))
              bad(where + ": descriptor not finite");
      }
    }
    for (size_t i = 0; i < n; ++i) {
      const auto& kp = f.keypoints[i];
      if (!std::isfinite(kp.pt.x) || !std::isfinite(kp.pt.y) || kp.pt.x < -1 || kp.pt.y < -1 ||
          kp.pt.x > camera.width + 1 || kp.pt.y > camera.height + 1)
        bad(where + ": keypoint " + std::to_string(i) + " outside the image");
      if ((f.labels[i] & ~class_bits) != 0)
        bad(where + ": keypoint " + std::to_string(i) + " has an unknown class");
      const int l = f.landmark[i];
      if (l < -1 || l >= static_cast<int>(landmarks.size()))
        bad(where + ": keypoint " + std::to_string(i) + ": landmark index out of range");
    }
  }
  size_t linked = 0;
  for (size_t li = 0; li < landmarks.size(); ++li) {
    const auto& l = landmarks[li];
    const std::string where = "landmark " + std::to_string(li);
    if (!l.position.allFinite()) bad(where + ": position not finite");
    if (l.class_id != -1 && classes.findById(l.class_id) == nullptr) bad(where + ": unknown class");
    if (!std::isfinite(l.vote_share) || l.vote_share < 0 || l.vote_share > 1)
      bad(where + ": vote share out of [0, 1]");
    if (!std::isfinite(l.reprojection_error) || l.reprojection_error < 0)
      bad(where + ": reprojection error not finite and >= 0");
    if (l.observations.size() < 2) bad(where + ": fewer than two observations");
    for (const auto& o : l.observations) {
      if (o.frame < 0 || o.frame >= static_cast<int>(frames.size()))
        bad(where + ": observation frame out of range");
      const auto& f = frames[o.frame];
      if (o.keypoint < 0 || o.keypoint >= static_cast<int>(f.size()))
        bad(where + ": observation keypoint out of range");
      if (f.landmark[o.keypoint] != static_cast<int>(li))
        bad(where + ": observation and keypoint disagree");
    }
    linked += l.observations.size();
  }
  size_t kp_linked = 0;
  for (const auto& f : frames)
    for (int l : f.landmark) kp_linked += l >= 0;
  if (kp_linked != linked) bad("keypoint->landmark links do not match the observations");
  if (!vocabulary.empty()) {
    if (bytes >= 0 && vocabulary.descriptorBytes() != bytes)
      bad("vocabulary descriptor width does not match the map's");
    if ((vocabulary.type() == DescriptorType::kBinary) != binary)
      bad("vocabulary descriptor type does not match the map's");
    if (database.size() != frames.size()) bad("database size differs from the frame count");
    if (database.numWords() != vocabulary.numWords())
      bad("database word count differs from the vocabulary's");
  }
}

void requireMapExtractor(const SparseMap& map, const ExtractorOptions& options, bool force) {
  if (force || map.extractor.toJson() == options.toJson()) return;
  throw OptionError("extractor settings " + options.toJson().dump() + " differ from the map's " +
                    map.extractor.toJson().dump() + " (force to override)");
}

std::string serializeMap(const SparseMap& map) {
  proto::MapData p;
  toProto(map, &p);
  std::string payload;
  if (!p.SerializeToString(&payload)) throw InputError("cannot serialize the map");
  return wrap(kMapMagic, "map", std::move(payload));
}

SparseMap parseMap(const std::string& bytes, const std::string& source) {
  const std::string payload = unwrap(bytes, kMapMagic, "map", source);
  proto::MapData p;
  if (!p.ParseFromString(payload)) fail(source, "map payload cannot be parsed");
  return fromProto(p, source);
}

void saveMap(const std::filesystem::path& path, const SparseMap& map) {
  map.validate("map to save as " + path.string());
  writeFileAtomic(path, serializeMap(map));
}

SparseMap loadMap(const std::filesystem::path& path) {
  return parseMap(readFile(path), path.string());
}

void saveVocabulary(const std::filesystem::path& path, const VocabularyTree& vocabulary) {
  if (vocabulary.empty()) throw InputError("cannot save an empty vocabulary to " + path.string());
  proto::VocabularyData p;
  toProto(vocabulary, &p);
  std::string payload;
  if (!p.SerializeToString(&payload)) throw InputError("cannot serialize the vocabulary");
  writeFileAtomic(path, wrap(kVocabMagic, "vocabulary", std::move(payload)));
}

VocabularyTree loadVocabulary(const std::filesystem::path& path) {
  const std::string source = path.string();
  const std::string payload = unwrap(readFile(path), kVocabMagic, "vocabulary", source);
  proto::VocabularyData p;
  if (!p.ParseFromString(payload)) fail(source, "vocabulary payload cannot be parsed");
  VocabularyTree t = fromProto(p, source);
  if (t.empty()) fail(source, "empty vocabulary");
  return t;
}

MapSectionBytes mapSectionBytes(const SparseMap& map) {
  proto::MapData p;
  toProto(map, &p);
  MapSectionBytes s;
  for (const auto& f : p.frames()) {
    s.keypoints += f.keypoints().ByteSizeLong();
    s.descriptors += f.descriptors().size();
    proto::Frame tmp;
    *tmp.mutable_labels() = f.labels();
    s.labels += tmp.ByteSizeLong();
    tmp.Clear();
    *tmp.mutable_landmark() = f.landmark();
    s.keypoint_landmarks += tmp.ByteSizeLong();
    s.frame_meta += f.ByteSizeLong();
  }
  s.frame_meta -= s.keypoints + s.descriptors + s.labels + s.keypoint_landmarks;
  for (const auto& l : p.landmarks()) s.landmarks += l.ByteSizeLong();
  s.vocabulary = p.vocabulary().ByteSizeLong();
  s.database = p.database().ByteSizeLong();
  s.total = serializeMap(map).size();
  s.header = s.total - (s.frame_meta + s.keypoints + s.descriptors + s.labels +
                        s.keypoint_landmarks + s.landmarks + s.vocabulary + s.database);
  return s;
}

SparseMap pruneMap(const SparseMap& map, uint64_t class_mask, const std::string& keep_name) {
  SparseMap out;
  out.camera = map.camera;
  out.extractor = map.extractor;
  out.descriptor_norm = map.descriptor_norm;
  out.classes = map.classes;
  out.vocabulary = map.vocabulary;
  out.keep = keep_name;
  out.build = map.build;
  // Landmarks kept: class in the mask.
  std::vector<int> lm_new(map.landmarks.size(), -1);
  // Keypoint remapping per frame.
  std::vector<std::vector<int>> kp_new(map.frames.size());
  for (size_t fi = 0; fi < map.frames.size(); ++fi) {
    const auto& f = map.frames[fi];
    auto& remap = kp_new[fi];
    remap.assign(f.size(), -1);
    int next = 0;
    for (size_t i = 0; i < f.size(); ++i)
      if ((f.labels[i] & class_mask) != 0) remap[i] = next++;
  }
  for (size_t li = 0; li < map.landmarks.size(); ++li) {
    const auto& l = map.landmarks[li];
    if (l.class_id < 0 || ((class_mask >> l.class_id) & 1u) == 0) continue;
    Landmark nl = l;
    nl.observations.clear();
    for (const auto& o : l.observations)
      if (kp_new[o.frame][o.keypoint] >= 0)
        nl.observations.push_back({o.frame, kp_new[o.frame][o.keypoint]});
    if (nl.observations.size() < 2) continue;
    lm_new[li] = static_cast<int>(out.landmarks.size());
    out.landmarks.push_back(std::move(nl));
  }
  for (size_t fi = 0; fi < map.frames.size(); ++fi) {
    const auto& f = map.frames[fi];
    MapFrame nf;
    nf.name = f.name;
    nf.timestamp_ns = f.timestamp_ns;
    nf.T_world_cam = f.T_world_cam;
    std::vector<int> rows;
    for (size_t i = 0; i < f.size(); ++i) {
      if (kp_new[fi][i] < 0) continue;
      nf.keypoints.push_back(f.keypoints[i]);
      nf.labels.push_back(f.labels[i]);
      const int l = f.landmark[i];
      nf.landmark.push_back(l >= 0 ? lm_new[l] : -1);
      rows.push_back(static_cast<int>(i));
    }
    if (!rows.empty()) {
      nf.descriptors.create(static_cast<int>(rows.size()), f.descriptors.cols,
                            f.descriptors.type());
      for (size_t r = 0; r < rows.size(); ++r)
        f.descriptors.row(rows[r]).copyTo(nf.descriptors.row(static_cast<int>(r)));
    }
    out.frames.push_back(std::move(nf));
  }
  // Observations of dropped landmarks were unlinked above; links of kept landmarks whose
  // observation was dropped are impossible (an observation is dropped only with its keypoint).
  out.rebuildDatabase();
  out.build["pruned"] = {{"keep", keep_name}, {"class_mask", class_mask}};
  out.validate("pruned map");
  return out;
}

nlohmann::json mapInfo(const SparseMap& map) {
  nlohmann::json j;
  size_t keypoints = 0, labelled = 0;
  for (const auto& f : map.frames) {
    keypoints += f.size();
    for (auto l : f.labels) labelled += l != 0;
  }
  j["frames"] = map.frames.size();
  j["keypoints"] = keypoints;
  j["labelled_keypoints"] = labelled;
  j["landmarks"] = map.landmarks.size();
  j["observations"] = map.numObservations();
  j["keep"] = map.keep;
  j["extractor"] = map.extractor.toJson();
  j["camera"] = cameraToJson(map.camera);
  j["vocabulary"] = {{"words", map.vocabulary.numWords()},
                     {"nodes", map.vocabulary.numNodes()},
                     {"branching", map.vocabulary.branching()},
                     {"depth", map.vocabulary.depth()}};
  nlohmann::json per_class = nlohmann::json::object();
  for (const auto& [id, n] : map.landmarksPerClass()) {
    const auto* c = map.classes.findById(id);
    per_class[id < 0 ? "none" : (c ? c->name : std::to_string(id))] = n;
  }
  j["landmarks_per_class"] = per_class;
  j["bytes"] = mapSectionBytes(map).toJson();
  j["memory_bytes"] = map.memoryBytes();
  return j;
}

std::string mapInfoText(const SparseMap& map) {
  const auto j = mapInfo(map);
  std::ostringstream o;
  o << "frames        " << j["frames"] << "\n"
    << "keypoints     " << j["keypoints"] << " (" << j["labelled_keypoints"] << " labelled)\n"
    << "landmarks     " << j["landmarks"] << "\n"
    << "observations  " << j["observations"] << "\n"
    << "keep          " << map.keep << "\n"
    << "extractor     " << map.extractor.toJson().dump() << "\n"
    << "camera        " << cameraModelName(map.camera.model) << " " << map.camera.width << "x"
    << map.camera.height << "\n"
    << "vocabulary    " << map.vocabulary.numWords() << " words (branching "
    << map.vocabulary.branching() << ", depth " << map.vocabulary.depth() << ")\n"
    << "landmarks per class:\n";
  for (const auto& [name, n] : j["landmarks_per_class"].items())
    o << "  " << name << " " << n << "\n";
  o << "bytes per section:\n";
  for (const auto& [name, n] : j["bytes"].items()) o << "  " << name << " " << n << "\n";
  o << "memory (in RAM, approx.) " << j["memory_bytes"] << " bytes\n";
  return o.str();
}

}  // namespace semloc
