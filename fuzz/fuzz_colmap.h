#pragma once
// The COLMAP model fuzz targets' one body (colmap_text, colmap_binary): the input is the three
// files of a model folder (cameras, images, points3D) joined by kColmapSplit; they are written to
// a scratch folder and read by readColmapModel (map from-colmap's reader); a model that reads
// gives semloc cameras and survives a write/read round trip in both forms.
#include <string>
#include <string_view>

#include "fuzz_input.h"
#include "semloc/io/colmap_model.h"

namespace semloc::fuzz {

inline constexpr std::string_view kColmapSplit = "\n--8<--\n";

inline int fuzzColmapModel(const uint8_t* data, size_t size, const std::string& ext) {
  const std::filesystem::path dir = scratchDir() / ("colmap" + ext);
  std::filesystem::create_directories(dir);
  std::string_view rest = asText(data, size);
  for (const char* name : {"cameras", "images", "points3D"}) {
    const size_t cut = rest.find(kColmapSplit);
    const std::string_view part = rest.substr(0, cut);
    std::error_code ec;
    std::filesystem::remove(dir / (name + ext), ec);
    if (!part.empty() || cut != std::string_view::npos)
      writeInput(reinterpret_cast<const uint8_t*>(part.data()), part.size(),
                 "colmap" + ext + "/" + name + ext);
    rest =
        cut == std::string_view::npos ? std::string_view() : rest.substr(cut + kColmapSplit.size());
  }
  expectCleanErrors([&] {
    const ColmapModel m = readColmapModel(dir);
    for (const auto& [id, c] : m.cameras) {
      try {
        cameraFromColmap(c, "fuzz");
      } catch (const InputError&) {  // a camera model semloc does not take
      }
    }
    const auto round = scratchDir() / "colmap_round";
    writeColmapText(round / "txt", m);
    writeColmapBinary(round / "bin", m);
    const ColmapModel t = readColmapModel(round / "txt"), b = readColmapModel(round / "bin");
    if (t.cameras.size() != m.cameras.size() || b.images.size() != m.images.size() ||
        b.points.size() != m.points.size())
      __builtin_trap();  // the round trip lost entries
  });
  return 0;
}

}  // namespace semloc::fuzz
