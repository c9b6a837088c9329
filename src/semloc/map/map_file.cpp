#include "semloc/map/map_file.h"

#include <google/protobuf/stubs/logging.h>

#include <utility>

#include "semloc/map/map_proto.h"
#include "semloc/map/map_stream.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace {

constexpr const char* kMapMagic = "semloc-map";
constexpr const char* kVocabMagic = "semloc-vocabulary";

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

std::string wrap(const std::string& magic, const std::string& kind, std::string payload,
                 uint32_t version) {
  proto::MapFile f;
  f.set_magic(magic);
  f.set_version(version);
  f.set_kind(kind);
  f.set_checksum(fnv1a64(payload.data(), payload.size()));
  f.set_payload(std::move(payload));
  std::string out;
  if (!f.SerializeToString(&out)) throw InputError("cannot serialize " + kind);
  return out;
}

SparseMap readMap(const StreamOpener& open, const std::string& source,
                  const MapLoadOptions& options) {
  const Envelope e = readEnvelope(open, kMapMagic, "map", source, kMapFormatVersion);
  return readMapPayload(open, e, source, options);
}

VocabularyTree readVocabulary(const StreamOpener& open, const std::string& source) {
  const Envelope e =
      readEnvelope(open, kVocabMagic, "vocabulary", source, kMapFormatVersionNarrowLabels);
  proto::VocabularyData p;
  const google::protobuf::LogSilencer quiet;  // as readMapPayload: errors are InputErrors
  if (!p.ParseFromString(readPayload(open, e, source)))
    fail(source, "vocabulary payload cannot be parsed");
  VocabularyTree t = fromProto(p, source);
  if (t.empty()) fail(source, "empty vocabulary");
  return t;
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

SparseMap parseMap(const std::string& bytes, const std::string& source,
                   const MapLoadOptions& options) {
  if (bytes.empty()) fail(source, "empty file");
  return readMap(bytesOpener(bytes), source, options);
}

void saveMap(const std::filesystem::path& path, const SparseMap& map) {
  map.validate("map to save as " + path.string());
  writeFileAtomic(path, serializeMap(map));
}

SparseMap loadMap(const std::filesystem::path& path, const MapLoadOptions& options) {
  return readMap(fileOpener(path.string()), path.string(), options);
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
  return readVocabulary(fileOpener(path.string()), path.string());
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
