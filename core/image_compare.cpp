#include "core/image_compare.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "core/captured_stderr.h"
#include "core/image_io.h"
#include "core/memory.h"

namespace sphereflake {
namespace {

namespace IBA = OIIO::ImageBufAlgo;
namespace fs = std::filesystem;

/// A file's pixels as float, and the steps of its integer format (0 for float formats).
struct Loaded {
    OIIO::ImageBuf buffer;
    int levels = 0;
};

Loaded read_image_file(const std::string& path) {
    if (const std::string problem = input_image_problem(path); !problem.empty())
        throw ImageInputError(problem, true);
    const auto available = available_memory_bytes();
    PixelFile file;
    try {
        file = read_pixel_file(path, available ? *available / 3 : UINT64_MAX);
    } catch (const UnreadableFormatError& e) {
        throw ImageInputError(e.what(), true);
    } catch (const std::exception& e) {
        throw ImageInputError("cannot read '" + path + "': " + e.what(), false);
    }
    OIIO::ImageSpec spec(file.width, file.height, file.channels, OIIO::TypeDesc::FLOAT);
    spec.channelnames = file.channel_names;
    Loaded loaded{OIIO::ImageBuf(spec), file.levels};
    loaded.buffer.set_pixels(loaded.buffer.roi(), OIIO::TypeDesc::FLOAT, file.values.data());
    return loaded;
}

/// Rounds every value to the nearest of `levels` steps: an 8-bit value read from its exact
/// 16-bit copy (v * 257 / 65535) comes back as v / 255.
void quantise(OIIO::ImageBuf& buffer, int levels) {
    const OIIO::ROI roi = buffer.roi();
    std::vector<float> values(roi.npixels() * static_cast<std::size_t>(roi.nchannels()));
    buffer.get_pixels(roi, OIIO::TypeDesc::FLOAT, values.data());
    for (float& v : values) v = std::nearbyint(v * float(levels)) / float(levels);
    buffer.set_pixels(roi, OIIO::TypeDesc::FLOAT, values.data());
}

/// Brings a float file's values to the steps of an integer file of `levels` steps the way
/// this program writes one (Image::pixels_8bit(): floor(256 v) for 8 bits, clamped): the
/// PNG of a render then equals its EXR. (Rounding to the nearest step did not: 1,303 of
/// 16,384 pixels of a level-5 render were one step apart.) NaN stays NaN.
void to_written_steps(OIIO::ImageBuf& buffer, int levels) {
    const OIIO::ROI roi = buffer.roi();
    std::vector<float> values(roi.npixels() * static_cast<std::size_t>(roi.nchannels()));
    buffer.get_pixels(roi, OIIO::TypeDesc::FLOAT, values.data());
    const double top = levels;
    for (float& v : values)
        if (!std::isnan(v)) v = float(std::clamp(std::floor((top + 1) * v), 0.0, top) / top);
    buffer.set_pixels(roi, OIIO::TypeDesc::FLOAT, values.data());
}

/// A grey file as three equal channels, to be compared with a colour one (a grey render
/// written as PPM, which holds colour only, is R = G = B).
void grey_as_rgb(OIIO::ImageBuf& buffer) {
    const int channel_order[] = {0, 0, 0};
    const std::string names[] = {"R", "G", "B"};
    OIIO::ImageBuf rgb;
    if (!IBA::channels(rgb, buffer, 3, channel_order, {}, names))
        throw std::runtime_error("cannot widen a grey picture to RGB: " + rgb.geterror());
    buffer = std::move(rgb);
}

/// The picture's 8-bit values as floats of full scale 1, one channel named Y (or R, G, B);
/// a mean that is not finite stays NaN, so that the comparison sees it.
OIIO::ImageBuf as_buffer(const Image& image) {
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
    if (image.channels == 1) spec.channelnames = {"Y"};
    OIIO::ImageBuf buffer(spec);
    const std::vector<std::uint8_t> levels = image.pixels_8bit();
    std::vector<float> values(levels.begin(), levels.end());
    for (std::size_t i = 0; i < values.size(); ++i)
        values[i] = std::isfinite(image.mean[i]) ? values[i] / 255.0f : NAN;
    buffer.set_pixels(OIIO::ROI(0, image.width, 0, image.height, 0, 1, 0, image.channels),
                      OIIO::TypeDesc::FLOAT, values.data());
    return buffer;
}

/// Counts the pixels with a NaN or infinite channel in `a` or `b` into `d`. Where there are
/// some, fills `a_finite` and `b_finite` with copies whose every channel of those pixels is
/// 0, so that OpenImageIO's statistics (which a NaN turns into NaN, and whose thresholds a
/// NaN never exceeds) cover the finite rest; returns whether it did.
bool set_aside_non_finite(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, ImageDifference& d,
                          OIIO::ImageBuf& a_finite, OIIO::ImageBuf& b_finite) {
    const OIIO::ROI roi = a.roi();
    const auto channels = static_cast<std::size_t>(roi.nchannels());
    std::vector<float> va(roi.npixels() * channels), vb(va.size());
    a.get_pixels(roi, OIIO::TypeDesc::FLOAT, va.data());
    b.get_pixels(roi, OIIO::TypeDesc::FLOAT, vb.data());
    for (std::size_t p = 0; p < roi.npixels(); ++p) {
        bool finite = true;
        for (std::size_t c = p * channels; c < (p + 1) * channels; ++c)
            finite = finite && std::isfinite(va[c]) && std::isfinite(vb[c]);
        if (finite) continue;
        if (d.non_finite++ == 0) {
            d.non_finite_x = roi.xbegin + static_cast<int>(p % roi.width());
            d.non_finite_y = roi.ybegin + static_cast<int>(p / roi.width());
        }
        std::fill_n(va.begin() + p * channels, channels, 0.0f);
        std::fill_n(vb.begin() + p * channels, channels, 0.0f);
    }
    if (d.non_finite == 0) return false;
    a_finite.reset(a.spec());
    b_finite.reset(b.spec());
    a_finite.set_pixels(roi, OIIO::TypeDesc::FLOAT, va.data());
    b_finite.set_pixels(roi, OIIO::TypeDesc::FLOAT, vb.data());
    return true;
}

ImageDifference compare_buffers(const OIIO::ImageBuf& a_given, const OIIO::ImageBuf& b_given,
                                const Tolerance& t) {
    ImageDifference d;
    d.pixels = static_cast<std::uint64_t>(a_given.spec().width) * a_given.spec().height;
    d.channels_a = a_given.spec().nchannels;
    d.channels_b = b_given.spec().nchannels;
    if (d.channels_a != d.channels_b) return d;
    // Copies only where a pixel is not finite: the usual pictures are compared as given.
    OIIO::ImageBuf a_finite, b_finite;
    const bool set_aside = set_aside_non_finite(a_given, b_given, d, a_finite, b_finite);
    const OIIO::ImageBuf& a = set_aside ? a_finite : a_given;
    const OIIO::ImageBuf& b = set_aside ? b_finite : b_given;
    // OpenImageIO counts a pixel once, in the first tier it reaches (fail before warn);
    // a pixel over the fail threshold also counts as a warning here, as a person reads it.
    const IBA::CompareResults any = IBA::compare(a, b, 0.0f, 0.0f);
    const IBA::CompareResults over_fail =
        IBA::compare(a, b, static_cast<float>(t.fail), static_cast<float>(t.fail));
    const IBA::CompareResults over_warn =
        IBA::compare(a, b, static_cast<float>(t.warn), static_cast<float>(t.warn));
    d.differing = any.nfail + d.non_finite;
    d.failing = over_fail.nfail + d.non_finite;
    d.warning = over_warn.nfail + d.non_finite;
    d.max_difference = any.maxerror;
    d.max_x = any.maxx;
    d.max_y = any.maxy;
    d.max_channel = a.spec().channel_name(std::max(any.maxc, 0));
    // The set-aside pixels added zeros to OpenImageIO's sums: the means are over the rest.
    const std::uint64_t finite = d.pixels - d.non_finite;
    const double share = finite ? double(d.pixels) / double(finite) : 0.0;
    d.mean_error = any.meanerror * share;
    d.rms_error = any.rms_error * std::sqrt(share);
    d.psnr = d.non_finite ? NAN : any.rms_error > 0 ? any.PSNR : INFINITY;
    return d;
}

void check_same_size(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                     const std::string& what) {
    if (a.spec().width != b.spec().width || a.spec().height != b.spec().height)
        throw std::invalid_argument(
            what + ": images of different sizes, " + std::to_string(a.spec().width) + "x" +
            std::to_string(a.spec().height) + " and " + std::to_string(b.spec().width) + "x" +
            std::to_string(b.spec().height));
}

std::string lowercase_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

void write_difference(OutputFiles& files, const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                      const std::string& path) {
    const std::string ext = lowercase_extension(path);
    OIIO::ImageBuf picture;
    OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;
    std::string format = ext == ".png"                     ? "png"
                         : ext == ".tif" || ext == ".tiff" ? "tiff"
                         : ext == ".exr"                   ? "openexr"
                                                           : "pnm";
    if (ext == ".exr") {
        picture = IBA::absdiff(a, b);
        type = OIIO::TypeDesc::FLOAT;
    } else {
        // One 8-bit step is a quarter of the colour map, so a single step shows.
        OIIO::ImageBuf amplified = IBA::mul(IBA::maxchan(IBA::absdiff(a, b)), 255.0f * 4.0f);
        amplified = IBA::clamp(amplified, 0.0f, 1.0f);
        picture = ext == ".pgm" ? amplified : IBA::color_map(amplified, 0, "inferno");
    }
    files.write(
        path,
        [&](const std::string& temporary) {
            CapturedStderr quiet;
            if (!picture.write(temporary, type, format))
                throw std::runtime_error(
                    library_reason(picture.geterror(), quiet, "the image writer failed"));
        },
        [&](const std::string& temporary) {
            verify_image_file(temporary, a.spec().width, a.spec().height);
        });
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
    const OIIO::ImageBuf ba = as_buffer(a), bb = as_buffer(b);
    check_same_size(ba, bb, "compare");
    return compare_buffers(ba, bb, tolerance);
}

ImageDifference compare_files(const std::string& a, const std::string& b,
                              const Tolerance& tolerance, OutputFiles* files,
                              const std::string& difference, bool only_if_different) {
    Loaded la = read_image_file(a), lb = read_image_file(b);
    check_same_size(la.buffer, lb.buffer, "'" + a + "' and '" + b + "'");
    const int ca = la.buffer.spec().nchannels, cb = lb.buffer.spec().nchannels;
    if (ca == 1 && cb == 3) grey_as_rgb(la.buffer);
    if (ca == 3 && cb == 1) grey_as_rgb(lb.buffer);
    // Compare at the coarser grid: a 16-bit file is rounded to the 8-bit steps of the other,
    // a float file brought to them as this program writes 8-bit files; two float files are
    // compared as they are.
    const int levels = la.levels && lb.levels ? std::min(la.levels, lb.levels)
                                              : std::max(la.levels, lb.levels);
    // Integer files go through the same rounding: OpenImageIO's 8-bit to float (v * (1 /
    // 255.0f)) and a rounded 16-bit value divided by 255 can differ in the last bit.
    if (levels)
        for (Loaded* file : {&la, &lb}) {
            if (file->levels)
                quantise(file->buffer, levels);
            else
                to_written_steps(file->buffer, levels);
        }
    const ImageDifference d = compare_buffers(la.buffer, lb.buffer, tolerance);
    if (files && !difference.empty() && d.channels_a == d.channels_b &&
        (!only_if_different || d.differing > 0))
        write_difference(*files, la.buffer, lb.buffer, difference);
    return d;
}

void write_difference_pictures(OutputFiles& files, const Image& a, const Image& b,
                               const std::string& png, const std::string& exr) {
    const OIIO::ImageBuf ba = as_buffer(a), bb = as_buffer(b);
    if (!png.empty()) write_difference(files, ba, bb, png);
    if (!exr.empty()) write_difference(files, ba, bb, exr);
}

}  // namespace sphereflake
