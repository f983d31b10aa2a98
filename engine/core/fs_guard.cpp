#include "engine/core/fs_guard.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <system_error>

namespace wc {

namespace fs = std::filesystem;

FsGuard::FsGuard(const fs::path& root) {
    std::error_code ec;
    fs::path canonical = fs::canonical(root, ec);
    root_ = ec ? fs::absolute(root).lexically_normal() : canonical;
}

bool FsGuard::contains(const fs::path& path) const {
    std::error_code ec;
    // weakly_canonical resolves the symbolic links of the part that exists, so a link inside
    // the folder that points outside it is refused too.
    fs::path full = fs::weakly_canonical(fs::absolute(path, ec), ec);
    if (ec) return false;
    auto r = root_.begin(), p = full.begin();
    for (; r != root_.end(); ++r, ++p) {
        // A trailing separator on the root shows up as an empty last component.
        if (r->empty() && std::next(r) == root_.end()) return true;
        if (p == full.end() || *r != *p) return false;
    }
    return true;
}

std::string uri_scheme(std::string_view uri) {
    // RFC 3986: scheme = ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ), then ':'.
    if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return {};
    for (size_t i = 1; i < uri.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(uri[i]);
        if (c == ':') return std::string(uri.substr(0, i));
        if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return {};
    }
    return {};
}

std::string decode_uri_path(std::string_view uri) {
    const auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;  // tinygltf's from_hex also maps a non-hex digit to some value; the guard still applies
    };
    std::string out;
    out.reserve(uri.size());
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            out += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            out += static_cast<char>((hex(uri[i + 1]) << 4) | hex(uri[i + 2]));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

std::string FsGuard::check_uri(std::string_view uri, fs::path* resolved) const {
    const std::string scheme = uri_scheme(uri);
    if (!scheme.empty()) {
        std::string lower = scheme;
        std::transform(lower.begin(), lower.end(), lower.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (lower == "data") return {};
        return "uses the '" + scheme + ":' scheme (only relative paths and data: URIs are allowed)";
    }
    const std::string path = decode_uri_path(uri);
    if (path.empty()) return "is empty";
    if (path.find('\0') != std::string::npos) return "contains a NUL byte";
    if (path[0] == '/' || path[0] == '\\') return "is outside the scene folder";
    const fs::path full = root_ / path;
    if (!contains(full)) return "is outside the scene folder";
    if (resolved) {
        std::error_code ec;
        *resolved = fs::weakly_canonical(full, ec);
        if (ec) *resolved = full.lexically_normal();
    }
    return {};
}

bool read_file_bytes(const fs::path& path, size_t max_bytes, std::vector<unsigned char>* out, std::string* problem) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) {
        *problem = "no such file";
        return false;
    }
    if (fs::is_directory(status)) {
        *problem = "is a directory";
        return false;
    }
    if (!fs::is_regular_file(status)) {
        *problem = "is not a regular file";
        return false;
    }
    const uintmax_t size = fs::file_size(path, ec);
    if (ec) {
        *problem = "cannot read its size (" + ec.message() + ")";
        return false;
    }
    if (size > max_bytes) {
        *problem = "is larger than the limit of " + std::to_string(max_bytes >> 20) + " MiB";
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        *problem = "cannot be opened";
        return false;
    }
    out->resize(static_cast<size_t>(size));
    if (size > 0 && !in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size))) {
        *problem = "cannot be read";
        return false;
    }
    return true;
}

}  // namespace wc
