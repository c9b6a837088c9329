#include "semloc/features/surf/integral_image.h"

#include "semloc/util/error.h"

namespace semloc::surf {

IntegralImage::IntegralImage(const cv::Mat& gray) {
  if (gray.empty() || gray.type() != CV_8UC1)
    throw InputError("integral image: expects a non-empty 8-bit grayscale image");
  rows_ = gray.rows;
  cols_ = gray.cols;
  table_.create(rows_ + 1, cols_ + 1, CV_32S);
  stride_ = static_cast<int>(table_.step1());
  int32_t* t = table_.ptr<int32_t>(0);
  std::fill(t, t + cols_ + 1, 0);
  for (int y = 0; y < rows_; ++y) {
    const uint8_t* src = gray.ptr<uint8_t>(y);
    const int32_t* above = table_.ptr<int32_t>(y);
    int32_t* row = table_.ptr<int32_t>(y + 1);
    row[0] = 0;
    int32_t run = 0;  // running sum of this image row
    for (int x = 0; x < cols_; ++x) {
      run += src[x];
      row[x + 1] = above[x + 1] + run;
    }
  }
  data_ = table_.ptr<int32_t>(0);
}

}  // namespace semloc::surf
