#include "semloc/features/surf/hessian.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace semloc::surf {

namespace {

// Scales a coordinate of the 9x9 templates to a filter of side `size` (sizes are multiples of
// 3, so k size / 9 is never halfway between two integers).
int scaled(int k, int size) { return static_cast<int>(std::lround(k * size / 9.0)); }

// Corner offsets of the box [x0, x1) x [y0, y1) in an integral image of the given stride.
void boxCorners(int x0, int y0, int x1, int y1, int stride, int* out) {
  out[0] = y0 * stride + x0;
  out[1] = y0 * stride + x1;
  out[2] = y1 * stride + x0;
  out[3] = y1 * stride + x1;
}

inline int32_t boxAt(const int32_t* p, const int* c) {
  return p[c[0]] - p[c[1]] - p[c[2]] + p[c[3]];
}

// det of one grid row segment: `count` cells, the first filter's top-left at p, `step` apart.
template <int kStep>
void detRow(const HessianFilter& f, const int32_t* p, int count, int step, float* det) {
  const int s = kStep > 0 ? kStep : step;
  const int* xx = f.xx;
  const int* yy = f.yy;
  const int* xy = f.xy;
  const float wxx = f.w_xx, wyy = f.w_yy, wxy = f.w_xy;
  for (int k = 0; k < count; ++k, p += s) {
    const int32_t sxx = boxAt(p, xx) - 3 * boxAt(p, xx + 4);
    const int32_t syy = boxAt(p, yy) - 3 * boxAt(p, yy + 4);
    const int32_t sxy = boxAt(p, xy) - boxAt(p, xy + 4) - boxAt(p, xy + 8) + boxAt(p, xy + 12);
    const float dxx = static_cast<float>(sxx) * wxx;
    const float dyy = static_cast<float>(syy) * wyy;
    const float dxy = static_cast<float>(sxy) * wxy;
    det[k] = dxx * dyy - 0.81f * dxy * dxy;
  }
}

// det of one grid row segment from a column-decimated table: q[n] points at corner n of the
// first cell, and corner n of cell k is q[n][k] (contiguous, so the loop vectorises).
void detRowDecimated(const int32_t* const* q, int count, const HessianFilter& f, float* det) {
  const float wxx = f.w_xx, wyy = f.w_yy, wxy = f.w_xy;
  const int32_t *a0 = q[0], *a1 = q[1], *a2 = q[2], *a3 = q[3], *a4 = q[4], *a5 = q[5], *a6 = q[6],
                *a7 = q[7];
  const int32_t *b0 = q[8], *b1 = q[9], *b2 = q[10], *b3 = q[11], *b4 = q[12], *b5 = q[13],
                *b6 = q[14], *b7 = q[15];
  const int32_t *c0 = q[16], *c1 = q[17], *c2 = q[18], *c3 = q[19], *c4 = q[20], *c5 = q[21],
                *c6 = q[22], *c7 = q[23], *c8 = q[24], *c9 = q[25], *c10 = q[26], *c11 = q[27],
                *c12 = q[28], *c13 = q[29], *c14 = q[30], *c15 = q[31];
  for (int k = 0; k < count; ++k) {
    const int32_t sxx = (a0[k] - a1[k] - a2[k] + a3[k]) - 3 * (a4[k] - a5[k] - a6[k] + a7[k]);
    const int32_t syy = (b0[k] - b1[k] - b2[k] + b3[k]) - 3 * (b4[k] - b5[k] - b6[k] + b7[k]);
    const int32_t sxy = (c0[k] - c1[k] - c2[k] + c3[k]) - (c4[k] - c5[k] - c6[k] + c7[k]) -
                        (c8[k] - c9[k] - c10[k] + c11[k]) + (c12[k] - c13[k] - c14[k] + c15[k]);
    const float dxx = static_cast<float>(sxx) * wxx;
    const float dyy = static_cast<float>(syy) * wyy;
    const float dxy = static_cast<float>(sxy) * wxy;
    det[k] = dxx * dyy - 0.81f * dxy * dxy;
  }
}

// The integral table split by column phase for a sampling step: phase ph holds columns
// ph, ph + step, ph + 2 step, ... (reused storage per thread).
struct DecimatedTable {
  std::vector<int32_t> data;
  int step = 1, rows = 0, cols = 0;  // rows of the table; columns per phase
  int ii_cols1_ = 0;                 // columns of the integral table

