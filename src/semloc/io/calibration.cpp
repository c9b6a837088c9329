#include "semloc/io/calibration.h"

#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

std::optional<fs::path> findCalibration(const fs::path& image_dir) {
  const fs::path dir = image_dir.has_filename() ? image_dir : image_dir.parent_path();
  const bool raw = dir.filename() == "gray_raw";
  const char* first = raw ? "distorted_calib.txt" : "undistorted_calib.txt";
  for (const fs::path& d : {dir, dir.parent_path()}) {
    std::error_code ec;
    if (fs::exists(d / first, ec)) return d / first;
  }
  return std::nullopt;
}

std::optional<Camera> resolveCamera(const std::optional<fs::path>& camera_file,
                                    const fs::path& image_dir, cv::Size image_size) {
  fs::path path;
  if (camera_file) {
    path = *camera_file;
  } else if (auto found = findCalibration(image_dir)) {
    path = *found;
  } else {
    return std::nullopt;
  }
  Camera c = path.extension() == ".txt"
                 ? loadAstrobeeCalibration(path, image_size.width, image_size.height)
                 : loadCamera(path);
  if (c.width != image_size.width || c.height != image_size.height)
    throw InputError(path.string() + ": camera is " + std::to_string(c.width) + "x" +
                     std::to_string(c.height) + " but the images are " +
                     std::to_string(image_size.width) + "x" + std::to_string(image_size.height));
  return c;
}

Camera assumedCamera(cv::Size image_size) {
  const Camera nav = Camera::astrobeeNavCam();
  Camera c;
  c.model = CameraModel::kPinhole;
  c.width = image_size.width;
  c.height = image_size.height;
  const double s = static_cast<double>(image_size.width) / nav.width;
  c.fx = nav.fx * s;
  c.fy = nav.fy * s;
  c.cx = 0.5 * (image_size.width - 1);
  c.cy = 0.5 * (image_size.height - 1);
  return c;
}

}  // namespace semloc
