#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "semloc/detection/detect_images.h"
#include "semloc/map/colmap_db_map.h"
#include "semloc/matching/matcher.h"
#include "semloc/pipeline/class_passes.h"
#include "semloc/pipeline/hloc_pairs.h"

namespace semloc::cli {

// Each subcommand file registers its subcommand; the callback it installs does the work and
// throws semloc::InputError / OptionError on bad input (main maps them to exit code 2).
//
// Options are bound to the fields of the library's options structs (a struct held by the
// subcommand, default-constructed or taken from a library preset): each default is the struct's
// own, shown by --help (capture_default_str or default_str of the field), and the library checks
// the struct (its Check(), at its entry point).
void registerVersion(CLI::App& app);
void registerRelpose(CLI::App& app);
void registerEval(CLI::App& app);
void registerMap(CLI::App& app);  // map build | info | prune, vocab train
// map label | export-colmap | from-colmap (cmd_map_io.cpp), called by registerMap.
void registerMapIo(CLI::App* map_cmd);
// `map import-astrobee | export-astrobee` (cmd_map_astrobee.cpp).
void registerMapAstrobee(CLI::App* map_cmd);
void registerSynth(CLI::App& app);
void registerFeatures(CLI::App& app);
void registerLocalize(CLI::App& app);
void registerDemo(CLI::App& app);
void registerDataset(CLI::App& app);  // dataset from-bag
void registerDetect(CLI::App& app);

// Splits a comma-separated list, dropping empty items.
std::vector<std::string> splitList(const std::string& s);
// Joins with ", ".
std::string joinList(const std::vector<std::string>& items, const std::string& sep = ", ");

// Binds --features and --dynamic to an extractor's name and dynamic threshold bounds (the
// defaults shown are their current values). --dynamic is `off` or MIN:MAX
// (parseDynamicRange). Given with an extractor other than surf it is an error (the library's
// ExtractorOptions::Check); not given, its default holds for surf only, and the other extractors
// run without one. Call the returned function in the subcommand's callback before using them.
std::function<void()> addExtractorOptions(CLI::App* cmd, std::string& name, int& dynamic_min,
                                          int& dynamic_max);

// Binds --pre-passes and --pre-pass-budget to the pre mode's class passes (TwoViewOptions);
// `scope` prefixes the help texts (e.g. "--relpose: ").
void addPrePassOptions(CLI::App* cmd, semloc::PrePasses& passes, int& budget,
                       const std::string& scope = "");
// Binds --model (the learned extractor's model file; "" = the model search, findModel) and
// returns a finishing step to call after addExtractorOptions' one: with a learned extractor
// (xfeat) the matcher becomes mutual nearest neighbours (MatcherOptions::mutualNearest), with
// the command's --ratio when given, else no ratio test. matcher may be null (no matching).
std::function<void()> addModelOption(CLI::App* cmd, std::string& model, const std::string& name,
                                     MatcherOptions* matcher);

// Binds an optional path option (unset unless given).
CLI::Option* addPathOption(CLI::App* cmd, const std::string& name,
                           std::optional<std::filesystem::path>& path, const std::string& help);

// Binds --seed to every seed field given (one value for all of them; default: the first's).
CLI::Option* addSeedOption(CLI::App* cmd, std::initializer_list<uint64_t*> seeds,
                           const std::string& help);

// Inline detection (--detector M.onnx instead of a detections file): --detector,
// --detector-card, --detector-score, --detector-threads bound to `detector` (model empty unless
// --detector is given; the other options excludes `detections`, when given).
void addDetectorOptions(CLI::App* cmd, DetectorOptions& detector, CLI::Option* detections);
// Runs the detector over `images`, prints one line "detect: N images, median X ms per image" and
// returns the run (the boxes in the detector's classes).
DetectRun runInlineDetector(const DetectorOptions& detector,
                            const std::vector<DetectImage>& images);

// A progress reporter that draws "label done/total" on a terminal (stderr) and is silent
// when stderr is not a terminal.
std::function<void(size_t, size_t)> terminalProgress(const std::string& label);
// The same per stage, progress(stage, done, total): one bar "prefix: stage done/total" per
// stage (BuildProgress, DemoProgress).
std::function<void(const std::string&, size_t, size_t)> stageProgress(const std::string& prefix);

// hloc's matches for two-view pairs: --hloc-features FEATURES.h5 and --hloc-matches MATCHES.h5,
// both or neither (`files` set when both are given; the check runs in the returned callback).
std::function<void()> addHlocOptions(CLI::App* cmd, std::optional<semloc::HlocMatchFiles>& files,
                                     const std::string& scope = "");

// `map from-colmap --database DB [--database-normalization l1-root|l2]` (cmd_colmap_database.cpp):
// the options (--images not needed with --database) and the import from the database.
struct ColmapDatabaseArgs {
  std::optional<std::filesystem::path> path;
  semloc::ColmapDatabaseImportOptions options;
};
std::shared_ptr<ColmapDatabaseArgs> addColmapDatabaseOptions(CLI::App* cmd, CLI::Option* images);
// `map export-colmap MAP OUT --database DB`: the options and the writing of the database.
std::shared_ptr<ColmapDatabaseArgs> addExportDatabaseOptions(CLI::App* cmd);
void writeExportDatabase(const semloc::SparseMap& map, const semloc::ColmapModel& model,
                         const ColmapDatabaseArgs& db);
void runFromColmapDatabase(const semloc::ColmapModel& model, const ColmapDatabaseArgs& db,
                           const std::optional<semloc::DetectionSet>& detections,
                           const std::string& out);

}  // namespace semloc::cli
