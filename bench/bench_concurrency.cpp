// One Localizer shared by N threads: queries/s against N, results identical to one thread, and
// resident memory growth between query 200 and the last query.
//   bench_concurrency SEQUENCE_DIR MAP [--queries 2000] [--threads 1,2,8,32] [--mode semantic]
// The sequence's images and detections are loaded first; query i is frame i mod frames with
// seed mixSeed(seed, i), taken by the threads from a shared counter. Each N's results are
// compared field by field with N = 1 (pose to the last bit). RSS is /proc/self/status VmRSS,
// read when the 200th query finishes, when half the queries are done and after the last one;
// beside it glibc's heap (mallinfo2): the bytes in use (a leak grows them) and the bytes the
// allocator holds from the system over all its arenas (what RSS sees of the heap).
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "semloc/io/dataset.h"
#include "semloc/io/image.h"
#include "semloc/localization/localizer.h"
#include "semloc/map/map_file.h"
#include "semloc/util/random.h"

namespace {

using namespace semloc;

long rssKb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

struct Memory {
  long rss_kb = -1;
  double heap_used_mb = 0, heap_held_mb = 0;
};

Memory memoryNow() {
  const struct mallinfo2 m = mallinfo2();
  return {rssKb(), (m.uordblks + m.hblkhd) / 1048576.0, (m.arena + m.hblkhd) / 1048576.0};
}

bool same(const LocalizationResult& a, const LocalizationResult& b) {
  return a.success == b.success && a.inliers == b.inliers && a.matches == b.matches &&
         a.keypoints == b.keypoints && a.candidates == b.candidates && a.match_set == b.match_set &&
         a.rms_px == b.rms_px && a.T_world_cam.matrix() == b.T_world_cam.matrix();
}

struct Run {
  std::vector<LocalizationResult> results;
  double seconds = 0;
  Memory at_200, at_half, at_end;
};

Run runThreads(const Localizer& loc, const std::vector<cv::Mat>& images,
               const std::vector<std::vector<Detection>>& dets, int queries, int threads) {
  Run r;
  r.results.resize(queries);
  std::atomic<int> next{0}, done{0};
  const auto start = std::chrono::steady_clock::now();
  auto work = [&] {
    for (int i; (i = next.fetch_add(1)) < queries;) {
      const size_t f = static_cast<size_t>(i) % images.size();
      r.results[i] = loc.localize(images[f], dets[f], mixSeed(loc.options().seed, i));
      const int finished = done.fetch_add(1) + 1;
      if (finished == std::min(200, queries)) r.at_200 = memoryNow();
      if (finished == queries / 2) r.at_half = memoryNow();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.at_end = memoryNow();
  return r;
}

std::vector<int> parseList(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');) out.push_back(std::stoi(t));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: bench_concurrency SEQUENCE_DIR MAP [--queries N] [--threads 1,2,8,32] "
                 "[--mode MODE]\n");
    return 2;
  }
  int queries = 2000;
  std::vector<int> thread_counts{1, 2, 8, 32};
  LocalizerOptions o;
  o.mode = LocalizationMode::kSemantic;
  try {
    for (int i = 3; i + 1 < argc; i += 2) {
      const std::string a = argv[i];
      if (a == "--queries")
        queries = std::stoi(argv[i + 1]);
      else if (a == "--threads")
        thread_counts = parseList(argv[i + 1]);
      else if (a == "--mode")
        o.mode = localizationModeFromName(argv[i + 1]);
      else
        throw std::invalid_argument("unknown option " + a);
    }
    cv::setNumThreads(1);
    const SequenceData seq = readSequence(argv[1]);
    const SparseMap map = loadMap(argv[2]);
    std::vector<cv::Mat> images;
    std::vector<std::vector<Detection>> dets;
    for (const auto& f : seq.frames) {
      images.push_back(loadGray(f.image));
      dets.push_back(seq.detections ? seq.detections->find(f.key) : std::vector<Detection>{});
    }
    const Localizer loc(map, o);
    std::printf("%s, %zu map frames, %zu landmarks, %zu query images, %d queries, mode %s\n",
                argv[2], map.frames.size(), map.landmarks.size(), images.size(), queries,
                localizationModeName(o.mode).c_str());
    std::printf("%8s %9s %10s %9s %18s %18s %18s %10s\n", "threads", "seconds", "queries/s",
                "RSS@200", "RSS +200..half..end", "heap used +..+", "heap held +..+", "identical");
    std::vector<LocalizationResult> reference;
    for (const int n : thread_counts) {
      const Run r = runThreads(loc, images, dets, queries, n);
      if (reference.empty()) reference = r.results;
      bool identical = true;
      for (int i = 0; i < queries; ++i) identical = identical && same(r.results[i], reference[i]);
      // Growth in MB from query 200 to half the queries, and from there to the end.
      auto growth = [&](double a, double b, double c) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%+.2f %+.2f", b - a, c - b);
        return std::string(buf);
      };
      const double kb = 1024.0;
      std::printf(
          "%8d %9.2f %10.2f %9.1f %18s %18s %18s %10s\n", n, r.seconds, queries / r.seconds,
          r.at_200.rss_kb / kb,
          growth(r.at_200.rss_kb / kb, r.at_half.rss_kb / kb, r.at_end.rss_kb / kb).c_str(),
          growth(r.at_200.heap_used_mb, r.at_half.heap_used_mb, r.at_end.heap_used_mb).c_str(),
          growth(r.at_200.heap_held_mb, r.at_half.heap_held_mb, r.at_end.heap_held_mb).c_str(),
          identical ? "yes" : "NO");
      if (!identical) return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_concurrency: %s\n", e.what());
    return 2;
  }
  return 0;
}
