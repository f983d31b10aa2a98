// Confines the files a scene may open to the folder tree of the scene file, so a hostile
// scene cannot make the renderer read (and echo back in errors) files elsewhere.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace wc {

class FsGuard {
public:
    // `root` must name an existing folder; it is made canonical here.
    explicit FsGuard(const std::filesystem::path& root);

    const std::filesystem::path& root() const { return root_; }

    // True when `path`, with `..` and symbolic links resolved, is the root or lies below it.
    bool contains(const std::filesystem::path& path) const;

    // Checks a URI reference as written in the file. Empty string when it is a data: URI or a
    // relative path that stays inside the root (then `resolved`, if given, receives the
    // canonical path); otherwise the problem, e.g. "is outside the scene folder".
    std::string check_uri(std::string_view uri, std::filesystem::path* resolved = nullptr) const;

private:
    std::filesystem::path root_;
};

// Percent-decoding exactly as tinygltf 2.7 applies it to file URIs before opening them ('+' is a
// space, %XX a byte), so the path checked here is the path tinygltf opens.
std::string decode_uri_path(std::string_view uri);

// The URI's scheme ("http", "data") when it has one, else empty.
std::string uri_scheme(std::string_view uri);

// Reads a whole regular file of at most `max_bytes` bytes. On failure returns false and sets
// `problem` to a short reason ("no such file", "is a directory", "is larger than 1 GiB").
bool read_file_bytes(const std::filesystem::path& path, size_t max_bytes, std::vector<unsigned char>* out,
                     std::string* problem);

}  // namespace wc
