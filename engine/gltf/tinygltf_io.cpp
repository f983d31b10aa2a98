// The glTF loader's tinygltf section: tinygltf 2.7 runs on the prescanned bytes, its file access
// routed through the scene folder's guard, and images kept encoded until a material needs one.
#include "engine/gltf/loader_internal.h"

#include <sstream>

#include "engine/core/text.h"

namespace wc::gltf {

namespace {

std::string canonical_key(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    return ec ? path : p.string();
}

bool fs_exists(const std::string& path, void* user) {
    const auto* state = static_cast<const FsState*>(user);
    if (state->skip.count(canonical_key(path))) return true;
    std::error_code ec;
    return state->guard->contains(path) && fs::is_regular_file(path, ec);
}

std::string fs_expand(const std::string& path, void*) {
    // No shell-style expansion (tinygltf's default runs wordexp on the URI).
    return path;
}

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    const auto* state = static_cast<const FsState*>(user);
    if (state->skip.count(canonical_key(path))) {
        // tinygltf insists on reading every image; one placeholder byte stands in for an image
        // no material samples, and keep_image_bytes drops it.
        out->assign(1, 0);
        return true;
    }
    if (!state->guard->contains(path)) {
        if (err) *err = "outside the scene folder";
        return false;
    }
    std::string problem;
    if (!read_file_bytes(path, kMaxFileBytes, out, &problem)) {
        if (err) *err = problem;
        return false;
    }
    return true;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "writing files is disabled";
    return false;
}

bool keep_image_bytes(tinygltf::Image*, const int index, std::string*, std::string*, int, int,
                      const unsigned char* data, int size, void* user) {
    auto* images = static_cast<ImageBytes*>(user);
    if (index >= 0 && static_cast<size_t>(index) < images->wanted.size() &&
        images->wanted[static_cast<size_t>(index)] && data && size > 0) {
        images->bytes[static_cast<size_t>(index)].assign(data, data + size);
    }
    return true;  // decoded later, and only if wanted
}

}  // namespace

void Loader::load_with_tinygltf() {
    fs_state_.guard = guard_.get();
    tinygltf::TinyGLTF gltf;
    gltf.SetFsCallbacks(tinygltf::FsCallbacks{&fs_exists, &fs_expand, &fs_read, &fs_write, &fs_state_});
    gltf.SetImageLoader(&keep_image_bytes, &images_);
    std::string err, warn_text;
    bool ok = false;
    const std::string base = guard_->root().string();
    try {
        if (binary_) {
            ok = gltf.LoadBinaryFromMemory(&model_, &err, &warn_text, file_.data(),
                                           static_cast<unsigned int>(file_.size()), base);
        } else {
            ok = gltf.LoadASCIIFromString(&model_, &err, &warn_text, reinterpret_cast<const char*>(file_.data()),
                                          static_cast<unsigned int>(file_.size()), base);
        }
    } catch (const std::exception& e) {
        fail("tinygltf: " + one_line(e.what()));
    }
    if (!ok) {
        const std::string text = one_line(err.empty() ? warn_text : err);
        fail(text.empty() ? "tinygltf could not load the file" : text);
    }
    // tinygltf reports a skin without inverseBindMatrices, which glTF allows (identity).
    for (const std::string* text : {&err, &warn_text}) {
        std::string kept, line;
        for (std::istringstream lines(*text); std::getline(lines, line);)
            if (line.find("'inverseBindMatrices' property is missing") == std::string::npos) kept += line + "\n";
        if (!one_line(kept).empty()) warn(one_line(kept));
    }
    std::vector<unsigned char>().swap(file_);
}

}  // namespace wc::gltf
