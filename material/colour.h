// Colour encoding of the output: the sRGB transfer function of the 8-bit images the renderer
// writes and compares (IEC 61966-2-1). Not part of the shading model (brdf.h).
#pragma once

#include <cstddef>
#include <cstdint>

namespace wc {

// sRGB transfer function (IEC 61966-2-1), input clamped to [0, 1].
float srgb_encode(float linear);
float srgb_decode(float encoded);

// out[k] = lrint(srgb_encode(in[k] * scale) * 255), exactly, without a pow per value: a table
// over the float's bits (built once from the curve's 255 steps) and one compare per value.
void srgb8_encode_batch(const float* in, float scale, unsigned char* out, size_t n);

// The table srgb8_encode_batch searches, in one word per bucket for vector encoders (one gather
// per value): a float x in (0, 1) with bits B lies in bucket B >> kSrgb8BucketShift, whose word
// holds the bucket's first value << 16 and the low kSrgb8BucketShift bits of its step's pattern
// (1 << kSrgb8BucketShift: none); the 8-bit value is word >> 16, plus one where B's low bits
// reach the step's. x <= 0 or NaN gives 0, x >= 1 gives 255. Same bytes as srgb8_encode_batch.
inline constexpr int kSrgb8BucketShift = 15;
const int32_t* srgb8_bucket_words();

}  // namespace wc
