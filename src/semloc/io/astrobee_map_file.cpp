#include "semloc/io/astrobee_map_file.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "semloc/io/astrobee_map.pb.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;
namespace pb = astrobee_proto;
using google::protobuf::io::ArrayInputStream;
using google::protobuf::io::CodedInputStream;
using google::protobuf::io::CodedOutputStream;
using google::protobuf::io::StringOutputStream;

int AstrobeeMap::descriptorBytes() const {
  for (const auto& f : frames)
    if (f.size() > 0) return f.descriptors.cols;
  return 0;
}

namespace {

// "frame 3 of 10" style names of the messages.
std::string nth(const std::string& what, size_t i, size_t n) {
  return what + " " + std::to_string(i + 1) + " of " + std::to_string(n);
}

// Reads the size-prefixed messages of a file held in memory.
class MessageReader {
 public:
  MessageReader(const std::string& bytes, const std::string& source)
      : array_(bytes.data(), static_cast<int>(bytes.size())),
        in_(&array_),
        total_(bytes.size()),
        source_(source) {
    in_.SetTotalBytesLimit(std::numeric_limits<int>::max());
  }

  [[noreturn]] void fail(const std::string& what, const std::string& problem) const {
    throw InputError(source_ + ": " + what + ": " + problem);
  }

  // Parses the next message into `m`; `what` names it in errors.
  void read(google::protobuf::MessageLite& m, const std::string& what) {
    const size_t at = static_cast<size_t>(in_.CurrentPosition());
    if (at >= total_) fail(what, "truncated (the file ends before it)");
    uint32_t size = 0;
    if (!in_.ReadVarint32(&size)) fail(what, "truncated or corrupt size prefix");
    const size_t body = static_cast<size_t>(in_.CurrentPosition());
    if (size > total_ - body)
      fail(what, "truncated (" + std::to_string(size) + " bytes announced, " +
                     std::to_string(total_ - body) + " left)");
    const auto limit = in_.PushLimit(static_cast<int>(size));
    if (!m.ParsePartialFromCodedStream(&in_) || !in_.ConsumedEntireMessage())
      fail(what, "corrupt message (does not parse)");
    in_.PopLimit(limit);
    if (!m.IsInitialized())
      fail(what, "missing required fields (" + m.InitializationErrorString() + ")");
  }

  size_t left() const { return total_ - static_cast<size_t>(in_.CurrentPosition()); }

