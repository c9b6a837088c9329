#include "semloc/io/image.h"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

cv::Mat loadGray(const std::filesystem::path& path) {
  const std::string bytes = readFile(path);
  cv::Mat img;
  try {
    const std::vector<uchar> buf(bytes.begin(), bytes.end());
    img = cv::imdecode(buf, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
    img.release();
  }
  if (img.empty())
    throw InputError(path.string() + ": not a readable image (corrupt or unknown format)");
  return img;
}

cv::Size imageSize(const std::filesystem::path& path) { return loadGray(path).size(); }

}  // namespace semloc
