#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace semloc {

// Version of the synthetic scene generator. Bumped on every change to the defaults or to what a
// given seed renders, so that results on "the default synthetic dataset" stay comparable
// (docs/DATASET.md lists the history).
constexpr int kSynthGeneratorVersion = 3;

// How much the scene of a query session differs from the year-0 mapping session.
enum class ChangeLevel { kNone, kLight, kHeavy };
std::string changeLevelName(ChangeLevel level);
ChangeLevel changeLevelFromName(const std::string& name);  // throws OptionError

// Names of the query sequences, as in the Astrobee ISS dataset.
const std::vector<std::string>& synthSequenceNames();
// The mapping sequence's folder name.
inline const char* kMapSequenceName = "map_survey";

// The wall textures, SynthOptions::texture_dir:
//   ""            the default: the real ISS images shipped with semloc (data/iss-real, found by
//                 findData(), src/semloc/util/resource_paths.h); they define the default dataset;
//   "procedural"  procedural panels only (a different dataset);
//   DIR           the images (.jpg/.jpeg/.png, at least 200x200) in DIR.
inline constexpr const char* kProceduralTextures = "procedural";
inline constexpr const char* kDefaultTextureData = "iss-real";

// The folder to load texture images from, empty for procedural panels. Throws InputError when
// the default images or DIR are not found (the message says where it looked and how to fix it).
std::filesystem::path resolveSynthTextureDir(const std::string& texture_dir);

// Settings of `semloc synth`. The defaults are the main job's dataset.
struct SynthOptions {
  uint64_t seed = 1;
  ChangeLevel changes = ChangeLevel::kHeavy;
  int width = 640;  // raw (distorted) image size: 640x480 or 1280x960
  int height = 480;
  std::vector<std::string> sequences = synthSequenceNames();
  int frames = 40;              // per query sequence
  int map_frames = 200;         // year-0 mapping survey
  double rate_hz = 5.0;         // frame rate of every sequence
  int motion_blur_samples = 1;  // > 1: average this many sub-poses over the exposure
  double exposure_s = 0.03;     // exposure time for motion blur
  double noise_sigma = 1.5;     // read noise (gray levels); shot noise adds to it
  int threads = 0;              // 0 = all cores; output does not depend on it
  int stats_frames = 8;         // realism statistics: frames sampled per sequence (0 = off)
  bool changed_masks = false;   // write changed/ and changed_raw/ (changed-pixel ground truth)
  // Wall textures: "" = the shipped ISS images, "procedural", or a folder of images
  // (resolveSynthTextureDir). Never a silent switch: a missing folder is an error.
  std::string texture_dir;

  void Check() const;  // throws OptionError
  nlohmann::json toJson() const;
};

// Parses "640x480" / "1280x960"; throws OptionError for anything else.
void parseSynthSize(const std::string& text, int& width, int& height);

// Deterministic 64-bit mixing of a seed with stream identifiers (splitmix64 based).
uint64_t mixSeed(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0);

}  // namespace semloc
