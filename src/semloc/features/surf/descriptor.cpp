#include "semloc/features/surf/descriptor.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace semloc::surf {

namespace {

constexpr int kOriRadius = 6;
constexpr float kOriSigma = 2.5f;
constexpr int kPatch = 20;
constexpr float kDescSigma = 3.3f;
constexpr int kOriWindow = 60;
constexpr int kOriStep = 5;

// A normalised 1D Gaussian of n taps centred at (n - 1) / 2.
std::vector<float> gaussian(int n, float sigma) {
  std::vector<double> g(n);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double x = i - (n - 1) * 0.5;
    g[i] = std::exp(-x * x / (2.0 * sigma * sigma));
    sum += g[i];
  }
  std::vector<float> out(n);
  for (int i = 0; i < n; ++i) out[i] = static_cast<float>(g[i] / sum);
  return out;
}

// atan2(y, x) in degrees in [0, 360), by a polynomial (max error about 0.0006 degrees), rounded
// to the nearest whole degree (ties to even, as cvRound): 0..360. Branch-free, so a loop over
// samples vectorises.
inline int roundedDegrees(float y, float x) {
  // Every arm of every select is computed first, so the selects are plain blends.
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  const float one = 1.f;
  const float den = mx > 0 ? mx : one;
  const float z = mn / den, z2 = z * z;  // mx = 0: z = 0, angle 0
  float a =
      z * (0.99997726f +
           z2 * (-0.33262347f +
                 z2 * (0.19354346f + z2 * (-0.11643287f + z2 * (0.05265332f - z2 * 0.01172120f)))));
  const float a1 = 1.57079633f - a;
  a = ay > ax ? a1 : a;
  const float a2 = 3.14159265f - a;
  a = x < 0 ? a2 : a;
  const float a3 = 6.28318531f - a;
  a = y < 0 ? a3 : a;
  const float d = a * 57.2957795f;
  const float d1 = d - 360.f;
  const float r = d >= 360.f ? d1 : d;
  // Round to nearest even by adding and removing 1.5 * 2^23 (r is in [0, 360)).
  constexpr float kMagic = 12582912.f;
  return static_cast<int>((r + kMagic) - kMagic);
}

float degrees(float y, float x) {
  if (x == 0 && y == 0) return 0.f;
  float a = static_cast<float>(std::atan2(y, x) * (180.0 / CV_PI));
  if (a < 0) a += 360.f;
  if (a >= 360.f) a -= 360.f;
  return a;
}

}  // namespace

SurfDescriber::SurfDescriber(bool extended, bool upright, PatchSampling sampling)
    : extended_(extended), upright_(upright), sampling_(sampling) {
  const auto g = gaussian(2 * kOriRadius + 1, kOriSigma);
  for (int i = -kOriRadius; i <= kOriRadius; ++i)
    for (int j = -kOriRadius; j <= kOriRadius; ++j)
      if (i * i + j * j <= kOriRadius * kOriRadius) {
        ori_points_.emplace_back(i, j);
        ori_weights_.push_back(g[i + kOriRadius] * g[j + kOriRadius]);
      }
  // Window a holds the bins b with circular |b - a| < kOriWindow / 2: [a - half + 1, a + half].
  // Each window start and each end + 1 is a group boundary; between two boundaries, every
  // window holds all bins of the group or none, so a window is a run of whole groups.
  constexpr int kHalf = kOriWindow / 2;
  auto wrap = [](int b) { return ((b % 360) + 360) % 360; };
  std::vector<bool> boundary(360, false);
  for (int a = 0; a < 360; a += kOriStep) {
    boundary[wrap(a - kHalf + 1)] = true;
    boundary[wrap(a + kHalf)] = true;
  }
  int first = 0;
  while (!boundary[first]) ++first;
  ori_group_.assign(360, 0);
  int group = -1;
  for (int k = 0; k < 360; ++k) {
    const int b = wrap(first + k);
    if (boundary[b]) ++group;
    ori_group_[b] = static_cast<uint8_t>(group);
  }
  ori_groups_ = group + 1;
  for (int a = 0; a < 360; a += kOriStep) {
    const int lo = ori_group_[wrap(a - kHalf + 1)];
    const int end = ori_group_[wrap(a + kHalf)];  // the first group after the window
    ori_windows_.emplace_back(lo, ((end - lo) % ori_groups_ + ori_groups_) % ori_groups_);
  }
  const auto d = gaussian(kPatch, kDescSigma);
  for (int i = 0; i < kPatch; ++i)
    for (int j = 0; j < kPatch; ++j) desc_weights_[i * kPatch + j] = d[i] * d[j];
}

