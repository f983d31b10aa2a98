// The noise benchmark (noise_bench.h): every SIMD target of this CPU, forced in turn with
// ScopedSimdTarget, timing the noise kernels and the fused shading batch on one thread.
#include "perf/noise_bench.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <random>
#include <vector>

#include "wetcloth/material/noise.h"
#include "wetcloth/material/noise_simd.h"
#include "wetcloth/material/shade.h"
#include "wetcloth/material/shade_simd.h"
#include "wetcloth/material/wet_mask.h"
#include "wetcloth/material/wet_params.h"

namespace wc {

namespace {

// CPU time of this thread in seconds: on a shared machine the wall clock also counts the time
// other processes run, which says nothing about the kernels.
double thread_seconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Median over `runs` timed calls (after one untimed warm-up) of ns per sample.
template <class Fn>
double median_ns(size_t samples, int runs, Fn&& fn) {
    fn();
    std::vector<double> ns;
    for (int r = 0; r < runs; ++r) {
        const double start = thread_seconds();
        fn();
        ns.push_back((thread_seconds() - start) * 1e9 / double(samples));
    }
    std::sort(ns.begin(), ns.end());
    return ns[ns.size() / 2];
}

struct Shading {
    std::vector<float> u, v, px, py, pz, nx, ny, nz, vx, vy, vz, br, bg, bb, dudx, dvdx, dudy, dvdy, r, g, b, mask;
    ShadeInputs in;
    ShadeOutputs out;

    explicit Shading(size_t n) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f);
        for (auto* a : {&u,  &v,  &px, &py,   &pz,   &nx,   &ny,   &nz, &vx, &vy, &vz,
                        &br, &bg, &bb, &dudx, &dvdx, &dudy, &dvdy, &r,  &g,  &b,  &mask})
            a->resize(n);
        for (size_t k = 0; k < n; ++k) {
            // A metre-sized cloth: uv over [0, 1), object-space points in [-1, 1]^3, normals
            // around +y, the viewer a few metres away, any base colour.
            u[k] = unit(rng), v[k] = unit(rng);
            px[k] = signed_unit(rng), py[k] = signed_unit(rng), pz[k] = signed_unit(rng);
            nx[k] = 0.4f * signed_unit(rng), ny[k] = 1.0f, nz[k] = 0.4f * signed_unit(rng);
            vx[k] = 3.0f * signed_unit(rng), vy[k] = 2.0f + 3.0f * unit(rng), vz[k] = 3.0f * signed_unit(rng);
            br[k] = unit(rng), bg[k] = unit(rng), bb[k] = unit(rng);
            // One pixel's uv step of that cloth seen at about 1000 pixels, any orientation.
            const float angle = 6.2831853f * unit(rng), step = 1.0f / 1024.0f;
            dudx[k] = step * std::cos(angle), dvdx[k] = step * std::sin(angle);
            dudy[k] = -dvdx[k], dvdy[k] = dudx[k];
        }
        in.count = n;
        in.u = u.data(), in.v = v.data();
        in.px = px.data(), in.py = py.data(), in.pz = pz.data();
        in.nx = nx.data(), in.ny = ny.data(), in.nz = nz.data();
        in.vx = vx.data(), in.vy = vy.data(), in.vz = vz.data();
        in.br = br.data(), in.bg = bg.data(), in.bb = bb.data();
        in.dudx = dudx.data(), in.dvdx = dvdx.data(), in.dudy = dudy.data(), in.dvdy = dvdy.data();
        out = {r.data(), g.data(), b.data(), mask.data()};
    }
};

}  // namespace

int run_bench_noise(size_t points, FILE* out) {
    if (points == 0) {
        std::fprintf(out, "bench-noise: --points must be positive\n");
        return 1;
    }
    // The setting: random points in [-128, 128)^3.
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> coord(-128.0f, 128.0f);
    std::vector<float> x(points), y(points), z(points), result(points);
    for (size_t k = 0; k < points; ++k) x[k] = coord(rng), y[k] = coord(rng), z[k] = coord(rng);

    const Shading shading(points);
    const WetParams params;
    const WetFrame frame = make_wet_frame(params, 0.3);
    AnalyticLighting lighting;
    lighting.light_count = 1;
    lighting.to_light[0] = glm::vec3(0.302f, 0.797f, 0.524f);
    lighting.irradiance[0] = glm::vec3(3.0f, 2.91f, 2.76f);
    lighting.ambient_radiance = glm::vec3(0.18f, 0.20f, 0.24f);

    const int runs = 7;
    for (const SimdTarget& target : supported_simd_targets()) {
        const ScopedSimdTarget scope(target);
        const size_t check = std::min<size_t>(points, 4096);
        noise3_batch_simd(x.data(), y.data(), z.data(), result.data(), check);
        for (size_t k = 0; k < check; ++k)
            if (!(result[k] == noise3(x[k], y[k], z[k]))) {
                std::fprintf(out, "bench-noise: target %s differs from the scalar noise3 at point %zu\n", target.name,
                             k);
                return 1;
            }
        const double noise3_ns =
            median_ns(points, runs, [&] { noise3_batch_simd(x.data(), y.data(), z.data(), result.data(), points); });
        const double mask2d_ns =
            median_ns(points, runs, [&] { noise2_slice_simd(x.data(), y.data(), result.data(), points); });
        // Fewer runs of the one-lane SCALAR shading (about 0.1 s each at 10^6 points).
        const int shade_runs = target.vector_bits > 32 ? runs : 3;
        const auto shade_with = [&](ShadeQuality quality) {
            ShadeInputs in = shading.in;
            in.quality = quality;
            return median_ns(points, shade_runs,
                             [&] { shade_wet_batch_simd(params, frame, lighting, in, shading.out); });
        };
        const double shade_ns = shade_with({});
        // The quality options (shade.h ShadeQuality): the fast Smith-GGX V, and the print edge
        // filtered over the pixel footprint (two more evaluations of D per point).
        const double shade_fast_ns = shade_with({true, false});
        const double shade_filtered_ns = shade_with({false, true});
        std::fprintf(out,
                     "target=%s bits=%d noise3_ns=%.3f mask2d_ns=%.3f shade_batch_ns=%.3f "
                     "shade_fast_smith_ns=%.3f shade_filtered_ns=%.3f\n",
                     target.name, target.vector_bits, noise3_ns, mask2d_ns, shade_ns, shade_fast_ns, shade_filtered_ns);
        std::fflush(out);
    }
    return 0;
}

}  // namespace wc
