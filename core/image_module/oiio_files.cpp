#include <memory>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/captured_stderr.h"
#include "core/image_module/oiio_module.h"

namespace sphereflake::oiio {

void write_picture(const Image& image, const std::string& target,
                   const std::string& temporary) {
    CapturedStderr quiet;
    const auto fail = [&](const std::string& why) {
        throw ImageFileError(library_reason(why, quiet, "the image writer failed"));
    };
    const std::string ext = lowercase_extension(target);
    const bool is_float = ext == ".exr";
    // PPM has no grey form here: a grey picture is written as three equal channels.
    const int channels = ext == ".ppm" ? 3 : image.channels;

    // The writer is chosen by the target's name; it writes to the temporary one.
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(target);
    if (!out) fail(OIIO::geterror());
    OIIO::ImageSpec spec(image.width, image.height, channels,
                         is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (channels == 1) spec.channelnames = {"Y"};
    // The values are linear (floor(256 * mean), no gamma, as in 2005): said so in the file
    // (a PNG's gAMA chunk of 1.0), where a reader would otherwise take 8 bits as sRGB. The
    // pixels are the same bytes.
    spec.attribute("oiio:ColorSpace", "Linear");
    if (!out->open(temporary, spec)) fail(out->geterror());

    bool ok;
    if (is_float) {
        ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels_float().data());
    } else {
        std::vector<std::uint8_t> grey = image.pixels_8bit();
        if (channels == 3 && image.channels == 1) {
            std::vector<std::uint8_t> rgb(grey.size() * 3);
            for (std::size_t i = 0; i < grey.size(); ++i)
                rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = grey[i];
            grey.swap(rgb);
        }
        ok = out->write_image(OIIO::TypeDesc::UINT8, grey.data());
    }
    const bool closed = out->close();
    if (!ok || !closed) fail(out->geterror());
}

PixelFile read(const std::string& path, std::uint64_t max_bytes) {
    CapturedStderr quiet;
    const auto fail = [&](const std::string& why) {
        throw std::runtime_error(library_reason(
            first_line(why), quiet, "not a complete image in a format this program reads"));
    };
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
    if (!in) fail(OIIO::geterror());
    const std::string format = in->format_name();
    if (format != "png" && format != "pnm" && format != "tiff" && format != "openexr" &&
        format != "jpeg")
        throw UnreadableFormatError("'" + path + "' is a " + format +
                                    " image; this program reads " + readable_formats());
    const OIIO::ImageSpec& spec = in->spec();
    // The header first: a file that claims more pixels than memory holds is refused
    // before anything is allocated for it.
    const double bytes = double(spec.width) * spec.height * spec.nchannels * sizeof(float);
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || bytes > double(max_bytes))
        fail("its header claims " + std::to_string(spec.width) + "x" +
             std::to_string(spec.height) + " pixels of " + std::to_string(spec.nchannels) +
             (spec.nchannels == 1 ? " channel" : " channels") +
             ", more than the memory available");
    PixelFile file{spec.width, spec.height, spec.nchannels, {}, 0, {}};
    for (int c = 0; c < spec.nchannels; ++c) file.channel_names.push_back(spec.channel_name(c));
    if (spec.format.basetype == OIIO::TypeDesc::UINT8) file.levels = 255;
    if (spec.format.basetype == OIIO::TypeDesc::UINT16) file.levels = 65535;
    file.values.resize(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
    // Every pixel is decoded. The libraries report a short strip or a missing end of a
    // JPEG only in the error text, with the read itself "successful".
    const bool ok =
        in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, file.values.data());
    const std::string error = in->geterror();
    if (!ok || !error.empty()) fail(error.empty() ? "the file is incomplete" : error);
    return file;
}

void save(const OIIO::ImageBuf& buffer, const std::string& path, OIIO::TypeDesc type,
          const std::string& format) {
    CapturedStderr quiet;
    if (!buffer.write(path, type, format))
        throw ImageFileError(
            "cannot write '" + path +
            "': " + library_reason(buffer.geterror(), quiet, "the image writer failed"));
}

}  // namespace sphereflake::oiio
