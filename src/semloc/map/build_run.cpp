#include "semloc/map/build_run.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <mutex>

namespace semloc {

struct BuildRun::Workers {
  explicit Workers(int threads) : arena(threads == 0 ? tbb::task_arena::automatic : threads) {}
  tbb::task_arena arena;
  std::mutex report_mutex;
};

BuildRun::BuildRun(int threads, BuildProgress progress)
    : workers_(std::make_unique<Workers>(threads)), progress_(std::move(progress)) {}

BuildRun::~BuildRun() = default;

void BuildRun::parallel(size_t n, const std::function<void(size_t)>& body) const {
  workers_->arena.execute([&] { tbb::parallel_for(size_t{0}, n, [&](size_t i) { body(i); }); });
}

void BuildRun::report(const std::string& stage, size_t done, size_t total) const {
  if (!progress_) return;
  std::lock_guard<std::mutex> lock(workers_->report_mutex);
  progress_(stage, done, total);
}

void BuildRun::advance(const std::string& stage, size_t* done, size_t total) const {
  std::lock_guard<std::mutex> lock(workers_->report_mutex);
  ++*done;
  if (progress_) progress_(stage, *done, total);
}

}  // namespace semloc
