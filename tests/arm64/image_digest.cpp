// Prints, for each image file named on the command line, one line
//   <name> <width>x<height> <FNV-1a of the bits of its decoded pixels>
// The pixels are read_image_rgb's (engine/image/image_io.h): float RGB in the stored encoding,
// so a linear EXR gives the frame's radiance x exposure, a PNG its codes / 255. Comparing these
// rather than the files' bytes keeps the check about the pictures, not the encoders.
// tests/arm64/test-arm64.sh compares the aarch64 app's renders with the x86-64 digests in
// tests/arm64/render-x86_64.txt.
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>

#include "engine/image/image_io.h"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: wetcloth_image_digest IMAGE...\n");
        return 2;
    }
    try {
        for (int a = 1; a < argc; ++a) {
            const wc::ImageRGB image = wc::read_image_rgb(argv[a]);
            // FNV-1a over each value's bits (no -0 folding: the frame's zeros are compared as written).
            uint64_t h = 1469598103934665603ull;
            for (float f : image.rgb) {
                uint32_t b;
                std::memcpy(&b, &f, 4);
                for (int i = 0; i < 4; ++i) h = (h ^ ((b >> (8 * i)) & 0xffu)) * 1099511628211ull;
            }
            std::printf("%s %dx%d %016" PRIx64 "\n", std::filesystem::path(argv[a]).filename().c_str(), image.width,
                        image.height, h);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
