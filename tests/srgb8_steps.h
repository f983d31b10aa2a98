// The 8-bit sRGB curve's steps by definition, for the tests of its table encoders.
#pragma once

#include "wetcloth/material/colour.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace wc::test {

// steps[k - 1]: the first float bit pattern in [0, 1] that lrint(srgb_encode(x) * 255) maps to
// k or more, k = 1..255, by bisection over the patterns of the monotonic curve.
inline std::vector<uint32_t> srgb8_steps() {
    std::vector<uint32_t> steps;
    for (int k = 1; k < 256; ++k) {
        uint32_t lo = 0, hi = 0x3f800000u;
        while (lo < hi) {
            const uint32_t mid = lo + (hi - lo) / 2;
            float x;
            std::memcpy(&x, &mid, sizeof x);
            if (std::lrint(srgb_encode(x) * 255.0f) >= k)
                hi = mid;
            else
                lo = mid + 1;
        }
        steps.push_back(lo);
    }
    return steps;
}

}  // namespace wc::test
