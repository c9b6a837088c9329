#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/synth/contact_sheet.h"
#include "semloc/synth/generator.h"
#include "semloc/util/atomic_file.h"

namespace semloc::cli {

namespace {

// The command's outputs; the dataset's settings are SynthOptions' own fields.
struct SynthArgs {
  std::string out, contact_sheet;
  SynthOptions o;
};

void runSynth(const SynthArgs& a) {
  const SynthSummary s = generateSynthDataset(a.o, a.out, terminalProgress("synth"));
  std::cout << s.toText();
  if (!a.contact_sheet.empty()) {
    writeImageAtomic(a.contact_sheet, makeContactSheet(a.out));
    std::cout << "wrote " << a.contact_sheet << "\n";
  }
}

}  // namespace

void registerSynth(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  auto* cmd = app.add_subcommand(
      "synth",
      "Generate the synthetic changing ISS-module benchmark (map survey + query sequences)");
  cmd->add_option("--out", args->out, "Output dataset folder")->required();
  SynthOptions& o = args->o;
  cmd->add_option("--seed", o.seed, "Scene/noise seed (same seed = identical files)")
      ->capture_default_str();
  cmd->add_option_function<std::string>(
         "--changes", [&o](const std::string& c) { o.changes = changeLevelFromName(c); },
         "Change level of the query sessions")
      ->check(CLI::IsMember({"none", "light", "heavy"}))
      ->default_str(changeLevelName(o.changes));
  cmd->add_option_function<std::string>(
         "--size", [&o](const std::string& s) { parseSynthSize(s, o.width, o.height); },
         "Raw image size: 640x480 or 1280x960")
      ->check(CLI::IsMember({"640x480", "1280x960"}))
      ->default_str(std::to_string(o.width) + "x" + std::to_string(o.height));
  cmd->add_option_function<std::string>(
         "--sequences", [&o](const std::string& s) { o.sequences = splitList(s); },
         "Comma-separated query sequences")
      ->default_str(joinList(o.sequences, ","));
  cmd->add_option("--frames", o.frames, "Frames per query sequence")->capture_default_str();
  cmd->add_option("--map-frames", o.map_frames, "Frames of the year-0 mapping survey")
      ->capture_default_str();
  cmd->add_option("--motion-blur", o.motion_blur_samples, "Sub-poses averaged per frame (1 = off)")
      ->capture_default_str();
  cmd->add_option("--threads", o.threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--stats-frames", o.stats_frames,
                  "Frames per sequence for the realism statistics (0 = off)")
      ->capture_default_str();
  cmd->add_flag("--changed-masks", o.changed_masks,
                "Also write changed/ and changed_raw/: per-frame changed-pixel ground truth (128 = "
                "changed rack-front region, 255 = moved/added object)");
  cmd->add_option("--textures", o.texture_dir,
                  "Wall textures: a folder of images, or 'procedural' (default: the ISS images "
                  "shipped in share/semloc/data/iss-real; SEMLOC_DATA=DIR overrides that)");
  cmd->add_option("--contact-sheet", args->contact_sheet,
                  "Also write a contact sheet (PNG/JPEG) of map and query frames with their boxes");
  cmd->callback([args] { runSynth(*args); });
}

}  // namespace semloc::cli