 private:
  ArrayInputStream array_;
  CodedInputStream in_;
  size_t total_;
  std::string source_;
};

bool finite(double v) { return std::isfinite(v); }

AstrobeeCamera cameraFromProto(const pb::CameraModel& c, const MessageReader& r) {
  const std::string what = "header (not an Astrobee sparse map?)";
  if (c.focal_length_size() != 2 || c.optical_offset_size() != 2 ||
      c.distorted_image_size_size() != 2 || c.undistorted_image_size_size() != 2)
    r.fail(what, "camera needs 2 focal lengths, 2 optical offsets and 2 image sizes");
  const int nd = c.distortion_size();
  if (nd != 0 && nd != 1 && nd != 4 && nd != 5)
    r.fail(what, "camera distortion has " + std::to_string(nd) + " values (0, 1, 4 or 5)");
  AstrobeeCamera cam;
  cam.fx = c.focal_length(0);
  cam.fy = c.focal_length(1);
  cam.cx = c.optical_offset(0);
  cam.cy = c.optical_offset(1);
  cam.width = c.distorted_image_size(0);
  cam.height = c.distorted_image_size(1);
  cam.undistorted_width = c.undistorted_image_size(0);
  cam.undistorted_height = c.undistorted_image_size(1);
  for (double d : c.distortion()) cam.distortion.push_back(d);
  bool ok = cam.fx > 0 && cam.fy > 0 && finite(cam.fx) && finite(cam.fy) && finite(cam.cx) &&
            finite(cam.cy) && cam.width > 0 && cam.height > 0 && cam.undistorted_width > 0 &&
            cam.undistorted_height > 0;
  for (double d : cam.distortion) ok = ok && finite(d);
  if (!ok) r.fail(what, "camera has a non-positive size or focal length, or a non-finite value");
  return cam;
}

void readHeader(MessageReader& r, AstrobeeMap& m, int& frames, int& landmarks) {
  pb::Map h;
  r.read(h, "header (not an Astrobee sparse map?)");
  if (h.num_frames() < 0 || h.num_landmarks() < 0)
    r.fail("header", "negative frame or landmark count");
  if (h.descriptor_depth() < CV_8U || h.descriptor_depth() > CV_64F)
    r.fail("header", "descriptor depth " + std::to_string(h.descriptor_depth()) +
                         " is no OpenCV depth (0..6)");
  m.detector = h.detector_name();
  if (h.has_descriptor_name()) m.descriptor_name = h.descriptor_name();
  m.descriptor_depth = h.descriptor_depth();
  m.camera = cameraFromProto(h.camera(), r);
  if (h.has_vocab_db()) m.vocab_db = static_cast<int>(h.vocab_db());
  if (h.has_orgbrisk_threshold()) m.orgbrisk_threshold = h.orgbrisk_threshold();
  m.histogram_equalization = h.histogram_equalization();
  frames = h.num_frames();
  landmarks = h.num_landmarks();
}

AstrobeeFrame frameFromProto(const pb::Frame& pf, int depth, int& row_bytes, const MessageReader& r,
                             const std::string& what) {
  AstrobeeFrame f;
  if (pf.has_name()) f.name = pf.name();
  const int n = pf.feature_size();
  bool any_scale = false, any_orientation = false;
  for (const auto& x : pf.feature()) {
    any_scale = any_scale || x.has_scale();
    any_orientation = any_orientation || x.has_orientation();
  }
  if (n > 0) {
    const int bytes = static_cast<int>(pf.feature(0).description().size());
    if (row_bytes < 0) row_bytes = bytes;
    if (bytes != row_bytes || bytes == 0 || bytes % static_cast<int>(CV_ELEM_SIZE1(depth)) != 0)
      r.fail(what, "descriptor of " + std::to_string(bytes) + " bytes (the map's are " +
                       std::to_string(row_bytes) + ", in elements of " +
                       std::to_string(CV_ELEM_SIZE1(depth)) + " bytes)");
    f.descriptors.create(n, row_bytes, CV_8U);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < n; ++i) {
    const pb::Feature& x = pf.feature(i);
    if (static_cast<int>(x.description().size()) != row_bytes)
      r.fail(what, "feature " + std::to_string(i) + " has a descriptor of " +
                       std::to_string(x.description().size()) + " bytes, not " +
                       std::to_string(row_bytes));
    if (!finite(x.x()) || !finite(x.y()))
      r.fail(what, "feature " + std::to_string(i) + " has a non-finite position");
    f.points.emplace_back(x.x(), x.y());
    std::memcpy(f.descriptors.ptr(i), x.description().data(), static_cast<size_t>(row_bytes));
    if (any_scale) f.scale.push_back(x.has_scale() ? x.scale() : nan);
    if (any_orientation) f.orientation.push_back(x.has_orientation() ? x.orientation() : nan);
  }
  if (pf.has_pose()) {
    const pb::Affine3d& a = pf.pose();
    Eigen::Matrix<double, 3, 4> T;
    T << a.r00(), a.r01(), a.r02(), a.t0(), a.r10(), a.r11(), a.r12(), a.t1(), a.r20(), a.r21(),
        a.r22(), a.t2();
    if (!T.allFinite()) r.fail(what, "non-finite pose");
    f.cam_t_world = T;
  }
  return f;
}

AstrobeeLandmark landmarkFromProto(const pb::Landmark& pl, const AstrobeeMap& m,
                                   const MessageReader& r, const std::string& what) {
  AstrobeeLandmark l;
  l.position = {pl.loc().x(), pl.loc().y(), pl.loc().z()};
  if (!l.position.allFinite()) r.fail(what, "non-finite position");
  for (const auto& mt : pl.match()) {
    const int fi = mt.camera_id(), k = mt.feature_id();
    if (fi < 0 || fi >= static_cast<int>(m.frames.size()))
      r.fail(what, "match to frame " + std::to_string(fi) + " (the map has " +
                       std::to_string(m.frames.size()) + ")");
    if (k < 0 || k >= static_cast<int>(m.frames[fi].size()))
      r.fail(what, "match to feature " + std::to_string(k) + " of frame " + std::to_string(fi) +
                       " (it has " + std::to_string(m.frames[fi].size()) + ")");
    l.matches.push_back({fi, k});
  }
  if (pl.has_cov()) {
    const pb::Covariance& c = pl.cov();
    l.covariance = std::array<double, 6>{c.r00(), c.r01(), c.r02(), c.r11(), c.r12(), c.r22()};
  }
  return l;
}

AstrobeeVocabulary readVocabulary(MessageReader& r) {
  AstrobeeVocabulary v;
  pb::DBoWVocab h;
  r.read(h, "vocabulary header");
  if (h.num_nodes() < 0 || h.num_words() < 0) r.fail("vocabulary header", "negative counts");
  v.k = h.k();
  v.l = h.l();
  v.scoring_type = h.scoring_type();
  v.weighting_type = h.weighting_type();
  for (int i = 0; i < h.num_nodes(); ++i) {
    pb::DBoWNode n;
    r.read(n, nth("vocabulary node", static_cast<size_t>(i), static_cast<size_t>(h.num_nodes())));
    v.nodes.push_back({n.node_id(), n.parent_id(), n.weight(), n.feature()});
  }
  for (int i = 0; i < h.num_words(); ++i) {
    pb::DBoWWord w;
    r.read(w, nth("vocabulary word", static_cast<size_t>(i), static_cast<size_t>(h.num_words())));
    v.words.push_back({w.word_id(), w.node_id()});
  }
  pb::DBoWDB db;
  r.read(db, "vocabulary database header");
  if (db.num_inverted_index() < 0) r.fail("vocabulary database header", "negative count");
  v.num_entries = db.num_entries();
  for (int i = 0; i < db.num_inverted_index(); ++i) {
    pb::DBoWInvertedIndexEntry e;
    r.read(e, nth("vocabulary index entry", static_cast<size_t>(i),
                  static_cast<size_t>(db.num_inverted_index())));
    v.inverted_index.push_back({e.word_id(), e.entry_id(), e.weight()});
  }
  return v;
}

// --- writing ---

void writeMessage(CodedOutputStream& out, const google::protobuf::MessageLite& m) {
  const size_t size = m.ByteSizeLong();
  out.WriteVarint32(static_cast<uint32_t>(size));
  m.SerializeWithCachedSizes(&out);
}

pb::Map headerToProto(const AstrobeeMap& m) {
  pb::Map h;
  if (m.descriptor_name) h.set_descriptor_name(*m.descriptor_name);
  h.set_detector_name(m.detector);
  h.set_descriptor_depth(m.descriptor_depth);
  h.set_num_frames(static_cast<int>(m.frames.size()));
  h.set_num_landmarks(static_cast<int>(m.landmarks.size()));
  if (m.vocab_db) h.set_vocab_db(static_cast<pb::Map::VocabDB>(*m.vocab_db));
  if (m.orgbrisk_threshold) h.set_orgbrisk_threshold(*m.orgbrisk_threshold);
  h.set_histogram_equalization(m.histogram_equalization);
  pb::CameraModel* c = h.mutable_camera();
  c->add_focal_length(m.camera.fx);
  c->add_focal_length(m.camera.fy);
  c->add_optical_offset(m.camera.cx);
  c->add_optical_offset(m.camera.cy);
  c->add_distorted_image_size(m.camera.width);
  c->add_distorted_image_size(m.camera.height);
  c->add_undistorted_image_size(m.camera.undistorted_width);
  c->add_undistorted_image_size(m.camera.undistorted_height);
  for (double d : m.camera.distortion) c->add_distortion(d);
  return h;
}

pb::Frame frameToProto(const AstrobeeFrame& f, int row_bytes) {
  pb::Frame pf;
  if (f.name) pf.set_name(*f.name);
  for (size_t i = 0; i < f.size(); ++i) {
    pb::Feature* x = pf.add_feature();
    x->set_x(f.points[i].x());
    x->set_y(f.points[i].y());
    x->set_description(reinterpret_cast<const char*>(f.descriptors.ptr(static_cast<int>(i))),
                       static_cast<size_t>(row_bytes));
    if (!f.scale.empty() && !std::isnan(f.scale[i])) x->set_scale(f.scale[i]);
    if (!f.orientation.empty() && !std::isnan(f.orientation[i]))
      x->set_orientation(f.orientation[i]);
  }
  if (f.cam_t_world) {
    const auto& T = *f.cam_t_world;
    pb::Affine3d* a = pf.mutable_pose();
    a->set_r00(T(0, 0));
    a->set_r01(T(0, 1));
    a->set_r02(T(0, 2));
    a->set_r10(T(1, 0));
    a->set_r11(T(1, 1));
    a->set_r12(T(1, 2));
    a->set_r20(T(2, 0));
    a->set_r21(T(2, 1));
    a->set_r22(T(2, 2));
    a->set_t0(T(0, 3));
    a->set_t1(T(1, 3));
    a->set_t2(T(2, 3));
  }
  return pf;
}

pb::Landmark landmarkToProto(const AstrobeeLandmark& l) {
  pb::Landmark pl;
  pl.mutable_loc()->set_x(l.position.x());
  pl.mutable_loc()->set_y(l.position.y());
  pl.mutable_loc()->set_z(l.position.z());
  for (const auto& mt : l.matches) {
    pb::Matching* x = pl.add_match();
    x->set_camera_id(mt.frame);
    x->set_feature_id(mt.feature);
  }
  if (l.covariance) {
    const auto& c = *l.covariance;
    pb::Covariance* pc = pl.mutable_cov();
    pc->set_r00(c[0]);
    pc->set_r01(c[1]);
    pc->set_r02(c[2]);
    pc->set_r11(c[3]);
    pc->set_r12(c[4]);
    pc->set_r22(c[5]);
  }
  return pl;
}

void writeVocabulary(CodedOutputStream& out, const AstrobeeVocabulary& v) {
  pb::DBoWVocab h;
  h.set_k(v.k);
  h.set_l(v.l);
  h.set_scoring_type(v.scoring_type);
  h.set_weighting_type(v.weighting_type);
  h.set_num_nodes(static_cast<int>(v.nodes.size()));
  h.set_num_words(static_cast<int>(v.words.size()));
  writeMessage(out, h);
  for (const auto& n : v.nodes) {
    pb::DBoWNode pn;
    pn.set_node_id(n.id);
    pn.set_parent_id(n.parent);
    pn.set_weight(n.weight);
    pn.set_feature(n.feature);
    writeMessage(out, pn);
  }
  for (const auto& w : v.words) {
    pb::DBoWWord pw;
    pw.set_word_id(w.id);
    pw.set_node_id(w.node);
    writeMessage(out, pw);
  }
  pb::DBoWDB db;
  db.set_num_entries(v.num_entries);
  db.set_num_inverted_index(static_cast<int>(v.inverted_index.size()));
  writeMessage(out, db);
  for (const auto& e : v.inverted_index) {
    pb::DBoWInvertedIndexEntry pe;
    pe.set_word_id(e.word);
    pe.set_entry_id(e.entry);
    pe.set_weight(e.weight);
    writeMessage(out, pe);
  }
}

// Throws InputError naming `path` unless the map can be written as Astrobee reads it.
void checkWritable(const fs::path& path, const AstrobeeMap& m) {
  const auto fail = [&](const std::string& problem) {
    throw InputError(path.string() + ": cannot write an Astrobee map: " + problem);
  };
  if (m.detector.empty()) fail("no detector name");
  if (m.descriptor_depth < CV_8U || m.descriptor_depth > CV_64F) fail("bad descriptor depth");
  const int nd = static_cast<int>(m.camera.distortion.size());
  if (nd != 0 && nd != 1 && nd != 4 && nd != 5) fail("camera distortion needs 0, 1, 4 or 5 values");
  if (m.vocab_db && *m.vocab_db == AstrobeeMap::kBinaryDb && !m.vocabulary)
    fail("the header announces a BINARYDB vocabulary but there is none");
  const int row_bytes = m.descriptorBytes();
  for (size_t fi = 0; fi < m.frames.size(); ++fi) {
    const AstrobeeFrame& f = m.frames[fi];
    const bool rows_ok =
        f.size() == 0 ||
        (f.descriptors.type() == CV_8U && f.descriptors.rows == static_cast<int>(f.size()) &&
         f.descriptors.cols == row_bytes && row_bytes > 0 && f.descriptors.isContinuous());
    if (!rows_ok) fail(nth("frame", fi, m.frames.size()) + ": descriptor rows do not match");
    if ((!f.scale.empty() && f.scale.size() != f.size()) ||
        (!f.orientation.empty() && f.orientation.size() != f.size()))
      fail(nth("frame", fi, m.frames.size()) + ": scale or orientation count");
  }
  for (size_t li = 0; li < m.landmarks.size(); ++li)
    for (const auto& mt : m.landmarks[li].matches)
      if (mt.frame < 0 || mt.frame >= static_cast<int>(m.frames.size()) || mt.feature < 0 ||
          mt.feature >= static_cast<int>(m.frames[mt.frame].size()))
        fail(nth("landmark", li, m.landmarks.size()) + ": match out of range");
}

}  // namespace

