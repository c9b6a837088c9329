#include "semloc/io/hloc_h5.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "semloc/util/error.h"

#if SEMLOC_HAVE_HDF5
#include <hdf5.h>
#endif

namespace semloc {

namespace fs = std::filesystem;

namespace {

std::string slashesToDashes(std::string name) {
  std::replace(name.begin(), name.end(), '/', '-');
  return name;
}

}  // namespace

std::string hlocPairName(const std::string& name0, const std::string& name1) {
  return slashesToDashes(name0) + "/" + slashesToDashes(name1);
}

std::string hlocPairNameOld(const std::string& name0, const std::string& name1) {
  return slashesToDashes(name0) + "_" + slashesToDashes(name1);
}

#if SEMLOC_HAVE_HDF5

namespace {

// HDF5 (Debian's serial build) is not known to be thread-safe: one call at a time.
std::mutex& hdf5Mutex() {
  static std::mutex m;
  return m;
}

// A handle closed by `close` when it goes out of scope.
template <herr_t (*close)(hid_t)>
struct Handle {
  hid_t id = -1;
  explicit Handle(hid_t i) : id(i) {}
  ~Handle() {
    if (id >= 0) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  bool ok() const { return id >= 0; }
};
using File = Handle<H5Fclose>;
using Dataset = Handle<H5Dclose>;
using Space = Handle<H5Sclose>;

// Opens a file read-only; HDF5's own error printing is turned off (the library prints nothing).
hid_t openFile(const fs::path& path, const char* what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string() + ": no such file");
  std::lock_guard<std::mutex> lock(hdf5Mutex());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InputError(path.string() + ": not an HDF5 file (expected hloc's " + what + ")");
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError(path.string() + ": corrupt or truncated HDF5 file");
  return f;
}

// Whether `name` (a path of groups, maybe nested) exists, each step checked in turn (HDF5
// fails rather than answering no when an intermediate group is missing).
bool exists(hid_t file, const std::string& name) {
  if (name.empty() || name.front() == '/' || name.back() == '/') return false;
  for (size_t pos = name.find('/');; pos = name.find('/', pos + 1)) {
    const std::string prefix = pos == std::string::npos ? name : name.substr(0, pos);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

struct Array {
  std::vector<hsize_t> dims;
  std::vector<double> values;  // row-major
};

// Reads a numeric dataset as doubles (HDF5 converts float16/32/64 and any integer type).
// Returns nullopt when the dataset does not exist; throws `fail(problem)` when it is unreadable.
template <class Fail>
std::optional<Array> readArray(hid_t file, const std::string& name, const Fail& fail) {
  if (!exists(file, name)) return std::nullopt;
  const Dataset d(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  if (!d.ok()) fail("'" + name + "' is not a dataset");
  const Handle<H5Tclose> type(H5Dget_type(d.id));
  const H5T_class_t cls = type.ok() ? H5Tget_class(type.id) : H5T_NO_CLASS;
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) fail("'" + name + "' is not numeric");
  const Space space(H5Dget_space(d.id));
  const int rank = space.ok() ? H5Sget_simple_extent_ndims(space.id) : -1;
  if (rank < 0 || rank > 4) fail("'" + name + "' has an unreadable shape");
  Array a;
  a.dims.resize(static_cast<size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.id, a.dims.data(), nullptr) < 0)
    fail("'" + name + "' has an unreadable shape");
  hsize_t n = 1;
  for (hsize_t v : a.dims) n *= v;
  if (n > (hsize_t{1} << 28)) fail("'" + name + "' is too large");
  a.values.resize(static_cast<size_t>(n));
  if (n > 0 && H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()) < 0)
    fail("'" + name + "' cannot be read (corrupt file?)");
  return a;
}

std::string shape(const Array& a) {
  std::string s;
  for (hsize_t v : a.dims) s += (s.empty() ? "" : " x ") + std::to_string(v);
  return s.empty() ? "scalar" : s;
}

// The group of a pair in any of hloc's forms, and whether it is stored reversed.
std::optional<std::pair<std::string, bool>> findPair(hid_t file, const std::string& name0,
                                                     const std::string& name1) {
  const std::pair<std::string, bool> candidates[] = {{hlocPairName(name0, name1), false},
                                                     {hlocPairName(name1, name0), true},
                                                     {hlocPairNameOld(name0, name1), false},
                                                     {hlocPairNameOld(name1, name0), true}};
  for (const auto& c : candidates)
    if (exists(file, c.first + "/matches0")) return c;
  return std::nullopt;
}

}  // namespace

bool hlocSupport() { return true; }

HlocFeaturesFile::HlocFeaturesFile(const fs::path& path)
    : path_(path), file_(openFile(path, "features.h5")) {}

HlocFeaturesFile::~HlocFeaturesFile() {
  std::lock_guard<std::mutex> lock(hdf5Mutex());
  H5Fclose(file_);
}

bool HlocFeaturesFile::contains(const std::string& image) const {
  std::lock_guard<std::mutex> lock(hdf5Mutex());
  return exists(file_, image + "/keypoints");
}

HlocKeypoints HlocFeaturesFile::keypoints(const std::string& image) const {
  const auto fail = [&](const std::string& problem) {
    throw InputError(path_.string() + ": image '" + image + "': " + problem);
  };
  std::optional<Array> kp, scores, size;
  {
    std::lock_guard<std::mutex> lock(hdf5Mutex());
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    if (!exists(file_, image)) fail("no such group (features extracted for other images?)");
    kp = readArray(file_, image + "/keypoints", fail);
    scores = readArray(file_, image + "/scores", fail);
    size = readArray(file_, image + "/image_size", fail);
  }
  if (!kp) fail("no 'keypoints' dataset");
  if (kp->dims.size() != 2 || kp->dims[1] != 2)
    fail("'keypoints' is " + shape(*kp) + ", expected N x 2");
  HlocKeypoints out;
  const size_t n = static_cast<size_t>(kp->dims[0]);
  out.points.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const double x = kp->values[2 * i], y = kp->values[2 * i + 1];
    if (!std::isfinite(x) || !std::isfinite(y))
      fail("keypoint " + std::to_string(i) + " is not finite");
    out.points.emplace_back(static_cast<float>(x), static_cast<float>(y));
  }
  if (scores) {
    if (scores->values.size() != n || scores->dims.size() != 1)
      fail("'scores' is " + shape(*scores) + ", expected " + std::to_string(n));
    out.scores.assign(scores->values.begin(), scores->values.end());
  }
  if (size) {
    if (size->values.size() != 2 || !(size->values[0] >= 1 && size->values[1] >= 1) ||
        size->values[0] > 1e6 || size->values[1] > 1e6)
      fail("'image_size' is not (width, height)");
    out.image_size = cv::Size(static_cast<int>(size->values[0]), static_cast<int>(size->values[1]));
  }
  return out;
}

