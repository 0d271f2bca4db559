#include "trajsim/render/fxaa.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace trajsim::sim {
namespace {

// the search's steps along the edge [px], each way (FXAA 3.11's quality preset 12, rounded to
// whole pixels: the samples stay on pixel columns, so each is the mean of two pixels)
constexpr int kSteps[] = {1, 1, 1, 1, 1, 2, 2, 2, 2, 4, 8};

}  // namespace

void fxaa(const std::uint8_t* in, std::uint8_t* out, int width, int height, const FxaaOptions& o, bool flip) {
  if (width <= 0 || height <= 0) return;
  if (in == out) throw std::invalid_argument("fxaa: the output must not be the input");
  const std::size_t w = static_cast<std::size_t>(width);
  // luma of every pixel, in [0, 1], with a border of one pixel repeating the edge pixels (the
  // 3 x 3 neighbourhood without bounds checks). In two passes over a row so that the second
  // vectorizes: the weighted sums (integers; the RGB triples' stride of 3 bytes keeps this one
  // scalar), then their scaling, in double as it always was (the same bits).
  const std::size_t pw = w + 2;
  thread_local std::vector<float> padded;  // kept: a frame's 3.7 MB are not mapped anew each time
  thread_local std::vector<std::int32_t> sums;
  padded.resize(pw * (height + 2));
  sums.resize(w);
  for (int y = 0; y < height; ++y) {
    float* row = padded.data() + (y + 1) * pw + 1;
    const std::uint8_t* p = in + 3 * w * y;
    std::int32_t* sum = sums.data();
    for (std::size_t x = 0; x < w; ++x, p += 3) sum[x] = 299 * p[0] + 587 * p[1] + 114 * p[2];
    for (std::size_t x = 0; x < w; ++x) row[x] = static_cast<float>(sum[x] * (1.0 / 255000.0));
    row[-1] = row[0];
    row[w] = row[w - 1];
  }
  std::copy_n(padded.data() + pw, pw, padded.data());
  std::copy_n(padded.data() + height * pw, pw, padded.data() + (height + 1) * pw);
  // any pixel, clamped to the image (the search along an edge)
  const auto L = [&](int x, int y) {
    x = std::clamp(x, 0, width - 1);
    y = std::clamp(y, 0, height - 1);
    return padded[(y + 1) * pw + x + 1];
  };
  const float contrast = static_cast<float>(o.contrast), min_contrast = static_cast<float>(o.min_contrast);
  const float subpixel = static_cast<float>(o.subpixel);

  // every pixel as it is; then those on an edge, found a row at a time: most pixels are on none
  const auto out_row = [&](int y) { return out + 3 * w * static_cast<std::size_t>(flip ? height - 1 - y : y); };
  for (int y = 0; y < height; ++y) std::copy_n(in + 3 * w * y, 3 * w, out_row(y));
  // the edge test as a loop GCC vectorizes: plain comparisons (a branch-free select each, the
  // same values as std::max and std::min, which it did not vectorize), a 0 or 1 per pixel in
  // floats. With the luma's scaling vectorized too, a 1280x720 frame of the Omega's look took
  // 1.77 ms against 3.75 (render_bench BM_Fxaa, medians of 5, one after the other), its output
  // the same bits (six frames, with and without the flip).
  thread_local std::vector<float> on_edge;
  on_edge.resize(w + 8);  // + 8: the scan below reads whole groups of 8
  std::fill(on_edge.begin() + static_cast<std::ptrdiff_t>(w), on_edge.end(), 0.0f);
  for (int y = 0; y < height; ++y) {
    const float* up = padded.data() + y * pw + 1;  // row y - 1
    const float* mid = up + pw;
    const float* down = mid + pw;
    float* edge = on_edge.data();
    for (std::size_t x = 0; x < w; ++x) {
      const float m = mid[x], n = up[x], s = down[x], wl = mid[x - 1], e = mid[x + 1];
      const float hi1 = m < n ? n : m, hi2 = s < wl ? wl : s, hi3 = hi1 < hi2 ? hi2 : hi1, hi = hi3 < e ? e : hi3;
      const float lo1 = n < m ? n : m, lo2 = wl < s ? wl : s, lo3 = lo2 < lo1 ? lo2 : lo1, lo = e < lo3 ? e : lo3;
      const float scaled = hi * contrast, least = min_contrast < scaled ? scaled : min_contrast;
      edge[x] = hi - lo >= least ? 1.0f : 0.0f;
    }
    for (int x = 0; x < width; ++x) {
      // most pixels are on no edge: skip groups of 8 of them at once
      if ((x & 7) == 0) {
        float any = 0;
        for (int k = 0; k < 8; ++k) any += edge[x + k];
        if (any == 0) {
          x += 7;
          continue;
        }
      }
      if (edge[x] == 0) continue;
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      std::uint8_t* dst = out_row(y) + 3 * x;
      const std::uint8_t* src = in + 3 * i;
      const float m = mid[x], n = up[x], s = down[x], wl = mid[x - 1], e = mid[x + 1];
      const float range = std::max(std::max(std::max(m, n), std::max(s, wl)), e) -
                          std::min(std::min(std::min(m, n), std::min(s, wl)), e);
      const float nw = up[x - 1], ne = up[x + 1], sw = down[x - 1], se = down[x + 1];
      // second differences along y (N, M, S in the columns W, M, E) and along x: an edge that
      // runs along x changes along y
      const float vert = std::abs(nw - 2 * wl + sw) + 2 * std::abs(n - 2 * m + s) + std::abs(ne - 2 * e + se);
      const float horz = std::abs(nw - 2 * n + ne) + 2 * std::abs(wl - 2 * m + e) + std::abs(sw - 2 * s + se);
      const bool along_x = vert >= horz;
      // the pair across the edge: N and S for an edge along x, W and E for one along y
      const float a = along_x ? n : wl, b = along_x ? s : e;
      const float grad_a = std::abs(a - m), grad_b = std::abs(b - m);
      const bool toward_a = grad_a >= grad_b;  // the neighbour across the edge
      const float side = toward_a ? a : b;
      const float gradient = std::max(grad_a, grad_b);
      const float edge_mean = 0.5f * (m + side);
      const float scaled = 0.25f * gradient;
      // the line between M's row (column) and the neighbour's: perpendicular offset dy (dx)
      const int px = along_x ? 0 : (toward_a ? -1 : 1), py = along_x ? (toward_a ? -1 : 1) : 0;
      const int ux = along_x ? 1 : 0, uy = along_x ? 0 : 1;  // along the edge
      const auto pair = [&](int k) { return 0.5f * (L(x + k * ux, y + k * uy) + L(x + k * ux + px, y + k * uy + py)); };
      int dn = 0, dp = 0;
      float end_n = 0, end_p = 0;
      bool done_n = false, done_p = false;
      for (int step : kSteps) {
        if (!done_n) {
          dn += step;
          end_n = pair(-dn) - edge_mean;
          done_n = std::abs(end_n) >= scaled;
        }
        if (!done_p) {
          dp += step;
          end_p = pair(dp) - edge_mean;
          done_p = std::abs(end_p) >= scaled;
        }
        if (done_n && done_p) break;
      }
      // the nearer end; the blend counts only where the edge turns towards M's side there
      const bool m_below = m - edge_mean < 0;
      const bool nearer_n = dn < dp;
      const float end = nearer_n ? end_n : end_p;
      const bool good = (end < 0) != m_below;
      const float span_offset = good ? 0.5f - static_cast<float>(std::min(dn, dp)) / static_cast<float>(dn + dp) : 0;
      // a lone pixel (a thin line, a corner): M's contrast with the 3 x 3 mean
      const float mean = (2 * (n + s + wl + e) + nw + ne + sw + se) / 12;
      const float c = std::clamp(std::abs(mean - m) / range, 0.0f, 1.0f);
      const float f1 = (-2 * c + 3) * c * c;
      const float sub = f1 * f1 * subpixel;
      const float f = std::max(span_offset, sub);
      const std::uint8_t* other = in + 3 * (static_cast<std::size_t>(std::clamp(y + py, 0, height - 1)) * w +
                                            std::clamp(x + px, 0, width - 1));
      for (int ch = 0; ch < 3; ++ch) {
        dst[ch] = static_cast<std::uint8_t>(std::lround((1 - f) * src[ch] + f * other[ch]));
      }
    }
  }
}

void fxaa(const Image& in, Image& out, const FxaaOptions& options) {
  if (&in == &out) throw std::invalid_argument("fxaa: the output must not be the input");
  if (out.width != in.width || out.height != in.height) out = Image(in.width, in.height);
  fxaa(in.rgb.data(), out.rgb.data(), in.width, in.height, options);
}

}  // namespace trajsim::sim
