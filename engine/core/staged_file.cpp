#include "engine/core/staged_file.h"

#include "engine/core/error.h"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace wc {

std::string staged_path(const std::string& path) {
    static std::atomic<unsigned> serial{0};
    const fs::path target(path);
    // Appended piece by piece: GCC 12's -Wrestrict misfires on "." + std::string (bug 105329).
    std::string name = ".";
    name += target.stem().string();
    name += ".tmp";
    name += std::to_string(::getpid());
    name += '-';
    name += std::to_string(serial++);
    name += target.extension().string();
    return (target.parent_path() / name).string();
}

void rename_into_place(const std::string& staged, const std::string& path) {
    std::error_code ec;
    fs::rename(staged, path, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(staged, ignored);
        fail(path + ": cannot write file (" + ec.message() + ")");
    }
}

void write_text_file(const std::string& path, const std::string& text) {
    const std::string staged = staged_path(path);
    {
        std::ofstream f(staged, std::ios::binary);
        f.write(text.data(), std::streamsize(text.size()));
        f.close();
        if (!f) {
            std::error_code ignored;
            fs::remove(staged, ignored);
            fail(path + ": cannot write file");
        }
    }
    rename_into_place(staged, path);
}

}  // namespace wc
