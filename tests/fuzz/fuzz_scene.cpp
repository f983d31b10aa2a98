// libFuzzer target: a scene from bytes. The input is written to a private folder as in.glb (when
// it starts with "glTF") or in.gltf, next to scene.bin and ok.png (tests/hard/corpus.h
// fuzz_folder_files, so seeds that name them load), then loaded with wc::load_gltf and, when it
// loads, rendered at 16x16 on one thread. Findings: any crash or sanitizer report, an exception
// other than wc::Error, an error that is not one line starting with the file's path, or a
// non-finite pixel.
#include "engine/core/error.h"
#include "engine/gltf/gltf_loader.h"
#include "engine/pipeline/pipeline.h"
#include "engine/scene/scene.h"
#include "tests/hard/corpus.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

std::filesystem::path g_dir;

void write(const std::filesystem::path& p, const uint8_t* data, size_t size) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "wetcloth_fuzz_scene: FINDING: %s\n", what.c_str());
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    char name[] = "/tmp/wetcloth-fuzz-scene-XXXXXX";
    if (!::mkdtemp(name)) std::abort();
    g_dir = name;
    for (const wc::hard::File& f : wc::hard::fuzz_folder_files()) write(g_dir / f.path, f.bytes.data(), f.bytes.size());
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::filesystem::path path = g_dir / (glb ? "in.glb" : "in.gltf");
    write(path, data, size);
    try {
        wc::Scene scene = wc::load_gltf(path.string());
        wc::Renderer renderer(scene);
        wc::RenderSettings settings;
        settings.width = 16;
        settings.height = 16;
        settings.threads = 1;
        settings.time = scene.time.value_or(0.3);
        wc::Frame frame;
        renderer.render(settings, frame);
        for (float x : frame.rgb)
            if (!std::isfinite(x)) finding("non-finite pixel");
        // The first animation, if any, past its last key (the pose every sampler clamps to).
        if (!scene.animations.empty()) {
            wc::pose_scene(scene, 0, scene.animations[0].end + 1.0);
            renderer.render(settings, frame);
            for (float x : frame.rgb)
                if (!std::isfinite(x)) finding("non-finite pixel in a pose");
        }
    } catch (const wc::Error& e) {
        const std::string message = e.what();
        if (message.find('\n') != std::string::npos) finding("error of several lines: " + message);
        if (message.rfind(path.string() + ": ", 0) != 0) finding("error not naming the file: " + message);
    }
    return 0;
}