  // Sizes the table for an integral image and a step (reused storage; contents stale).
  void prepare(const IntegralImage& ii, int s) {
    step = s;
    rows = ii.rows() + 1;
    cols = (ii.cols() + 1 + s - 1) / s;
    data.resize(static_cast<size_t>(s) * rows * cols);
    ii_cols1_ = ii.cols() + 1;
  }
  // Fills table row y, columns [x_lo, x_hi) (clipped to the table).
  void fill(const IntegralImage& ii, int y, int x_lo, int x_hi) {
    x_lo = std::max(x_lo, 0);
    x_hi = std::min(x_hi, ii_cols1_);
    if (x_hi <= x_lo) return;
    if (step == 2)
      deinterleaveRow<2>(ii.at(y, 0), y, x_lo, x_hi);
    else if (step == 4)
      deinterleaveRow<4>(ii.at(y, 0), y, x_lo, x_hi);
    else
      deinterleaveRow<0>(ii.at(y, 0), y, x_lo, x_hi);
  }
  // Table row y, columns [x_lo, x_hi) of every phase, from integral row src (kStep: the step
  // when known at compile time, so the loads vectorise; 0 = step).
  template <int kStep>
  void deinterleaveRow(const int32_t* src, int y, int x_lo, int x_hi) {
    const int s = kStep > 0 ? kStep : step;
    const int k_lo = x_lo / s, k_hi = (x_hi + s - 1) / s;  // whole groups of s columns
    int32_t* dst[8];
    for (int ph = 0; ph < s; ++ph)
      dst[ph] = data.data() + (static_cast<size_t>(ph) * rows + y) * cols;
    const int k_full = std::min(k_hi, (ii_cols1_) / s);  // groups lying wholly inside the row
    for (int k = k_lo; k < k_full; ++k)
      for (int ph = 0; ph < s; ++ph) dst[ph][k] = src[k * s + ph];
    for (int k = std::max(k_full, k_lo); k < k_hi; ++k)
      for (int ph = 0; ph < s && k * s + ph < ii_cols1_; ++ph) dst[ph][k] = src[k * s + ph];
  }
};

// Fills the parts of the table that the needed cells' filters read: each table row, the union of
// the column intervals of the grid rows that read it. Consecutive grid rows with the same runs
// (most rows of a mask made of boxes) are taken once.
void fillDecimated(const CellRuns& need, int step, int reach_lo, int reach_hi,
                   const IntegralImage& integral, DecimatedTable* dec) {
  const int grid_rows = need.rows();
  // Per grid row: the index of the first row of its group of identical consecutive rows.
  std::vector<int> group(grid_rows);
  for (int i = 0; i < grid_rows; ++i) {
    const auto r = need.row(i);
    group[i] = i;
    if (i > 0) {
      const auto p = need.row(i - 1);
      if (r.size() == p.size() && std::equal(r.begin(), r.end(), p.begin()))
        group[i] = group[i - 1];
    }
  }
  std::vector<std::pair<int, int>> spans;
  for (int y = 0; y <= integral.rows(); ++y) {
    // The grid rows reading table row y: step i - reach_lo <= y <= step i + reach_hi.
    const int i0 = y <= reach_hi ? 0 : (y - reach_hi + step - 1) / step;
    const int i1 = std::min(grid_rows - 1, (y + reach_lo) / step);
    spans.clear();
    for (int i = i0; i <= i1; ++i) {
      if (i > i0 && group[i] == group[i - 1]) continue;
      for (const auto& [b, e] : need.row(i))
        spans.emplace_back(step * b - reach_lo, step * (e - 1) + reach_hi + 1);
    }
    if (spans.empty()) continue;
    std::sort(spans.begin(), spans.end());
    int lo = spans[0].first, hi = spans[0].second;
    for (size_t k = 1; k < spans.size(); ++k) {
      if (spans[k].first > hi) {
        dec->fill(integral, y, lo, hi);
        lo = spans[k].first;
      }
      hi = std::max(hi, spans[k].second);
    }
    dec->fill(integral, y, lo, hi);
  }
}

DecimatedTable& decimatedStorage() {
  static thread_local DecimatedTable table;
  return table;
}

}  // namespace

