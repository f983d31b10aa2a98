// wetcloth_corpus: writes the generated hard-case corpus (tests/hard/corpus.h) into a folder.
//   wetcloth_corpus DIR [--shared SHARED_DIR]            every case in DIR/{hostile,valid,stress}/NAME/,
//                                                        and DIR/index.tsv (name, kind, what, expected)
//   wetcloth_corpus DIR --fuzz-seeds [--shared DIR]      one file per case that fits a single fuzz
//                                                        input (DIR/NAME.gltf or .glb, at most 256 KiB)
#include "tests/hard/corpus.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

int main(int argc, char** argv) {
    std::string dir, shared;
    bool seeds = false;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--fuzz-seeds")) {
            seeds = true;
        } else if (!std::strcmp(argv[i], "--shared") && i + 1 < argc) {
            shared = argv[++i];
        } else if (dir.empty() && argv[i][0] != '-') {
            dir = argv[i];
        } else {
            std::fprintf(stderr, "usage: wetcloth_corpus DIR [--fuzz-seeds] [--shared SHARED_DIR]\n");
            return 2;
        }
    }
    if (dir.empty()) {
        std::fprintf(stderr, "usage: wetcloth_corpus DIR [--fuzz-seeds] [--shared SHARED_DIR]\n");
        return 2;
    }
    namespace fs = std::filesystem;
    try {
        fs::create_directories(dir);
        struct Group {
            const char* kind;
            std::vector<wc::hard::Case> cases;
        };
        std::vector<Group> groups = {{"hostile", wc::hard::hostile_cases()}, {"valid", wc::hard::valid_cases(shared)}};
        if (!seeds) groups.push_back({"stress", wc::hard::stress_cases()});
        int written = 0;
        std::ofstream index;
        if (!seeds) index.open(fs::path(dir) / "index.tsv");
        for (const Group& g : groups)
            for (const wc::hard::Case& c : g.cases) {
                if (seeds) {
                    std::vector<unsigned char> bytes;
                    if (!wc::hard::fuzz_input(c, &bytes) || bytes.size() > (256u << 10)) continue;
                    std::ofstream out(fs::path(dir) / (c.name + fs::path(c.scene).extension().string()),
                                      std::ios::binary);
                    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
                } else {
                    wc::hard::write_case(c, fs::path(dir) / g.kind / c.name);
                    std::string expected;
                    for (const std::string& f : c.fragments) expected += (expected.empty() ? "" : " | ") + f;
                    index << c.name << '\t' << g.kind << '\t' << c.what << '\t' << expected << '\n';
                }
                ++written;
            }
        std::printf("wetcloth_corpus: wrote %d cases to %s\n", written, dir.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "wetcloth_corpus: %s\n", e.what());
        return 1;
    }
    return 0;
}
