// Parsing an option's text into an enum through the enum's own name function, so each set of
// names is written once (the name function), never again as a separate parse table.
#pragma once

#include <cstddef>
#include <string>

namespace wc {

// Finds the value among `all` whose name is `text`.
template <class E, size_t N>
bool parse_named(const std::string& text, const E (&all)[N], const char* (*name)(E), E& out) {
    for (E value : all)
        if (text == name(value)) {
            out = value;
            return true;
        }
    return false;
}

}  // namespace wc
