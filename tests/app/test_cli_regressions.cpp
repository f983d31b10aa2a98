// Regression tests of command-line bugs found while writing test_cli.cpp (at 649d145) and fixed in
// 24ba54d ("app: check outputs before rendering and stage both files, ..."). Each comment gives
// the reproduction and what the app did then.
#include "cli_helpers.h"

#include "tests/support.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

using namespace wc::test::cli;

// apps/commands.cpp run_render wrote (and renamed into place) the PNG before the EXR's folder was
// checked, so a failing --linear-out left a finished o.png behind and exited 1.
//   wetcloth render --size 16x16 --out D/o.png --linear-out D/blocker/sub/o.exr   (D/blocker a file)
TEST_CASE("render with an impossible --linear-out folder leaves no PNG behind") {
    std::string dir = scratch_dir("regr-linear-folder");
    write_file(in_dir(dir, "blocker"), "");
    Result r = app("render --size 16x16 --out " + q(in_dir(dir, "o.png")) + " --linear-out " +
                   q(in_dir(dir, "blocker/sub/o.exr")));
    check_one_line_failure(r, {"blocker/sub"});
    INFO("left behind: " << join(entries(dir)));
    CHECK(entries(dir) == std::vector<std::string>{"blocker"});
}

// The same fault with an EXR name OpenImageIO has no writer for.
//   wetcloth render --size 16x16 --out D/o.png --linear-out D/o.txt
TEST_CASE("render with an unwritable --linear-out format leaves no PNG behind") {
    std::string dir = scratch_dir("regr-linear-format");
    Result r = app("render --size 16x16 --out " + q(in_dir(dir, "o.png")) + " --linear-out " + q(in_dir(dir, "o.txt")));
    check_one_line_failure(r, {"o.txt"});
    INFO("left behind: " << join(entries(dir)));
    CHECK(entries(dir).empty());
}

// apps/commands.cpp ensure_parent_folder ran before OpenImageIO was asked for a writer, so a
// refused file name still created its folder:
//   wetcloth render --size 16x16 --out D/new/o.txt   -> exit 1, but D/new/ existed afterwards
TEST_CASE("render with an unwritable --out format creates no folder") {
    std::string dir = scratch_dir("regr-out-format");
    Result r = app("render --size 16x16 --out " + q(in_dir(dir, "new/o.txt")));
    check_one_line_failure(r, {"o.txt"});
    INFO("left behind: " << join(entries(dir)));
    CHECK(entries(dir).empty());
}

// engine/image/image_io.cpp write_atomically: when the rename onto the target failed, `ec` was reused
// by fs::remove(tmp, ec) before ec.message() was read, so the reason printed was "(Success)":
//   mkdir D/o.png; wetcloth render --size 16x16 --out D/o.png
//   -> "wetcloth: D/o.png: cannot write image (Success)"
TEST_CASE("render onto an existing folder names the real reason") {
    std::string dir = scratch_dir("regr-out-isdir");
    std::string target = in_dir(dir, "o.png");
    fs::create_directories(target);
    Result r = app("render --size 16x16 --out " + q(target));
    check_one_line_failure(r, {"o.png"});
    CHECK(!contains(r.out, "Success"));
    CHECK(entries(dir) == std::vector<std::string>{"o.png"});  // no temporary file
    CHECK(entries(target).empty());

    std::string frames = in_dir(dir, "frames");
    fs::create_directories(in_dir(frames, "frame_0001.png"));
    r = app("animate --size 16x16 --from 0 --to 1 --frames 2 --out-dir " + q(frames));
    check_one_line_failure(r, {"frame_0001.png"});
    CHECK(!contains(r.out, "Success"));
}

// engine/profile/profile.cpp's rename_into_place had the same reuse of `ec` (its own copy of the staged
// write, now engine/core/staged_file.cpp):
//   mkdir D/report.json; wetcloth profile --size 16x16 --out D
//   -> "wetcloth: D/report.json: cannot write file (Success)"
TEST_CASE("profile onto a report.json folder names the real reason") {
    std::string dir = scratch_dir("regr-report-isdir");
    fs::create_directories(in_dir(dir, "report.json"));
    Result r = app("profile --size 16x16 --out " + q(dir));
    check_one_line_failure(r, {"report.json"});
    CHECK(!contains(r.out, "Success"));
    for (const std::string& name : entries(dir)) CHECK(name.find(".tmp") == std::string::npos);  // no staged file
}

