// A user of the installed library: renders a small synthetic sequence with the shipped ISS
// textures (found through SEMLOC_DATA), builds a map from its first frames and localizes the
// last one (baseline mode). Prints the result; exit 0 when localized within 10 cm of the ground
// truth.
#include <semloc/io/image.h>
#include <semloc/localization/localizer.h>
#include <semloc/map/map_builder.h>
#include <semloc/map/map_sequence.h>
#include <semloc/synth/generator.h>
#include <semloc/version.h>

#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: locate_one WORK_DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  semloc::SynthOptions so;
  so.sequences = {"iva_kibo_trans"};
  so.frames = 6;
  so.map_frames = 2;
  so.stats_frames = 0;
  so.changes = semloc::ChangeLevel::kNone;
  so.threads = 2;
  semloc::generateSynthDataset(so, dir);

  semloc::SequenceSource src;
  src.dir = dir / "iva_kibo_trans";
  semloc::MapSequence seq = semloc::loadMapSequence(src);
  const semloc::SequenceImage query = seq.images.back();
  seq.images.pop_back();
  const semloc::SparseMap map = semloc::buildMap(seq, semloc::MapBuildOptions{}).map;

  semloc::LocalizerOptions lo;
  lo.mode = semloc::LocalizationMode::kBaseline;  // no detections given
  const semloc::Localizer localizer(map, lo);
  const semloc::LocalizationResult r = localizer.localize(semloc::loadGray(query.path), {});
  const double error_m = (r.T_world_cam.translation() - query.T_world_cam.translation()).norm();
  std::cout << "semloc " << semloc::kVersion << ": " << map.frames.size() << " map frames, "
            << map.landmarks.size() << " landmarks; " << query.name << ": "
            << (r.success ? "localized" : "not localized") << ", " << r.inliers << " inliers, "
            << error_m << " m from the ground truth\n";
  return r.success && error_m < 0.1 ? 0 : 1;
}
