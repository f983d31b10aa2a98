// Helpers shared by the engine and app tests.
#pragma once

#include "engine/pipeline/pipeline.h"
#include "engine/scene/scene.h"

#include <string>

namespace wc::test {

// Path below the read-only shared folder (bench scene, assets, peer). Fails the running test
// with a clear message when the folder is missing: asset tests never skip silently.
std::string shared_path(const std::string& relative);

// One frame of the scene through the pipeline with default settings but these.
wc::Frame render(const wc::Scene& scene, int width, int height, double t = 0.3, int threads = 2,
                 wc::ShadingMode mode = wc::ShadingMode::Analytic);

// Path of a file in tests/data.
std::string data_path(const std::string& relative);

// A fresh empty folder under the build's temporary area, unique per call.
std::string temp_dir(const std::string& tag);

// Runs the wetcloth app with arguments (a shell-quoted string); returns the exit code and
// fills `output` with stdout+stderr.
int run_app(const std::string& args, std::string* output = nullptr, const std::string& stdin_file = "");

}  // namespace wc::test
