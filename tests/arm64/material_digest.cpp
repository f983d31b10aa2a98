// Prints, in lines "key value", what the material library computes on this machine: the SIMD
// targets it runs, a few reference values in full precision (as `wetcloth eval` prints them)
// and a hash of the bits of each scalar reference batch and of each SIMD kernel on each
// target. Built for x86-64 and for aarch64 (tests/arm64/test-arm64.sh), the two outputs'
// reference lines must be equal line for line: the scalar references are the spec, and the
// same source must give the same bits on both architectures.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "wetcloth/material/noise.h"
#include "wetcloth/material/noise_simd.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/shade_simd.h"
#include "wetcloth/material/simd_target.h"
#include "wetcloth/material/wet_mask.h"
#include "wetcloth/material/wet_params.h"

namespace {

// A fixed sequence of floats in [lo, hi) from a 32-bit LCG (the same on every platform).
struct Lcg {
    uint32_t s;
    float next(float lo, float hi) {
        s = s * 1664525u + 1013904223u;
        return lo + (hi - lo) * float(s >> 8) * (1.0f / 16777216.0f);
    }
};

// FNV-1a over the values' bits, -0 counted as +0 (the kernels may differ in a zero's sign).
uint64_t digest(const std::vector<float>& v) {
    uint64_t h = 1469598103934665603ull;
    for (float f : v) {
        if (f == 0.0f) f = 0.0f;
        uint32_t b;
        std::memcpy(&b, &f, 4);
        for (int i = 0; i < 4; ++i) h = (h ^ ((b >> (8 * i)) & 0xffu)) * 1099511628211ull;
    }
    return h;
}

struct Points {
    std::vector<float> u, v, px, py, pz, nx, ny, nz, vx, vy, vz, br, bg, bb;
    explicit Points(size_t n) {
        Lcg r{12345u};
        for (auto* a : {&u, &v, &px, &py, &pz, &nx, &ny, &nz, &vx, &vy, &vz, &br, &bg, &bb}) a->resize(n);
        for (size_t k = 0; k < n; ++k) {
            u[k] = r.next(0.0f, 2.0f), v[k] = r.next(-0.5f, 1.5f);
            px[k] = r.next(-2.0f, 2.0f), py[k] = r.next(-0.3f, 0.3f), pz[k] = r.next(-2.0f, 2.0f);
            nx[k] = r.next(-0.4f, 0.4f), ny[k] = r.next(0.1f, 0.9f), nz[k] = r.next(-0.4f, 0.4f);
            vx[k] = r.next(-3.0f, 3.0f), vy[k] = r.next(2.0f, 5.0f), vz[k] = r.next(-3.0f, 3.0f);
            br[k] = r.next(0.0f, 1.0f), bg[k] = r.next(0.0f, 1.0f), bb[k] = r.next(0.0f, 1.0f);
        }
    }
    wc::ShadeInputs inputs() const {
        wc::ShadeInputs in;
        in.count = u.size();
        in.u = u.data(), in.v = v.data(), in.px = px.data(), in.py = py.data(), in.pz = pz.data();
        in.nx = nx.data(), in.ny = ny.data(), in.nz = nz.data();
        in.vx = vx.data(), in.vy = vy.data(), in.vz = vz.data();
        in.br = br.data(), in.bg = bg.data(), in.bb = bb.data();
        return in;
    }
};

wc::AnalyticLighting lights() {
    wc::AnalyticLighting l;
    l.light_count = 2;
    l.to_light[0] = glm::vec3(0.0f, 0.8f, 0.6f);
    l.to_light[1] = glm::vec3(-0.6f, 0.8f, 0.0f);
    l.irradiance[0] = glm::vec3(2.0f, 1.9f, 1.7f);
    l.irradiance[1] = glm::vec3(0.4f, 0.5f, 0.7f);
    l.ambient_radiance = glm::vec3(0.18f, 0.20f, 0.24f);
    return l;
}

struct Rgb {
    std::vector<float> r, g, b, m;
    explicit Rgb(size_t n) : r(n), g(n), b(n), m(n) {}
    wc::ShadeOutputs outputs() {
        wc::ShadeOutputs o;
        o.r = r.data(), o.g = g.data(), o.b = b.data(), o.mask = m.data();
        return o;
    }
    uint64_t hash() const {
        std::vector<float> all(r);
        all.insert(all.end(), g.begin(), g.end());
        all.insert(all.end(), b.begin(), b.end());
        return digest(all);
    }
};

}  // namespace

