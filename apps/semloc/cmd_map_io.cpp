// `semloc map label | export-colmap | from-colmap`: semantic labels for an existing map, and
// COLMAP models in and out.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "semloc/io/colmap_model.h"
#include "semloc/map/colmap_map.h"
#include "semloc/map/map_file.h"
#include "semloc/map/map_label.h"
#include "semloc/semantic/detections.h"
#include "semloc/util/stopwatch.h"

namespace semloc::cli {

namespace {

void registerMapLabel(CLI::App* map_cmd) {
  struct LabelArgs {
    std::string in, detections, out;
  };
  auto a = std::make_shared<LabelArgs>();
  auto* cmd = map_cmd->add_subcommand(
      "label", "Label a map's keypoints and landmarks from a detections file (any map)");
  cmd->add_option("MAP", a->in, "Map file")->required();
  cmd->add_option("--detections", a->detections,
                  "Detections JSON keyed by the map's frame names (semloc map info lists them)")
      ->required();
  cmd->add_option("-o,--out", a->out, "Map file to write")->required();
  cmd->callback([a] {
    SparseMap m = loadMap(a->in);
    const DetectionSet d = loadDetections(a->detections);
    const MapLabelStats st = labelMap(m, d, a->detections);
    saveMap(a->out, m);
    std::cout << "frames with detections " << st.frames_with_detections << " of " << st.frames
              << "\nlabelled keypoints " << st.labelled_keypoints << " of " << st.keypoints
              << "\nlabelled landmarks " << st.labelled_landmarks << " of " << st.landmarks
              << "\nwrote " << a->out << " (" << std::filesystem::file_size(a->out) << " bytes)\n";
    if (st.frames_with_detections == 0)
      std::cerr << "semloc: warning: no frame of the map is in " << a->detections
                << " (keys must be the map's frame names)\n";
  });
}

void registerExportColmap(CLI::App* map_cmd) {
  struct ExportArgs {
    std::string in, out;
    bool binary = false;
  };
  auto a = std::make_shared<ExportArgs>();
  auto* cmd = map_cmd->add_subcommand("export-colmap",
                                      "Write a map as a COLMAP model (cameras, images, points3D)");
  cmd->add_option("MAP", a->in, "Map file")->required();
  cmd->add_option("OUT_DIR", a->out, "Model folder to write")->required();
  cmd->add_flag("--binary", a->binary, "Binary model (.bin) instead of text (.txt)");
  const auto db = addExportDatabaseOptions(cmd);
  cmd->callback([a, db] {
    const Stopwatch t;
    const SparseMap map = loadMap(a->in);
    const ColmapModel model = mapToColmap(map);
    if (db->path) writeExportDatabase(map, model, *db);
    if (a->binary) {
      writeColmapBinary(a->out, model);
    } else {
      writeColmapText(a->out, model);
    }
    std::cout << "wrote " << a->out << ": " << model.cameras.size() << " camera, "
              << model.images.size() << " images, " << model.points.size() << " points ("
              << t.seconds() << " s)\n";
  });
}

void registerFromColmap(CLI::App* map_cmd) {
  struct FromArgs {
    std::string model, images, out;
    std::optional<std::filesystem::path> detections;
    ColmapImportOptions o;
  };
  auto a = std::make_shared<FromArgs>();
  auto* cmd = map_cmd->add_subcommand(
      "from-colmap", "Build a semloc map from a COLMAP model (text or binary) and its images");
  cmd->add_option("MODEL_DIR", a->model, "COLMAP model folder (cameras, images, points3D)")
      ->required();
  auto* images = cmd->add_option("--images", a->images,
                                 "Image folder (the model's image names are relative to it)");
  cmd->add_option("-o,--out", a->out, "Map file to write")->required();
  addPathOption(cmd, "--detections", a->detections,
                "Detections JSON keyed by the model's image names (labels the map)");
  const auto db = addColmapDatabaseOptions(cmd, images);
  auto finish = addExtractorOptions(cmd, a->o.extractor.name, a->o.extractor.dynamic_min,
                                    a->o.extractor.dynamic_max);
  cmd->add_option("--max-features", a->o.extractor.max_features,
                  "Keep the N best keypoints (0 = extractor default)")
      ->capture_default_str();
  cmd->add_option("--max-distance-px", a->o.max_distance_px,
                  "Associate a model point with the nearest keypoint within this distance of its "
                  "reprojection (pixels)")
      ->capture_default_str();
  cmd->add_option("--threads", a->o.threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  addSeedOption(cmd, {&a->o.vocabulary.seed}, "Seed of the vocabulary");
  cmd->callback([a, finish, db] {
    finish();
    const Stopwatch t;
    const ColmapModel model = readColmapModel(a->model);
    std::optional<DetectionSet> dets;
    if (a->detections) dets = loadDetections(*a->detections);
    if (db->path) return runFromColmapDatabase(model, *db, dets, a->out);
    if (a->images.empty()) throw CLI::RequiredError("--images (or --database)");
    const ColmapImportResult r =
        mapFromColmap(model, a->images, a->o, dets, stageProgress("from-colmap"));
    saveMap(a->out, r.map);
    const auto& s = r.stats;
    std::cout << "images " << s.images << ", keypoints " << s.keypoints << "\nmodel points "
              << s.model_points << " (" << s.model_observations << " observations): " << s.landmarks
              << " landmarks with " << s.associated << " associated observations (median "
              << s.median_distance_px << " px), " << s.dropped_points
              << " points dropped (fewer than two)\nwrote " << a->out << " ("
              << std::filesystem::file_size(a->out) << " bytes, " << t.seconds() << " s)\n";
  });
}

}  // namespace

void registerMapIo(CLI::App* map_cmd) {
  registerMapLabel(map_cmd);
  registerExportColmap(map_cmd);
  registerFromColmap(map_cmd);
}

}  // namespace semloc::cli