AstrobeeMap readAstrobeeMap(const fs::path& path) {
  const std::string bytes = readFile(path);
  MessageReader r(bytes, path.string());
  AstrobeeMap m;
  int frames = 0, landmarks = 0;
  readHeader(r, m, frames, landmarks);
  int row_bytes = -1;
  for (int i = 0; i < frames; ++i) {
    const std::string what = nth("frame", static_cast<size_t>(i), static_cast<size_t>(frames));
    pb::Frame pf;
    r.read(pf, what);
    m.frames.push_back(frameFromProto(pf, m.descriptor_depth, row_bytes, r, what));
  }
  for (int i = 0; i < landmarks; ++i) {
    const std::string what =
        nth("landmark", static_cast<size_t>(i), static_cast<size_t>(landmarks));
    pb::Landmark pl;
    r.read(pl, what);
    m.landmarks.push_back(landmarkFromProto(pl, m, r, what));
  }
  if (m.vocab_db && *m.vocab_db == AstrobeeMap::kBinaryDb) m.vocabulary = readVocabulary(r);
  if (r.left() != 0)
    r.fail("end", std::to_string(r.left()) + " unexpected bytes after the last message");
  return m;
}

void writeAstrobeeMap(const fs::path& path, const AstrobeeMap& m) {
  checkWritable(path, m);
  std::string bytes;
  {
    StringOutputStream stream(&bytes);
    CodedOutputStream out(&stream);
    writeMessage(out, headerToProto(m));
    const int row_bytes = m.descriptorBytes();
    for (const auto& f : m.frames) writeMessage(out, frameToProto(f, row_bytes));
    for (const auto& l : m.landmarks) writeMessage(out, landmarkToProto(l));
    if (m.vocab_db && *m.vocab_db == AstrobeeMap::kBinaryDb && m.vocabulary)
      writeVocabulary(out, *m.vocabulary);
    if (out.HadError()) throw InputError(path.string() + ": cannot serialize the Astrobee map");
  }
  writeFileAtomic(path, bytes);
}

}  // namespace semloc
