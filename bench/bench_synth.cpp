// Synthetic benchmark generator timing: world construction, single-core rendering speed at
// 640x480 and 1280x960, and the default dataset written with all cores.
// Usage: bench_synth [--full] [--kinds] [--out DIR]
//   --full   also writes the default dataset with all cores
//   --kinds  also prints SIFT feature density per object kind (default scene, every 3rd frame of a
//            30-frame map and 6-frame queries)
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "semloc/features/extractor.h"
#include "semloc/synth/generator.h"

namespace {

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  bool full = false, kinds = false;
  std::string out = "/tmp/semloc_bench_synth";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--full")) full = true;
    if (!std::strcmp(argv[i], "--kinds")) kinds = true;
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
  }
  const std::string textures = semloc::SynthOptions{}.texture_dir;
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
  if (kinds) {
    semloc::SynthOptions o;
    o.frames = 6;
    o.map_frames = 30;
    o.stats_frames = 0;
    const semloc::SynthGenerator gen(o);
    const auto sift = semloc::createExtractor(semloc::ExtractorOptions{});
    std::map<std::string, std::pair<double, double>> acc;  // kind -> (features, pixels)
    for (size_t s = 0; s < gen.sessionCount(); ++s)
      for (int f = 0; f < gen.path(s).frames; f += 3) {
        const semloc::SynthFrame fr = gen.renderFrame(s, f);
        std::map<int, std::string> kind{{0, "wall"}};
        for (const auto& ob : gen.session(s).state.objects) kind[ob.id] = ob.kind;
        for (int y = 0; y < fr.ids_gray.rows; ++y)
          for (int x = 0; x < fr.ids_gray.cols; ++x)
            acc[kind[fr.ids_gray.at<uint16_t>(y, x)]].second++;
        for (const auto& k : sift->extract(fr.gray).keypoints) {
          const int x = std::min(fr.gray.cols - 1, static_cast<int>(k.pt.x + 0.5f));
          const int y = std::min(fr.gray.rows - 1, static_cast<int>(k.pt.y + 0.5f));
          acc[kind[fr.ids_gray.at<uint16_t>(y, x)]].first++;
        }
      }
    std::printf("\n%-12s %10s %12s %14s\n", "kind", "features", "pixels", "features/Mpx");
    for (const auto& [k, v] : acc)
      std::printf("%-12s %10.0f %12.0f %14.0f\n", k.c_str(), v.first, v.second,
                  v.first / (v.second * 1e-6));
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
