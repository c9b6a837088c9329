// SURF masks at the scale-space level: maskCells against its definition, and masked extrema
// equal to the unmasked ones at the mask's cells, exactly, border included.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "semloc/features/surf/detector.h"
#include "semloc/features/surf/hessian.h"
#include "semloc/features/surf/integral_image.h"

namespace semloc::test {
namespace {

using surf::CellRuns;
using surf::HessianPyramid;
using surf::ScaleSpaceLayout;

// A mask of boxes, discs and isolated pixels, with values other than 255, of an odd size (so rows
// are not multiples of the 8-byte words maskCells reads).
cv::Mat randomMask(int w, int h, uint64_t seed) {
  cv::Mat mask = cv::Mat::zeros(h, w, CV_8U);
  cv::RNG rng(seed);
  for (int k = 0; k < 6; ++k) {
    const cv::Point a(rng.uniform(-20, w), rng.uniform(-20, h));
    const cv::Point b = a + cv::Point(rng.uniform(5, w / 2), rng.uniform(5, h / 2));
    cv::rectangle(mask, a, b, cv::Scalar(rng.uniform(1, 256)), cv::FILLED);
  }
  for (int k = 0; k < 3; ++k)
    cv::circle(mask, cv::Point(rng.uniform(0, w), rng.uniform(0, h)), rng.uniform(4, 40),
               cv::Scalar(255), cv::FILLED);
  for (int k = 0; k < 40; ++k) mask.at<uint8_t>(rng.uniform(0, h), rng.uniform(0, w)) = 1;
  return mask;
}

cv::Mat texturedImage(int w, int h, uint64_t seed) {
  cv::Mat img(h, w, CV_8U, cv::Scalar(100));
  cv::RNG rng(seed);
  for (int k = 0; k < w * h / 600; ++k)
    cv::circle(img, cv::Point(rng.uniform(0, w), rng.uniform(0, h)), rng.uniform(2, 16),
               cv::Scalar(rng.uniform(0, 255)), cv::FILLED);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  return img;
}

// The runs of a row as a dense 0/1 vector; checks they are sorted, disjoint and non-empty.
std::vector<uint8_t> dense(const CellRuns& runs, int i, int cols) {
  std::vector<uint8_t> out(cols, 0);
  int last_end = -1;
  for (const auto& [b, e] : runs.row(i)) {
    EXPECT_LT(b, e);
    EXPECT_GT(b, last_end) << "runs overlap or touch in row " << i;
    EXPECT_GE(b, 0);
    EXPECT_LE(e, cols);
    for (int j = std::max(b, 0); j < std::min(e, cols); ++j) out[j] = 1;
    last_end = e;
  }
  return out;
}

TEST(SurfMaskCells, MatchDefinitionOnRandomMasks) {
  ScaleSpaceLayout layout;
  for (const auto& [w, h, seed] : {std::tuple{317, 251, 1}, {780, 620, 2}, {129, 97, 3}}) {
    const cv::Mat mask = randomMask(w, h, seed);
    HessianPyramid pyramid;
    surf::pyramidGeometry(layout, &pyramid);
    const auto cells = surf::maskCells(pyramid, mask);
    ASSERT_EQ(static_cast<int>(cells.size()), layout.octaves);
    for (int o = 0; o < layout.octaves; ++o) {
      const int step = ScaleSpaceLayout::step(o);
      const int rows = h / step, cols = w / step;
      const int margin = (ScaleSpaceLayout::filterSize(o, 2) / 2) / step + 1;
      ASSERT_EQ(cells[o].candidates.rows(), rows);
      ASSERT_EQ(cells[o].needed.rows(), rows);
      // Candidates: cells inside the margin whose centre pixel is non-zero.
      std::vector<std::vector<uint8_t>> cand(rows, std::vector<uint8_t>(cols, 0));
      for (int i = margin; i < rows - margin; ++i)
        for (int j = margin; j < cols - margin; ++j)
          cand[i][j] = mask.at<uint8_t>(surf::cellPixel(pyramid, o, i, h),
                                        surf::cellPixel(pyramid, o, j, w)) != 0;
      for (int i = 0; i < rows; ++i) {
        ASSERT_EQ(dense(cells[o].candidates, i, cols), cand[i]) << "octave " << o << " row " << i;
        // Needed: the candidates dilated by one cell (3x3).
        std::vector<uint8_t> need(cols, 0);
        for (int di = -1; di <= 1; ++di)
          for (int j = 0; j < cols; ++j)
            for (int dj = -1; dj <= 1; ++dj) {
              const int r = i + di, c = j + dj;
              if (r >= 0 && r < rows && c >= 0 && c < cols && cand[r][c]) need[j] = 1;
            }
        ASSERT_EQ(dense(cells[o].needed, i, cols), need) << "octave " << o << " row " << i;
      }
    }
  }
}

TEST(SurfMaskCells, EmptyAndFullMasks) {
  ScaleSpaceLayout layout;
  HessianPyramid pyramid;
  surf::pyramidGeometry(layout, &pyramid);
  const auto none = surf::maskCells(pyramid, cv::Mat::zeros(101, 203, CV_8U));
  for (const auto& c : none) {
    EXPECT_TRUE(c.candidates.empty());
    EXPECT_TRUE(c.needed.empty());
  }
  const auto all = surf::maskCells(pyramid, cv::Mat(101, 203, CV_8U, cv::Scalar(255)));
  // A full mask: one run per row inside the margin, octave 0.
  const int margin = (ScaleSpaceLayout::filterSize(0, 2) / 2) + 1;
  for (int i = margin; i < 101 - margin; ++i) {
    ASSERT_EQ(all[0].candidates.row(i).size(), 1u);
    EXPECT_EQ(all[0].candidates.row(i)[0], std::make_pair(margin, 203 - margin));
    EXPECT_EQ(all[0].needed.row(i)[0], std::make_pair(margin - 1, 203 - margin + 1));
  }
}

// The cost follows the masked area: with five boxes covering 29% of a 780x620 image, the response
// cells to compute (needed cells x the layers of each octave) are about that share of the cells
// an unmasked detection computes (the layers' valid ranges), plus a one-cell dilation.
TEST(SurfMaskCells, NeededCellsFollowTheMaskedArea) {
  const int w = 780, h = 620;
  cv::Mat mask = cv::Mat::zeros(h, w, CV_8U);
  const double boxes[5][4] = {{0.05, 0.08, 0.25, 0.20},
                              {0.62, 0.05, 0.30, 0.18},
                              {0.10, 0.55, 0.20, 0.35},
                              {0.40, 0.40, 0.20, 0.25},
                              {0.70, 0.60, 0.22, 0.30}};
  for (const auto& b : boxes)
    mask(cv::Rect(static_cast<int>(b[0] * w), static_cast<int>(b[1] * h),
                  static_cast<int>(b[2] * w), static_cast<int>(b[3] * h)))
        .setTo(255);
  const double area = cv::countNonZero(mask) / static_cast<double>(mask.total());
  ASSERT_NEAR(area, 0.29, 0.01);
  ScaleSpaceLayout layout;
  HessianPyramid pyramid;
  surf::pyramidGeometry(layout, &pyramid);
  const auto cells = surf::maskCells(pyramid, mask);
  // Middle layers only (the outer ones are computed on demand, masked or not), octave 0 first:
  // it holds most of the work.
  double masked = 0, unmasked = 0, octave0 = 0;
  for (int o = 0; o < layout.octaves; ++o) {
    const int step = ScaleSpaceLayout::step(o);
    double needed = 0;
    for (const auto& [b, e] : cells[o].needed.runs) needed += e - b;
    double octave_masked = 0, octave_unmasked = 0;
    for (int l = 1; l <= layout.layers; ++l) {
      surf::HessianLayer L;
      L.size = ScaleSpaceLayout::filterSize(o, l);
      L.step = step;
      octave_unmasked += static_cast<double>(L.validCount(h)) * L.validCount(w);
      octave_masked += needed;  // needed cells lie inside every layer's valid range or are clipped
    }
    if (o == 0) {
      octave0 = octave_masked / octave_unmasked;
      EXPECT_LT(octave0, area + 0.03);
      EXPECT_GT(octave0, area - 0.02);
    }
    masked += octave_masked;  // summed over octaves: coarser ones have fewer cells
    unmasked += octave_unmasked;
  }
  std::printf("[mask cells] area %.3f, response cells computed: octave 0 %.3f, all octaves %.3f\n",
              area, octave0, masked / unmasked);
  EXPECT_LT(masked / unmasked, area + 0.04);
}

// Extrema of the masked scale space (responses only at the needed cells, outer layers only next
// to candidates, computed by detectExtrema) are exactly those of the fully computed unmasked one
// whose cell centre is in the mask, at any threshold (the second, lower one reuses the cells).
TEST(SurfMaskCells, MaskedExtremaEqualUnmaskedAtMaskCells) {
  ScaleSpaceLayout layout;
  for (const auto& [w, h, seed] : {std::tuple{401, 333, 11}, {780, 620, 12}}) {
    const cv::Mat img = texturedImage(w, h, seed);
    const cv::Mat mask = randomMask(w, h, seed + 100);
    const surf::IntegralImage integral(img);
    HessianPyramid full;
    surf::computeHessian(integral, layout, nullptr, &full, true);
    HessianPyramid masked;
    surf::pyramidGeometry(layout, &masked);
    const auto cells = surf::maskCells(masked, mask);
    surf::computeHessian(integral, layout, &cells, &masked, false);
    for (const float threshold : {400.f, 50.f}) {
      const auto got = surf::detectExtrema(&masked, integral, threshold, &cells);
      std::vector<surf::Extremum> want;
      for (const auto& e : surf::findExtrema(full, threshold))
        if (mask.at<uint8_t>(surf::cellPixel(full, e.octave, e.i, h),
                             surf::cellPixel(full, e.octave, e.j, w)) != 0)
          want.push_back(e);
      ASSERT_GT(want.size(), 20u) << "threshold " << threshold;
      ASSERT_EQ(got.size(), want.size()) << "threshold " << threshold;
      for (size_t k = 0; k < got.size(); ++k) {
        EXPECT_EQ(got[k].response, want[k].response);
        EXPECT_EQ(std::tie(got[k].octave, got[k].layer, got[k].i, got[k].j),
                  std::tie(want[k].octave, want[k].layer, want[k].i, want[k].j));
      }
    }
  }
}

// Without a mask: the outer layers computed on demand give the extrema of the full pyramid.
TEST(SurfMaskCells, OnDemandOuterLayersEqualFullPyramid) {
  ScaleSpaceLayout layout;
  const cv::Mat img = texturedImage(640, 480, 21);
  const surf::IntegralImage integral(img);
  HessianPyramid full, lazy;
  surf::computeHessian(integral, layout, nullptr, &full, true);
  surf::computeHessian(integral, layout, nullptr, &lazy, false);
  for (const float threshold : {400.f, 20.f}) {
    const auto want = surf::findExtrema(full, threshold);
    const auto got = surf::detectExtrema(&lazy, integral, threshold);
    ASSERT_GT(want.size(), 50u);
    ASSERT_EQ(got.size(), want.size()) << "threshold " << threshold;
    for (size_t k = 0; k < got.size(); ++k)
      EXPECT_EQ(std::tie(got[k].response, got[k].octave, got[k].layer, got[k].i, got[k].j),
                std::tie(want[k].response, want[k].octave, want[k].layer, want[k].i, want[k].j));
  }
}

}  // namespace
}  // namespace semloc::test
