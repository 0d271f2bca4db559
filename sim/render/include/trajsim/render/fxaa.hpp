// Anti-aliasing after the fact: fast approximate anti-aliasing (FXAA), after the method
// T. Lottes published with FXAA 3.11 (NVIDIA white paper "FXAA", 2009, and its 2011
// revision), written here for 8-bit RGB images on the CPU.
//
// Why: llvmpipe's 4x multisampling more than doubles the cost of a frame (23.0 against
// 52.3 frames/s for the Omega's look, bench/README.md), while this pass costs a few
// milliseconds of one core. It finds the pixels on a luma edge, follows the edge both ways
// to its ends, and blends each such pixel with its neighbour across the edge by the share of
// it the true edge would cover: the staircase of an aliased edge becomes a ramp, as
// multisampling would draw it.
//
// Per pixel M with neighbours N, S, W, E and corners (luma L = (299 R + 587 G + 114 B) / 255000):
//  1. range = max - min of L over M, N, S, W, E. Below max(min_contrast, max * contrast) the
//     pixel is not on an edge and is copied unchanged.
//  2. The edge runs along x when the second differences along y (weighted 1, 2, 1 over the
//     columns W, M, E) exceed those along x; the neighbour across it is the one of the pair
//     (N and S, or W and E) with the larger luma step from M.
//  3. Along the edge, on the line between M's row (or column) and that neighbour's, the search
//     steps 1, 1, 1, 1, 1, 2, 2, 2, 2, 4, 8 px each way until the pair's mean luma departs from
//     the edge's mean (M and the neighbour) by a quarter of their step: the edge's two ends, at
//     distances dN and dP.
//  4. Blend fraction f = 0.5 - min(dN, dP) / (dN + dP) where the nearer end turns towards M's
//     side (else 0), or more for a lone pixel: with c = |3 x 3 weighted mean - M| / range,
//     at least subpixel (c^2 (3 - 2 c))^2.
//  5. out = (1 - f) M + f neighbour, per channel, rounded.
// So every output pixel is a convex blend of itself and one of its four neighbours, with
// f <= max(0.5, subpixel) (tests/sim/render/fxaa_test.cpp checks this over random images).
#pragma once

#include <cstdint>

#include "trajsim/render/video.hpp"

namespace trajsim::sim {

/// FXAA's thresholds (FXAA 3.11's names in brackets).
struct FxaaOptions {
  double contrast = 0.125;       //!< [edgeThreshold] least local contrast, relative to the brightest
  double min_contrast = 0.0312;  //!< [edgeThresholdMin] least absolute contrast (dark regions)
  double subpixel = 0.75;        //!< [subpix] how much a single-pixel feature is softened, 0..1
};

/// `in` anti-aliased into `out` (same size; must not be the same image). Rows may run either
/// way (the method is symmetric). Deterministic: the same input gives the same bits.
void fxaa(const Image& in, Image& out, const FxaaOptions& options = {});

/// The same on a raw RGB buffer of width x height pixels, rows packed (3 * width bytes each);
/// with `flip` the output's rows are in the opposite order (OpenGL's bottom-up rows into an
/// Image's top-down ones, in the same pass).
void fxaa(const std::uint8_t* in, std::uint8_t* out, int width, int height, const FxaaOptions& options = {},
          bool flip = false);

}  // namespace trajsim::sim
