#include "semloc/util/atomic_file.h"

#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "semloc/util/error.h"
#include "semloc/util/image_codec.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

// The largest file semloc reads (1 GiB): maps, detections, trajectories, images, calibration
// (docs/ARCHITECTURE.md, "Limits"). A larger file is refused before anything is allocated.
constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{1} << 30;

}  // namespace

void writeFileAtomic(const fs::path& path, std::string_view content) {
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) {
      throw InputError(path.parent_path().string() + ": cannot create folder: " + ec.message());
    }
  }
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw InputError(path.string() + ": write failed");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path.string() + ": cannot rename temporary file into place");
  }
}

void writeImageAtomic(const fs::path& path, const cv::Mat& image) {
  const std::string ext = path.extension().string();
  if (ext.empty()) throw InputError(path.string() + ": image file name needs an extension");
  std::string bytes;
  try {
    bytes = encodeImage(ext, image);
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": cannot encode image: " + e.what());
  }
  writeFileAtomic(path, bytes);
}

void checkInputFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string() + ": no such file");
  if (fs::is_directory(path, ec)) throw InputError(path.string() + ": is a folder, not a file");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxInputFileBytes)
    throw InputError(path.string() + ": " + std::to_string(bytes) +
                     " bytes, more than the largest file semloc reads (" +
                     std::to_string(kMaxInputFileBytes) + " bytes, 1 GiB)");
}

std::string readFile(const fs::path& path) {
  checkInputFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace semloc
