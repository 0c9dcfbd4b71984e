#include "core/image_compare.h"

#include <cmath>
#include <stdexcept>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "core/atomic_file.h"
#include "core/image_io.h"

namespace sphereflake {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

/// The picture's 8-bit values as floats of full scale 1, one channel.
OIIO::ImageBuf as_buffer(const Image& image) {
    OIIO::ImageBuf buffer(OIIO::ImageSpec(image.width, image.height, 1, OIIO::TypeDesc::FLOAT));
    const std::vector<std::uint8_t> levels = image.pixels_8bit();
    std::vector<float> values(levels.begin(), levels.end());
    for (float& v : values) v /= 255.0f;
    buffer.set_pixels(OIIO::ROI(0, image.width, 0, image.height, 0, 1, 0, 1),
                      OIIO::TypeDesc::FLOAT, values.data());
    return buffer;
}

OIIO::ImageBuf read_first_channel(const std::string& path) {
    OIIO::ImageBuf buffer(path);
    if (!buffer.read(0, 0, true, OIIO::TypeDesc::FLOAT))
        throw ImageFileError("cannot read '" + path + "': " + buffer.geterror());
    return IBA::channels(buffer, 1, {0});
}

ImageDifference compare_buffers(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                                const Tolerance& tolerance) {
    const IBA::CompareResults any = IBA::compare(a, b, 0.0f, 0.0f);
    const IBA::CompareResults over = IBA::compare(a, b, static_cast<float>(tolerance.fail),
                                                  static_cast<float>(tolerance.fail));
    // CompareResults::error is set by OpenImageIO 2.4 whenever a pixel fails, so it says
    // nothing beyond nfail; sizes were checked before.
    ImageDifference d;
    d.pixels = static_cast<std::uint64_t>(a.spec().width) * a.spec().height;
    d.differing = any.nfail;
    d.failing = over.nfail;
    d.max_difference = any.maxerror;
    d.psnr = any.rms_error > 0 ? any.PSNR : INFINITY;
    return d;
}

/// |a - b| times 255 * 4 (one 8-bit step is a quarter of the colour map), mapped to
/// "inferno": black where the pictures agree, yellow where they differ most.
void write_false_colour(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                        const std::string& png) {
    OIIO::ImageBuf amplified = IBA::mul(IBA::absdiff(a, b), 255.0f * 4.0f);
    amplified = IBA::clamp(amplified, 0.0f, 1.0f);
    const OIIO::ImageBuf coloured = IBA::color_map(amplified, 0, "inferno");
    replace_file(png, [&](const std::string& temporary) {
        if (!coloured.write(temporary, OIIO::TypeDesc::UINT8, "png"))
            throw ImageFileError("cannot write '" + png + "': " + coloured.geterror());
    });
}

void check_same_size(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                     const std::string& what) {
    if (a.spec().width != b.spec().width || a.spec().height != b.spec().height)
        throw std::invalid_argument(
            what + ": images of different sizes, " + std::to_string(a.spec().width) + "x" +
            std::to_string(a.spec().height) + " and " + std::to_string(b.spec().width) + "x" +
            std::to_string(b.spec().height));
}

}  // namespace

ImageDifference compare_images(const Image& a, const Image& b, const Tolerance& tolerance) {
    const OIIO::ImageBuf ba = as_buffer(a), bb = as_buffer(b);
    check_same_size(ba, bb, "compare");
    return compare_buffers(ba, bb, tolerance);
}

ImageDifference compare_files(const std::string& a, const std::string& b,
                              const Tolerance& tolerance,
                              const std::optional<std::string>& difference_png) {
    const OIIO::ImageBuf ba = read_first_channel(a), bb = read_first_channel(b);
    check_same_size(ba, bb, "'" + a + "' and '" + b + "'");
    const ImageDifference d = compare_buffers(ba, bb, tolerance);
    if (difference_png) write_false_colour(ba, bb, *difference_png);
    return d;
}

void write_difference_pictures(const Image& a, const Image& b, const std::string& png,
                               const std::string& exr) {
    const OIIO::ImageBuf ba = as_buffer(a), bb = as_buffer(b);
    if (!png.empty()) write_false_colour(ba, bb, png);
    if (!exr.empty()) {
        const OIIO::ImageBuf difference = IBA::absdiff(ba, bb);
        replace_file(exr, [&](const std::string& temporary) {
            if (!difference.write(temporary, OIIO::TypeDesc::FLOAT, "openexr"))
                throw ImageFileError("cannot write '" + exr + "': " + difference.geterror());
        });
    }
}

}  // namespace sphereflake
