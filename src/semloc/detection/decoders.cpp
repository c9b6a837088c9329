#include "semloc/detection/decoders.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "semloc/util/error.h"

namespace semloc {

namespace {

std::string shapeText(const cv::Mat& m) {
  std::string s = "[";
  for (int i = 0; i < m.dims; ++i) s += (i ? ", " : "") + std::to_string(m.size[i]);
  return s + "]";
}

[[noreturn]] void contradicts(const cv::Mat& blob, const ModelCard& card, const std::string& want) {
  throw InputError(card.source.string() + ": the model's output " + shapeText(blob) +
                   " contradicts the card (" + decoderFamilyName(card.decoder) + " expects " +
                   want + ")");
}

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

// The best class of a score vector (first of equal maxima).
std::pair<int, float> bestClass(const float* scores, int n, size_t stride) {
  int best = 0;
  float s = scores[0];
  for (int c = 1; c < n; ++c)
    if (scores[c * stride] > s) {
      s = scores[c * stride];
      best = c;
    }
  return {best, s};
}

void push(std::vector<Detection>& out, int cls, float score, const cv::Rect2f& box) {
  if (box.width > 0 && box.height > 0) out.push_back({cls, std::clamp(score, 0.0f, 1.0f), box});
}

}  // namespace

cv::Rect2f InputTransform::toImage(double x0, double y0, double x1, double y1) const {
  auto ix = [&](double x) {
    return std::clamp((x - offset_x) / scale_x, 0.0, double(image.width));
  };
  auto iy = [&](double y) {
    return std::clamp((y - offset_y) / scale_y, 0.0, double(image.height));
  };
  const double a = ix(x0), b = iy(y0), c = ix(x1), d = iy(y1);
  return {static_cast<float>(a), static_cast<float>(b), static_cast<float>(c - a),
          static_cast<float>(d - b)};
}

std::vector<Detection> decodeFastestDet(const cv::Mat& blob, const ModelCard& card,
                                        const InputTransform& t, float min_score) {
  const int a = card.attributes();
  if (blob.dims != 4 || blob.size[0] != 1 || blob.size[1] != a)
    contradicts(blob, card, "[1, " + std::to_string(a) + ", H, W]");
  const int h = blob.size[2], w = blob.size[3], nc = a - 5;
  const size_t plane = static_cast<size_t>(h) * w;
  const float* p = blob.ptr<float>();
  std::vector<Detection> out;
  for (int gy = 0; gy < h; ++gy)
    for (int gx = 0; gx < w; ++gx) {
      const float* cell = p + static_cast<size_t>(gy) * w + gx;
      const float obj = cell[0];
      const auto [cls, cs] = bestClass(cell + 5 * plane, nc, plane);
      const float score = std::pow(std::max(obj, 0.0f), 0.6f) * std::pow(std::max(cs, 0.0f), 0.4f);
      if (!(score >= min_score)) continue;
      // Centre and size as fractions of the network input.
      const double cx = (gx + std::tanh(cell[plane])) / w;
      const double cy = (gy + std::tanh(cell[2 * plane])) / h;
      const double bw = sigmoid(cell[3 * plane]), bh = sigmoid(cell[4 * plane]);
      const double W = card.input.width, H = card.input.height;
      push(out, cls, score,
           t.toImage((cx - bw / 2) * W, (cy - bh / 2) * H, (cx + bw / 2) * W, (cy + bh / 2) * H));
    }
  return out;
}

std::vector<Detection> decodeSingleStageRows(const cv::Mat& blob, const ModelCard& card,
                                             const InputTransform& t, float min_score) {
  const int a = card.attributes();
  const int attr_axis = card.transposed ? 1 : 2;
  if (blob.dims != 3 || blob.size[0] != 1 || blob.size[attr_axis] != a)
    contradicts(blob, card,
                card.transposed ? "[1, " + std::to_string(a) + ", N]"
                                : "[1, N, " + std::to_string(a) + "]");
  const int n = blob.size[card.transposed ? 2 : 1];
  // Element (row r, attribute k).
  const size_t row_stride = card.transposed ? 1 : static_cast<size_t>(a);
  const size_t attr_stride = card.transposed ? static_cast<size_t>(n) : 1;
  const float* p = blob.ptr<float>();
  const int first_class = card.objectness ? 5 : 4;
  std::vector<Detection> out;
  for (int r = 0; r < n; ++r) {
    const float* row = p + r * row_stride;
    auto at = [&](int k) { return row[k * attr_stride]; };
    const auto [cls, cs] = bestClass(row + first_class * attr_stride, a - first_class, attr_stride);
    const float score = card.objectness ? at(4) * cs : cs;
    if (!(score >= min_score)) continue;
    const double cx = at(0), cy = at(1), bw = at(2), bh = at(3);
    push(out, cls, score, t.toImage(cx - bw / 2, cy - bh / 2, cx + bw / 2, cy + bh / 2));
  }
  return out;
}

std::vector<Detection> decodeOutput(const cv::Mat& blob, const ModelCard& card,
                                    const InputTransform& t, float min_score) {
  if (blob.type() != CV_32F)
    throw InputError(card.source.string() + ": the model's output is not float32");
  return card.decoder == DecoderFamily::kFastestDet
             ? decodeFastestDet(blob, card, t, min_score)
             : decodeSingleStageRows(blob, card, t, min_score);
}

}  // namespace semloc