HessianFilter::HessianFilter(int filter_size, int stride) : size(filter_size) {
  // Corner coordinates first (for decimated tables), then as offsets.
  int n = 0;
  auto corners = [&](int x0, int y0, int x1, int y1, int* offsets) {
    boxCorners(x0, y0, x1, y1, stride, offsets);
    const int xs[4] = {x0, x1, x0, x1}, ys[4] = {y0, y0, y1, y1};
    for (int k = 0; k < 4; ++k, ++n) {
      cx[n] = xs[k];
      cy[n] = ys[k];
    }
  };
  const int third = size / 3;
  const int a = scaled(2, size), b = scaled(7, size);
  // Dxx: three lobes (+1, -2, +1) side by side along x; as outer box - 3 x middle lobe.
  corners(0, a, size, b, xx);
  corners(third, a, 2 * third, b, xx + 4);
  w_xx = 1.f / static_cast<float>(third * (b - a));
  // Dyy: the same along y.
  corners(a, 0, b, size, yy);
  corners(a, third, b, 2 * third, yy + 4);
  w_yy = w_xx;
  // Dxy: four boxes (+1 top-left, -1 top-right, -1 bottom-left, +1 bottom-right).
  const int c1 = scaled(1, size), c4 = scaled(4, size), c5 = scaled(5, size), c8 = scaled(8, size);
  corners(c1, c1, c4, c4, xy);
  corners(c5, c1, c8, c4, xy + 4);
  corners(c1, c5, c4, c8, xy + 8);
  corners(c5, c5, c8, c8, xy + 12);
  w_xy = 1.f / static_cast<float>((c4 - c1) * (c4 - c1));
}

void HessianFilter::responses(const int32_t* p, float* dxx, float* dyy, float* dxy) const {
  *dxx = static_cast<float>(boxAt(p, xx) - 3 * boxAt(p, xx + 4)) * w_xx;
  *dyy = static_cast<float>(boxAt(p, yy) - 3 * boxAt(p, yy + 4)) * w_yy;
  *dxy =
      static_cast<float>(boxAt(p, xy) - boxAt(p, xy + 4) - boxAt(p, xy + 8) + boxAt(p, xy + 12)) *
      w_xy;
}

int extremumMargin(const HessianPyramid& pyramid, int octave, int layer) {
  const HessianLayer& above = pyramid.layer(octave, layer + 1);
  return (above.size / 2) / above.step + 1;
}

void pyramidGeometry(const ScaleSpaceLayout& layout, HessianPyramid* pyramid) {
  pyramid->layout = layout;
  pyramid->layers.resize(static_cast<size_t>(layout.octaves) * layout.layersPerOctave());
  pyramid->offsets.resize(layout.octaves);
  for (int o = 0; o < layout.octaves; ++o) {
    const int step = ScaleSpaceLayout::step(o);
    const int s0 = ScaleSpaceLayout::filterSize(o, 0);
    pyramid->offsets[o] = (s0 - 1) * 0.5f - static_cast<float>(step * ((s0 / 2) / step));
  }
}

int cellPixel(const HessianPyramid& pyramid, int octave, int index, int extent) {
  return std::clamp(static_cast<int>(std::floor(pyramid.centre(octave, index) + 0.5f)), 0,
                    extent - 1);
}

namespace {

// Appends the [begin, end) runs of non-zero bytes of m[0, n) to *out, skipping 8 bytes at a
// time inside long runs of zeros or of non-zeros.
void byteRuns(const uint8_t* m, int n, std::vector<std::pair<int, int>>* out) {
  constexpr uint64_t kOnes = 0x0101010101010101ull, kHigh = 0x8080808080808080ull;
  auto word = [m](int x) {
    uint64_t w;
    std::memcpy(&w, m + x, sizeof w);
    return w;
  };
  auto has_zero_byte = [](uint64_t w) { return ((w - kOnes) & ~w & kHigh) != 0; };
  int x = 0;
  while (x < n) {
    while (x + 8 <= n && word(x) == 0) x += 8;
    while (x < n && m[x] == 0) ++x;
    if (x == n) break;
    const int begin = x;
    while (x + 8 <= n && !has_zero_byte(word(x))) x += 8;
    while (x < n && m[x] != 0) ++x;
    out->emplace_back(begin, x);
  }
}

}  // namespace

