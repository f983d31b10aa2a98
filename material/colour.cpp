// sRGB encoding of the output (colour.h).
#include "wetcloth/material/colour.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

namespace wc {

// IEC 61966-2-1: 12.92 x for x <= 0.0031308, else 1.055 x^(1/2.4) - 0.055. NaN gives 0.
float srgb_encode(float linear) {
    if (!(linear > 0.0f)) return 0.0f;
    if (linear >= 1.0f) return 1.0f;
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

// IEC 61966-2-1 inverse: x / 12.92 for x <= 0.04045, else ((x + 0.055) / 1.055)^2.4. NaN gives 0.
float srgb_decode(float encoded) {
    if (!(encoded > 0.0f)) return 0.0f;
    if (encoded >= 1.0f) return 1.0f;
    if (encoded <= 0.04045f) return encoded / 12.92f;
    return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

namespace {

inline int srgb8_of(float linear) { return int(std::lrint(srgb_encode(linear) * 255.0f)); }

// The 8-bit sRGB value as a function of the float's bits in [2^-13, 1): buckets of 2^16
// consecutive bit patterns (1/128 of a binade) each hold the value at their start and the one
// step inside them, if any. A bucket is narrower than any 8-bit step of the curve (the
// narrowest, near linear 0.5, is about 1.5 buckets wide; the constructor checks it), so one step
// per bucket suffices; the steps themselves are found by bisection over bit patterns of the
// monotonic curve. The curve's first step (linear 1.5e-4) lies above bucket 0, so everything
// below 2^-13 shares bucket 0's value 0.
struct Srgb8Table {
    static constexpr int kShift = kSrgb8BucketShift;
    static constexpr uint32_t kBase = uint32_t(kSrgb8BucketBase);
    static constexpr uint32_t kOne = 0x3f800000u;  // bits of 1.0f
    static constexpr uint32_t kBuckets = (kOne - kBase) >> kShift;
    std::vector<uint8_t> value;
    std::vector<float> step;    // the bucket's step (value + 1 from there on), or +inf
    std::vector<int32_t> word;  // srgb8_bucket_words: value << 17 | the step's low bits
    Srgb8Table() : value(kBuckets), step(kBuckets, std::numeric_limits<float>::infinity()) {
        uint32_t steps[255];  // steps[k]: first bit pattern whose value exceeds k
        for (int k = 0; k < 255; ++k) {
            uint32_t lo = 0, hi = kOne;  // srgb8_of(1) = 255 > k
            while (lo < hi) {
                const uint32_t mid = lo + (hi - lo) / 2;
                if (srgb8_of(from_bits(mid)) > k)
                    hi = mid;
                else
                    lo = mid + 1;
            }
            steps[k] = lo;
        }
        // What makes one word per bucket exact: no step below bucket 1, no two in one bucket.
        if (steps[0] < kBase + (1u << kShift)) std::abort();
        for (int k = 1; k < 255; ++k)
            if ((steps[k] - kBase) >> kShift == (steps[k - 1] - kBase) >> kShift) std::abort();
        int k = 0;
        for (uint32_t b = 0; b < kBuckets; ++b) {
            const uint32_t start = kBase + (b << kShift), end = start + (1u << kShift);
            while (k < 255 && steps[k] <= start) ++k;
            value[b] = uint8_t(k);
            if (k < 255 && steps[k] < end) step[b] = from_bits(steps[k]);
        }
        word.resize(kBuckets);
        for (uint32_t b = 0; b < kBuckets; ++b) {
            uint32_t low = 1u << kShift;  // no step: never reached by a bucket's low bits
            if (step[b] != std::numeric_limits<float>::infinity()) {
                uint32_t bits;
                std::memcpy(&bits, &step[b], sizeof bits);
                low = bits & ((1u << kShift) - 1);
            }
            word[b] = int32_t((uint32_t(value[b]) << 17) | low);
        }
    }
    static float from_bits(uint32_t bits) {
        float x;
        std::memcpy(&x, &bits, sizeof x);
        return x;
    }
};

const Srgb8Table& srgb8_table() {
    static const Srgb8Table table;
    return table;
}

}  // namespace

const int32_t* srgb8_bucket_words() { return srgb8_table().word.data(); }

void srgb8_encode_batch(const float* in, float scale, unsigned char* out, size_t n) {
    const Srgb8Table& table = srgb8_table();
    const uint8_t* value = table.value.data();
    const float* step = table.step.data();
    for (size_t i = 0; i < n; ++i) {
        const float x = in[i] * scale;
        if (!(x > 0.0f)) {  // zero, negative, NaN: srgb_encode gives 0
            out[i] = 0;
        } else if (x >= 1.0f) {
            out[i] = 255;
        } else {
            uint32_t bits;
            std::memcpy(&bits, &x, sizeof bits);
            const uint32_t b = bits < Srgb8Table::kBase ? 0 : (bits - Srgb8Table::kBase) >> Srgb8Table::kShift;
            out[i] = (unsigned char)(value[b] + (x >= step[b]));
        }
    }
}

}  // namespace wc
