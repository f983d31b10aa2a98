// wetcloth reference and wetcloth compare, run as a user would.
#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <string>

using namespace wc::test::cli;

TEST_CASE("reference writes a PNG and a linear EXR and compare reads them", "[cli][reference]") {
    const std::string dir = scratch_dir("cli_reference");
    const std::string ref_png = in_dir(dir, "ref.png"), ref_exr = in_dir(dir, "ref.exr"),
                      ras_png = in_dir(dir, "ras.png"), small = in_dir(dir, "small.png");
    std::vector<Result> r = app_batch({
        {"reference --size 48x27 --spp 2 --out " + q(ref_png) + " --linear-out " + q(ref_exr), ""},
        {"render --size 48x27 --out " + q(ras_png), ""},
        {"render --size 40x27 --out " + q(small), ""},
    });
    for (const Result& x : r) {
        INFO(x.out);
        REQUIRE(x.code == 0);
    }
    CHECK(contains(r[0].out, "spp=2x2"));
    CHECK(contains(r[0].out, "samples=5184"));
    const wc::ImageRGB image = wc::read_image_rgb(ref_png);
    CHECK(image.width == 48);
    CHECK(image.height == 27);

    std::vector<Result> c = app_batch({
        {"compare " + q(ref_png) + " " + q(ref_png), ""},
        {"compare " + q(ref_png) + " " + q(ref_exr), ""},
        {"compare " + q(ref_png) + " " + q(ras_png) + " --json", ""},
        {"compare " + q(ref_png) + " " + q(small), ""},
        {"compare " + q(ref_png) + " " + q(in_dir(dir, "missing.png")), ""},
        {"compare " + q(ref_png), ""},
    });
    INFO(c[0].out);
    CHECK(c[0].code == 0);
    CHECK(nonempty_lines(c[0].out) == std::vector<std::string>{"rms=0 psnr=inf max=0 ssim=1"});
    CHECK(c[1].code == 0);  // the EXR encodes to the PNG's bytes
    CHECK(contains(c[1].out, "psnr=inf"));
    INFO(c[2].out);
    CHECK(c[2].code == 0);
    CHECK(nonempty_lines(c[2].out).size() == 1);
    CHECK(contains(c[2].out, "\"psnr\": "));
    CHECK(contains(c[2].out, "\"ssim\": "));
    check_one_line_failure(c[3], {small, "40x27", "48x27"});
    CHECK(c[3].code == 1);
    check_one_line_failure(c[4], {"missing.png"});
    CHECK(c[4].code == 1);
    check_one_line_failure(c[5], {"b"});
    CHECK(c[5].code == 2);
}

TEST_CASE("reference refuses probe mode and bad --spp with one line", "[cli][reference]") {
    const std::string dir = scratch_dir("cli_reference_bad");
    std::vector<Result> r = app_batch({
        {"reference --size 8x8 --mode probe --out " + q(in_dir(dir, "a.png")), ""},
        {"reference --size 8x8 --spp 0 --out " + q(in_dir(dir, "b.png")), ""},
        {"reference --size 8x8 --spp 65 --out " + q(in_dir(dir, "c.png")), ""},
    });
    check_one_line_failure(r[0], {"probe"});
    check_one_line_failure(r[1], {"--spp"});
    check_one_line_failure(r[2], {"--spp"});
    for (const char* name : {"a.png", "b.png", "c.png"}) CHECK_FALSE(fs::exists(in_dir(dir, name)));
}
