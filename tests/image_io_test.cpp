// Image files: every format round-trips through OpenImageIO, and failures leave files alone.

#include <filesystem>
#include <fstream>

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>

#include "core/image_io.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

Image gradient(int w, int h) {
    Image image(w, h);
    for (std::size_t i = 0; i < image.mean.size(); ++i)
        image.mean[i] = double(i % 300) / 299.0;  // 0 up to 1 inclusive
    return image;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

TEST(ImageIo, EightBitValueIsFloorOf256TimesTheMeanClamped) {
    EXPECT_EQ(Image::to_8bit(0.0), 0);
    EXPECT_EQ(Image::to_8bit(0.5), 128);
    EXPECT_EQ(Image::to_8bit(127.999 / 256), 127);
    EXPECT_EQ(Image::to_8bit(1.0), 255);  // 256 is clamped
    EXPECT_EQ(Image::to_8bit(-0.1), 0);
}

class EveryFormat : public testing::TestWithParam<std::string> {};

TEST_P(EveryFormat, WritesAndReadsBack) {
    const std::string dir = test::make_temp_dir();
    const std::string path = dir + "/image" + GetParam();
    const Image image = gradient(37, 23);
    write_image(image, path);

    OIIO::ImageBuf buffer(path);
    ASSERT_TRUE(buffer.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << buffer.geterror();
    EXPECT_EQ(buffer.spec().width, 37);
    EXPECT_EQ(buffer.spec().height, 23);
    EXPECT_EQ(buffer.spec().nchannels, GetParam() == ".ppm" ? 3 : 1);
    const bool is_float = GetParam() == ".exr";
    for (int y = 0; y < 23; ++y)
        for (int x = 0; x < 37; ++x) {
            float px[3];
            buffer.getpixel(x, y, px, 3);
            const double mean = image.mean[std::size_t(y) * 37 + x];
            if (is_float)
                ASSERT_EQ(px[0], static_cast<float>(mean)) << x << "," << y;
            else
                ASSERT_EQ(std::lround(px[0] * 255), Image::to_8bit(mean)) << x << "," << y;
        }
    // Nothing but the image is left in the folder: the temporary file was renamed.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Formats, EveryFormat,
                         testing::Values(".png", ".pgm", ".ppm", ".tif", ".exr"),
                         [](const auto& info) { return info.param.substr(1); });

// The pictures are linear (floor(256 * mean), no gamma) and say so: a PNG carries gAMA 1.0,
// which readers would otherwise replace by sRGB's; the pixel bytes are the same.
TEST(ImageIo, PicturesDeclareTheyAreLinear) {
    const std::string dir = test::make_temp_dir();
    for (const char* ext : {".png", ".exr"}) {  // TIFF has no tag OpenImageIO reads back
        const std::string path = dir + "/image" + ext;
        write_image(gradient(8, 4), path);
        const auto in = OIIO::ImageInput::open(path);
        ASSERT_TRUE(in) << path;
        EXPECT_EQ(in->spec().get_string_attribute("oiio:ColorSpace"), "Linear") << path;
    }
    const std::string png = read_text(dir + "/image.png");
    const std::string gamma_one("gAMA\x00\x01\x86\xa0", 8);  // 100000: gamma 1.0
    EXPECT_NE(png.find(gamma_one), std::string::npos);
    fs::remove_all(dir);
}

TEST(ImageIo, UnknownExtensionIsRefusedAndNothingIsWritten) {
    const std::string dir = test::make_temp_dir();
    EXPECT_THROW(write_image(gradient(4, 4), dir + "/image.jpg2"), ImageFileError);
    EXPECT_THROW(write_image(gradient(4, 4), dir + "/image"), ImageFileError);
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(ImageIo, FailedWriteLeavesTheExistingFileIntact) {
    const std::string dir = test::make_temp_dir();
    const std::string path = dir + "/keep.png";
    { std::ofstream(path) << "precious"; }
    // A zero-sized image makes the PNG writer fail after the temporary file was opened.
    EXPECT_THROW(write_image(Image(0, 0), path), ImageFileError);
    EXPECT_EQ(read_text(path), "precious");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    EXPECT_THROW(write_image(gradient(4, 4), dir + "/missing/dir.png"), ImageFileError);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace sphereflake
