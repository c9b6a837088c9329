#include "semloc/synth/synth_options.h"

#include <algorithm>

#include "semloc/util/error.h"
#include "semloc/util/resource_paths.h"

namespace semloc {

std::string changeLevelName(ChangeLevel level) {
  switch (level) {
    case ChangeLevel::kNone:
      return "none";
    case ChangeLevel::kLight:
      return "light";
    case ChangeLevel::kHeavy:
      return "heavy";
  }
  return "unknown";
}

ChangeLevel changeLevelFromName(const std::string& name) {
  if (name == "none") return ChangeLevel::kNone;
  if (name == "light") return ChangeLevel::kLight;
  if (name == "heavy") return ChangeLevel::kHeavy;
  throw OptionError("unknown change level '" + name + "' (expected none, light or heavy)");
}

const std::vector<std::string>& synthSequenceNames() {
  static const std::vector<std::string> names = {"td_roll",
                                                 "td_pitch",
                                                 "td_yaw",
                                                 "ff_return_journey_forward",
                                                 "ff_return_journey_left",
                                                 "iva_kibo_trans",
                                                 "iva_kibo_rot",
                                                 "iva_ARtag"};
  return names;
}

std::filesystem::path resolveSynthTextureDir(const std::string& texture_dir) {
  if (texture_dir == kProceduralTextures) return {};
  if (!texture_dir.empty() && !std::filesystem::is_directory(texture_dir))
    throw InputError("synth: texture folder " + texture_dir +
                     " not found (--textures DIR, or --textures procedural)");
  return findData(kDefaultTextureData, texture_dir, "--textures DIR (or --textures procedural)");
}

void parseSynthSize(const std::string& text, int& width, int& height) {
  if (text == "640x480") {
    width = 640;
    height = 480;
  } else if (text == "1280x960") {
    width = 1280;
    height = 960;
  } else {
    throw OptionError("synth: --size must be 640x480 or 1280x960, not '" + text + "'");
  }
}

void SynthOptions::Check() const {
  require((width == 640 && height == 480) || (width == 1280 && height == 960),
          "synth: size must be 640x480 or 1280x960");
  require(frames >= 1 && frames <= 100000, "synth: frames must be in [1, 100000]");
  require(map_frames >= 2 && map_frames <= 100000, "synth: map frames must be in [2, 100000]");
  require(rate_hz > 0 && rate_hz <= 1000, "synth: rate must be in (0, 1000] Hz");
  require(motion_blur_samples >= 1 && motion_blur_samples <= 16,
          "synth: motion blur samples must be in [1, 16]");
  require(exposure_s >= 0 && exposure_s < 1.0 / rate_hz, "synth: exposure must be in [0, 1/rate)");
  require(noise_sigma >= 0 && noise_sigma <= 50, "synth: noise sigma must be in [0, 50]");
  require(threads >= 0 && threads <= 256, "synth: threads must be in [0, 256]");
  require(stats_frames >= 0, "synth: stats frames must be >= 0");
  const auto& known = synthSequenceNames();
  for (const auto& s : sequences)
    require(std::find(known.begin(), known.end(), s) != known.end(),
            "synth: unknown sequence '" + s + "'");
  for (size_t i = 0; i < sequences.size(); ++i)
    for (size_t j = i + 1; j < sequences.size(); ++j)
      require(sequences[i] != sequences[j], "synth: sequence '" + sequences[i] + "' listed twice");
}

nlohmann::json SynthOptions::toJson() const {
  nlohmann::json j = {{"seed", seed},
                      {"changes", changeLevelName(changes)},
                      {"width", width},
                      {"height", height},
                      {"sequences", sequences},
                      {"frames", frames},
                      {"map_frames", map_frames},
                      {"rate_hz", rate_hz},
                      {"motion_blur_samples", motion_blur_samples},
                      {"exposure_s", exposure_s},
                      {"noise_sigma", noise_sigma},
                      {"changed_masks", changed_masks}};
  // Only when not the default, so that the default dataset's settings stay as they were.
  if (!texture_dir.empty()) j["textures"] = texture_dir;
  return j;
}

uint64_t mixSeed(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  auto mix = [](uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  uint64_t h = mix(seed);
  h = mix(h ^ a);
  h = mix(h ^ (b + 0x632be59bd9b4e019ULL));
  h = mix(h ^ (c + 0x8cb92ba72f3d8dd7ULL));
  return h;
}

}  // namespace semloc