HlocMatchesFile::HlocMatchesFile(const fs::path& path)
    : path_(path), file_(openFile(path, "matches.h5")) {}

HlocMatchesFile::~HlocMatchesFile() {
  std::lock_guard<std::mutex> lock(hdf5Mutex());
  H5Fclose(file_);
}

HlocMatches HlocMatchesFile::matches(const std::string& name0, const std::string& name1,
                                     size_t keypoints0, size_t keypoints1) const {
  const auto fail = [&](const std::string& problem) {
    throw InputError(path_.string() + ": pair '" + name0 + "' '" + name1 + "': " + problem);
  };
  HlocMatches out;
  std::optional<Array> m, s;
  {
    std::lock_guard<std::mutex> lock(hdf5Mutex());
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const auto found = findPair(file_, name0, name1);
    if (!found)
      fail("no group '" + hlocPairName(name0, name1) +
           "' (nor the reverse or the old '_' form; matched with another pairs list?)");
    out.group = found->first;
    out.reversed = found->second;
    m = readArray(file_, out.group + "/matches0", fail);
    s = readArray(file_, out.group + "/matching_scores0", fail);
  }
  // matches0 is indexed by the first image of the stored pair.
  const size_t n_first = out.reversed ? keypoints1 : keypoints0;
  const size_t n_second = out.reversed ? keypoints0 : keypoints1;
  if (m->dims.size() != 1 || m->values.size() != n_first)
    fail("'matches0' is " + shape(*m) + ", expected " + std::to_string(n_first) +
         " (the keypoints of the pair's first image)");
  if (s && s->values.size() != n_first)
    fail("'matching_scores0' is " + shape(*s) + ", expected " + std::to_string(n_first));
  for (size_t i = 0; i < n_first; ++i) {
    const double j = m->values[i];
    if (j == -1) continue;
    if (!(j >= 0 && j < static_cast<double>(n_second)) || j != std::floor(j))
      fail("match " + std::to_string(i) + " -> " + std::to_string(j) + " is out of range (" +
           std::to_string(n_second) + " keypoints)");
    const int a = static_cast<int>(i), b = static_cast<int>(j);
    const float distance = s ? static_cast<float>(1.0 - s->values[i]) : 0.0f;
    out.matches.emplace_back(out.reversed ? b : a, out.reversed ? a : b, distance);
  }
  if (out.reversed)
    std::sort(out.matches.begin(), out.matches.end(),
              [](const cv::DMatch& x, const cv::DMatch& y) { return x.queryIdx < y.queryIdx; });
  return out;
}

#else  // !SEMLOC_HAVE_HDF5

namespace {
[[noreturn]] void noSupport(const fs::path& path) {
  throw InputError(path.string() +
                   ": semloc was built without HDF5 support for hloc's files (install "
                   "libhdf5-dev, then rebuild)");
}
}  // namespace

bool hlocSupport() { return false; }
HlocFeaturesFile::HlocFeaturesFile(const fs::path& path) : path_(path) { noSupport(path); }
HlocFeaturesFile::~HlocFeaturesFile() = default;
bool HlocFeaturesFile::contains(const std::string&) const { noSupport(path_); }
HlocKeypoints HlocFeaturesFile::keypoints(const std::string&) const { noSupport(path_); }
HlocMatchesFile::HlocMatchesFile(const fs::path& path) : path_(path) { noSupport(path); }
HlocMatchesFile::~HlocMatchesFile() = default;
HlocMatches HlocMatchesFile::matches(const std::string&, const std::string&, size_t, size_t) const {
  noSupport(path_);
}

#endif

}  // namespace semloc
