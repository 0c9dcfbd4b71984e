#include <algorithm>
#include <cmath>
#include <vector>

#include <OpenImageIO/imagebufalgo.h>

#include "core/captured_stderr.h"
#include "core/image_module/oiio_module.h"

namespace sphereflake::oiio {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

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

/// `file`'s values as a float buffer with its channel names.
OIIO::ImageBuf as_buffer(const PixelFile& file) {
    OIIO::ImageSpec spec(file.width, file.height, file.channels, OIIO::TypeDesc::FLOAT);
    if (int(file.channel_names.size()) == file.channels) spec.channelnames = file.channel_names;
    OIIO::ImageBuf buffer(spec);
    buffer.set_pixels(buffer.roi(), OIIO::TypeDesc::FLOAT, file.values.data());
    return buffer;
}

}  // namespace

ImageDifference compare(const PixelFile& a, const PixelFile& b, const Tolerance& tolerance) {
    return compare_buffers(as_buffer(a), as_buffer(b), tolerance);
}

void write_difference(const PixelFile& pa, const PixelFile& pb, const std::string& target,
                      const std::string& temporary) {
    const OIIO::ImageBuf a = as_buffer(pa), b = as_buffer(pb);
    const std::string ext = lowercase_extension(target);
    OIIO::ImageBuf picture;
    OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;
    const std::string format = ext == ".png"                     ? "png"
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
    CapturedStderr quiet;
    if (!picture.write(temporary, type, format))
        throw std::runtime_error(
            library_reason(picture.geterror(), quiet, "the image writer failed"));
}

}  // namespace sphereflake::oiio
