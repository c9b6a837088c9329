#include "support/hloc_writer.h"

#include <stdexcept>

#include "semloc/io/hloc_h5.h"

#if SEMLOC_HAVE_HDF5
#include <hdf5.h>
#endif

namespace semloc::test {

#if SEMLOC_HAVE_HDF5

namespace {

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("hloc writer: " + what);
}

// IEEE half precision (as numpy's float16, which h5py stores as a 16-bit float type).
hid_t halfType() {
  const hid_t t = H5Tcopy(H5T_IEEE_F32LE);
  check(H5Tset_fields(t, 15, 10, 5, 0, 10), "half fields");
  check(H5Tset_size(t, 2), "half size");
  check(H5Tset_ebias(t, 15), "half bias");
  return t;
}

void write(hid_t file, const std::string& path, const std::vector<hsize_t>& dims, hid_t file_type,
           hid_t mem_type, const void* data) {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t d = H5Dcreate2(file, path.c_str(), file_type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  check(d, "create " + path);
  check(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + path);
  H5Dclose(d);
  H5Sclose(space);
  H5Pclose(lcpl);
}

}  // namespace

HlocWriter::HlocWriter(const std::filesystem::path& path) {
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  check(static_cast<herr_t>(file_ < 0 ? -1 : 0), "create " + path.string());
}

HlocWriter::~HlocWriter() {
  if (file_ >= 0) H5Fclose(file_);
}

void HlocWriter::features(const std::string& image, const std::vector<cv::Point2f>& keypoints,
                          cv::Size image_size, HlocFloat type, int dim) {
  const hsize_t n = keypoints.size();
  std::vector<float> xy, scores(n, 0.5f), desc(static_cast<size_t>(dim) * n, 0.0f);
  for (const auto& p : keypoints) xy.insert(xy.end(), {p.x, p.y});
  const hid_t ft = type == HlocFloat::kFloat16 ? halfType() : H5Tcopy(H5T_IEEE_F32LE);
  write(file_, image + "/keypoints", {n, 2}, ft, H5T_NATIVE_FLOAT, xy.data());
  write(file_, image + "/scores", {n}, ft, H5T_NATIVE_FLOAT, scores.data());
  write(file_, image + "/descriptors", {static_cast<hsize_t>(dim), n}, ft, H5T_NATIVE_FLOAT,
        desc.data());
  H5Tclose(ft);
  if (image_size.width > 0) {
    const int size[2] = {image_size.width, image_size.height};
    write(file_, image + "/image_size", {2}, H5T_STD_I64LE, H5T_NATIVE_INT, size);
  }
}

void HlocWriter::matches(const std::string& name0, const std::string& name1,
                         const std::vector<int>& matches0, HlocPairForm form) {
  const std::string group =
      form == HlocPairForm::kNested ? hlocPairName(name0, name1) : hlocPairNameOld(name0, name1);
  std::vector<short> m(matches0.begin(), matches0.end());
  std::vector<float> s(matches0.size());
  for (size_t i = 0; i < m.size(); ++i) s[i] = m[i] >= 0 ? 0.9f : 0.0f;
  write(file_, group + "/matches0", {m.size()}, H5T_STD_I16LE, H5T_NATIVE_SHORT, m.data());
  write(file_, group + "/matching_scores0", {s.size()}, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, s.data());
}

void HlocWriter::dataset(const std::string& path, const std::vector<size_t>& dims,
                         const std::vector<float>& values) {
  std::vector<hsize_t> d(dims.begin(), dims.end());
  write(file_, path, d, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, values.data());
}

#else

HlocWriter::HlocWriter(const std::filesystem::path&) {
  throw std::runtime_error("hloc writer: built without HDF5");
}
HlocWriter::~HlocWriter() = default;
void HlocWriter::features(const std::string&, const std::vector<cv::Point2f>&, cv::Size, HlocFloat,
                          int) {}
void HlocWriter::matches(const std::string&, const std::string&, const std::vector<int>&,
                         HlocPairForm) {}
void HlocWriter::dataset(const std::string&, const std::vector<size_t>&,
                         const std::vector<float>&) {}

#endif

}  // namespace semloc::test
