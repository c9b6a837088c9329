#include "semloc/features/surf/detector.h"

#include <algorithm>
#include <cmath>

namespace semloc::surf {

namespace {

// True when v is strictly larger than the 9 values of row segment r[-1..1] (skipping the
// centre when `centre` is false).
inline bool above3(float v, const float* r) { return v > r[-1] && v > r[0] && v > r[1]; }

}  // namespace

namespace {

// The 3x3x3 maxima above the threshold, sorted. complete(o, l, i, j) is called before the 3x3 of
// outer layer l (0 or layers + 1) around cell (i, j) is read, only for cells that are above the
// threshold, strict 3x3 maxima in their own layer and above their 3x3 in the adjacent middle
// layer (when there is one).
template <typename Complete>
std::vector<Extremum> scanExtrema(const HessianPyramid& pyramid, float threshold,
                                  const std::vector<OctaveCells>* cells, Complete&& complete) {
  std::vector<Extremum> out;
  const ScaleSpaceLayout& lay = pyramid.layout;
  for (int o = 0; o < lay.octaves; ++o) {
    for (int l = 1; l <= lay.layers; ++l) {
      const HessianLayer& below = pyramid.layer(o, l - 1);
      const HessianLayer& mid = pyramid.layer(o, l);
      const HessianLayer& above = pyramid.layer(o, l + 1);
      if (!below.computed || !mid.computed || !above.computed) continue;
      const bool outer_below = l == 1, outer_above = l == lay.layers;
      const int margin = extremumMargin(pyramid, o, l);
      for (int i = margin; i < mid.rows - margin; ++i) {
        const float* m0 = mid.row(i - 1);
        const float* m1 = mid.row(i);
        const float* m2 = mid.row(i + 1);
        auto above9 = [&](float v, const HessianLayer& L, int j) {
          return above3(v, L.row(i - 1) + j) && above3(v, L.row(i) + j) &&
                 above3(v, L.row(i + 1) + j);
        };
        auto visit = [&](int j) {
          const float v = m1[j];
          if (!(v > m1[j - 1] && v > m1[j + 1] && above3(v, m0 + j) && above3(v, m2 + j))) return;
          // The middle neighbours first (computed), then the outer ones, completed on demand.
          if (!outer_below && !above9(v, below, j)) return;
          if (!outer_above && !above9(v, above, j)) return;
          if (outer_below) {
            complete(o, l - 1, i, j);
            if (!above9(v, below, j)) return;
          }
          if (outer_above) {
            complete(o, l + 1, i, j);
            if (!above9(v, above, j)) return;
          }
          out.push_back({v, o, l, i, j});
        };
        if (cells) {
          for (const auto& [b, e] : (*cells)[o].candidates.row(i))
            forEachAbove(m1, std::max(b, margin), std::min(e, mid.cols - margin), threshold, visit);
        } else {
          forEachAbove(m1, margin, mid.cols - margin, threshold, visit);
        }
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Extremum& a, const Extremum& b) {
    if (a.response != b.response) return a.response > b.response;
    if (a.octave != b.octave) return a.octave < b.octave;
    if (a.layer != b.layer) return a.layer < b.layer;
    if (a.i != b.i) return a.i < b.i;
    return a.j < b.j;
  });
  return out;
}

}  // namespace

std::vector<Extremum> findExtrema(const HessianPyramid& pyramid, float threshold,
                                  const std::vector<OctaveCells>* cells) {
  return scanExtrema(pyramid, threshold, cells, [](int, int, int, int) {});
}

std::vector<Extremum> detectExtrema(HessianPyramid* pyramid, const IntegralImage& integral,
                                    float threshold, const std::vector<OctaveCells>* cells) {
  const int per_octave = pyramid->layout.layersPerOctave();
  return scanExtrema(*pyramid, threshold, cells, [&](int o, int l, int i, int j) {
    computeBlock(&pyramid->layers[static_cast<size_t>(o) * per_octave + l], integral, i, j);
  });
}

bool refineExtremum(const HessianPyramid& pyramid, const IntegralImage& integral, const Extremum& e,
                    cv::KeyPoint* keypoint) {
  const HessianLayer& below = pyramid.layer(e.octave, e.layer - 1);
  const HessianLayer& mid = pyramid.layer(e.octave, e.layer);
  const HessianLayer& above = pyramid.layer(e.octave, e.layer + 1);
  const int i = e.i, j = e.j;
  auto M = [&](int di, int dj) { return mid.at(i + di, j + dj); };
  auto B = [&](int di, int dj) { return below.at(i + di, j + dj); };
  auto A = [&](int di, int dj) { return above.at(i + di, j + dj); };
  const float c = M(0, 0);
  // Negative gradient and Hessian of det in (x, y, s) by central differences.
  const cv::Vec3f g(-(M(0, 1) - M(0, -1)) / 2, -(M(1, 0) - M(-1, 0)) / 2, -(A(0, 0) - B(0, 0)) / 2);
  const float dxx = M(0, -1) - 2 * c + M(0, 1);
  const float dyy = M(-1, 0) - 2 * c + M(1, 0);
  const float dss = B(0, 0) - 2 * c + A(0, 0);
  const float dxy = (M(1, 1) - M(1, -1) - M(-1, 1) + M(-1, -1)) / 4;
  const float dxs = (A(0, 1) - A(0, -1) - B(0, 1) + B(0, -1)) / 4;
  const float dys = (A(1, 0) - A(-1, 0) - B(1, 0) + B(-1, 0)) / 4;
  const cv::Matx33f H(dxx, dxy, dxs, dxy, dyy, dys, dxs, dys, dss);
  const cv::Vec3f x = H.solve(g, cv::DECOMP_LU);
  const bool ok = (x[0] != 0 || x[1] != 0 || x[2] != 0) && std::abs(x[0]) <= 1 &&
                  std::abs(x[1]) <= 1 && std::abs(x[2]) <= 1;
  if (!ok) return false;
  const int step = mid.step;
  const int ds = mid.size - below.size;
  // Laplacian sign: the trace of the Hessian at the cell.
  const HessianFilter& filter = mid.filter;
  const int first = mid.firstValid();
  float fxx, fyy, fxy;
  filter.responses(integral.at(step * (i - first), step * (j - first)), &fxx, &fyy, &fxy);
  const float trace = fxx + fyy;
  keypoint->pt.x = pyramid.centre(e.octave, j) + x[0] * static_cast<float>(step);
  keypoint->pt.y = pyramid.centre(e.octave, i) + x[1] * static_cast<float>(step);
  keypoint->size = static_cast<float>(cvRound(static_cast<float>(mid.size) + x[2] * ds));
  keypoint->angle = -1;
  keypoint->response = e.response;
  keypoint->octave = e.octave;
  keypoint->class_id = (trace > 0) - (trace < 0);
  return true;
}

void sortKeypoints(std::vector<cv::KeyPoint>& keypoints) {
  std::stable_sort(keypoints.begin(), keypoints.end(),
                   [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
                     if (a.response != b.response) return a.response > b.response;
                     if (a.size != b.size) return a.size > b.size;
                     if (a.octave != b.octave) return a.octave > b.octave;
                     if (a.pt.y != b.pt.y) return a.pt.y > b.pt.y;
                     return a.pt.x < b.pt.x;
                   });
}

}  // namespace semloc::surf
