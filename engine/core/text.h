// Text fit for the project's one-line error messages (core/error.h).
#pragma once

#include <string>

namespace wc {

// A library's message (tinygltf, Embree, OIIO, nlohmann::json; any of them may span lines) as
// one line: its non-empty lines trimmed and joined with "; ", control characters as spaces.
std::string one_line(const std::string& text);

}  // namespace wc
