// Colour encoding of the output: the sRGB transfer function of the 8-bit images the renderer
// writes and compares (IEC 61966-2-1). Not part of the shading model (brdf.h).
#pragma once

#include <cstddef>

namespace wc {

// sRGB transfer function (IEC 61966-2-1), input clamped to [0, 1].
float srgb_encode(float linear);
float srgb_decode(float encoded);

// out[k] = lrint(srgb_encode(in[k] * scale) * 255), exactly, without a pow per value: a table
// over the float's bits (built once from the curve's 255 steps) and one compare per value.
void srgb8_encode_batch(const float* in, float scale, unsigned char* out, size_t n);

}  // namespace wc