bool SurfDescriber::orient(const IntegralImage& integral, cv::KeyPoint& kp) const {
  const float s = kp.size * 1.2f / 9.0f;
  const int wav = 2 * cvRound(2 * s);  // Haar wavelet side, even
  if (integral.rows() + 1 < wav || integral.cols() + 1 < wav) return false;
  if (upright_) {
    kp.angle = 270.f;
    return true;
  }
  const int half = wav / 2;
  const float w = 1.f / static_cast<float>(half * wav);
  const float corner = static_cast<float>(wav - 1) / 2;
  // The sample points' columns and rows (the disc's points share 13 of each).
  constexpr int kSide = 2 * kOriRadius + 1;
  int xs[kSide], ys[kSide];
  bool x_ok[kSide], y_ok[kSide];
  for (int t = 0; t < kSide; ++t) {
    const float d = static_cast<float>(t - kOriRadius) * s - corner;
    xs[t] = cvRound(kp.pt.x + d);
    ys[t] = cvRound(kp.pt.y + d);
    x_ok[t] = xs[t] >= 0 && xs[t] < integral.cols() + 1 - wav;
    y_ok[t] = ys[t] >= 0 && ys[t] < integral.rows() + 1 - wav;
  }
  // The wavelet sums of the samples inside the image (integer, scalar loads), then their
  // weighted values and angles in a branch-free loop.
  const int n = static_cast<int>(ori_points_.size());
  int32_t DX[256], DY[256];
  float G[256];
  const float* weights = G;
  int m = 0;
  const int stride = integral.stride();
  // Both wavelets from the 8 table values at rows and columns 0, half, wav (not the centre):
  // dx = right half - left half, dy = top half - bottom half.
  auto wavelets = [&](const int32_t* p0, int32_t* dx, int32_t* dy) {
    const int32_t* ph = p0 + static_cast<ptrdiff_t>(half) * stride;
    const int32_t* pw = p0 + static_cast<ptrdiff_t>(wav) * stride;
    const int32_t s00 = p0[0], s0h = p0[half], s0w = p0[wav];
    const int32_t sh0 = ph[0], shw = ph[wav];
    const int32_t sw0 = pw[0], swh = pw[half], sww = pw[wav];
    *dx = sww - 2 * swh - s0w + 2 * s0h + sw0 - s00;
    *dy = 2 * shw - 2 * sh0 - s0w + s00 - sww + sw0;
  };
  // The columns and rows grow with t: when the extreme ones are inside, all samples are.
  if (x_ok[0] && x_ok[kSide - 1] && y_ok[0] && y_ok[kSide - 1]) {
    ptrdiff_t row[kSide];
    for (int t = 0; t < kSide; ++t) row[t] = static_cast<ptrdiff_t>(ys[t]) * stride;
    const int32_t* data = integral.data();
    for (int k = 0; k < n; ++k)
      wavelets(data + row[ori_points_[k].y + kOriRadius] + xs[ori_points_[k].x + kOriRadius],
               &DX[k], &DY[k]);
    m = n;
    weights = ori_weights_.data();
  } else {
    for (int k = 0; k < n; ++k) {
      const int tx = ori_points_[k].x + kOriRadius, ty = ori_points_[k].y + kOriRadius;
      if (!x_ok[tx] || !y_ok[ty]) continue;
      wavelets(integral.at(ys[ty], xs[tx]), &DX[m], &DY[m]);
      G[m] = ori_weights_[k];
      ++m;
    }
  }
  if (m == 0) return false;
  float X[256], Y[256];
  int bin[256];
  for (int k = 0; k < m; ++k) {
    X[k] = static_cast<float>(DX[k]) * w * weights[k];
    Y[k] = static_cast<float>(DY[k]) * w * weights[k];
    bin[k] = roundedDegrees(Y[k], X[k]);
  }
  // Sums per group, then the windows' sums, each from the previous one: add the groups it gains,
  // remove those it loses.
  constexpr int kMaxGroups = 2 * 360 / kOriStep;  // two boundaries per window at most
  float hx[kMaxGroups], hy[kMaxGroups];
  const int ng = ori_groups_;
  std::fill_n(hx, ng, 0.f);
  std::fill_n(hy, ng, 0.f);
  for (int k = 0; k < m; ++k) {
    const int g = ori_group_[bin[k] == 360 ? 0 : bin[k]];
    hx[g] += X[k];
    hy[g] += Y[k];
  }
  float sx = 0, sy = 0;
  {
    const auto [lo, count] = ori_windows_[0];
    for (int g = lo; g < lo + count; ++g) {
      sx += hx[g % ng];
      sy += hy[g % ng];
    }
  }
  float best_x = sx, best_y = sy, best_mod = sx * sx + sy * sy;
  for (size_t a = 1; a < ori_windows_.size(); ++a) {
    const auto [lo0, count0] = ori_windows_[a - 1];
    const auto [lo, count] = ori_windows_[a];
    for (int g = lo0 + count0; g != lo + count + (lo + count < lo0 + count0 ? ng : 0); ++g) {
      sx += hx[g % ng];
      sy += hy[g % ng];
    }
    for (int g = lo0; g != lo + (lo < lo0 ? ng : 0); ++g) {
      sx -= hx[g % ng];
      sy -= hy[g % ng];
    }
    const float mod = sx * sx + sy * sy;
    if (mod > best_mod) {
      best_mod = mod;
      best_x = sx;
      best_y = sy;
    }
  }
  kp.angle = degrees(-best_y, best_x);
  return true;
}

