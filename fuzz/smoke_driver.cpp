// fuzz-smoke driver: runs a fuzz target's entry point (LLVMFuzzerTestOneInput) over every file
// of its seed corpus and then over deterministic mutations of them (bit flips, byte changes,
// insertions, deletions, truncations, splices of two seeds, repeated chunks), without libFuzzer.
// Usage: fuzz_smoke_<target> CORPUS_DIR [MUTATIONS] [SEED]
// A finding aborts the process (an escaping exception, a sanitizer report in sanitizer builds).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

using Bytes = std::vector<uint8_t>;

std::vector<Bytes> readCorpus(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<Bytes> corpus;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return corpus;
}

// Bytes that matter to the text formats semloc reads.
constexpr char kInteresting[] = "0123456789.-+eE \t\n,#:\"[]{}nNxXyY\xff\x00";

void mutateOnce(Bytes& b, const std::vector<Bytes>& corpus, std::mt19937_64& rng) {
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  const size_t kind = pick(7);
  if (b.empty() && kind != 3 && kind != 5) {
    b.push_back(static_cast<uint8_t>(kInteresting[pick(sizeof(kInteresting))]));
    return;
  }
  switch (kind) {
    case 0:  // flip a bit
      b[pick(b.size())] ^= static_cast<uint8_t>(1u << pick(8));
      break;
    case 1:  // set a byte to an interesting one
      b[pick(b.size())] = static_cast<uint8_t>(kInteresting[pick(sizeof(kInteresting))]);
      break;
    case 2:  // random byte
      b[pick(b.size())] = static_cast<uint8_t>(pick(256));
      break;
    case 3:  // insert a byte
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)),
               static_cast<uint8_t>(kInteresting[pick(sizeof(kInteresting))]));
      break;
    case 4: {  // erase a range
      const size_t at = pick(b.size());
      const size_t n = std::min(b.size() - at, 1 + pick(8));
      b.erase(b.begin() + static_cast<std::ptrdiff_t>(at),
              b.begin() + static_cast<std::ptrdiff_t>(at + n));
      break;
    }
    case 5: {  // splice the head of this one with the tail of another seed
      const Bytes& other = corpus[pick(corpus.size())];
      if (other.empty()) break;
      b.resize(b.empty() ? 0 : pick(b.size() + 1));
      b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(pick(other.size())),
               other.end());
      break;
    }
    default: {  // duplicate a chunk in place, or truncate
      if (pick(2) == 0) {
        b.resize(pick(b.size() + 1));
      } else {
        const size_t at = pick(b.size());
        const size_t n = std::min(b.size() - at, 1 + pick(16));
        const Bytes chunk(b.begin() + static_cast<std::ptrdiff_t>(at),
                          b.begin() + static_cast<std::ptrdiff_t>(at + n));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), chunk.begin(), chunk.end());
      }
      break;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [MUTATIONS] [SEED]\n", argv[0]);
    return 2;
  }
  const auto corpus = readCorpus(argv[1]);
  if (corpus.empty()) {
    std::fprintf(stderr, "%s: empty corpus\n", argv[1]);
    return 2;
  }
  const long mutations = argc > 2 ? std::atol(argv[2]) : 3000;
  std::mt19937_64 rng(argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 19);
  for (const auto& seed : corpus) LLVMFuzzerTestOneInput(seed.data(), seed.size());
  for (long i = 0; i < mutations; ++i) {
    Bytes b = corpus[static_cast<size_t>(i) % corpus.size()];
    const int rounds = 1 + static_cast<int>(rng() % 4);
    for (int r = 0; r < rounds; ++r) mutateOnce(b, corpus, rng);
    LLVMFuzzerTestOneInput(b.data(), b.size());
  }
  std::printf("%zu seeds + %ld mutations: no finding\n", corpus.size(), mutations);
  return 0;
}
