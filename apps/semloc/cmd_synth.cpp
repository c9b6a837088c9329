#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/synth/contact_sheet.h"
#include "semloc/synth/generator.h"
#include "semloc/util/atomic_file.h"

namespace semloc::cli {

namespace {

struct SynthArgs {
  std::string out;
  uint64_t seed = SynthOptions{}.seed;
  std::string changes = changeLevelName(SynthOptions{}.changes);
  std::string size = "640x480";
  std::string sequences;
  int frames = SynthOptions{}.frames;
  int map_frames = SynthOptions{}.map_frames;
  int motion_blur = 1;
  int threads = 0;
  int stats_frames = SynthOptions{}.stats_frames;
  std::string textures = SynthOptions{}.texture_dir;
  std::string contact_sheet;
};

void runSynth(const SynthArgs& a) {
  SynthOptions o;
  o.seed = a.seed;
  o.changes = changeLevelFromName(a.changes);
  parseSynthSize(a.size, o.width, o.height);
  if (!a.sequences.empty()) o.sequences = splitList(a.sequences);
  o.frames = a.frames;
  o.map_frames = a.map_frames;
  o.motion_blur_samples = a.motion_blur;
  o.threads = a.threads;
  o.stats_frames = a.stats_frames;
  o.texture_dir = a.textures;
  const SynthSummary s = generateSynthDataset(o, a.out, terminalProgress("synth"));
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
  cmd->add_option("--seed", args->seed, "Scene/noise seed (same seed = identical files)");
  cmd->add_option("--changes", args->changes, "Change level of the query sessions")
      ->check(CLI::IsMember({"none", "light", "heavy"}));
  cmd->add_option("--size", args->size, "Raw image size: 640x480 or 1280x960")
      ->check(CLI::IsMember({"640x480", "1280x960"}));
  cmd->add_option("--sequences", args->sequences,
                  "Comma-separated query sequences (default: all eight)");
  cmd->add_option("--frames", args->frames, "Frames per query sequence");
  cmd->add_option("--map-frames", args->map_frames, "Frames of the year-0 mapping survey");
  cmd->add_option("--motion-blur", args->motion_blur, "Sub-poses averaged per frame (1 = off)");
  cmd->add_option("--threads", args->threads, "Worker threads (0 = all cores)");
  cmd->add_option("--stats-frames", args->stats_frames,
                  "Frames per sequence for the realism statistics (0 = off)");
  cmd->add_option("--textures", args->textures,
                  "Folder of real ISS images for wall textures (missing = procedural)");
  cmd->add_option("--contact-sheet", args->contact_sheet,
                  "Also write a contact sheet (PNG/JPEG) of map and query frames with their boxes");
  cmd->callback([args] { runSynth(*args); });
}

}  // namespace semloc::cli