void SurfDescriber::windowPatch(const cv::Mat& gray, const cv::KeyPoint& kp, float* out) const {
  const float s = kp.size * 1.2f / 9.0f;
  const int win = static_cast<int>((kPatch + 1) * s);
  cv::Mat window(win, win, CV_8U);
  const float offset = -static_cast<float>(win - 1) / 2;
  const int cols1 = gray.cols - 1, rows1 = gray.rows - 1;
  if (!upright_) {
    const float dir = kp.angle * static_cast<float>(CV_PI / 180);
    const float sin_dir = -std::sin(dir), cos_dir = std::cos(dir);
    const float start_x = kp.pt.x + offset * cos_dir + offset * sin_dir;
    const float start_y = kp.pt.y - offset * sin_dir + offset * cos_dir;
    const size_t step = gray.step;
    for (int i = 0; i < win; ++i) {
      uint8_t* W = window.ptr<uint8_t>(i);
      const double row_x = start_x + static_cast<double>(i) * sin_dir;
      const double row_y = start_y + static_cast<double>(i) * cos_dir;
      for (int j = 0; j < win; ++j) {
        const double px = row_x + static_cast<double>(j) * cos_dir;
        const double py = row_y - static_cast<double>(j) * sin_dir;
        const int ix = cvFloor(px), iy = cvFloor(py);
        if (static_cast<unsigned>(ix) < static_cast<unsigned>(cols1) &&
            static_cast<unsigned>(iy) < static_cast<unsigned>(rows1)) {
          const float a = static_cast<float>(px - ix), b = static_cast<float>(py - iy);
          const uint8_t* p = gray.ptr<uint8_t>(iy) + ix;
          W[j] = static_cast<uint8_t>(cvRound(p[0] * (1.f - a) * (1.f - b) + p[1] * a * (1.f - b) +
                                              p[step] * (1.f - a) * b + p[step + 1] * a * b));
        } else {
          const int x = std::min(std::max(cvRound(px), 0), cols1);
          const int y = std::min(std::max(cvRound(py), 0), rows1);
          W[j] = gray.at<uint8_t>(y, x);
        }
      }
    }
  } else {
    // Angle 270: window rows run along +x, columns along -y.
    const int start_x = cvRound(kp.pt.x + offset);
    const int start_y = cvRound(kp.pt.y - offset);
    for (int i = 0; i < win; ++i) {
      uint8_t* W = window.ptr<uint8_t>(i);
      const int x = std::min(std::max(start_x + i, 0), cols1);
      for (int j = 0; j < win; ++j) {
        const int y = std::min(std::max(start_y - j, 0), rows1);
        W[j] = gray.at<uint8_t>(y, x);
      }
    }
  }
  cv::Mat patch;
  cv::resize(window, patch, cv::Size(kPatch + 1, kPatch + 1), 0, 0, cv::INTER_AREA);
  for (int i = 0; i <= kPatch; ++i)
    for (int j = 0; j <= kPatch; ++j) out[i * (kPatch + 1) + j] = patch.at<uint8_t>(i, j);
}