std::vector<OctaveCells> maskCells(const HessianPyramid& pyramid, const cv::Mat& mask) {
  const ScaleSpaceLayout& layout = pyramid.layout;
  const int height = mask.rows, width = mask.cols;
  // The runs of every mask row.
  CellRuns pixels;
  pixels.first.resize(static_cast<size_t>(height) + 1, 0);
  for (int y = 0; y < height; ++y) {
    const uint8_t* m = mask.ptr<uint8_t>(y);
    if (y > 0 && std::memcmp(m, mask.ptr<uint8_t>(y - 1), static_cast<size_t>(width)) == 0) {
      // The same bytes as the row above (most rows of a mask made of boxes): the same runs.
      for (int k = pixels.first[y - 1]; k < pixels.first[y]; ++k) {
        const auto run = pixels.runs[k];
        pixels.runs.push_back(run);
      }
    } else {
      byteRuns(m, width, &pixels.runs);
    }
    pixels.first[y + 1] = static_cast<int>(pixels.runs.size());
  }
  std::vector<OctaveCells> out(layout.octaves);
  std::vector<int> first_cell(static_cast<size_t>(width) + 1);
  std::vector<std::pair<int, int>> near;
  for (int o = 0; o < layout.octaves; ++o) {
    const int step = ScaleSpaceLayout::step(o);
    const int rows = height / step, cols = width / step;
    // The margin of the first middle layer (the smallest of all middle layers).
    const int margin = (ScaleSpaceLayout::filterSize(o, 2) / 2) / step + 1;
    // first_cell[x]: the first cell whose pixel is >= x (cols when none); pixels grow with the
    // cell index, so the cells of a pixel run [a, b) are [first_cell[a], first_cell[b]).
    for (int x = 0, j = 0; x <= width; ++x) {
      while (j < cols && cellPixel(pyramid, o, j, width) < x) ++j;
      first_cell[x] = j;
    }
    CellRuns& cand = out[o].candidates;
    cand.first.assign(static_cast<size_t>(rows) + 1, 0);
    for (int i = 0; i < rows; ++i) {
      if (i >= margin && i < rows - margin) {
        const size_t row_start = cand.runs.size();
        for (const auto& [a, b] : pixels.row(cellPixel(pyramid, o, i, height))) {
          const int begin = std::max(first_cell[a], margin);
          const int end = std::min(first_cell[b], cols - margin);
          if (end <= begin) continue;
          // Pixel runs apart by less than a step give touching cell runs: join them.
          if (cand.runs.size() > row_start && cand.runs.back().second == begin)
            cand.runs.back().second = end;
          else
            cand.runs.emplace_back(begin, end);
        }
      }
      cand.first[i + 1] = static_cast<int>(cand.runs.size());
    }
    // Needed: the candidates of rows i - 1 .. i + 1, each run widened by one cell, merged.
    CellRuns& need = out[o].needed;
    need.first.assign(static_cast<size_t>(rows) + 1, 0);
    for (int i = 0; i < rows; ++i) {
      near.clear();
      for (int k = std::max(i - 1, 0); k <= std::min(i + 1, rows - 1); ++k)
        for (const auto& [b, e] : cand.row(k))
          near.emplace_back(std::max(b - 1, 0), std::min(e + 1, cols));
      std::sort(near.begin(), near.end());
      const size_t row_start = need.runs.size();
      for (const auto& r : near) {
        if (need.runs.size() > row_start && r.first <= need.runs.back().second)
          need.runs.back().second = std::max(need.runs.back().second, r.second);
        else
          need.runs.push_back(r);
      }
      need.first[i + 1] = static_cast<int>(need.runs.size());
    }
  }
  return out;
}

