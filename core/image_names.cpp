#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <string_view>

#include "core/image_io.h"

// The names of image files, which both the program and the image module use.

namespace sphereflake {
namespace {

constexpr std::array<std::string_view, 6> kExtensions = {".png", ".pgm",  ".ppm",
                                                         ".tif", ".tiff", ".exr"};

}  // namespace

std::string lowercase_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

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

std::string readable_formats() {
    return "PNG, PNM (.pgm .ppm), TIFF, OpenEXR, JPEG";
}

}  // namespace sphereflake
