#include "semloc/io/dataset.h"

#include <algorithm>
#include <map>

#include "semloc/io/calibration.h"
#include "semloc/io/completion.h"
#include "semloc/io/image.h"
#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

SequenceData readSequence(const fs::path& dir, const SequenceReadOptions& opt) {
  SequenceData seq;
  seq.dir = dir;
  seq.name =
      dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string();
  const fs::path list = dir / "gray.txt";
  std::error_code ec;
  requireCompleteDataset(fs::absolute(dir, ec).parent_path());
  if (!fs::exists(list, ec)) throw InputError(list.string() + ": missing (not a sequence folder)");
  std::map<int64_t, Rigid3> gt;
  if (fs::exists(dir / "groundtruth.txt", ec)) {
    for (const StampedPose& p : readTrajectory(dir / "groundtruth.txt"))
      gt[p.timestamp_ns] = p.T_world_cam;
    seq.has_groundtruth = true;
  } else if (opt.require_groundtruth) {
    throw InputError((dir / "groundtruth.txt").string() + ": missing");
  }
  for (const auto& [ts, rel] : readImageList(list)) {
    SequenceFrame f;
    f.timestamp_ns = ts;
    std::string key = rel;
    if (opt.image_folder != "gray") {
      const fs::path p(rel);
      key = opt.image_folder + "/" + p.filename().string();
    }
    f.key = key;
    f.image = dir / key;
    if (auto it = gt.find(ts); it != gt.end()) f.T_world_cam = it->second;
    seq.frames.push_back(f);
  }
  if (seq.frames.empty()) throw InputError(list.string() + ": no images listed");
  if (!fs::exists(seq.frames.front().image, ec))
    throw InputError(seq.frames.front().image.string() + ": image listed in " + list.string() +
                     " is missing");
  const cv::Size size = imageSize(seq.frames.front().image);
  seq.camera = resolveCamera(std::nullopt, dir / opt.image_folder, size);
  if (!opt.detections_file.empty() && fs::exists(dir / opt.detections_file, ec))
    seq.detections = loadDetections(dir / opt.detections_file);
  return seq;
}

std::vector<fs::path> listSequences(const fs::path& dataset_dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dataset_dir, ec)) throw InputError(dataset_dir.string() + ": not a folder");
  requireCompleteDataset(dataset_dir);
  for (const auto& e : fs::directory_iterator(dataset_dir, ec))
    if (e.is_directory() && fs::exists(e.path() / "gray.txt")) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace semloc
