#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace semloc::surf {

// Summed-area table of an 8-bit image: sum(y, x) = sum of the pixels above and left of (x, y),
// one row and one column larger than the image (the first row and column are zero). 32-bit
// integers hold the sum of up to 8.4 million 8-bit pixels exactly.
class IntegralImage {
 public:
  IntegralImage() = default;
  // gray: CV_8UC1. Throws InputError for another type or an empty image.
  explicit IntegralImage(const cv::Mat& gray);

  int rows() const { return rows_; }  // image rows (the table has rows() + 1)
  int cols() const { return cols_; }
  int stride() const { return stride_; }  // elements per table row
  const int32_t* data() const { return data_; }
  const int32_t* at(int y, int x) const { return data_ + static_cast<ptrdiff_t>(y) * stride_ + x; }

  // Sum of the pixels in [x0, x1) x [y0, y1); the corners must lie in [0, cols] x [0, rows].
  int32_t box(int x0, int y0, int x1, int y1) const {
    const int32_t* a = at(y0, 0);
    const int32_t* b = at(y1, 0);
    return a[x0] - a[x1] - b[x0] + b[x1];
  }

 private:
  cv::Mat table_;  // CV_32S, (rows + 1) x (cols + 1)
  const int32_t* data_ = nullptr;
  int rows_ = 0, cols_ = 0, stride_ = 0;
};

}  // namespace semloc::surf
