#pragma once

// Reading map and vocabulary files as streams (internal to the library; map_file.h is the
// interface). A map is never held whole in memory while it loads: one pass over the file checks
// the envelope and hashes the payload, a second converts the payload's frames one at a time, so
// the peak is the loaded map plus one frame (not the file, its envelope copy and the parsed
// message besides, as when the file is read into a string first).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "semloc/map/map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/retrieval/vocab_tree.h"

namespace google::protobuf::io {
class ZeroCopyInputStream;
}

namespace semloc {

// Opens the bytes to read from their start; called once per pass.
using StreamOpener = std::function<std::unique_ptr<google::protobuf::io::ZeroCopyInputStream>()>;

// What a file's proto::MapFile envelope says, and where its payload lies.
struct Envelope {
  std::string magic, kind;
  uint32_t version = 0;
  uint64_t checksum = 0;      // as written
  uint64_t payload_hash = 0;  // FNV-1a 64 of the payload as read
  int64_t payload_offset = -1, payload_size = 0;
};

// Reads and checks the envelope (magic, version <= max_version, kind, checksum) in one pass;
// throws InputError naming `source`.
Envelope readEnvelope(const StreamOpener& open, const std::string& magic, const std::string& kind,
                      const std::string& source, uint32_t max_version);

// The map in the checked envelope's payload; throws InputError naming `source`.
SparseMap readMapPayload(const StreamOpener& open, const Envelope& envelope,
                         const std::string& source, const MapLoadOptions& options);

// The payload bytes themselves (for the small vocabulary files).
std::string readPayload(const StreamOpener& open, const Envelope& envelope,
                        const std::string& source);

// Openers over a file and over bytes in memory (which must outlive the opener's streams).
StreamOpener fileOpener(const std::string& path);
StreamOpener bytesOpener(const std::string& bytes);

// FNV-1a 64, the envelope's checksum.
uint64_t fnv1a64(const void* data, size_t size, uint64_t h = 0xcbf29ce484222325ull);

}  // namespace semloc
