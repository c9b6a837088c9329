#include "semloc/features/surf/hessian.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

  // Fills the table rows [y_lo, y_hi) and columns [x_lo, x_hi) (the rest is left stale).
  void build(const IntegralImage& ii, int s, int y_lo, int y_hi, int x_lo, int x_hi) {
    step = s;
    rows = ii.rows() + 1;
    cols = (ii.cols() + 1 + s - 1) / s;
    data.resize(static_cast<size_t>(s) * rows * cols);
    y_lo = std::max(y_lo, 0);
    y_hi = std::min(y_hi, rows);
    x_lo = std::max(x_lo, 0);
    x_hi = std::min(x_hi, ii.cols() + 1);
    for (int y = y_lo; y < y_hi; ++y) {
      const int32_t* src = ii.at(y, 0);
      for (int ph = 0; ph < s; ++ph) {
        int32_t* dst = data.data() + (static_cast<size_t>(ph) * rows + y) * cols;
        const int k0 = (x_lo + s - 1 - ph) / s;  // first k with ph + k s >= x_lo
        for (int k = std::max(k0, 0), x = ph + std::max(k0, 0) * s; x < x_hi; ++k, x += s)
          dst[k] = src[x];
      }
    }
  }
  const int32_t* at(int y, int x) const {
    return data.data() + (static_cast<size_t>(x % step) * rows + y) * cols + x / step;
  }
};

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

std::vector<RowRuns> maskRuns(const ScaleSpaceLayout& layout, const cv::Mat& mask) {
  std::vector<RowRuns> out(layout.octaves);
  for (int o = 0; o < layout.octaves; ++o) {
    const int step = ScaleSpaceLayout::step(o);
    const int rows = mask.rows / step, cols = mask.cols / step;
    const int s0 = ScaleSpaceLayout::filterSize(o, 0);
    const float offset = (s0 - 1) * 0.5f - static_cast<float>(step * ((s0 / 2) / step));
    const int margin = (ScaleSpaceLayout::filterSize(o, 2) / 2) / step + 1;
    // Candidate cells: centre pixel inside the mask (and inside the extremum margin).
    std::vector<uint8_t> cand(static_cast<size_t>(rows) * cols, 0);
    std::vector<int> px(cols);
    for (int j = 0; j < cols; ++j)
      px[j] = std::clamp(static_cast<int>(std::floor(step * j + offset + 0.5f)), 0, mask.cols - 1);
    for (int i = margin; i < rows - margin; ++i) {
      const int y =
          std::clamp(static_cast<int>(std::floor(step * i + offset + 0.5f)), 0, mask.rows - 1);
      const uint8_t* m = mask.ptr<uint8_t>(y);
      uint8_t* c = cand.data() + static_cast<size_t>(i) * cols;
      if (step == 1) {
        for (int j = margin; j < cols - margin; ++j) c[j] = m[j] != 0;
      } else {
        for (int j = margin; j < cols - margin; ++j) c[j] = m[px[j]] != 0;
      }
    }
    // Needed cells: candidates dilated by one cell (rows OR-ed, then runs widened by one).
    RowRuns runs(rows);
    std::vector<uint8_t> any(cols);
    for (int i = 1; i + 1 < rows; ++i) {
      const uint8_t* c0 = cand.data() + static_cast<size_t>(i - 1) * cols;
      const uint8_t* c1 = c0 + cols;
      const uint8_t* c2 = c1 + cols;
      for (int j = 0; j < cols; ++j) any[j] = c0[j] | c1[j] | c2[j];
      auto& r = runs[i];
      for (int j = 0; j < cols;) {
        if (!any[j]) {
          ++j;
          continue;
        }
        int e = j;
        while (e < cols && any[e]) ++e;
        const int b = std::max(j - 1, 0), end = std::min(e + 1, cols);
        if (!r.empty() && r.back().second >= b)
          r.back().second = end;
        else
          r.emplace_back(b, end);
        j = e;
      }
    }
    out[o] = std::move(runs);
  }
  return out;
}