void SurfDescriber::integralPatch(const IntegralImage& integral, const cv::KeyPoint& kp,
                                  float* out) const {
  constexpr int kN = kPatch + 1;  // 21 patch pixels a side
  const float s = kp.size * 1.2f / 9.0f;
  const int win = static_cast<int>(kN * s);
  const double f = static_cast<double>(win) / kN;  // patch pixel side, in image pixels
  const int cols = integral.cols(), rows = integral.rows();
  const double fcols = cols, frows = rows;
  const int stride = integral.stride();
  const int32_t* S = integral.data();
  // Table coordinates (pixel p covers [p, p + 1)) = image coordinates + 0.5.
  double cx = kp.pt.x + 0.5, cy = kp.pt.y + 0.5;
  // F(x, y): the continuous summed area, bilinear in the table (exact for a piecewise-constant
  // image), relative to the table value `ref` (it cancels out of every box sum), in double
  // precision so that identical patches give identical values wherever they are.
  int32_t ref = 0;
  auto F = [&](double x, double y) {
    int ix = static_cast<int>(x), iy = static_cast<int>(y);
    ix = std::min(ix, cols - 1);
    iy = std::min(iy, rows - 1);
    const double a = x - ix, b = y - iy;
    const int32_t* p = S + static_cast<ptrdiff_t>(iy) * stride + ix;
    const double top = static_cast<double>(p[0] - ref) + a * static_cast<double>(p[1] - p[0]);
    const double bot =
        static_cast<double>(p[stride] - ref) + a * static_cast<double>(p[stride + 1] - p[stride]);
    return top + b * (bot - top);
  };
  auto nearest = [&](double px, double py) {
    const int x = std::clamp(static_cast<int>(std::floor(px)), 0, cols - 1);
    const int y = std::clamp(static_cast<int>(std::floor(py)), 0, rows - 1);
    return static_cast<double>(integral.box(x, y, x + 1, y + 1));
  };
  if (upright_) {
    // Angle 270: patch rows run along +x, columns along -y; the boxes tile the patch, so the
    // 22 x 22 box corners are shared. As the reference, the window starts at a whole pixel.
    const float offset = -static_cast<float>(win - 1) / 2;
    cx = cvRound(kp.pt.x + offset) - offset + 0.5;
    cy = cvRound(kp.pt.y - offset) + offset + 0.5;
    double X[kN + 1], Y[kN + 1];
    for (int k = 0; k <= kN; ++k) {
      X[k] = std::clamp(cx + (k - 10.5) * f, 0.0, fcols);
      Y[k] = std::clamp(cy - (k - 10.5) * f, 0.0, frows);
    }
    ref = *integral.at(static_cast<int>(Y[kN]), static_cast<int>(X[0]));
    double G[kN + 1][kN + 1];
    for (int r = 0; r <= kN; ++r)
      for (int c = 0; c <= kN; ++c) G[r][c] = F(X[r], Y[c]);
    for (int r = 0; r < kN; ++r)
      for (int c = 0; c < kN; ++c) {
        const double area = (X[r + 1] - X[r]) * (Y[c] - Y[c + 1]);
        const double v = area > 1e-4
                             ? (G[r + 1][c] - G[r][c] - G[r + 1][c + 1] + G[r][c + 1]) / area
                             : nearest(cx - 0.5 + (r - 10) * f, cy - 0.5 - (c - 10) * f);
        out[r * kN + c] = static_cast<float>(static_cast<int>(v + 0.5));  // v >= 0
      }
    return;
  }
  const float dir = kp.angle * static_cast<float>(CV_PI / 180);
  const float sin_dir = -std::sin(dir), cos_dir = std::cos(dir);
  const double ux = sin_dir * f, uy = cos_dir * f;   // one patch row
  const double vx = cos_dir * f, vy = -sin_dir * f;  // one patch column
  const double half = 0.5 * f;
  {
    // Fast path, when every box lies inside the image: coordinates relative to a whole-pixel
    // anchor in float, no clamping.
    const float ff = static_cast<float>(f), fh = 0.5f * ff;
    const int ax = static_cast<int>(std::floor(cx)), ay = static_cast<int>(std::floor(cy));
    const int reach =
        static_cast<int>(std::ceil(13.f * ff * (std::fabs(sin_dir) + std::fabs(cos_dir)) + fh)) + 2;
    if (ax - reach >= 0 && ax + reach < cols && ay - reach >= 0 && ay + reach < rows) {
      const float fx = static_cast<float>(cx - ax), fy = static_cast<float>(cy - ay);
      const float fux = sin_dir * ff, fuy = cos_dir * ff, fvx = cos_dir * ff, fvy = -sin_dir * ff;
      const int32_t* A = S + static_cast<ptrdiff_t>(ay) * stride + ax;
      const float inv_area = 1.f / (ff * ff);
      // One patch row at a time, in phases the compiler can vectorise: coordinates and
      // weights (24 lanes, the last 3 unused), the 16 table reads per box, the weighted sums.
      constexpr int kL = 24;
      alignas(16) float wx0[kL], wx2[kL], wy0[kL], wy2[kL], sum[kL];
      alignas(16) int X0[kL], X1[kL], Y0[kL], Y1[kL];
      alignas(16) int32_t D[4][3][kL];
      for (int r = 0; r < kN; ++r) {
        const float ri = static_cast<float>(r - kPatch / 2);
        const float rx = fx + ri * fux, ry = fy + ri * fuy;
        for (int c = 0; c < kL; ++c) {
          const float ci = static_cast<float>(c - kPatch / 2);
          const float px = rx + ci * fvx, py = ry + ci * fvy;
          const float x0 = px - fh, x1 = px + fh, y0 = py - fh, y1 = py + fh;
          const int ix0 = static_cast<int>(x0), ix1 = static_cast<int>(x1);
          const int iy0 = static_cast<int>(y0), iy1 = static_cast<int>(y1);
          // floor: truncation rounds negative values up
          X0[c] = ix0 - (x0 < static_cast<float>(ix0));
          X1[c] = ix1 - (x1 < static_cast<float>(ix1));
          Y0[c] = iy0 - (y0 < static_cast<float>(iy0));
          Y1[c] = iy1 - (y1 < static_cast<float>(iy1));
          wx0[c] = static_cast<float>(X0[c] + 1) - x0;
          wx2[c] = x1 - static_cast<float>(X1[c]);
          wy0[c] = static_cast<float>(Y0[c] + 1) - y0;
          wy2[c] = y1 - static_cast<float>(Y1[c]);
        }
        for (int c = 0; c < kN; ++c) {
          // Rows Y0, Y0+1, Y1, Y1+1 of the table at columns X0, X0+1, X1, X1+1.
          const int32_t* rows4[4] = {A + static_cast<ptrdiff_t>(Y0[c]) * stride,
                                     A + static_cast<ptrdiff_t>(Y0[c] + 1) * stride,
                                     A + static_cast<ptrdiff_t>(Y1[c]) * stride,
                                     A + static_cast<ptrdiff_t>(Y1[c] + 1) * stride};
          for (int k = 0; k < 4; ++k) {
            const int32_t* t = rows4[k];
            const int32_t a0 = t[X0[c]], a1 = t[X0[c] + 1], a2 = t[X1[c]], a3 = t[X1[c] + 1];
            D[k][0][c] = a1 - a0;
            D[k][1][c] = a2 - a1;
            D[k][2][c] = a3 - a2;
          }
        }
        for (int c = 0; c < kN; ++c) {
          float rs[3];
          for (int k = 0; k < 3; ++k)
            rs[k] = wx0[c] * static_cast<float>(D[k + 1][0][c] - D[k][0][c]) +
                    static_cast<float>(D[k + 1][1][c] - D[k][1][c]) +
                    wx2[c] * static_cast<float>(D[k + 1][2][c] - D[k][2][c]);
          sum[c] = wy0[c] * rs[0] + rs[1] + wy2[c] * rs[2];
        }
        for (int c = 0; c < kN; ++c)
          out[r * kN + c] = static_cast<float>(static_cast<int>(sum[c] * inv_area + 0.5f));
      }
      return;
    }
  }
  ref = *integral.at(std::clamp(static_cast<int>(cy), 0, rows),
                     std::clamp(static_cast<int>(cx), 0, cols));
  for (int r = 0; r < kN; ++r) {
    const double ri = r - kPatch / 2;
    const double rx = cx + ri * ux, ry = cy + ri * uy;
    for (int c = 0; c < kN; ++c) {
      const double ci = c - kPatch / 2;
      const double px = rx + ci * vx, py = ry + ci * vy;
      const double x0 = std::clamp(px - half, 0.0, fcols), x1 = std::clamp(px + half, 0.0, fcols);
      const double y0 = std::clamp(py - half, 0.0, frows), y1 = std::clamp(py + half, 0.0, frows);
      const double area = (x1 - x0) * (y1 - y0);
      double v;
      int X0 = static_cast<int>(x0), X1 = static_cast<int>(x1);
      int Y0 = static_cast<int>(y0), Y1 = static_cast<int>(y1);
      if (X1 >= cols) X1 = cols - 1;
      if (Y1 >= rows) Y1 = rows - 1;
      if (X1 > X0 && Y1 > Y0) {
        // Whole pixels and partial edge pixels: 3x3 integer block sums (local, exact) weighted
        // by the covered fractions; 16 table reads.
        const float wx[3] = {static_cast<float>(X0 + 1 - x0), 1.f, static_cast<float>(x1 - X1)};
        const float wy[3] = {static_cast<float>(Y0 + 1 - y0), 1.f, static_cast<float>(y1 - Y1)};
        const int xs[4] = {X0, X0 + 1, X1, X1 + 1};
        const int ys[4] = {Y0, Y0 + 1, Y1, Y1 + 1};
        int32_t D[4][3];
        for (int k = 0; k < 4; ++k) {
          const int32_t* row = S + static_cast<ptrdiff_t>(ys[k]) * stride;
          const int32_t t0 = row[xs[0]], t1 = row[xs[1]], t2 = row[xs[2]], t3 = row[xs[3]];
          D[k][0] = t1 - t0;
          D[k][1] = t2 - t1;
          D[k][2] = t3 - t2;
        }
        float sum = 0;
        for (int k = 0; k < 3; ++k) {
          const float rowsum = wx[0] * static_cast<float>(D[k + 1][0] - D[k][0]) +
                               static_cast<float>(D[k + 1][1] - D[k][1]) +
                               wx[2] * static_cast<float>(D[k + 1][2] - D[k][2]);
          sum += wy[k] * rowsum;
        }
        v = sum / area;
      } else if (area > 1e-4) {
        v = (F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0)) / area;
      } else {
        v = nearest(px - 0.5, py - 0.5);
      }
      out[r * kN + c] = static_cast<float>(static_cast<int>(v + 0.5));  // v >= 0
    }
  }
}

