#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "semloc/features/surf/hessian.h"

namespace semloc::surf {

// A 3x3x3 local maximum of the Hessian determinant on a middle layer, before interpolation.
struct Extremum {
  float response = 0;
  int octave = 0, layer = 0;  // layer: 1..layers (a middle layer)
  int i = 0, j = 0;           // grid cell
};

// All strict 3x3x3 maxima with det > threshold of a fully computed pyramid; with `cells` (the
// maskCells() the pyramid was computed with), only those at candidate cells: whose centre pixel
// lies inside the mask. Sorted by decreasing response (ties: octave, layer, row, column), so the
// result is deterministic.
std::vector<Extremum> findExtrema(const HessianPyramid& pyramid, float threshold,
                                  const std::vector<OctaveCells>* cells = nullptr);

// The same extrema from a pyramid computed without its outer layers (computeHessian with
// outer = false): the outer layers' cells are computed where the scan reads them, next to the
// cells of layers 1 and `layers` that pass every other test. One scan of the middle layers, and
// the outer layers cost a few cells per candidate instead of a full layer. Calls with lower
// thresholds may follow (cells computed before stay valid).
std::vector<Extremum> detectExtrema(HessianPyramid* pyramid, const IntegralImage& integral,
                                    float threshold,
                                    const std::vector<OctaveCells>* cells = nullptr);

// Interpolates an extremum in x, y and scale by fitting a 3D quadratic to its neighbourhood
// (Brown and Lowe 2002, as Bay et al. sec. 3.3); fills a keypoint in OpenCV's convention:
// pt = centre (pixel centres at integers), size = interpolated filter side, rounded, response =
// det at the cell, octave, class_id = sign of the Hessian trace (Laplacian sign, 1 or -1).
// Returns false (the extremum is dropped) when the offset exceeds one cell in any dimension.
bool refineExtremum(const HessianPyramid& pyramid, const IntegralImage& integral, const Extremum& e,
                    cv::KeyPoint* keypoint);

// Sorts keypoints by decreasing response, ties broken by size, octave, y and x.
void sortKeypoints(std::vector<cv::KeyPoint>& keypoints);

}  // namespace semloc::surf
