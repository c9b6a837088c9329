#include "semloc/features/surf/integral_image.h"

#include <opencv2/imgproc.hpp>

#include "semloc/util/error.h"

namespace semloc::surf {

IntegralImage::IntegralImage(const cv::Mat& gray) {
  if (gray.empty() || gray.type() != CV_8UC1)
    throw InputError("integral image: expects a non-empty 8-bit grayscale image");
  rows_ = gray.rows;
  cols_ = gray.cols;
  cv::integral(gray, table_, CV_32S);  // (rows + 1) x (cols + 1), first row and column zero
  stride_ = static_cast<int>(table_.step1());
  data_ = table_.ptr<int32_t>(0);
}

}  // namespace semloc::surf
