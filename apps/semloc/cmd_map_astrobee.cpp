// `semloc map import-astrobee | export-astrobee`: Astrobee's sparse maps in and out.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/io/astrobee_map_file.h"
#include "semloc/map/astrobee_map.h"
#include "semloc/map/map_file.h"
#include "semloc/util/stopwatch.h"

namespace semloc::cli {

namespace {

void registerImportAstrobee(CLI::App* map_cmd) {
  struct ImportArgs {
    std::string in, out;
    AstrobeeImportOptions o;
  };
  auto a = std::make_shared<ImportArgs>();
  auto* cmd = map_cmd->add_subcommand(
      "import-astrobee", "Convert an Astrobee sparse map (.map, protobuf) to a semloc map");
  cmd->add_option("MAP", a->in, "Astrobee map file")->required();
  cmd->add_option("-o,--out", a->out, "semloc map file to write")->required();
  addSeedOption(cmd, {&a->o.vocabulary.seed}, "Seed of the vocabulary");
  cmd->callback([a] {
    const Stopwatch t;
    const AstrobeeImportResult r = mapFromAstrobee(readAstrobeeMap(a->in), a->o, a->in);
    saveMap(a->out, r.map);
    const auto& s = r.stats;
    std::cout << "detector " << r.map.build["astrobee"]["detector"].get<std::string>()
              << ", frames " << s.frames << ", features " << s.features << "\nlandmarks "
              << s.landmarks << " (" << s.observations << " observations, median reprojection "
              << s.median_reprojection_px << " px; " << s.dropped_matches
              << " duplicate matches and " << s.dropped_landmarks
              << " empty landmarks dropped)\nAstrobee vocabulary: " << s.vocabulary << "\nwrote "
              << a->out << " (" << std::filesystem::file_size(a->out) << " bytes, " << t.seconds()
              << " s)\n";
    const std::string foreign = foreignAstrobeeDetector(r.map);
    if (!foreign.empty())
      std::cerr << "semloc: note: semloc cannot reproduce Astrobee's " << foreign
                << " features: the map converts, labels, prunes and exports, but does not "
                   "localize\n";
  });
}

void registerExportAstrobee(CLI::App* map_cmd) {
  struct ExportArgs {
    std::string in, out;
  };
  auto a = std::make_shared<ExportArgs>();
  auto* cmd = map_cmd->add_subcommand(
      "export-astrobee", "Write a map as an Astrobee sparse map (.map) for Astrobee's tools");
  cmd->add_option("MAP", a->in, "semloc map file")->required();
  cmd->add_option("-o,--out", a->out, "Astrobee map file to write")->required();
  cmd->callback([a] {
    const Stopwatch t;
    const AstrobeeMap m = mapToAstrobee(loadMap(a->in), a->in);
    writeAstrobeeMap(a->out, m);
    std::cout << "wrote " << a->out << ": detector " << m.detector << ", " << m.frames.size()
              << " frames, " << m.landmarks.size() << " landmarks, no vocabulary ("
              << std::filesystem::file_size(a->out) << " bytes, " << t.seconds() << " s)\n";
  });
}

}  // namespace

void registerMapAstrobee(CLI::App* map_cmd) {
  registerImportAstrobee(map_cmd);
  registerExportAstrobee(map_cmd);
}

}  // namespace semloc::cli
