#include "core/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <memory>
#include <system_error>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/atomic_file.h"
#include "core/captured_stderr.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::string_view, 6> kExtensions = {".png", ".pgm",  ".ppm",
                                                         ".tif", ".tiff", ".exr"};

}  // namespace

std::string lowercase_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

namespace {

/// Writes `image` in the format `target`'s extension names into the file `temporary`; throws
/// the library's reason.
void write_pixels(const Image& image, const std::string& target, const std::string& temporary) {
    CapturedStderr quiet;
    const auto fail = [&](const std::string& why) {
        throw std::runtime_error(library_reason(why, quiet, "the image writer failed"));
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

}  // namespace

std::string image_extensions() {
    std::string list;
    for (std::string_view ext : kExtensions) {
        if (!list.empty()) list += ", ";
        list += ext;
    }
    return list;
}

bool has_image_extension(const std::string& path) {
    const std::string ext = lowercase_extension(path);
    return std::find(kExtensions.begin(), kExtensions.end(), ext) != kExtensions.end();
}

void check_image_path(const std::string& path) {
    if (!has_image_extension(path))
        throw ImageFileError("unknown image extension in '" + path +
                             "'; allowed: " + image_extensions());
    if (const std::string problem = output_target_problem(path); !problem.empty())
        throw ImageFileError(problem);
}

std::string readable_formats() {
    return "PNG, PNM (.pgm .ppm), TIFF, OpenEXR, JPEG";
}

PixelFile read_pixel_file(const std::string& path, std::uint64_t max_bytes) {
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

void verify_image_file(const std::string& path, int width, int height) {
    // Every pixel is decoded: a file cut short by a full disk fails here, whichever
    // library wrote it and whether or not it reported the short write.
    PixelFile file;
    try {
        file = read_pixel_file(path);
    } catch (const std::exception& e) {
        throw std::runtime_error(std::string("cannot read it back: ") + e.what());
    }
    if (file.width != width || file.height != height)
        throw std::runtime_error("cannot read it back: it reads as " +
                                 std::to_string(file.width) + "x" +
                                 std::to_string(file.height));
}

void write_image(OutputFiles& files, const Image& image, const std::string& path) {
    files.write(
        path, [&](const std::string& temporary) { write_pixels(image, path, temporary); },
        [&](const std::string& temporary) {
            verify_image_file(temporary, image.width, image.height);
        });
}

void write_image(const Image& image, const std::string& path) {
    check_image_path(path);
    try {
        OutputFiles files;
        files.add("output", path);
        write_image(files, image, path);
        files.commit();
    } catch (const std::exception& e) {
        throw ImageFileError(e.what());
    }
}

}  // namespace sphereflake