// apps/commands.cpp run_render printed "wrote " + --out even when --out was empty and only the
// EXR was written:
//   wetcloth render --size 16x16 --out '' --linear-out D/o.exr   -> "wrote : 16x16 t=0.3 ..."
TEST_CASE("render with only --linear-out names the file it wrote") {
    std::string dir = scratch_dir("regr-exr-only");
    std::string exr = in_dir(dir, "o.exr");
    Result r = app("render --size 16x16 --out '' --linear-out " + q(exr));
    INFO(r.out);
    REQUIRE(r.code == 0);
    CHECK(fs::is_regular_file(exr));
    CHECK(contains(r.out, exr));
    CHECK(!contains(r.out, "wrote :"));
}

// apps/main.cpp: with require_subcommand(1) an unknown command word got CLI11's
// "A subcommand is required", which did not name the word the user typed:
//   wetcloth paint   -> "wetcloth: A subcommand is required (see --help)"
TEST_CASE("an unknown command is named in the error") { check_one_line_failure(app("paint --size 16x16"), {"paint"}); }

// apps/commands.cpp parse_csv_numbers: std::getline(s, field, ',') never yields the empty field
// after a trailing comma, so a 7-field row whose 7th field is empty was taken as 6 numbers:
//   printf 'u,v,x,y,z,t\n0,0,1,2,3,4,\n' | wetcloth eval   -> exit 0 and a result row
// (while "0,0,1,2,3," with an empty 6th field was refused).
TEST_CASE("eval refuses a row with a trailing comma") {
    std::string dir = scratch_dir("regr-eval-comma");
    std::string in = in_dir(dir, "comma.csv");
    write_file(in, "u,v,x,y,z,t\n0,0,1,2,3,4,\n");
    Result r = app("eval", in);
    check_one_line_failure(r, {"line 2"});
}

// apps/main.cpp printed e.what() as is, and the messages quote the user's text verbatim, so a
// value holding a newline gave a two-line message:
//   wetcloth render --size $'8\n8'          -> "wetcloth: --size 8" / "8: expected WxH, e.g. 1280x720"
//   wetcloth render --wet $'a\nb'           -> two lines
//   wetcloth render $'no\nfile.gltf'        -> two lines
TEST_CASE("error messages stay on one line when the input holds a newline") {
    std::string dir = scratch_dir("regr-newline");
    std::string out = " --out " + q(in_dir(dir, "o.png"));
    check_one_line_failure(app("render --size " + q("8\n8") + out), {"--size"});
    check_one_line_failure(app("render --size 8x8 --wet " + q("a\nb") + out), {"--wet"});
    check_one_line_failure(app("render --size 8x8 " + q(in_dir(dir, "no\nfile.gltf")) + out), {"file.gltf"});
    CHECK(entries(dir).empty());
}

// Found after 24ba54d, fixed with a clash check in run_render and unique temporary names.
// --out and --linear-out naming one file. engine/image/image_io.cpp StagedImage derives its temporary
// name from the target path alone (".<stem>.tmp<pid><ext>"), so apps/commands.cpp run_render
// stages both images into the same temporary file: the EXR data overwrites the staged PNG, the
// first commit() renames it onto the target, and the second commit() fails:
//   wetcloth render --size 8x8 --out D/a.png --linear-out D/a.png
//   -> "wetcloth: D/a.png: cannot write image (No such file or directory)", exit 1, and D/a.png
//      is left behind (holding the linear data written through the PNG writer).
// Same with --out D/a.png --linear-out D/./a.png and with two .exr names. Expected: refused up
// front with one line naming the clash, nothing written.
TEST_CASE("regression: render refuses --out and --linear-out naming the same file and writes nothing") {
    for (const char* second : {"a.png", "./a.png"}) {
        std::string dir = scratch_dir("reg-same-file");
        std::string out = in_dir(dir, "a.png"), linear = in_dir(dir, second);
        INFO("--out " << out << " --linear-out " << linear);
        Result r = app("render --size 8x8 --out " + q(out) + " --linear-out " + q(linear));
        check_one_line_failure(r, {"a.png"});
        CHECK(!contains(r.out, "No such file"));
        INFO("left behind: " << join(entries(dir)));
        CHECK(entries(dir).empty());
    }
    std::string dir = scratch_dir("reg-same-exr");
    std::string exr = in_dir(dir, "a.exr");
    Result r = app("render --size 8x8 --out " + q(exr) + " --linear-out " + q(exr));
    check_one_line_failure(r, {"a.exr"});
    INFO("left behind: " << join(entries(dir)));
    CHECK(entries(dir).empty());
}
