// Synthetic benchmark generator timing: world construction, single-core rendering speed at
// 640x480 and 1280x960, and the default dataset written with all cores.
// Usage: bench_synth [--full] [--out DIR]   (--full also writes the default dataset)
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "semloc/synth/generator.h"

namespace {

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  bool full = false;
  std::string out = "/tmp/semloc_bench_synth";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--full")) full = true;
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
  }
  const std::string textures = std::string(SEMLOC_SHARED_DIR) + "/data/iss-real";
  std::printf("%-34s %10s %10s\n", "case", "seconds", "frames/s");
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1280, 960}}) {
    semloc::SynthOptions o;
    o.width = w;
    o.height = h;
    o.texture_dir = textures;
    const auto t0 = std::chrono::steady_clock::now();
    semloc::SynthGenerator gen(o);
    const auto t1 = std::chrono::steady_clock::now();
    std::printf("%-34s %10.2f %10s\n", ("world + sessions " + std::to_string(w)).c_str(),
                seconds(t0, t1), "-");
    const int n = w == 640 ? 20 : 6;
    for (int i = 0; i < n; ++i) {
      const semloc::SynthFrame f = gen.renderFrame(i % gen.sessionCount(), i);
      if (f.gray.empty()) return 1;
    }
    const auto t2 = std::chrono::steady_clock::now();
    std::printf("%-34s %10.2f %10.2f\n",
                ("render 1 core " + std::to_string(w) + "x" + std::to_string(h)).c_str(),
                seconds(t1, t2), n / seconds(t1, t2));
  }
  if (full) {
    semloc::SynthOptions o;
    o.texture_dir = textures;
    const auto t0 = std::chrono::steady_clock::now();
    std::filesystem::remove_all(out);
    const semloc::SynthSummary s = semloc::generateSynthDataset(o, out);
    const auto t1 = std::chrono::steady_clock::now();
    std::printf("%-34s %10.2f %10.2f\n", "default dataset, all cores", seconds(t0, t1),
                s.frames / seconds(t0, t1));
    std::printf("%s", s.toText().c_str());
  }
  return 0;
}