void computeHessian(const IntegralImage& integral, const ScaleSpaceLayout& layout,
                    const std::vector<OctaveCells>* cells, HessianPyramid* out, bool outer) {
  HessianPyramid& pyr = *out;
  pyramidGeometry(layout, &pyr);
  for (int o = 0; o < layout.octaves; ++o) {
    const int step = ScaleSpaceLayout::step(o);
    const CellRuns* need = cells && !(*cells)[o].needed.empty() ? &(*cells)[o].needed : nullptr;
    const bool masked = cells != nullptr;
    DecimatedTable& dec = decimatedStorage();
    // Octaves 1 and 2 read column-decimated tables (vectorised rows); the coarser ones have too
    // few cells to pay for building them.
    const bool decimate = step > 1 && step <= 4;
    if (decimate && (!masked || need)) {
      // Cell i of a layer of side S reads table rows (and, for j, columns) step (i - first) ..
      // step (i - first) + S: over all layers, step i - reach_lo .. step i + reach_hi.
      int reach_lo = 0, reach_hi = 0;
      for (int l = 0; l < layout.layersPerOctave(); ++l) {
        const int size = ScaleSpaceLayout::filterSize(o, l), first = (size / 2) / step;
        reach_lo = std::max(reach_lo, step * first);
        reach_hi = std::max(reach_hi, size - step * first);
      }
      dec.prepare(integral, step);
      if (!need) {
        for (int y = 0; y <= integral.rows(); ++y) dec.fill(integral, y, 0, integral.cols() + 1);
      } else {
        fillDecimated(*need, step, reach_lo, reach_hi, integral, &dec);
      }
    }
    for (int l = 0; l < layout.layersPerOctave(); ++l) {
      HessianLayer& L = pyr.layers[static_cast<size_t>(o) * layout.layersPerOctave() + l];
      L.size = ScaleSpaceLayout::filterSize(o, l);
      L.step = step;
      L.rows = integral.rows() / step;
      L.cols = integral.cols() / step;
      L.det.resize(static_cast<size_t>(L.rows) * L.cols);  // reused storage
      const int nr = L.validCount(integral.rows()), nc = L.validCount(integral.cols());
      L.computed = nr > 0 && nc > 0;
      if (!L.computed) continue;
      L.filter = HessianFilter(L.size, integral.stride());
      if (!outer && (l == 0 || l == layout.layers + 1)) continue;  // detectExtrema
      const int first = L.firstValid();
      if (!masked) {
        // Zero the cells where the filter does not fit (the rest is computed below).
        for (int i = 0; i < L.rows; ++i) {
          float* r = L.det.data() + static_cast<size_t>(i) * L.cols;
          if (i < first || i >= first + nr) {
            std::fill(r, r + L.cols, 0.f);
          } else {
            std::fill(r, r + std::min(first, L.cols), 0.f);
            if (first + nc < L.cols) std::fill(r + first + nc, r + L.cols, 0.f);
          }
        }
      }
      if (masked && !need) continue;  // nothing of this octave is needed
      const HessianFilter& filter = L.filter;
      // Decimated tables: corner n of the filter whose top-left is (x0, y0) = step (j, i) (x0 a
      // multiple of step) lies in phase cx % step, table row y0 + cy, column j + cx / step.
      ptrdiff_t corner[32] = {};
      if (decimate)
        for (int n = 0; n < 32; ++n)
          corner[n] =
              (static_cast<ptrdiff_t>(filter.cx[n] % step) * dec.rows + filter.cy[n]) * dec.cols +
              filter.cx[n] / step;
      auto compute = [&](int i, int b, int e) {
        b = std::max(b, first);
        e = std::min(e, first + nc);
        if (e <= b) return;
        float* dst = L.det.data() + static_cast<size_t>(i) * L.cols + b;
        if (step == 1) {
          detRow<1>(filter, integral.at(i - first, b - first), e - b, 1, dst);
        } else if (!decimate) {
          detRow<0>(filter, integral.at(step * (i - first), step * (b - first)), e - b, step, dst);
        } else {
          const int32_t* base =
              dec.data.data() + static_cast<ptrdiff_t>(step * (i - first)) * dec.cols + (b - first);
          const int32_t* q[32];
          for (int n = 0; n < 32; ++n) q[n] = base + corner[n];
          detRowDecimated(q, e - b, filter, dst);
        }
      };
      for (int i = first; i < first + nr; ++i) {
        if (need) {
          for (const auto& [b, e] : need->row(i)) compute(i, b, e);
        } else {
          compute(i, first, first + nc);
        }
      }
    }
  }
}

void computeBlock(HessianLayer* layer, const IntegralImage& integral, int i, int j) {
  const HessianFilter& filter = layer->filter;
  const int first = layer->firstValid(), step = layer->step;
  for (int di = -1; di <= 1; ++di) {
    const int32_t* p = integral.at(step * (i + di - first), step * (j - 1 - first));
    detRow<0>(filter, p, 3, step,
              layer->det.data() + static_cast<size_t>(i + di) * layer->cols + j - 1);
  }
}

}  // namespace semloc::surf
