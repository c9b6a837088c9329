// `semloc map from-colmap MODEL --database DB`: keypoints and descriptors from COLMAP's database.
#include <iostream>

#include "commands.h"
#include "semloc/map/map_file.h"
#include "semloc/util/stopwatch.h"

namespace semloc::cli {

std::shared_ptr<ColmapDatabaseArgs> addColmapDatabaseOptions(CLI::App* cmd, CLI::Option* images) {
  auto a = std::make_shared<ColmapDatabaseArgs>();
  auto* db = addPathOption(
      cmd, "--database", a->path,
      "COLMAP database (SQLite): its keypoints and SIFT descriptors instead of re-extracting "
      "(the map localizes with semloc's sift; no images read)");
  images->excludes(db);
  cmd->add_option_function<std::string>(
         "--database-normalization",
         [a](const std::string& n) {
           a->options.normalization = colmapSiftNormalizationFromName(n);
         },
         "--database: how COLMAP normalised its SIFT (SiftExtraction.normalization): l1-root "
         "(COLMAP's default) | l2")
      ->check(CLI::IsMember({"l1-root", "l2"}))
      ->default_str("l1-root")
      ->needs(db);
  return a;
}

void runFromColmapDatabase(const ColmapModel& model, const ColmapDatabaseArgs& db,
                           const std::optional<DetectionSet>& detections, const std::string& out) {
  const Stopwatch t;
  const ColmapDatabaseImportResult r =
      mapFromColmapDatabase(model, *db.path, db.options, detections);
  saveMap(out, r.map);
  const auto& s = r.stats;
  std::cout << "images " << s.images << ", keypoints " << s.keypoints
            << " (COLMAP's SIFT from the database)\nmodel points " << s.model_points << ": "
            << s.landmarks << " landmarks with " << s.observations << " observations, "
            << s.dropped_points << " points dropped (fewer than two)\nwrote " << out << " ("
            << std::filesystem::file_size(out) << " bytes, " << t.seconds()
            << " s); localize it with semloc's sift features\n";
}

std::shared_ptr<ColmapDatabaseArgs> addExportDatabaseOptions(CLI::App* cmd) {
  auto a = std::make_shared<ColmapDatabaseArgs>();
  auto* db = addPathOption(cmd, "--database", a->path,
                           "Also a COLMAP database: keypoints, sift descriptors (sift maps), the "
                           "tracks' matches as verified pairs (for colmap point_triangulator)");
  cmd->add_option_function<std::string>(
         "--database-normalization",
         [a](const std::string& n) {
           a->options.normalization = colmapSiftNormalizationFromName(n);
         },
         "--database: SIFT stored as l1-root (COLMAP's default) | l2")
      ->check(CLI::IsMember({"l1-root", "l2"}))
      ->default_str("l1-root")
      ->needs(db);
  return a;
}

void writeExportDatabase(const SparseMap& map, const ColmapModel& model,
                         const ColmapDatabaseArgs& db) {
  const size_t pairs = writeMapColmapDatabase(map, model, *db.path, db.options.normalization);
  std::cout << "wrote " << db.path->string() << ": " << model.images.size() << " images, " << pairs
            << " image pairs"
            << (map.extractor.name == "sift"
                    ? ", sift descriptors"
                    : " (no descriptors: the map's are " + map.extractor.name + ", not SIFT)")
            << "\n";
}

}  // namespace semloc::cli
