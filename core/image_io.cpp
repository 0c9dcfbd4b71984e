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

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::string_view, 6> kExtensions = {".png", ".pgm",  ".ppm",
                                                         ".tif", ".tiff", ".exr"};

std::string lowercase_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

void write_pixels(const Image& image, const std::string& target, const std::string& temporary) {
    const std::string ext = lowercase_extension(target);
    const bool is_float = ext == ".exr";
    const int channels = ext == ".ppm" ? 3 : 1;

    // The writer is chosen by the target's name; it writes to the temporary one.
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(target);
    if (!out) throw ImageFileError("cannot write " + target + ": " + OIIO::geterror());
    OIIO::ImageSpec spec(image.width, image.height, channels,
                         is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (channels == 1) spec.channelnames = {"Y"};
    if (!out->open(temporary, spec))
        throw ImageFileError("cannot write " + target + ": " + out->geterror());

    bool ok;
    if (is_float) {
        ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels_float().data());
    } else {
        std::vector<std::uint8_t> grey = image.pixels_8bit();
        if (channels == 3) {
            std::vector<std::uint8_t> rgb(grey.size() * 3);
            for (std::size_t i = 0; i < grey.size(); ++i)
                rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = grey[i];
            grey.swap(rgb);
        }
        ok = out->write_image(OIIO::TypeDesc::UINT8, grey.data());
    }
    if (!ok || !out->close())
        throw ImageFileError("cannot write " + target + ": " + out->geterror());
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
    std::error_code error;
    if (fs::is_directory(path, error))
        throw ImageFileError("'" + path + "' is a directory, not an image file");
    const fs::path parent = fs::path(path).parent_path();
    const fs::path dir = parent.empty() ? fs::path(".") : parent;
    if (!fs::is_directory(dir, error))
        throw ImageFileError("cannot write '" + path + "': directory '" + dir.string() +
                             "' does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
        throw ImageFileError("cannot write '" + path + "': directory '" + dir.string() +
                             "' is not writable");
    if (fs::exists(path, error) && ::access(path.c_str(), W_OK) != 0)
        throw ImageFileError("cannot write '" + path + "': the file is not writable");
}

void write_image(const Image& image, const std::string& path) {
    check_image_path(path);
    try {
        replace_file(
            path, [&](const std::string& temporary) { write_pixels(image, path, temporary); });
    } catch (const ImageFileError&) {
        throw;
    } catch (const std::exception& e) {
        throw ImageFileError(e.what());
    }
}

}  // namespace sphereflake
