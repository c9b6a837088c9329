// Relocalizer timing: per-stage median and p90 milliseconds per query on one thread.
//   bench_localize SEQUENCE_DIR MAP [MAP ...] [--mode MODE] [--repeat N] [--brute-force]
//                  [--checks N]
// --brute-force / --checks: MatcherOptions::brute_force / flann_checks, to measure what the
// matcher's search costs (they change results; the defaults are the library's).
// Each map is loaded once; every frame of the sequence is localized N times (default 1) on one
// thread (OpenCV's own threads off), and the table gives, per map, its size and the per-stage
// median / p90 over queries: wall-clock milliseconds, and the same as thread CPU time (the
// query's CPU time; its stages = wall x the query's CPU/wall ratio), which a machine shared with
// other work inflates far less.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semloc/io/dataset.h"
#include "semloc/io/image.h"
#include "semloc/localization/sequence_localizer.h"
#include "semloc/map/map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/util/random.h"

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

void printRow(const std::string& name, const char* clock, size_t frames, size_t landmarks,
              const std::vector<double> (&st)[6], const char* tail) {
  std::printf("%-28s %4s %7zu %9zu |", name.c_str(), clock, frames, landmarks);
  for (int k = 0; k < 6; ++k)
    std::printf(" %8.2f / %-11.2f", quantile(st[k], 0.5), quantile(st[k], 0.9));
  std::printf("  %s\n", tail);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::string mode = "semantic";
  int repeat = 1;
  bool brute_force = false;
  int checks = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mode" && i + 1 < argc) {
      mode = argv[++i];
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--brute-force") {
      brute_force = true;
    } else if (a == "--checks" && i + 1 < argc) {
      checks = std::max(1, std::atoi(argv[++i]));
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() < 2) {
    std::fprintf(stderr,
                 "usage: bench_localize SEQUENCE_DIR MAP [MAP ...] [--mode M] [--repeat N] "
                 "[--brute-force] [--checks N]\n");
    return 2;
  }
  try {
    cv::setNumThreads(0);  // OpenCV's parallel loops run in this thread
    const semloc::SequenceData seq = semloc::readSequence(positional[0]);
    std::printf("sequence %s: %zu frames, mode %s, 1 thread, %d repeat(s)\n", positional[0].c_str(),
                seq.frames.size(), mode.c_str(), repeat);
    std::printf("%-28s %4s %7s %9s | %-22s %-22s %-22s %-22s %-22s %-22s\n", "map", "ms", "frames",
                "landmarks", "features med/p90", "retrieval med/p90", "matching med/p90",
                "ransac med/p90", "refine med/p90", "total med/p90");
    for (size_t m = 1; m < positional.size(); ++m) {
      const semloc::SparseMap map = semloc::loadMap(positional[m]);
      semloc::LocalizerOptions o;
      o.mode = semloc::localizationModeFromName(mode);
      o.matcher.brute_force = brute_force;
      if (checks > 0) o.matcher.flann_checks = checks;
      const semloc::Localizer loc(map, o);
      std::vector<double> st[6], cpu[6];
      int ok = 0, n = 0;
      const semloc::DetectionSet* dets = seq.detections ? &*seq.detections : nullptr;
      for (int r = 0; r < repeat; ++r) {
        for (size_t i = 0; i < seq.frames.size(); ++i) {
          const semloc::SequenceFrame& sf = seq.frames[i];
          const cv::Mat gray = semloc::loadGray(sf.image);
          const std::vector<semloc::Detection> d =
              dets ? dets->find(sf.key) : std::vector<semloc::Detection>{};
          const double c0 = threadCpuMs();
          const semloc::LocalizationResult res = loc.localize(gray, d, semloc::mixSeed(o.seed, i));
          const double c = threadCpuMs() - c0;
          const auto& t = res.ms;
          const double v[6] = {t.features, t.retrieval,  t.matching,
                               t.ransac,   t.refinement, t.total};
          const double scale = t.total > 0 ? c / t.total : 1;
          for (int k = 0; k < 6; ++k) {
            st[k].push_back(v[k]);
            cpu[k].push_back(k == 5 ? c : v[k] * scale);
          }
          ok += res.success;
          ++n;
        }
      }
      char tail[64];
      std::snprintf(tail, sizeof tail, "(%d/%d localized)", ok, n);
      printRow(positional[m], "wall", map.frames.size(), map.landmarks.size(), st, tail);
      printRow(positional[m], "cpu", map.frames.size(), map.landmarks.size(), cpu, "");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_localize: %s\n", e.what());
    return 2;
  }
  return 0;
}
