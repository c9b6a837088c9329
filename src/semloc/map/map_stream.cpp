#include "semloc/map/map_stream.h"

#include <fcntl.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/stubs/logging.h>
#include <google/protobuf/wire_format_lite.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>
#include <utility>
#include <vector>

#include "semloc/map/map_ops.h"
#include "semloc/map/map_proto.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace pbio = google::protobuf::io;
using google::protobuf::internal::WireFormatLite;

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

constexpr uint32_t tagOf(int field, WireFormatLite::WireType type) {
  return (static_cast<uint32_t>(field) << 3) | static_cast<uint32_t>(type);
}

// proto::MapFile's fields (map.proto).
constexpr uint32_t kMagicTag = tagOf(1, WireFormatLite::WIRETYPE_LENGTH_DELIMITED);
constexpr uint32_t kVersionTag = tagOf(2, WireFormatLite::WIRETYPE_VARINT);
constexpr uint32_t kKindTag = tagOf(3, WireFormatLite::WIRETYPE_LENGTH_DELIMITED);
constexpr uint32_t kPayloadTag = tagOf(4, WireFormatLite::WIRETYPE_LENGTH_DELIMITED);
constexpr uint32_t kChecksumTag = tagOf(5, WireFormatLite::WIRETYPE_FIXED64);
// proto::MapData's repeated frames.
constexpr uint32_t kFrameTag = tagOf(7, WireFormatLite::WIRETYPE_LENGTH_DELIMITED);

// A string field of the envelope; the magic and the kind are short, so a long one is cut to
// what an error message shows.
bool readShortString(pbio::CodedInputStream& in, std::string* out) {
  uint32_t size = 0;
  if (!in.ReadVarint32(&size)) return false;
  const uint32_t keep = std::min<uint32_t>(size, 256);
  return in.ReadString(out, static_cast<int>(keep)) && in.Skip(static_cast<int>(size - keep));
}

// Hashes the next `size` bytes without holding them.
bool hashBytes(pbio::CodedInputStream& in, uint32_t size, uint64_t* hash) {
  uint64_t h = fnv1a64(nullptr, 0);
  while (size > 0) {
    const void* data = nullptr;
    int available = 0;
    if (!in.GetDirectBufferPointer(&data, &available) || available <= 0) return false;
    const uint32_t take = std::min<uint32_t>(size, static_cast<uint32_t>(available));
    h = fnv1a64(data, take, h);
    in.Skip(static_cast<int>(take));
    size -= take;
  }
  *hash = h;
  return true;
}

// One field of the envelope; false when it cannot be read.
bool readEnvelopeField(pbio::CodedInputStream& in, uint32_t tag, Envelope& e) {
  switch (tag) {
    case kMagicTag:
      return readShortString(in, &e.magic);
    case kKindTag:
      return readShortString(in, &e.kind);
    case kVersionTag:
      return in.ReadVarint32(&e.version);
    case kChecksumTag:
      return in.ReadLittleEndian64(&e.checksum);
    case kPayloadTag: {
      uint32_t size = 0;
      if (!in.ReadVarint32(&size)) return false;
      e.payload_offset = in.CurrentPosition();
      e.payload_size = size;
      return hashBytes(in, size, &e.payload_hash);
    }
    default:
      return WireFormatLite::SkipField(&in, tag);
  }
}

// A stream positioned at the payload, limited to it.
struct PayloadStream {
  std::unique_ptr<pbio::ZeroCopyInputStream> raw;
  std::unique_ptr<pbio::CodedInputStream> in;
};

PayloadStream openPayload(const StreamOpener& open, const Envelope& e, const std::string& source) {
  PayloadStream s;
  s.raw = open();
  s.in = std::make_unique<pbio::CodedInputStream>(s.raw.get());
  if (!s.in->Skip(static_cast<int>(e.payload_offset))) fail(source, "truncated while reading");
  s.in->PushLimit(static_cast<int>(e.payload_size));
  return s;
}

// Everything of a MapData but its frames, which arrive one at a time: the frames are converted
// as they come (and compacted when asked), the other fields gathered and parsed at the end.
class MapPayloadAssembler {
 public:
  MapPayloadAssembler(const std::string& source, const MapLoadOptions& options)
      : source_(source), options_(options), rest_out_(&rest_bytes_), rest_(&rest_out_) {}

  void frame(pbio::CodedInputStream& in) {
    uint32_t size = 0;
    if (!in.ReadVarint32(&size)) fail(source_, "map payload cannot be parsed");
    const auto limit = in.PushLimit(static_cast<int>(size));
    proto::Frame pf;
    if (!pf.ParseFromCodedStream(&in) || !in.ConsumedEntireMessage())
      fail(source_, "map payload cannot be parsed");
    in.PopLimit(limit);
    if (!format_) format_ = descriptorFormatFromProto(restSoFar(), source_);
    const std::string where = source_ + ": frame " + std::to_string(frames_.size());
    frames_.push_back(frameFromProto(pf, *format_, where));
    if (options_.landmark_keypoints_only) keypoint_map_.push_back(compact(frames_.back()));
  }

  void other(pbio::CodedInputStream& in, uint32_t tag) {
    if (!WireFormatLite::SkipField(&in, tag, &rest_)) fail(source_, "map payload cannot be parsed");
  }

