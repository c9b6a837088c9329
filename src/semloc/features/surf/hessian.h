#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "semloc/features/surf/integral_image.h"

namespace semloc::surf {

// The scale space of Fast-Hessian (Bay et al. 2008, sec. 3.3), with the reference
// implementation's choices: octave o samples every 2^o pixels; its layers l = 0..layers+1 use
// box filters of side (9 + 6 l) 2^o (9, 15, 21, 27, 33 in octave 0); layers 1..layers are the
// "middle" ones where extrema are sought, 0 and layers+1 only serve as their neighbours.
struct ScaleSpaceLayout {
  int octaves = 4;
  int layers = 3;  // middle layers per octave

  int layersPerOctave() const { return layers + 2; }
  static int filterSize(int octave, int layer) { return (9 + 6 * layer) << octave; }
  static int step(int octave) { return 1 << octave; }
};

// The three box filters (Dxx, Dyy, Dxy) of one filter size, as offsets into the integral image
// relative to the filter's top-left corner, and their area normalisation weights.
struct HessianFilter {
  int size = 0;
  int xx[8] = {}, yy[8] = {}, xy[16] = {};  // box corners: (a - b - c + d) per box
  int cx[32] = {}, cy[32] = {};  // the same corners (xx, yy, xy) as (x, y) from the top-left
  float w_xx = 0, w_yy = 0, w_xy = 0;

  HessianFilter() = default;
  HessianFilter(int size, int stride);
  // Dxx, Dyy and Dxy at the filter whose top-left corner in the integral image is p.
  void responses(const int32_t* p, float* dxx, float* dyy, float* dxy) const;
};

// Grid cells of one octave to compute: for each grid row, half-open [begin, end) column runs.
using RowRuns = std::vector<std::vector<std::pair<int, int>>>;

// Determinant of the Hessian, det = Dxx Dyy - (0.9 Dxy)^2, of one layer on its octave's grid.
// Cell (i, j) is centred on image pixel (step i + offset, step j + offset); cells that were not
// computed (outside the image's valid range, or outside the mask's reach) hold 0.
struct HessianLayer {
  int size = 0, step = 1;
  int rows = 0, cols = 0;  // grid size: image size / step
  bool computed = false;   // false when the filter is larger than the image
  std::vector<float> det;

  float at(int i, int j) const { return det[static_cast<size_t>(i) * cols + j]; }
  const float* row(int i) const { return det.data() + static_cast<size_t>(i) * cols; }
  // The first cell index whose filter fits, and the number of such cells, along a dimension.
  int firstValid() const { return (size / 2) / step; }
  int validCount(int image_extent) const {
    return image_extent < size ? 0 : 1 + (image_extent - size) / step;
  }
};

// All layers of all octaves, octave-major.
struct HessianPyramid {
  ScaleSpaceLayout layout;
  std::vector<HessianLayer> layers;
  std::vector<float> offsets;  // per octave: image coordinate of cell 0's centre

  const HessianLayer& layer(int octave, int l) const {
    return layers[static_cast<size_t>(octave) * layout.layersPerOctave() + l];
  }
  float centre(int octave, int index) const {
    return static_cast<float>(ScaleSpaceLayout::step(octave) * index) + offsets[octave];
  }
};

// The range of cells of a middle layer where extrema are sought (so that the 3x3x3
// neighbourhood exists): [margin, extent - margin) in both grid dimensions.
int extremumMargin(const HessianPyramid& pyramid, int octave, int layer);

// For a mask (CV_8U, non-zero = allowed, image-sized), the cells of each octave that must be
// computed so that every extremum whose centre falls inside the mask is found exactly as
// without the mask: the candidate cells and their 3x3 neighbours.
std::vector<RowRuns> maskRuns(const ScaleSpaceLayout& layout, const cv::Mat& mask);

// Computes the pyramid into *out, reusing its storage. runs: the cells to compute per octave
// (from maskRuns; null = every valid cell). With runs, cells outside them keep stale values: only
// findExtrema with the same runs may read the pyramid then (it reads only computed cells for any
// extremum it can return).
// outer = false: the outer layers (0 and layers+1 of each octave, only ever read as the
// neighbours of extrema) are left for completeOuterLayers.
void computeHessian(const IntegralImage& integral, const ScaleSpaceLayout& layout,
                    const std::vector<RowRuns>* runs, HessianPyramid* out, bool outer = true);

// Computes the outer layers only where findExtrema(threshold, mask, runs) will read them: the
// 3x3 cells next to each cell of the adjacent middle layer that is above the threshold, inside
// the mask and a strict maximum of its 3x3 in-layer neighbourhood. The result of findExtrema is
// then identical to that on a fully computed pyramid, at a fraction of the cost.
void completeOuterLayers(HessianPyramid* pyramid, const IntegralImage& integral, float threshold,
                         const cv::Mat& mask = cv::Mat(),
                         const std::vector<RowRuns>* runs = nullptr);

}  // namespace semloc::surf
