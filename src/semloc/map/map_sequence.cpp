#include "semloc/map/map_sequence.h"

#include <algorithm>
#include <cctype>
#include <utility>

#include "semloc/io/calibration.h"
#include "semloc/io/completion.h"
#include "semloc/io/image.h"
#include "semloc/io/pose_lookup.h"
#include "semloc/io/trajectory.h"
#include "semloc/util/error.h"

namespace fs = std::filesystem;

namespace semloc {

namespace {

bool isImageFile(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".pgm" || e == ".bmp" || e == ".tif" ||
         e == ".tiff";
}

std::optional<int64_t> stemTimestamp(const fs::path& p) {
  const std::string s = p.stem().string();
  if (s.empty() ||
      !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
    return std::nullopt;
  try {
    return parseTimestamp(s);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

// The images of a folder in name order, timestamped by their numeric stems (else their index).
std::vector<SequenceImage> folderImages(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && isImageFile(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir.string() + ": no images");
  std::vector<SequenceImage> out;
  for (size_t i = 0; i < files.size(); ++i) {
    SequenceImage im;
    im.name = files[i].filename().string();
    im.timestamp_ns = stemTimestamp(files[i]).value_or(static_cast<int64_t>(i));
    im.path = dir / im.name;
    out.push_back(std::move(im));
  }
  return out;
}

// The images of a gray.txt-style list, paths relative to the list's folder.
std::vector<SequenceImage> listedImages(const fs::path& list_file) {
  const auto listed = readImageList(list_file);
  if (listed.empty()) throw InputError(list_file.string() + ": no images listed");
  std::vector<SequenceImage> out;
  for (const auto& [t, name] : listed) {
    SequenceImage im;
    im.name = name;
    im.timestamp_ns = t;
    im.path = list_file.parent_path() / name;
    out.push_back(std::move(im));
  }
  return out;
}

// A folder of a synthetic dataset (or a list or image folder inside one) must be complete.
void requireComplete(const SequenceSource& src) {
  std::error_code ec;
  for (const fs::path& p : {src.dir, src.images.value_or(fs::path())}) {
    if (p.empty()) continue;
    const fs::path a = fs::absolute(p, ec);
    requireCompleteDataset(a.parent_path());
    requireCompleteDataset(a.parent_path().parent_path());
  }
}

std::vector<SequenceImage> sequenceImages(const SequenceSource& src) {
  requireComplete(src);
  if (src.images)
    return fs::is_directory(*src.images) ? folderImages(*src.images) : listedImages(*src.images);
  const fs::path list_file = src.dir / "gray.txt";
  if (!fs::exists(list_file))
    throw InputError(src.dir.string() +
                     ": no gray.txt (dataset layout); give the images, poses "
                     "and camera explicitly");
  return listedImages(list_file);
}

// Trajectories by the images' timestamps (exact, else interpolated); named poses by the exact
// image name, else its bare file name.
void assignPoses(const fs::path& poses, std::vector<SequenceImage>& images) {
  if (!fs::exists(poses)) throw InputError(poses.string() + ": pose file not found");
  const PoseLookup lookup(poses, {.index_bare_pose_names = false, .interpolate = true});
  for (auto& im : images) {
    const auto T = lookup.isTrajectory() ? lookup.at(im.timestamp_ns) : lookup.find(im.name);
    if (!T && lookup.isTrajectory())
      throw InputError(poses.string() + ": no pose at or around the time of image '" + im.name +
                       "' (" + std::to_string(im.timestamp_ns) + ")");
    if (!T) throw InputError(poses.string() + ": no pose for image '" + im.name + "'");
    im.T_world_cam = *T;
  }
}

void loadCamera(const SequenceSource& src, MapSequence& seq) {
  const fs::path first = seq.images.front().path;
  const cv::Size size = imageSize(first);
  const auto cam = resolveCamera(src.camera, first.parent_path(), size);
  if (!cam)
    throw InputError(first.parent_path().string() + ": no calibration found (give a camera file)");
  seq.camera = cam->width == size.width && cam->height == size.height
                   ? *cam
                   : cam->scaled(size.width, size.height);
  seq.camera_source = src.camera ? src.camera->string()
                                 : findCalibration(first.parent_path()).value_or("").string();
}

}  // namespace

MapSequence loadMapSequence(const SequenceSource& src) {
  MapSequence seq;
  seq.images = sequenceImages(src);
  assignPoses(src.poses ? *src.poses : src.dir / "groundtruth.txt", seq.images);
  loadCamera(src, seq);
  const fs::path det = src.detections ? *src.detections : src.dir / "detections.json";
  if (src.detections || fs::exists(det)) {
    seq.detections = loadDetections(det);
    seq.detections_source = det.string();
  }
  return seq;
}

}  // namespace semloc
