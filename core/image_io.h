#pragma once
// Image files through OpenImageIO, chosen by extension. The only part of the project that
// includes OpenImageIO for writing.

#include <stdexcept>
#include <string>

#include "core/image.h"

namespace sphereflake {

/// A file that cannot be written or read; the message names the file and the cause.
struct ImageFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// ".png, .pgm, .ppm, .tif, .tiff, .exr": what write_image accepts.
std::string image_extensions();

/// True when `path` ends in one of image_extensions() (case-insensitive).
bool has_image_extension(const std::string& path);

/// Throws ImageFileError unless `path` could be written: a known extension, an existing
/// directory that may be written to, and not itself a directory. Writes nothing.
void check_image_path(const std::string& path);

/// Writes `image` to `path`: 8-bit grey floor(256 * mean) for .png, .pgm, .tif (.ppm repeats
/// it in three channels), float linear mean for .exr. The file is written beside the target
/// under a temporary name and renamed over it, so a failure never leaves a truncated file
/// and never damages an existing one. Throws ImageFileError.
void write_image(const Image& image, const std::string& path);

}  // namespace sphereflake
