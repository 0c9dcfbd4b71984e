#pragma once
// Image files are read and written by a separate shared module, loaded the first time a
// command reads or writes a picture: Debian's OpenImageIO pulls in some 260 libraries (FFmpeg,
// GDAL, OpenCV, ...), which cost every process half a second and 130 MB before main(), so only
// the module links it. This is the interface between the two sides: data and paths, no
// OpenImageIO type. The module writes only to the temporary it is given; choosing, checking
// and renaming files stays with OutputFiles on the program's side.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <string>

#include "core/image.h"
#include "core/image_compare.h"
#include "core/image_io.h"

namespace sphereflake {

/// The bands around a cost panel, in pixels: the title above it; below it a gap, the colour
/// ramp, its ticks and two lines of labels (numbers, then the legend). The module draws them,
/// the program checks the file's height against them.
struct CostPanelBands {
    static constexpr int kTitle = 20, kGap = 4, kRamp = 12, kTick = 4, kLine = 15, kEnd = 2;
    static constexpr int kBelow = kGap + kRamp + kTick + 2 * kLine + kEnd;
    static constexpr int height(int map_height) { return kTitle + map_height + kBelow; }
};

/// A cost picture's panel as the module draws it (core/cost_image.h makes them).
struct CostPicture {
    int width = 0, height = 0;
    const float* values = nullptr;  ///< width x height, row-major
    float top = 0;                  ///< the colour scale's top
    bool log = false;               ///< log10(1 + value) instead of the value
    std::string title;              ///< above the picture
    std::string legend;             ///< below the ramp: unit, scale, top
};

/// What the module does. Every call throws std::runtime_error (ImageFileError,
/// UnreadableFormatError where said) with the library's reason in one line.
class ImageCodec {
  public:
    /// kImageCodecAbi of the module's build: a program refuses a module of another.
    virtual int abi() const = 0;
    /// `image` in the format `target`'s extension names (8-bit floor(256 * mean), float for
    /// .exr, .ppm as three channels), into the file `temporary`.
    virtual void write_picture(const Image& image, const std::string& target,
                               const std::string& temporary) const = 0;
    /// Every pixel of `path` (read_pixel_file() in core/image_io.h says what is refused).
    virtual PixelFile read(const std::string& path, std::uint64_t max_bytes) const = 0;
    /// Two pictures of one size, every channel (differing counts: a failed result).
    virtual ImageDifference compare(const PixelFile& a, const PixelFile& b,
                                    const Tolerance& tolerance) const = 0;
    /// The difference picture of two pictures of one size and channel count, in the format
    /// `target`'s extension names, into `temporary` (write_difference_pictures()).
    virtual void write_difference(const PixelFile& a, const PixelFile& b,
                                  const std::string& target,
                                  const std::string& temporary) const = 0;
    /// The panels side by side, `pad` pixels apart (one panel: a single picture), as PNG.
    virtual void write_cost_png(std::span<const CostPicture> panels, int pad,
                                const std::string& temporary) const = 0;
    /// A panel's raw values as a float EXR, `unit` in its description.
    virtual void write_cost_exr(const CostPicture& panel, const std::string& unit,
                                const std::string& temporary) const = 0;

  protected:
    ~ImageCodec() = default;
};

/// Changed whenever ImageCodec or a type it passes changes.
inline constexpr int kImageCodecAbi = 1;
/// The module's one exported function: `const ImageCodec* sphereflake_image_codec_1()`.
inline constexpr const char* kImageCodecEntry = "sphereflake_image_codec_1";

/// The module could not be loaded (missing file, missing library, another build's module).
struct ImageModuleError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The module, loaded on the first call (once, whichever thread asks first). Looks in
/// $SPHEREFLAKE_IMAGE_MODULE (a file), then beside the program (../LIBDIR/sphereflake, as
/// in the build tree and an install), then the build tree's and the install's folders.
/// Throws ImageModuleError naming what is missing.
const ImageCodec& image_codec();

/// True once image_codec() has loaded the module.
bool image_codec_loaded();

/// Wall seconds the load took (dlopen, its libraries' relocations and constructors); 0
/// until it is loaded.
double image_codec_load_seconds();

/// The process's peak resident memory before the module was loaded (while it is not, the
/// peak so far): the program's own memory, the scene's structure and picture included,
/// without the image libraries' (some 130 MB of Debian's OpenImageIO and what it links).
std::uint64_t peak_resident_bytes_before_images();

/// "1.5M", "25k", "1408", "147", "0.5": a number short enough for a colour scale's tick.
inline std::string short_number(float v) {
    char text[32];
    if (v >= 1e6f)
        std::snprintf(text, sizeof text, "%gM", double(v) / 1e6);
    else if (v >= 1e4f)
        std::snprintf(text, sizeof text, "%gk", std::round(double(v) / 1e2) / 10);
    else
        std::snprintf(text, sizeof text, v >= 100 ? "%.0f" : "%.3g", double(v));
    return text;
}

}  // namespace sphereflake
