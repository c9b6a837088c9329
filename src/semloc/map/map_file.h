#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "semloc/map/sparse_map.h"
#include "semloc/retrieval/vocab_tree.h"

namespace semloc {

// Version of the map file format (map.proto). Version 2 adds the label words of class ids >= 64;
// a map whose class ids are all < 64 is written as version 1 (the layout before), so maps of the
// ISS classes stay byte-identical; both are read, other versions are refused.
constexpr uint32_t kMapFormatVersion = 2;
constexpr uint32_t kMapFormatVersionNarrowLabels = 1;

// A map file is a proto::MapFile envelope (magic, version, kind, FNV-1a 64 checksum of the
// payload) around a serialized proto::MapData; a vocabulary file the same around a
// proto::VocabularyData.

// How much of a map to keep in memory when it loads.
struct MapLoadOptions {
  // Drop every keypoint (with its descriptor and labels) that no landmark observes, renumbering
  // the observations. Localization reads nothing else (matching is against landmarks and
  // retrieval uses the stored database), so its results are the same while the map takes about
  // a third of the memory (docs/MAP_FORMAT.md). Such a map is for reading: saved, it would lack
  // the dropped keypoints, whose words its stored database still counts.
  bool landmark_keypoints_only = false;
};

// Writes the map atomically (temporary file + rename). Throws InputError.
void saveMap(const std::filesystem::path& path, const SparseMap& map);
// Reads and validates a map as a stream, frame by frame (the file is never held whole in
// memory); throws InputError naming the file and the problem.
SparseMap loadMap(const std::filesystem::path& path, const MapLoadOptions& options = {});
// The serialized bytes (what saveMap writes) and their parser (`source` names the input).
std::string serializeMap(const SparseMap& map);
SparseMap parseMap(const std::string& bytes, const std::string& source,
                   const MapLoadOptions& options = {});

// Bytes of each part of a serialized map (what `semloc map info` prints).
struct MapSectionBytes {
  size_t header = 0;  // camera, extractor, classes, build settings, envelope
  size_t frame_meta = 0, keypoints = 0, descriptors = 0, labels = 0, keypoint_landmarks = 0;
  size_t landmarks = 0, vocabulary = 0, database = 0;
  size_t total = 0;
  nlohmann::json toJson() const;
};
MapSectionBytes mapSectionBytes(const SparseMap& map);

// A vocabulary alone, so that one vocabulary serves many maps.
void saveVocabulary(const std::filesystem::path& path, const VocabularyTree& vocabulary);
VocabularyTree loadVocabulary(const std::filesystem::path& path);

}  // namespace semloc
