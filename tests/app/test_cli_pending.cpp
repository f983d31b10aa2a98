// Command-line behaviour the app gets wrong today. Each test asserts the correct behaviour and
// fails until the app (or the engine code it calls) is fixed; the comment on each gives the
// reproduction and where the fault is.
#include "cli_helpers.h"

#include "tests/support.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace wc::test::cli;

// --out and --linear-out naming one file. engine/image_io.cpp StagedImage derives its temporary
// name from the target path alone (".<stem>.tmp<pid><ext>"), so apps/commands.cpp run_render
// stages both images into the same temporary file: the EXR data overwrites the staged PNG, the
// first commit() renames it onto the target, and the second commit() fails:
//   wetcloth render --size 8x8 --out D/a.png --linear-out D/a.png
//   -> "wetcloth: D/a.png: cannot write image (No such file or directory)", exit 1, and D/a.png
//      is left behind (holding the linear data written through the PNG writer).
// Same with --out D/a.png --linear-out D/./a.png and with two .exr names. Expected: refused up
// front with one line naming the clash, nothing written.
TEST_CASE("pending: render refuses --out and --linear-out naming the same file and writes nothing") {
    for (const char* second : {"a.png", "./a.png"}) {
        std::string dir = scratch_dir("pend-same-file");
        std::string out = in_dir(dir, "a.png"), linear = in_dir(dir, second);
        INFO("--out " << out << " --linear-out " << linear);
        Result r = app("render --size 8x8 --out " + q(out) + " --linear-out " + q(linear));
        check_one_line_failure(r, {"a.png"});
        CHECK(!contains(r.out, "No such file"));
        INFO("left behind: " << join(entries(dir)));
        CHECK(entries(dir).empty());
    }
    std::string dir = scratch_dir("pend-same-exr");
    std::string exr = in_dir(dir, "a.exr");
    Result r = app("render --size 8x8 --out " + q(exr) + " --linear-out " + q(exr));
    check_one_line_failure(r, {"a.exr"});
    INFO("left behind: " << join(entries(dir)));
    CHECK(entries(dir).empty());
}
