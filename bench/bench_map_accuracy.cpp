// Landmark accuracy of maps built from a `semloc synth` dataset's map survey, against the
// generator's exact scene geometry (issue 5's check, on any survey size), plus the build log's
// per-stage timings when MAP.log.json is next to the map.
// Usage: bench_map_accuracy DATASET_DIR MAP [MAP...]
//   DATASET_DIR: written by `semloc synth` (its scene.json settings rebuild the same world)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "semloc/evaluation/map_accuracy.h"
#include "semloc/map/map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/synth/generator.h"
#include "semloc/synth/scene.h"
#include "semloc/util/error.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_map_accuracy DATASET_DIR MAP [MAP...]\n");
    return 2;
  }
  try {
    std::ifstream in(fs::path(argv[1]) / "scene.json");
    if (!in) throw semloc::InputError(std::string(argv[1]) + ": no scene.json");
    const nlohmann::json scene = nlohmann::json::parse(in);
    const nlohmann::json& s = scene.at("settings");
    semloc::SynthOptions o;
    o.seed = s.at("seed");
    o.changes = semloc::changeLevelFromName(s.at("changes"));
    o.width = s.at("width");
    o.height = s.at("height");
    o.sequences = s.at("sequences").get<std::vector<std::string>>();
    o.frames = s.at("frames");
    o.map_frames = s.at("map_frames");
    o.rate_hz = s.at("rate_hz");
    o.motion_blur_samples = s.at("motion_blur_samples");
    o.exposure_s = s.at("exposure_s");
    o.noise_sigma = s.at("noise_sigma");
    o.stats_frames = 0;
    const semloc::SynthGenerator gen(o);
    if (gen.world().toJson().at("objects") != scene.at("objects"))
      throw semloc::InputError(std::string(argv[1]) +
                               ": scene.json's objects differ from the regenerated world (other "
                               "textures or generator version?)");
    const semloc::SynthWorld& w = gen.world();
    const semloc::SceneState& state = gen.session(0).state;
    std::printf("%-40s %6s %9s %10s %9s %9s %9s %10s %10s\n", "map", "frames", "landmarks",
                "median cm", "p90 cm", "<3 cm %", "obs", "reproj px", "lm reproj");
    for (int i = 2; i < argc; ++i) {
      const semloc::SparseMap map = semloc::loadMap(argv[i]);
      const auto a = semloc::evaluateLandmarks(
          map, [&](const Eigen::Vector3d& p) { return semloc::distanceToSurface(w, state, p); });
      std::printf("%-40s %6zu %9zu %10.3f %9.3f %9.1f %9zu %10.3f %10.3f\n",
                  fs::path(argv[i]).filename().string().c_str(), map.frames.size(), a.landmarks,
                  a.median_distance_m * 100, a.p90_distance_m * 100, a.within_3cm * 100,
                  a.observations, a.median_reprojection_px, a.median_landmark_reprojection_px);
      std::ifstream log(std::string(argv[i]) + ".log.json");
      if (log) {
        const nlohmann::json j = nlohmann::json::parse(log);
        std::printf("    timings:");
        for (const auto& t : j.at("stats").at("timings"))
          std::printf(" %s %.2f s,", t.at("stage").get<std::string>().c_str(),
                      t.at("seconds").get<double>());
        std::printf(" total %.2f s\n", j.at("stats").at("total_seconds").get<double>());
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_map_accuracy: %s\n", e.what());
    return 2;
  }
  return 0;
}