int main() {
    constexpr size_t kN = 4099;  // not a multiple of any vector length: the tails run too
    const Points p(kN);
    const wc::WetParams params;
    const wc::WetFrame frame = wc::make_wet_frame(params, 1.25);
    const wc::AnalyticLighting light = lights();
    const wc::DryParams dry;

    std::printf("targets");
    for (const wc::SimdTarget& t : wc::supported_simd_targets()) std::printf(" %s(%d)", t.name, t.vector_bits);
    std::printf("\n");

    // Reference values, printed as `wetcloth eval` prints floats (9 significant digits).
    std::printf("ref noise3(0.3,0.7,1.1) %.9g\n", double(wc::noise3(0.3f, 0.7f, 1.1f)));
    std::printf("ref noise3(-12.5,3.25,1e6) %.9g\n", double(wc::noise3(-12.5f, 3.25f, 1.0e6f)));
    std::printf("ref mask_D(0.3,0.6) %.9g\n", double(wc::mask_D(params, glm::vec2(0.3f, 0.6f))));
    std::printf("ref moving_term(t=1.25,p=(0.1,0.2,0.3)) %.9g\n",
                double(wc::moving_term(params, frame, glm::vec3(0.1f, 0.2f, 0.3f))));
    std::printf("ref static_term(p=(0.1,0.2,0.3)) %.9g\n",
                double(wc::static_term(params, glm::vec3(0.1f, 0.2f, 0.3f))));

    std::vector<float> noise_ref(kN), noise_simd(kN);
    wc::noise3_batch_reference(p.px.data(), p.vx.data(), p.pz.data(), noise_ref.data(), kN);
    std::printf("ref noise3_batch %016" PRIx64 "\n", digest(noise_ref));
    Rgb wet_ref(kN), dry_ref(kN);
    wc::shade_wet_batch_reference(params, frame, light, p.inputs(), wet_ref.outputs());
    wc::shade_dry_batch_reference(dry, light, p.inputs(), dry_ref.outputs());
    std::printf("ref shade_wet_batch %016" PRIx64 " mask %016" PRIx64 "\n", wet_ref.hash(), digest(wet_ref.m));
    std::printf("ref shade_dry_batch %016" PRIx64 "\n", dry_ref.hash());
    std::printf("ref shade_wet rgb[0] %.9g %.9g %.9g\n", double(wet_ref.r[0]), double(wet_ref.g[0]),
                double(wet_ref.b[0]));

    // Each target: noise and dry shading bit-exact; wet shading bit-exact given the
    // reference's mask (the mask kernels may differ from the reference on print edges).
    int differ = 0;
    for (const wc::SimdTarget& t : wc::supported_simd_targets()) {
        const wc::ScopedSimdTarget scope(t);
        wc::noise3_batch_simd(p.px.data(), p.vx.data(), p.pz.data(), noise_simd.data(), kN);
        Rgb wet(kN), dry_out(kN);
        wc::ShadeInputs in = p.inputs();
        in.mask = wet_ref.m.data();
        wc::shade_wet_batch_simd(params, frame, light, in, wet.outputs());
        wc::shade_dry_batch_simd(dry, light, p.inputs(), dry_out.outputs());
        const bool ok = digest(noise_simd) == digest(noise_ref) && wet.hash() == wet_ref.hash() &&
                        dry_out.hash() == dry_ref.hash();
        differ += !ok;
        std::printf("simd %s noise3 %016" PRIx64 " shade_wet %016" PRIx64 " shade_dry %016" PRIx64 " %s\n", t.name,
                    digest(noise_simd), wet.hash(), dry_out.hash(), ok ? "= reference" : "DIFFERS from reference");
    }
    return differ == 0 ? 0 : 1;
}