  SparseMap finish() {
    proto::MapData p = restSoFar();
    if (format_ && !(descriptorFormatFromProto(p, source_) == *format_))
      fail(source_, "map payload cannot be parsed (descriptor format after the frames)");
    if (options_.landmark_keypoints_only) remapObservations(p);
    return fromProto(p, std::move(frames_), source_);
  }

 private:
  proto::MapData restSoFar() {
    rest_.Trim();
    proto::MapData p;
    if (!p.ParseFromString(rest_bytes_)) fail(source_, "map payload cannot be parsed");
    return p;
  }

  // Drops the frame's keypoints without a landmark; returns old -> new keypoint index (-1 gone).
  static std::vector<int> compact(MapFrame& f) {
    std::vector<int> map(f.size(), -1);
    std::vector<int> keep;
    for (size_t k = 0; k < f.size(); ++k)
      if (f.landmark[k] >= 0) {
        map[k] = static_cast<int>(keep.size());
        keep.push_back(static_cast<int>(k));
      }
    f = frameSubset(f, keep);
    return map;
  }

  // Renumbers the landmarks' observations after compaction; an observation of a dropped or
  // absent keypoint points outside its frame, which validation reports.
  void remapObservations(proto::MapData& p) const {
    for (auto& l : *p.mutable_landmarks()) {
      auto& obs = *l.mutable_observations();
      for (int i = 0; i + 1 < obs.size(); i += 2) {
        const uint32_t f = obs.Get(i), k = obs.Get(i + 1);
        int to = -1;
        if (f < keypoint_map_.size() && k < keypoint_map_[f].size()) to = keypoint_map_[f][k];
        obs.Set(i + 1, to < 0 ? UINT32_MAX : static_cast<uint32_t>(to));
      }
    }
  }

  const std::string& source_;
  const MapLoadOptions& options_;
  std::string rest_bytes_;
  pbio::StringOutputStream rest_out_;
  pbio::CodedOutputStream rest_;
  std::optional<MapDescriptorFormat> format_;
  std::vector<MapFrame> frames_;
  std::vector<std::vector<int>> keypoint_map_;  // per frame, when compacting
};

}  // namespace

uint64_t fnv1a64(const void* data, size_t size, uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

Envelope readEnvelope(const StreamOpener& open, const std::string& magic, const std::string& kind,
                      const std::string& source, uint32_t max_version) {
  const auto raw = open();
  pbio::CodedInputStream in(raw.get());
  Envelope e;
  bool any = false;
  for (uint32_t tag = in.ReadTag(); tag != 0; tag = in.ReadTag()) {
    any = true;
    if (!readEnvelopeField(in, tag, e))
      fail(source, "not a semloc " + kind + " file (cannot parse; truncated?)");
  }
  if (!in.ConsumedEntireMessage())
    fail(source, "not a semloc " + kind + " file (cannot parse; truncated?)");
  if (!any) fail(source, "empty file");
  if (e.magic != magic)
    fail(source, "not a semloc " + kind + " file (magic '" + e.magic.substr(0, 32) + "')");
  if (e.version < kMapFormatVersionNarrowLabels || e.version > max_version)
    fail(source, "unsupported format version " + std::to_string(e.version) +
                     " (this semloc reads versions " +
                     std::to_string(kMapFormatVersionNarrowLabels) + ".." +
                     std::to_string(max_version) + ")");
  if (e.kind != kind) fail(source, "holds a '" + e.kind.substr(0, 32) + "', expected a " + kind);
  if (e.payload_offset < 0) e.payload_hash = fnv1a64(nullptr, 0);
  if (e.payload_hash != e.checksum) fail(source, "checksum mismatch (file corrupt)");
  return e;
}

SparseMap readMapPayload(const StreamOpener& open, const Envelope& envelope,
                         const std::string& source, const MapLoadOptions& options) {
  // libprotobuf would print its own complaints (invalid UTF-8 in a string field) to stderr; the
  // failure reaches the caller as an InputError instead, and the library prints nothing.
  const google::protobuf::LogSilencer quiet;
  MapPayloadAssembler map(source, options);
  if (envelope.payload_offset >= 0) {
    PayloadStream s = openPayload(open, envelope, source);
    pbio::CodedInputStream& in = *s.in;
    for (uint32_t tag = in.ReadTag(); tag != 0; tag = in.ReadTag()) {
      if (tag == kFrameTag)
        map.frame(in);
      else
        map.other(in, tag);
    }
    if (!in.ConsumedEntireMessage()) fail(source, "map payload cannot be parsed");
  }
  return map.finish();
}

std::string readPayload(const StreamOpener& open, const Envelope& envelope,
                        const std::string& source) {
  std::string out;
  if (envelope.payload_offset < 0) return out;
  PayloadStream s = openPayload(open, envelope, source);
  if (!s.in->ReadString(&out, static_cast<int>(envelope.payload_size)))
    fail(source, "truncated while reading");
  return out;
}

StreamOpener fileOpener(const std::string& path) {
  checkInputFile(path);
  return [path]() -> std::unique_ptr<pbio::ZeroCopyInputStream> {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path + ": cannot open for reading (" + std::strerror(errno) + ")");
    auto s = std::make_unique<pbio::FileInputStream>(fd);
    s->SetCloseOnDelete(true);
    return s;
  };
}

StreamOpener bytesOpener(const std::string& bytes) {
  return [&bytes]() -> std::unique_ptr<pbio::ZeroCopyInputStream> {
    return std::make_unique<pbio::ArrayInputStream>(bytes.data(), static_cast<int>(bytes.size()));
  };
}

}  // namespace semloc
