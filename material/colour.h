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

// The table srgb8_encode_batch searches, in one word per bucket for vector encoders (one lookup
// per value; 6.5 KiB, so it stays in L1): a float x in (0, 1) with bits B lies in bucket
// max(B - kSrgb8BucketBase, 0) >> kSrgb8BucketShift, whose word holds the bucket's first value
// << 17 and the low kSrgb8BucketShift bits of its step's pattern (1 << kSrgb8BucketShift: none);
// the 8-bit value is word >> 17, plus one where B's low bits reach the step's. Every x below
// 2^-13 (kSrgb8BucketBase) encodes to 0 and shares bucket 0, which has no step. x <= 0 or NaN
// gives 0, x >= 1 gives 255. Same bytes as srgb8_encode_batch.
inline constexpr int kSrgb8BucketShift = 16;
inline constexpr int32_t kSrgb8BucketBase = 0x39000000;  // bits of 2^-13
const int32_t* srgb8_bucket_words();

}  // namespace wc
