// libFuzzer target: the material kernels with arbitrary numbers. The input is read as floats:
// the first 20 map onto every wet parameter's documented range (README "Material parameters")
// and the time, the next few make up to three directional lights, and the rest are points
// (uv, p, n, v as raw floats, NaN and infinity included; base colour mapped into [0, 1]).
// Findings: any crash or sanitizer report, a radiance that is NaN, infinite, negative or above
// the bound the model's clamps give, or M outside [0, 1].
#include "wetcloth/material/brdf.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/wet_mask.h"
#include "wetcloth/material/wet_params.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "wetcloth_fuzz_shade: FINDING: %s\n", what.c_str());
    std::abort();
}

struct Reader {
    const uint8_t* data;
    size_t size, at = 0;
    float raw() {
        uint32_t bits = 0;
        for (int k = 0; k < 4; ++k) bits |= uint32_t(at < size ? data[at++] : 0) << (8 * k);
        float f;
        std::memcpy(&f, &bits, 4);
        return f;
    }
    // A number in [lo, hi] from the next 4 bytes (finite whatever the bits).
    double in(double lo, double hi) {
        uint32_t bits = 0;
        for (int k = 0; k < 4; ++k) bits |= uint32_t(at < size ? data[at++] : 0) << (8 * k);
        return lo + (hi - lo) * (double(bits) / 4294967295.0);
    }
    bool more() const { return at < size; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    Reader r{data, size};
    wc::WetParams p;
    // Ranges from material/wet_params.cpp; the open lower ends of the frequencies start at 1e-6.
    p.mask_frequency = float(r.in(1e-6, 1e4));
    p.mask_octaves = 1 + int(r.in(0, 7.999));
    p.mask_gain = float(r.in(0, 1));
    p.anim_frequency = float(r.in(1e-6, 1e4));
    p.drift = glm::vec3(float(r.in(-1e4, 1e4)), float(r.in(-1e4, 1e4)), float(r.in(-1e4, 1e4)));
    p.f = float(r.in(0, 64));
    p.dark_color = glm::vec3(float(r.in(0, 1)), float(r.in(0, 1)), float(r.in(0, 1)));
    p.beta = float(r.in(0, 1));
    p.roughness_dry = float(r.in(0, 1));
    p.roughness_wet = float(r.in(0, 1));
    p.specular_dry = float(r.in(0, 1));
    p.specular_wet = float(r.in(0, 1));
    p.k_d = float(r.in(0, 10));
    p.k_s = float(r.in(0, 10));
    if (!wc::validate_wet_params(p).empty()) return 0;  // rounding at a range's end
    const double t = std::pow(10.0, r.in(-9, 9)) - 1e-9;

    wc::AnalyticLighting lighting;
    lighting.light_count = 1 + int(r.in(0, 2.999));
    double irradiance = 0.0;
    for (int i = 0; i < lighting.light_count; ++i) {
        glm::vec3 d(float(r.in(-1, 1)), float(r.in(-1, 1)), float(r.in(-1, 1)));
        if (!(glm::length(d) > 1e-3f)) d = glm::vec3(0, 0, 1);
        lighting.to_light[i] = glm::normalize(d);
        const float e = float(r.in(0, 10));
        lighting.irradiance[i] = glm::vec3(e, float(r.in(0, 10)), float(r.in(0, 10)));
        irradiance += std::max({lighting.irradiance[i].x, lighting.irradiance[i].y, lighting.irradiance[i].z});
    }
    lighting.ambient_radiance = glm::vec3(float(r.in(0, 1)));

    std::vector<float> u, v, px, py, pz, nx, ny, nz, vx, vy, vz, br, bg, bb;
    while (r.more() && u.size() < 256) {
        u.push_back(r.raw()), v.push_back(r.raw());
        px.push_back(r.raw()), py.push_back(r.raw()), pz.push_back(r.raw());
        nx.push_back(r.raw()), ny.push_back(r.raw()), nz.push_back(r.raw());
        vx.push_back(r.raw()), vy.push_back(r.raw()), vz.push_back(r.raw());
        br.push_back(float(r.in(0, 1))), bg.push_back(float(r.in(0, 1))), bb.push_back(float(r.in(0, 1)));
    }
    const size_t n = u.size();
    if (n == 0) return 0;
    std::vector<float> outr(n), outg(n), outb(n), mask(n);
    wc::ShadeInputs in;
    in.count = n;
    in.u = u.data(), in.v = v.data(), in.px = px.data(), in.py = py.data(), in.pz = pz.data();
    in.nx = nx.data(), in.ny = ny.data(), in.nz = nz.data(), in.vx = vx.data(), in.vy = vy.data(), in.vz = vz.data();
    in.br = br.data(), in.bg = bg.data(), in.bb = bb.data();
    const wc::ShadeOutputs out{outr.data(), outg.data(), outb.data(), mask.data()};

    const double a = wc::kMinGgxAlpha;
    // D_GGX <= 1.07 / (pi a^2) (its peak, with the float rounding of a^2 - 1 at the alpha floor),
    // V n.l <= 0.5 / a, F <= 1 (README "Clamps of the model").
    const double lobe = 1.07 / (3.14159265358979 * a * a) * (0.5 / a);
    const double bound =
        (irradiance * (p.k_d / 3.14159265358979 + p.k_s * lobe) + lighting.ambient_radiance.x) * (1.0 + 1e-5);
    const auto check = [&](const char* kernel) {
        for (size_t k = 0; k < n; ++k) {
            const float c[3] = {outr[k], outg[k], outb[k]};
            for (float x : c)
                if (!(std::isfinite(x) && x >= 0.0f && x <= bound))
                    finding(std::string(kernel) + ": radiance " + std::to_string(x) + " at point " + std::to_string(k) +
                            " (bound " + std::to_string(bound) + ")");
            if (!(mask[k] >= 0.0f && mask[k] <= 1.0f))
                finding(std::string(kernel) + ": M = " + std::to_string(mask[k]));
        }
    };
    wc::shade_wet_batch_reference(p, wc::make_wet_frame(p, t), lighting, in, out);
    check("shade_wet_batch_reference");
    wc::shade_dry_batch_reference(wc::DryParams{p.roughness_dry, p.specular_dry, p.k_d, p.k_s}, lighting, in, out);
    check("shade_dry_batch_reference");
    return 0;
}
