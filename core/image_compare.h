#pragma once
// Pixel comparison of two pictures through OpenImageIO's ImageBufAlgo::compare, every
// channel, with idiff's meaning of the thresholds and tiers, and the difference pictures a
// person can read.

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/atomic_file.h"
#include "core/image.h"

namespace sphereflake {

/// idiff's thresholds, as fractions of full scale: a pixel fails when one of its channels
/// differs by more than `fail`, and warns above `warn`; the comparison fails when more than
/// `fail_percent` percent of the pixels fail or any channel differs by more than
/// `hard_fail`, and warns when more than `warn_percent` percent warn.
struct Tolerance {
    double fail = 0;
    double fail_percent = 0;
    double warn = 0;
    double warn_percent = 0;
    double hard_fail = INFINITY;
};

enum class Verdict { kPass, kWarning, kFail };

/// "PASS", "WARNING", "FAIL".
const char* verdict_name(Verdict verdict);

struct ImageDifference {
    std::uint64_t pixels = 0;
    int channels_a = 1, channels_b = 1;  ///< a different count fails the comparison
    std::uint64_t differing = 0;         ///< pixels with any channel different at all
    std::uint64_t failing = 0;           ///< pixels with a channel over Tolerance::fail
    std::uint64_t warning = 0;           ///< pixels with a channel over Tolerance::warn
    /// Pixels with a NaN or infinite channel in either picture: they differ, fail and warn
    /// whatever the tolerance, and the statistics below leave them out.
    std::uint64_t non_finite = 0;
    int non_finite_x = 0, non_finite_y = 0;  ///< the first of them, in reading order
    double max_difference = 0;  ///< largest absolute difference of one finite channel
    int max_x = 0, max_y = 0;   ///< where it is
    std::string max_channel;    ///< and in which channel ("Y", "R", ...)
    double mean_error = 0, rms_error = 0;  ///< over the pixels finite in both
    /// dB; infinite for identical pictures, NaN (undefined) where a pixel is not finite.
    double psnr = INFINITY;
    double failing_percent() const { return percent(failing); }
    double warning_percent() const { return percent(warning); }
    Verdict verdict(const Tolerance& t) const;
    bool within(const Tolerance& t) const { return verdict(t) != Verdict::kFail; }

  private:
    double percent(std::uint64_t n) const {
        return pixels ? 100.0 * double(n) / double(pixels) : 0;
    }
};

/// An image file that cannot be compared; `bad_input` when it was refused before reading
/// (an empty path, a directory, a device, a FIFO), so that nothing was read.
struct ImageInputError : std::runtime_error {
    ImageInputError(const std::string& message, bool refused)
        : std::runtime_error(message), bad_input(refused) {}
    bool bad_input;
};

/// Why `path` cannot be read as an image without reading it, or "" when it might be: an
/// empty path or anything but a regular file (a FIFO or /dev/zero would never end).
std::string input_image_problem(const std::string& path);

/// The pictures as their 8-bit files hold them (floor(256 * mean) of 255); a mean that is
/// NaN or infinite counts as a non-finite pixel.
ImageDifference compare_images(const Image& a, const Image& b, const Tolerance& tolerance);

/// Two image files, every channel, at the precision of the less precise one (an 8-bit file
/// equals its exact 16-bit copy). Throws ImageInputError when one cannot be read (one line:
/// the file and the library's reason; the library prints nothing itself) and
/// std::invalid_argument when their sizes differ. A different channel count is not an
/// error: the result names both counts and fails. With `difference`, also writes the
/// difference picture (in the format of its extension, as write_difference_pictures does)
/// as that output of `files` (added before), unless `only_if_different` and the images
/// are equal.
ImageDifference compare_files(const std::string& a, const std::string& b,
                              const Tolerance& tolerance, OutputFiles* files = nullptr,
                              const std::string& difference = "",
                              bool only_if_different = false);

/// The difference of two pictures as the outputs `png` and `exr` of `files` (either may be
/// empty), each in the format its extension names: .exr the absolute difference of every
/// channel in float; .png, .tif, .tiff, .ppm the largest channel difference amplified so that
/// one 8-bit step is a quarter of the "inferno" colour map (black where equal), 8-bit; .pgm the
/// same in grey.
void write_difference_pictures(OutputFiles& files, const Image& a, const Image& b,
                               const std::string& png, const std::string& exr);

}  // namespace sphereflake
