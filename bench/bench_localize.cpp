// Relocalizer timing: per-stage median and p90 milliseconds per query on one thread.
//   bench_localize SEQUENCE_DIR MAP [MAP ...] [--mode MODE] [--repeat N]
// Each map is loaded once; every frame of the sequence is localized N times (default 1) on one
// thread, and the table gives, per map, its size and the per-stage median / p90 over queries.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "semloc/io/dataset.h"
#include "semloc/localization/sequence_localizer.h"
#include "semloc/map/sparse_map.h"

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::string mode = "semantic";
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mode" && i + 1 < argc) {
      mode = argv[++i];
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() < 2) {
    std::fprintf(stderr,
                 "usage: bench_localize SEQUENCE_DIR MAP [MAP ...] [--mode M] [--repeat N]\n");
    return 2;
  }
  try {
    const semloc::SequenceData seq = semloc::readSequence(positional[0]);
    std::printf("sequence %s: %zu frames, mode %s, 1 thread, %d repeat(s)\n", positional[0].c_str(),
                seq.frames.size(), mode.c_str(), repeat);
    std::printf("%-28s %7s %9s | %-22s %-22s %-22s %-22s %-22s %-22s\n", "map", "frames",
                "landmarks", "features med/p90", "retrieval med/p90", "matching med/p90",
                "ransac med/p90", "refine med/p90", "total med/p90");
    for (size_t m = 1; m < positional.size(); ++m) {
      const semloc::SparseMap map = semloc::loadMap(positional[m]);
      semloc::LocalizerOptions o;
      o.mode = semloc::localizationModeFromName(mode);
      const semloc::Localizer loc(map, o);
      std::vector<double> st[6];
      int ok = 0, n = 0;
      for (int r = 0; r < repeat; ++r) {
        const auto s =
            semloc::localizeSequence(loc, seq, seq.detections ? &*seq.detections : nullptr, 1);
        for (const auto& f : s.frames) {
          const auto& t = f.result.ms;
          const double v[6] = {t.features, t.retrieval,  t.matching,
                               t.ransac,   t.refinement, t.total};
          for (int k = 0; k < 6; ++k) st[k].push_back(v[k]);
          ok += f.result.success;
          ++n;
        }
      }
      std::printf("%-28s %7zu %9zu |", positional[m].c_str(), map.frames.size(),
                  map.landmarks.size());
      for (int k = 0; k < 6; ++k)
        std::printf(" %8.2f / %-11.2f", quantile(st[k], 0.5), quantile(st[k], 0.9));
      std::printf("  (%d/%d localized)\n", ok, n);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_localize: %s\n", e.what());
    return 2;
  }
  return 0;
}
