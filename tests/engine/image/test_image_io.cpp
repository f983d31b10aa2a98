// Image files (engine/image/image_io.h): the same frame gives the same bytes at any moment it
// is written (no capture date in the file), and what is written reads back.
#include "engine/image/image_io.h"
#include "tests/support.h"

#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>

#include <fstream>
#include <iterator>

namespace {

wc::Frame gradient_frame(int w, int h) {
    wc::Frame f;
    f.width = w;
    f.height = h;
    f.rgb.resize(size_t(w) * h * 3);
    for (size_t i = 0; i < f.rgb.size(); ++i) f.rgb[i] = float(i % 97) / 96.0f;
    return f;
}

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("a linear EXR carries a fixed date, so the same frame is the same bytes", "[image]") {
    const std::string dir = wc::test::temp_dir("image_io_date");
    const wc::Frame frame = gradient_frame(8, 5);
    const std::string a = dir + "/a.exr", b = dir + "/b.exr";
    wc::write_linear_image(a, frame);
    wc::write_linear_image(b, frame);
    auto in = OIIO::ImageInput::open(a);
    REQUIRE(in);
    // OpenEXR's capDate would otherwise be the wall-clock time of writing.
    CHECK(in->spec().get_string_attribute("DateTime") == "1970:01:01 00:00:00");
    in->close();
    CHECK(file_bytes(a) == file_bytes(b));
    const wc::ImageRGB back = wc::read_image_rgb(a);
    REQUIRE(back.width == 8);
    REQUIRE(back.height == 5);
    CHECK(back.rgb == frame.rgb);  // exposure 1: the radiance itself
}
