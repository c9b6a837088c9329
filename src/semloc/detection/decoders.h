#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "semloc/detection/model_card.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// How the image was fitted into the network input: input = image * scale + offset (per axis).
struct InputTransform {
  double scale_x = 1, scale_y = 1;
  double offset_x = 0, offset_y = 0;
  cv::Size image;  // the original image size

  // A box in input pixels (x0, y0, x1, y1) back in image pixels, clipped to the image.
  cv::Rect2f toImage(double x0, double y0, double x1, double y1) const;
};

// Decodes a network output (the model's first output blob, shape as the card says) into
// candidate boxes with score >= min_score, in image pixels, before NMS; boxes that vanish after
// clipping are dropped. Throws InputError naming the card when the blob's shape contradicts it.
std::vector<Detection> decodeOutput(const cv::Mat& blob, const ModelCard& card,
                                    const InputTransform& t, float min_score);

// The two families (decodeOutput dispatches on card.decoder).
std::vector<Detection> decodeFastestDet(const cv::Mat& blob, const ModelCard& card,
                                        const InputTransform& t, float min_score);
std::vector<Detection> decodeSingleStageRows(const cv::Mat& blob, const ModelCard& card,
                                             const InputTransform& t, float min_score);

}  // namespace semloc
