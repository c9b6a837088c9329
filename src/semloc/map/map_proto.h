#pragma once

// The map file's schema (map.proto) to and from the in-memory model. Internal to the library
// (the generated map.pb.h is not installed): map_file.h is the interface.

#include <string>

#include "semloc/map/map.pb.h"
#include "semloc/map/sparse_map.h"
#include "semloc/retrieval/vocab_tree.h"

namespace semloc {

void toProto(const SparseMap& map, proto::MapData* p);
// Checks every field it converts and validates the map; throws InputError naming `source`.
SparseMap fromProto(const proto::MapData& p, const std::string& source);

void toProto(const VocabularyTree& vocabulary, proto::VocabularyData* p);
// An empty vocabulary when the message has no nodes. Throws InputError naming `source`.
VocabularyTree fromProto(const proto::VocabularyData& p, const std::string& source);

}  // namespace semloc
