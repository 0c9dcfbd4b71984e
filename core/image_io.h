#pragma once
// Image files through OpenImageIO, chosen by extension. The only part of the project that
// includes OpenImageIO for writing.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/image.h"

namespace sphereflake {

/// A file that cannot be written or read; the message names the file and the cause.
struct ImageFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// ".png, .pgm, .ppm, .tif, .tiff, .exr": what write_image accepts.
std::string image_extensions();

/// `path`'s extension with its dot, lowercased (".png"), or "" where it has none.
std::string lowercase_extension(const std::string& path);

/// True when `path` ends in one of image_extensions() (case-insensitive).
bool has_image_extension(const std::string& path);

/// Throws ImageFileError unless `path` could be written: a known extension and
/// output_target_problem() has nothing against it. Writes nothing.
void check_image_path(const std::string& path);

/// An image file's pixels, every channel as float, and what its header says.
struct PixelFile {
    int width = 0, height = 0, channels = 0;
    std::vector<std::string> channel_names;
    int levels = 0;  ///< steps of its integer format: 255, 65535; 0 for float formats
    std::vector<float> values;  ///< row-major, channels interleaved
};

/// "PNG, PNM (.pgm .ppm), TIFF, OpenEXR, JPEG": the formats read_pixel_file() reads.
std::string readable_formats();

/// A file that is an image in a format this program does not read (BMP, GIF, ...).
struct UnreadableFormatError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Reads every pixel of `path`. Throws std::runtime_error with the library's reason (one
/// line) when the file is not a complete image: OpenImageIO reads a truncated TIFF or JPEG
/// as zero or grey pixels and reports it only in its error text, which is checked here.
/// Throws UnreadableFormatError for a format not in readable_formats(), and
/// std::runtime_error before allocating when the header claims more than `max_bytes` of
/// float pixels.
PixelFile read_pixel_file(const std::string& path, std::uint64_t max_bytes = UINT64_MAX);

/// Reads every pixel of the image file `path` (throws the reason when one cannot be read,
/// or the size is not `width` x `height`): how a written file is checked before it
/// replaces anything.
void verify_image_file(const std::string& path, int width, int height);

/// Writes `image` as the output `path` of `files` (added before): 8-bit grey
/// floor(256 * mean) for .png, .pgm, .tif (.ppm repeats it in three channels), float linear
/// mean for .exr; then reads it back. Throws OutputWriteError.
void write_image(OutputFiles& files, const Image& image, const std::string& path);

/// write_image() as the only output of its own OutputFiles: checked, written, read back,
/// renamed over `path`. A failure never leaves a truncated file nor changes an existing
/// one. Throws ImageFileError.
void write_image(const Image& image, const std::string& path);

}  // namespace sphereflake
