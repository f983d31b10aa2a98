// The project's one error type: a one-line message that names the file (or option) and the
// problem, e.g. "scene.gltf: accessor 3 reads past the end of buffer 0".
#pragma once

#include <stdexcept>
#include <string>

namespace wc {

struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

[[noreturn]] inline void fail(const std::string& message) { throw Error(message); }

}  // namespace wc