void computeHessian(const IntegralImage& integral, const ScaleSpaceLayout& layout,
                    const std::vector<RowRuns>* runs, HessianPyramid* out, bool outer) {
  HessianPyramid& pyr = *out;
  pyr.layout = layout;
  pyr.layers.resize(static_cast<size_t>(layout.octaves) * layout.layersPerOctave());
  pyr.offsets.resize(layout.octaves);
  for (int o = 0; o < layout.octaves; ++o) {
    const int step = ScaleSpaceLayout::step(o);
    const int s0 = ScaleSpaceLayout::filterSize(o, 0);
    pyr.offsets[o] = (s0 - 1) * 0.5f - static_cast<float>(step * ((s0 / 2) / step));
    const RowRuns* octave_runs = runs && !(*runs)[o].empty() ? &(*runs)[o] : nullptr;
    const bool masked = runs != nullptr;
    DecimatedTable& dec = decimatedStorage();
    // Octaves 1 and 2 read column-decimated tables (vectorised rows); the coarser ones have too
    // few cells to pay for building them.
    const bool decimate = step > 1 && step <= 4;
    if (decimate && (!masked || octave_runs)) {
      // The part of the table the octave's cells can read: their bounding box, grown by the
      // largest filter.
      const int reach = ScaleSpaceLayout::filterSize(o, layout.layers + 1) + step;
      int i_lo = 0, i_hi = integral.rows() / step, j_lo = 0, j_hi = integral.cols() / step;
      if (octave_runs) {
        i_lo = j_lo = std::numeric_limits<int>::max();
        i_hi = j_hi = -1;
        for (int i = 0; i < static_cast<int>(octave_runs->size()); ++i)
          for (const auto& [b, e] : (*octave_runs)[i]) {
            i_lo = std::min(i_lo, i);
            i_hi = std::max(i_hi, i + 1);
            j_lo = std::min(j_lo, b);
            j_hi = std::max(j_hi, e);
          }
      }
      if (i_hi > i_lo)
        dec.build(integral, step, step * i_lo - reach, step * i_hi + reach, step * j_lo - reach,
                  step * j_hi + reach);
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
      if (!outer && (l == 0 || l == layout.layers + 1)) continue;  // completeOuterLayers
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
      if (masked && !octave_runs) continue;  // nothing of this octave is needed
      const HessianFilter filter(L.size, integral.stride());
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
          const int y0 = step * (i - first), x0 = step * (b - first);
          const int32_t* q[32];
          for (int n = 0; n < 32; ++n) q[n] = dec.at(y0 + filter.cy[n], x0 + filter.cx[n]);
          detRowDecimated(q, e - b, filter, dst);
        }
      };
      for (int i = first; i < first + nr; ++i) {
        if (octave_runs) {
          for (const auto& [b, e] : (*octave_runs)[i]) compute(i, b, e);
        } else {
          compute(i, first, first + nc);
        }
      }
    }
  }
}

void completeOuterLayers(HessianPyramid* pyramid, const IntegralImage& integral, float threshold,
                         const cv::Mat& mask, const std::vector<RowRuns>* runs) {
  const ScaleSpaceLayout& lay = pyramid->layout;
  for (int o = 0; o < lay.octaves; ++o) {
    for (int l : {1, lay.layers}) {
      const HessianLayer& mid = pyramid->layer(o, l);
      if (!mid.computed) continue;
      // The outer layer(s) next to this middle layer.
      int outers[2], n_outers = 0;
      if (l == 1) outers[n_outers++] = 0;
      if (l == lay.layers) outers[n_outers++] = lay.layers + 1;
      const int margin = extremumMargin(*pyramid, o, l);
      for (int k = 0; k < n_outers; ++k) {
        HessianLayer& L =
            pyramid->layers[static_cast<size_t>(o) * lay.layersPerOctave() + outers[k]];
        if (!L.computed) continue;
        const HessianFilter filter(L.size, integral.stride());
        const int first = L.firstValid(), step = L.step;
        for (int i = margin; i < mid.rows - margin; ++i) {
          const float* m0 = mid.row(i - 1);
          const float* m1 = mid.row(i);
          const float* m2 = mid.row(i + 1);
          const uint8_t* mrow = nullptr;
          if (!mask.empty()) {
            const int y = std::clamp(static_cast<int>(std::floor(pyramid->centre(o, i) + 0.5f)), 0,
                                     mask.rows - 1);
            mrow = mask.ptr<uint8_t>(y);
          }
          auto visit = [&](int j) {
            const float v = m1[j];
            if (mrow) {
              const int x = std::clamp(static_cast<int>(std::floor(pyramid->centre(o, j) + 0.5f)),
                                       0, mask.cols - 1);
              if (!mrow[x]) return;
            }
            if (!(v > m1[j - 1] && v > m1[j + 1] && v > m0[j - 1] && v > m0[j] && v > m0[j + 1] &&
                  v > m2[j - 1] && v > m2[j] && v > m2[j + 1]))
              return;
            for (int di = -1; di <= 1; ++di) {
              const int32_t* p = integral.at(step * (i + di - first), step * (j - 1 - first));
              detRow<0>(filter, p, 3, step,
                        L.det.data() + static_cast<size_t>(i + di) * L.cols + j - 1);
            }
          };
          auto scan = [&](int b, int e) {
            for (int j = b; j < e; ++j)
              if (m1[j] > threshold) visit(j);
          };
          if (runs) {
            for (const auto& [b, e] : (*runs)[o][i])
              scan(std::max(b, margin), std::min(e, mid.cols - margin));
          } else {
            scan(margin, mid.cols - margin);
          }
        }
      }
    }
  }
}

}  // namespace semloc::surf
