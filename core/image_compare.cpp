#include "core/image_compare.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/image_codec.h"
#include "core/image_io.h"
#include "core/memory.h"

namespace sphereflake {
namespace {

PixelFile read_image_file(const std::string& path) {
    if (const std::string problem = input_image_problem(path); !problem.empty())
        throw ImageInputError(problem, true);
    const auto available = available_memory_bytes();
    try {
        return read_pixel_file(path, available ? *available / 3 : UINT64_MAX);
    } catch (const UnreadableFormatError& e) {
        throw ImageInputError(e.what(), true);
    } catch (const ImageModuleError&) {
        throw;  // not the file's fault: the module's own message, exit 3
    } catch (const std::exception& e) {
        throw ImageInputError("cannot read '" + path + "': " + e.what(), false);
    }
}

/// Rounds every value to the nearest of `levels` steps: an 8-bit value read from its exact
/// 16-bit copy (v * 257 / 65535) comes back as v / 255.
void quantise(PixelFile& file, int levels) {
    for (float& v : file.values) v = std::nearbyint(v * float(levels)) / float(levels);
}

/// Brings a float file's values to the steps of an integer file of `levels` steps the way
/// this program writes one (Image::pixels_8bit(): floor(256 v) for 8 bits, clamped): the
/// PNG of a render then equals its EXR. (Rounding to the nearest step did not: 1,303 of
/// 16,384 pixels of a level-5 render were one step apart.) NaN stays NaN.
void to_written_steps(PixelFile& file, int levels) {
    const double top = levels;
    for (float& v : file.values)
        if (!std::isnan(v)) v = float(std::clamp(std::floor((top + 1) * v), 0.0, top) / top);
}

/// A grey file as three equal channels, to be compared with a colour one (a grey render
/// written as PPM, which holds colour only, is R = G = B).
void grey_as_rgb(PixelFile& file) {
    std::vector<float> rgb(file.values.size() * 3);
    for (std::size_t i = 0; i < file.values.size(); ++i)
        rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = file.values[i];
    file.values.swap(rgb);
    file.channels = 3;
    file.channel_names = {"R", "G", "B"};
}

/// The picture's 8-bit values as floats of full scale 1, one channel named Y (or R, G, B);
/// a mean that is not finite stays NaN, so that the comparison sees it.
PixelFile as_pixels(const Image& image) {
    PixelFile file{image.width, image.height, image.channels, {}, 255, {}};
    file.channel_names = image.channels == 1 ? std::vector<std::string>{"Y"}
                                             : std::vector<std::string>{"R", "G", "B"};
    const std::vector<std::uint8_t> levels = image.pixels_8bit();
    file.values.assign(levels.begin(), levels.end());
    for (std::size_t i = 0; i < file.values.size(); ++i)
        file.values[i] = std::isfinite(image.mean[i]) ? file.values[i] / 255.0f : NAN;
    return file;
}

void check_same_size(const PixelFile& a, const PixelFile& b, const std::string& what) {
    if (a.width != b.width || a.height != b.height)
        throw std::invalid_argument(what + ": images of different sizes, " +
                                    std::to_string(a.width) + "x" + std::to_string(a.height) +
                                    " and " + std::to_string(b.width) + "x" +
                                    std::to_string(b.height));
}

void write_difference(OutputFiles& files, const PixelFile& a, const PixelFile& b,
                      const std::string& path) {
    files.write(
        path,
        [&](const std::string& temporary) {
            image_codec().write_difference(a, b, path, temporary);
        },
        [&](const std::string& temporary) { verify_image_file(temporary, a.width, a.height); });
}

}  // namespace

const char* verdict_name(Verdict verdict) {
    switch (verdict) {
        case Verdict::kPass:
            return "PASS";
        case Verdict::kWarning:
            return "WARNING";
        case Verdict::kFail:
            return "FAIL";
    }
    return "FAIL";
}

Verdict ImageDifference::verdict(const Tolerance& t) const {
    if (channels_a != channels_b || non_finite > 0) return Verdict::kFail;
    if (failing_percent() > t.fail_percent || max_difference > t.hard_fail)
        return Verdict::kFail;
    if (warning_percent() > t.warn_percent) return Verdict::kWarning;
    return Verdict::kPass;
}

std::string input_image_problem(const std::string& path) {
    if (path.empty()) return "an image path is empty";
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        return errno == ENOENT ? "" : "cannot read '" + path + "': " + std::strerror(errno);
    if (S_ISDIR(st.st_mode)) return "'" + path + "' is a directory, not an image file";
    if (S_ISCHR(st.st_mode)) return "'" + path + "' is a character device, not an image file";
    if (S_ISBLK(st.st_mode)) return "'" + path + "' is a block device, not an image file";
    if (S_ISFIFO(st.st_mode)) return "'" + path + "' is a FIFO, not an image file";
    if (!S_ISREG(st.st_mode)) return "'" + path + "' is not a regular file";
    return "";
}

ImageDifference compare_images(const Image& a, const Image& b, const Tolerance& tolerance) {
    const PixelFile pa = as_pixels(a), pb = as_pixels(b);
    check_same_size(pa, pb, "compare");
    return image_codec().compare(pa, pb, tolerance);
}

ImageDifference compare_files(const std::string& a, const std::string& b,
                              const Tolerance& tolerance, OutputFiles* files,
                              const std::string& difference, bool only_if_different) {
    PixelFile la = read_image_file(a), lb = read_image_file(b);
    check_same_size(la, lb, "'" + a + "' and '" + b + "'");
    if (la.channels == 1 && lb.channels == 3) grey_as_rgb(la);
    if (la.channels == 3 && lb.channels == 1) grey_as_rgb(lb);
    // Compare at the coarser grid: a 16-bit file is rounded to the 8-bit steps of the other,
    // a float file brought to them as this program writes 8-bit files; two float files are
    // compared as they are.
    const int levels = la.levels && lb.levels ? std::min(la.levels, lb.levels)
                                              : std::max(la.levels, lb.levels);
    // Integer files go through the same rounding: OpenImageIO's 8-bit to float (v * (1 /
    // 255.0f)) and a rounded 16-bit value divided by 255 can differ in the last bit.
    if (levels)
        for (PixelFile* file : {&la, &lb}) {
            if (file->levels)
                quantise(*file, levels);
            else
                to_written_steps(*file, levels);
        }
    const ImageDifference d = image_codec().compare(la, lb, tolerance);
    if (files && !difference.empty() && d.channels_a == d.channels_b &&
        (!only_if_different || d.differing > 0))
        write_difference(*files, la, lb, difference);
    return d;
}

void write_difference_pictures(OutputFiles& files, const Image& a, const Image& b,
                               const std::string& png, const std::string& exr) {
    const PixelFile pa = as_pixels(a), pb = as_pixels(b);
    if (!png.empty()) write_difference(files, pa, pb, png);
    if (!exr.empty()) write_difference(files, pa, pb, exr);
}

}  // namespace sphereflake
