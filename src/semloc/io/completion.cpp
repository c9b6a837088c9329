#include "semloc/io/completion.h"

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

void clearCompletion(const fs::path& dir) {
  std::error_code ec;
  fs::remove(dir / kCompletionMarker, ec);
  if (ec) throw InputError((dir / kCompletionMarker).string() + ": cannot remove: " + ec.message());
}

void markComplete(const fs::path& dir, const nlohmann::json& content) {
  writeFileAtomic(dir / kCompletionMarker, content.dump(2) + "\n");
}

bool isComplete(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / kCompletionMarker, ec);
}

void requireCompleteDataset(const fs::path& dataset_dir) {
  std::error_code ec;
  if (!fs::exists(dataset_dir / "scene.json", ec) || isComplete(dataset_dir)) return;
  throw InputError(dataset_dir.string() + ": incomplete synthetic dataset (no " +
                   kCompletionMarker +
                   ": the synth run that wrote it did not finish); run synth again");
}

}  // namespace semloc
