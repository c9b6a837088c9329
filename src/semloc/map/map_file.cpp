#include "semloc/map/map_file.h"

#include <utility>

#include "semloc/map/map_proto.h"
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

std::string wrap(const std::string& magic, const std::string& kind, std::string payload,
                 uint32_t version) {
  proto::MapFile f;
  f.set_magic(magic);
  f.set_version(version);
  f.set_kind(kind);
  f.set_checksum(fnv1a64(payload));
  f.set_payload(std::move(payload));
  std::string out;
  if (!f.SerializeToString(&out)) throw InputError("cannot serialize " + kind);
  return out;
}

std::string unwrap(const std::string& bytes, const std::string& magic, const std::string& kind,
                   const std::string& source, uint32_t max_version) {
  proto::MapFile f;
  if (bytes.empty()) fail(source, "empty file");
  if (!f.ParseFromString(bytes))
    fail(source, "not a semloc " + kind + " file (cannot parse; truncated?)");
  if (f.magic() != magic)
    fail(source, "not a semloc " + kind + " file (magic '" + f.magic().substr(0, 32) + "')");
  if (f.version() < kMapFormatVersionNarrowLabels || f.version() > max_version)
    fail(source, "unsupported format version " + std::to_string(f.version()) +
                     " (this semloc reads versions " +
                     std::to_string(kMapFormatVersionNarrowLabels) + ".." +
                     std::to_string(max_version) + ")");
  if (f.kind() != kind)
    fail(source, "holds a '" + f.kind().substr(0, 32) + "', expected a " + kind);
  if (fnv1a64(f.payload()) != f.checksum()) fail(source, "checksum mismatch (file corrupt)");
  return std::move(*f.mutable_payload());
}

}  // namespace

nlohmann::json MapSectionBytes::toJson() const {
  return {{"header", header},       {"frame_meta", frame_meta},
          {"keypoints", keypoints}, {"descriptors", descriptors},
          {"labels", labels},       {"keypoint_landmarks", keypoint_landmarks},
          {"landmarks", landmarks}, {"vocabulary", vocabulary},
          {"database", database},   {"total", total}};
}

std::string serializeMap(const SparseMap& map) {
  proto::MapData p;
  toProto(map, &p);
  std::string payload;
  if (!p.SerializeToString(&payload)) throw InputError("cannot serialize the map");
  bool wide = false;
  for (const auto& f : p.frames()) wide = wide || f.label_words_per_keypoint() > 0;
  return wrap(kMapMagic, "map", std::move(payload),
              wide ? kMapFormatVersion : kMapFormatVersionNarrowLabels);
}

SparseMap parseMap(const std::string& bytes, const std::string& source) {
  const std::string payload = unwrap(bytes, kMapMagic, "map", source, kMapFormatVersion);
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
  writeFileAtomic(
      path, wrap(kVocabMagic, "vocabulary", std::move(payload), kMapFormatVersionNarrowLabels));
}

VocabularyTree loadVocabulary(const std::filesystem::path& path) {
  const std::string source = path.string();
  const std::string payload =
      unwrap(readFile(path), kVocabMagic, "vocabulary", source, kMapFormatVersionNarrowLabels);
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
    *tmp.mutable_label_words() = f.label_words();
    tmp.set_label_words_per_keypoint(f.label_words_per_keypoint());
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

}  // namespace semloc
