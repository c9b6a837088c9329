// Retrieval query time against databases of 100, 1,000 and 10,000 frames (synthetic binary
// descriptors, a branching-10 depth-4 vocabulary), through the inverted index and by a linear
// scan over all frames.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>

#include "semloc/retrieval/vocab_tree.h"

namespace {

using semloc::BowVector;
using semloc::DescriptorType;
using semloc::RetrievalDatabase;
using semloc::VocabularyTree;

constexpr int kPerFrame = 300;
constexpr int kPool = 20000;  // "visual features" of the synthetic world

struct World {
  std::vector<cv::Mat> pool;
  VocabularyTree tree;
  std::vector<BowVector> frames;  // 10,000
  std::vector<BowVector> queries;

  cv::Mat frame(std::mt19937& rng, int centre) const {
    std::uniform_int_distribution<int> pick(-400, 400);
    std::bernoulli_distribution flip(0.03);
    cv::Mat d(kPerFrame, 32, CV_8U);
    for (int r = 0; r < kPerFrame; ++r) {
      const int c = std::clamp(centre + pick(rng), 0, kPool - 1);
      for (int j = 0; j < 32; ++j) {
        uint8_t b = pool[c].at<uint8_t>(0, j);
        for (int k = 0; k < 8; ++k)
          if (flip(rng)) b = static_cast<uint8_t>(b ^ (1u << k));
        d.at<uint8_t>(r, j) = b;
      }
    }
    return d;
  }

  World() {
    std::mt19937 rng(1);
    for (int i = 0; i < kPool; ++i) {
      cv::Mat m(1, 32, CV_8U);
      for (int j = 0; j < 32; ++j) m.at<uint8_t>(0, j) = static_cast<uint8_t>(rng());
      pool.push_back(m);
    }
    std::vector<cv::Mat> train;
    for (int i = 0; i < 200; ++i) train.push_back(frame(rng, i * kPool / 200));
    semloc::VocabularyOptions o;  // branching 10, depth 4
    tree = VocabularyTree::train(train, DescriptorType::kBinary, o);
    for (int i = 0; i < 10000; ++i)
      frames.push_back(tree.transform(frame(rng, (i * 7919) % kPool)));
    for (int i = 0; i < 64; ++i)
      queries.push_back(tree.transform(frame(rng, (i * 104729) % kPool)));
  }
};

const World& world() {
  static const World w;
  return w;
}

const RetrievalDatabase& database(int n) {
  static std::map<int, std::unique_ptr<RetrievalDatabase>> dbs;
  auto& db = dbs[n];
  if (!db) {
    db = std::make_unique<RetrievalDatabase>(world().tree.numWords());
    for (int i = 0; i < n; ++i) db->add(world().frames[i]);
  }
  return *db;
}

void BM_QueryInvertedIndex(benchmark::State& state) {
  const auto& db = database(static_cast<int>(state.range(0)));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(db.query(world().queries[i++ % 64], 5));
  state.counters["words"] = world().tree.numWords();
}
void BM_QueryLinearScan(benchmark::State& state) {
  const auto& db = database(static_cast<int>(state.range(0)));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(db.queryLinear(world().queries[i++ % 64], 5));
}
void BM_Transform(benchmark::State& state) {
  std::mt19937 rng(9);
  const cv::Mat d = world().frame(rng, 5000);
  for (auto _ : state) benchmark::DoNotOptimize(world().tree.transform(d));
  state.counters["descriptors"] = kPerFrame;
}

BENCHMARK(BM_QueryInvertedIndex)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryLinearScan)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Transform)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
