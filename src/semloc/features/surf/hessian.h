#pragma once

#include <bit>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "semloc/features/surf/integral_image.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// Half-open [begin, end) column runs of grid cells, per grid row, in one flat array: row i's runs
// are runs[first[i]] .. runs[first[i + 1] - 1], sorted and disjoint.
struct CellRuns {
  std::vector<int> first;  // rows + 1 offsets into runs
  std::vector<std::pair<int, int>> runs;

  int rows() const { return first.empty() ? 0 : static_cast<int>(first.size()) - 1; }
  std::span<const std::pair<int, int>> row(int i) const {
    return {runs.data() + first[i], static_cast<size_t>(first[i + 1] - first[i])};
  }
  bool empty() const { return runs.empty(); }
};

// The cells of one octave's grid that a mask selects. candidates: the cells whose centre pixel is
// inside the mask, within the margin where a middle layer can hold an extremum (findExtrema visits
// only these); needed: the candidates and their 3x3 neighbours (computeHessian computes only
// these, all findExtrema reads).
struct OctaveCells {
  CellRuns candidates, needed;
};

// Determinant of the Hessian, det = Dxx Dyy - (0.9 Dxy)^2, of one layer on its octave's grid.
// Cell (i, j) is centred on image pixel (step i + offset, step j + offset); cells that were not
// computed (outside the image's valid range, or outside the mask's reach) hold 0.
struct HessianLayer {
  int size = 0, step = 1;
  int rows = 0, cols = 0;  // grid size: image size / step
  bool computed = false;   // false when the filter is larger than the image
  HessianFilter filter;    // this layer's box filters, for the integral image it was computed on
  std::vector<float> det;

  float at(int i, int j) const { return det[static_cast<size_t>(i) * cols + j]; }
  const float* row(int i) const { return det.data() + static_cast<size_t>(i) * cols; }
  // The first cell index whose filter fits, and the number of such cells, along a dimension.
  int firstValid() const { return (size / 2) / step; }
  int validCount(int image_extent) const {
    return image_extent < size ? 0 : 1 + (image_extent - size) / step;
  }
};

// Calls visit(j) for each j in [begin, end) with row[j] > threshold, in increasing order. Most
// cells of a layer are below any useful threshold, so 8 are compared at a time (SSE2 where the
// target has it).
template <typename Visit>
inline void forEachAbove(const float* row, int begin, int end, float threshold, Visit&& visit) {
  int j = begin;
#if defined(__SSE2__)
  const __m128 t = _mm_set1_ps(threshold);
  for (; j + 8 <= end; j += 8) {
    unsigned bits =
        static_cast<unsigned>(_mm_movemask_ps(_mm_cmpgt_ps(_mm_loadu_ps(row + j), t))) |
        static_cast<unsigned>(_mm_movemask_ps(_mm_cmpgt_ps(_mm_loadu_ps(row + j + 4), t))) << 4;
    while (bits != 0) {
      visit(j + std::countr_zero(bits));
      bits &= bits - 1;
    }
  }
#endif
  for (; j < end; ++j)
    if (row[j] > threshold) visit(j);
}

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

// The image pixel of grid cell `index` of an octave along a dimension of `extent` pixels: the
// cell centre, rounded, clamped to the image. The mask is read there.
int cellPixel(const HessianPyramid& pyramid, int octave, int index, int extent);

// For a mask (CV_8U, non-zero = allowed, image-sized), the cells of each octave that must be
// computed so that every extremum whose centre falls inside the mask is found exactly as without
// the mask. Built from the mask's row runs (its cost follows the number of runs, plus one pass
// over the mask's bytes, 8 at a time). `pyramid` supplies the layout and cell offsets (from
// pyramidGeometry).
std::vector<OctaveCells> maskCells(const HessianPyramid& pyramid, const cv::Mat& mask);

// Sets the layout and per-octave cell offsets of *pyramid (what maskCells and cellPixel read);
// computeHessian does this too.
void pyramidGeometry(const ScaleSpaceLayout& layout, HessianPyramid* pyramid);

// Computes the pyramid into *out, reusing its storage. cells: the cells to compute per octave
// (from maskCells; null = every valid cell). With cells, those outside them keep stale values:
// only findExtrema with the same cells may read the pyramid then (it reads only computed cells).
// outer = false: the outer layers (0 and layers+1 of each octave, only ever read as the
// neighbours of extrema) are left for detectExtrema.
void computeHessian(const IntegralImage& integral, const ScaleSpaceLayout& layout,
                    const std::vector<OctaveCells>* cells, HessianPyramid* out, bool outer = true);

// Computes the 3x3 cells of `layer` centred on cell (i, j) (which must lie inside the valid range
// by one cell): how detectExtrema fills the outer layers where it reads them.
void computeBlock(HessianLayer* layer, const IntegralImage& integral, int i, int j);

}  // namespace semloc::surf