void SurfDescriber::describe(const cv::Mat& gray, const IntegralImage& integral,
                             const cv::KeyPoint& kp, float* out) const {
  float P[(kPatch + 1) * (kPatch + 1)];
  if (sampling_ == PatchSampling::kWindow)
    windowPatch(gray, kp, P);
  else
    integralPatch(integral, kp, P);
  float DX[kPatch][kPatch], DY[kPatch][kPatch];
  for (int i = 0; i < kPatch; ++i) {
    const float* p0 = P + i * (kPatch + 1);
    const float* p1 = p0 + (kPatch + 1);
    for (int j = 0; j < kPatch; ++j) {
      const float dw = desc_weights_[i * kPatch + j];
      DX[i][j] = (p0[j + 1] - p0[j] + p1[j + 1] - p1[j]) * dw;
      DY[i][j] = (p1[j] - p0[j] + p1[j + 1] - p0[j + 1]) * dw;
    }
  }
  const int dims = size();
  for (int k = 0; k < dims; ++k) out[k] = 0;
  float* v = out;
  for (int bi = 0; bi < 4; ++bi)
    for (int bj = 0; bj < 4; ++bj) {
      for (int y = bi * 5; y < bi * 5 + 5; ++y)
        for (int x = bj * 5; x < bj * 5 + 5; ++x) {
          const float tx = DX[y][x], ty = DY[y][x];
          if (extended_) {
            if (ty >= 0) {
              v[0] += tx;
              v[1] += std::fabs(tx);
            } else {
              v[2] += tx;
              v[3] += std::fabs(tx);
            }
            if (tx >= 0) {
              v[4] += ty;
              v[5] += std::fabs(ty);
            } else {
              v[6] += ty;
              v[7] += std::fabs(ty);
            }
          } else {
            v[0] += tx;
            v[1] += ty;
            v[2] += std::fabs(tx);
            v[3] += std::fabs(ty);
          }
        }
      v += extended_ ? 8 : 4;
    }
  double sq = 0;
  for (int k = 0; k < dims; ++k) sq += static_cast<double>(out[k]) * out[k];
  const float scale = static_cast<float>(1.0 / (std::sqrt(sq) + FLT_EPSILON));
  for (int k = 0; k < dims; ++k) out[k] *= scale;
}

}  // namespace semloc::surf
