#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace semloc {

// progress(stage, done, total); called from one thread at a time (serialised), done increasing.
using BuildProgress = std::function<void(const std::string&, size_t, size_t)>;

// The worker threads and progress reports of one map build, shared by its stages.
class BuildRun {
 public:
  // threads: TBB workers, 0 = all cores.
  explicit BuildRun(int threads = 0, BuildProgress progress = {});
  ~BuildRun();
  BuildRun(const BuildRun&) = delete;
  BuildRun& operator=(const BuildRun&) = delete;

  // Runs body(i) for i in [0, n) on the worker threads; every body writes only its own slot.
  void parallel(size_t n, const std::function<void(size_t)>& body) const;
  // Reports progress (serialised with the other reports).
  void report(const std::string& stage, size_t done, size_t total) const;
  // One more item of a parallel stage done: counts and reports under one lock (so the reported
  // counts increase).
  void advance(const std::string& stage, size_t* done, size_t total) const;

 private:
  struct Workers;
  std::unique_ptr<Workers> workers_;
  BuildProgress progress_;
};

}  // namespace semloc
