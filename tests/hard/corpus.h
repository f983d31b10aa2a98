// The malformed-scene corpus, written by code (never hand-copied files): a table of
// hostile cases, each a set of files and the problem its error must name, plus a few small valid
// scenes (the seeds of the scene fuzzer). Used by tests/engine/test_hard_corpus.cpp and by the
// wetcloth_corpus tool, which writes the whole corpus into a folder (README "Fuzzing").
// Depends only on the standard library and nlohmann-json.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace wc::hard {

// One file of a case, relative to the case's own folder. A FIFO or a symbolic link instead of
// a plain file when asked.
struct File {
    enum class Kind { Plain, Fifo, Symlink };
    File(std::string path_, std::vector<unsigned char> bytes_, Kind kind_ = Kind::Plain, std::string link_target_ = {})
        : path(std::move(path_)), bytes(std::move(bytes_)), kind(kind_), link_target(std::move(link_target_)) {}
    std::string path;
    std::vector<unsigned char> bytes;
    Kind kind = Kind::Plain;
    std::string link_target;  // for Symlink: absolute, or relative to the link's folder
};

struct Case {
    std::string name;                    // unique, [a-z0-9_]
    std::string what;                    // one line: what is wrong with it
    std::string scene;                   // the file to load, relative to the case folder
    std::vector<File> files;             // everything to write
    std::vector<std::string> fragments;  // the error message must contain each (valid cases: none)
    bool valid = false;                  // a seed or stress case: must load (and render)
};

// Every hostile case: each must be refused with one wc::Error line naming the scene file.
std::vector<Case> hostile_cases();

// Small valid scenes: the base triangle as .gltf (data: URI) and .glb, textured, skinned, strip
// and fan, several materials; with `shared_dir` (the folder holding bench/ and assets/) also the
// bench's materials, wet parameters, camera and light on a small mesh, and Fox with its buffer
// inline. Stress cases (many nodes, many unused images) are valid too but slow to fuzz.
std::vector<Case> valid_cases(const std::string& shared_dir);
std::vector<Case> stress_cases();

// Writes a case's files under `root` (created; must not exist or be empty); returns the path of
// its scene file. Symbolic links and FIFOs are made as the case says.
std::filesystem::path write_case(const Case& c, const std::filesystem::path& root);

// The files the scene fuzzer keeps next to every input it loads (scene.bin, the base triangle's
// buffer, and ok.png), so that cases naming them need only their scene file.
std::vector<File> fuzz_folder_files();

// The bytes of the case's scene file when everything else it needs is in fuzz_folder_files()
// (and no FIFO or link is involved); false otherwise.
bool fuzz_input(const Case& c, std::vector<unsigned char>* bytes);

// A valid RGBA8 PNG (stored deflate, no compression) of `width` x `height` pixels.
std::vector<unsigned char> png_rgba(int width, int height, const std::vector<unsigned char>& rgba);

// RFC 4648 base64.
std::string base64(const std::vector<unsigned char>& bytes);

}  // namespace wc::hard
