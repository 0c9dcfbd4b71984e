#pragma once
// Pixel comparison of two pictures through OpenImageIO's ImageBufAlgo::compare, with
// idiff's meaning of the thresholds, and the difference pictures a person can read.

#include <cstdint>
#include <optional>
#include <string>

#include "core/image.h"

namespace sphereflake {

/// idiff's thresholds: a pixel fails when it differs by more than `fail` (a fraction of full
/// scale); the comparison passes while at most `fail_percent` percent of pixels fail.
struct Tolerance {
    double fail = 0;
    double fail_percent = 0;
};

struct ImageDifference {
    std::uint64_t pixels = 0;
    std::uint64_t differing = 0;  ///< pixels that differ at all
    std::uint64_t failing = 0;    ///< pixels that differ by more than Tolerance::fail
    double max_difference = 0;    ///< largest absolute difference, fraction of full scale
    double psnr = 0;              ///< infinite for identical pictures
    double failing_percent() const {
        return pixels ? 100.0 * double(failing) / double(pixels) : 0;
    }
    bool within(const Tolerance& t) const { return failing_percent() <= t.fail_percent; }
};

/// The pictures as their 8-bit files hold them (floor(256 * mean) of 255).
ImageDifference compare_images(const Image& a, const Image& b, const Tolerance& tolerance);

/// Two image files; throws ImageFileError when one cannot be read and std::invalid_argument
/// when their sizes differ. With `difference_png`, also writes the difference picture.
ImageDifference compare_files(const std::string& a, const std::string& b,
                              const Tolerance& tolerance,
                              const std::optional<std::string>& difference_png = {});

/// The difference of two pictures: amplified so that one 8-bit step is visible, in false
/// colour (black where equal), as PNG; and the absolute difference as float EXR. Either
/// path may be empty.
void write_difference_pictures(const Image& a, const Image& b, const std::string& png,
                               const std::string& exr);

}  // namespace sphereflake
