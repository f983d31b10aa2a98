// A consumer of the installed wetcloth::material package: reads points as `wetcloth eval` does
// (CSV on stdin, header u,v,x,y,z,t) and prints the same CSV line per point, every value
// `%.9g`: u,v,x,y,z,t,noise3,D,moving,static,w,M for the default wet parameters.
// `--precision double` evaluates the double reference instead of the renderer's float path.
// Bad input (a wrong header, a malformed line, a negative t) stops with status 1, as eval does.
#include "wetcloth/material/noise.h"
#include "wetcloth/material/wet_mask.h"
#include "wetcloth/material/wet_params.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>

namespace {

[[noreturn]] void fail(const std::string& message) {
    std::fprintf(stderr, "material_consumer: %s\n", message.c_str());
    std::exit(1);
}

// Six comma-separated finite numbers (spaces around a number and a trailing '\r' allowed).
bool parse_point(const std::string& line, std::array<double, 6>& p) {
    const char* at = line.c_str();
    for (int n = 0; n < 6; ++n) {
        while (*at == ' ') ++at;
        char* end = nullptr;
        p[n] = std::strtod(at, &end);
        if (end == at || !std::isfinite(p[n])) return false;
        while (*end == ' ' || *end == '\r') ++end;
        if (n < 5 && *end != ',') return false;
        at = n < 5 ? end + 1 : end;
    }
    return *at == '\0';
}

}  // namespace

int main(int argc, char** argv) {
    bool use_double = false;
    for (int i = 1; i < argc; ++i) {
        std::string_view a = argv[i];
        if (a == "--precision" && i + 1 < argc &&
            (std::string_view(argv[i + 1]) == "float" || std::string_view(argv[i + 1]) == "double")) {
            use_double = std::string_view(argv[++i]) == "double";
        } else {
            fail("usage: material_consumer [--precision float|double] < points.csv");
        }
    }
    const wc::WetParams params;  // the default wet parameters
    std::string line;
    if (!std::getline(std::cin, line)) fail("stdin: empty input, expected the header u,v,x,y,z,t");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line != "u,v,x,y,z,t") fail("stdin line 1: expected the header u,v,x,y,z,t");
    std::printf("u,v,x,y,z,t,noise3,D,moving,static,w,M\n");
    for (int number = 2; std::getline(std::cin, line); ++number) {
        if (line.empty() || line == "\r") continue;
        std::array<double, 6> q{};
        if (!parse_point(line, q) || q[5] < 0.0)
            fail("stdin line " + std::to_string(number) + ": expected 6 finite numbers u,v,x,y,z,t with t >= 0");
        double noise, D, moving, stat, w, M;
        if (use_double) {
            noise = wc::noise3_double(q[2], q[3], q[4]);
            D = wc::mask_D_double(params, q[0], q[1]);
            moving = wc::moving_term_double(params, q[5], q[2], q[3], q[4]);
            stat = wc::static_term_double(params, q[2], q[3], q[4]);
            w = (q[5] + moving) - stat;
            M = wc::mask_M_double(D, w);
        } else {
            const glm::vec3 p{float(q[2]), float(q[3]), float(q[4])};
            noise = wc::noise3(p.x, p.y, p.z);
            const float Df = wc::mask_D(params, glm::vec2(float(q[0]), float(q[1])));
            const wc::WetFrame frame = wc::make_wet_frame(params, q[5]);
            const float mf = wc::moving_term(params, frame, p);
            const float sf = wc::static_term(params, p);
            const float wf = wc::mask_threshold(frame.time, mf, sf);
            D = Df, moving = mf, stat = sf, w = wf, M = wc::mask_M(Df, wf);
        }
        std::printf("%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", q[0], q[1], q[2], q[3], q[4], q[5],
                    noise, D, moving, stat, w, M);
    }
    return 0;
}
