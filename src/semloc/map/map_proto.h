#pragma once

// The map file's schema (map.proto) to and from the in-memory model. Internal to the library
// (the generated map.pb.h is not installed): map_file.h is the interface.

#include <string>
#include <vector>

#include "semloc/map/map.pb.h"
#include "semloc/map/sparse_map.h"
#include "semloc/retrieval/vocab_tree.h"

namespace semloc {

void toProto(const SparseMap& map, proto::MapData* p);
// Checks every field it converts and validates the map; throws InputError naming `source`.
SparseMap fromProto(const proto::MapData& p, const std::string& source);
// The same with the frames already converted (`p`'s own frames are ignored): the streaming
// reader (map_stream.h) converts them one at a time as it reads them.
SparseMap fromProto(const proto::MapData& p, std::vector<MapFrame> frames,
                    const std::string& source);

// How the map's descriptors are stored (MapData's descriptor fields); throws InputError naming
// `source` unless type, norm and width agree.
struct MapDescriptorFormat {
  bool binary = false;
  int bytes = 0;  // per descriptor row
  bool operator==(const MapDescriptorFormat&) const = default;
};
MapDescriptorFormat descriptorFormatFromProto(const proto::MapData& p, const std::string& source);
// One frame, checked; `where` names it in errors.
MapFrame frameFromProto(const proto::Frame& pf, const MapDescriptorFormat& format,
                        const std::string& where);

void toProto(const VocabularyTree& vocabulary, proto::VocabularyData* p);
// An empty vocabulary when the message has no nodes. Throws InputError naming `source`.
VocabularyTree fromProto(const proto::VocabularyData& p, const std::string& source);

}  // namespace semloc
