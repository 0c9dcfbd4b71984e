#include "core/cost_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "core/image_io.h"

namespace sphereflake {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

constexpr int kTitle = 20;  // the band above the picture: its title
constexpr int kRamp = 12;   // the colour ramp below it, after a gap of 4
constexpr int kTick = 4;    // tick marks under the ramp
constexpr int kLine = 15;   // one line of labels
constexpr int kBand = 4 + kRamp + kTick + 2 * kLine + 2;  // ramp, ticks, numbers, describe()
constexpr int kPad = 8;                                   // between mosaic panels
constexpr float kFontSize = 12;
constexpr const char* kFont = "DejaVuSans";  // .ci/bootstrap installs it
const float kWhite[3] = {1, 1, 1};
const float kBlack[3] = {0, 0, 0};

/// Where `v` lies on the scale, 0 to 1.
float position(float v, const CostScale& s) {
    const float top = s.top > 0 ? s.top : 1.0f;
    const float p = s.log ? std::log1p(std::max(v, 0.0f)) / std::log1p(top) : v / top;
    return std::clamp(p, 0.0f, 1.0f);
}

/// "0.5", "147", "1408", "25k", "1.5M": short enough for a tick.
std::string number(float v) {
    char text[32];
    if (v >= 1e6f)
        std::snprintf(text, sizeof text, "%gM", double(v) / 1e6);
    else if (v >= 1e4f)
        std::snprintf(text, sizeof text, "%gk", std::round(double(v) / 1e2) / 10);
    else
        std::snprintf(text, sizeof text, v >= 100 ? "%.0f" : "%.3g", double(v));
    return text;
}

/// Round values to mark: linear, steps of 1, 2 or 5 times a power of ten, about one per 64
/// pixels; log, 0 and the powers of ten, those too close to the last dropped.
std::vector<float> ticks(const CostScale& s, int width) {
    std::vector<float> marks{0.0f};
    if (!(s.top > 0)) return marks;
    if (s.log) {
        for (float v = 1; v <= s.top; v *= 10)
            if ((position(v, s) - position(marks.back(), s)) * float(width) >= 28)
                marks.push_back(v);
        return marks;
    }
    const double wanted = double(s.top) / std::clamp(width / 64, 1, 4);
    const double decade = std::pow(10.0, std::floor(std::log10(wanted)));
    double step = decade * 10;
    for (double m : {1.0, 2.0, 5.0})
        if (decade * m >= wanted) {
            step = decade * m;
            break;
        }
    for (double v = step; v <= double(s.top) * (1 + 1e-6); v += step) marks.push_back(float(v));
    return marks;
}

void save(OIIO::ImageBuf& buffer, const std::string& path, OIIO::TypeDesc type) {
    if (!buffer.write(path, type))
        throw ImageFileError("cannot write '" + path + "': " + buffer.geterror());
}

/// One panel: title, false colour, ramp with its ticks and numbers, the scale's line.
OIIO::ImageBuf panel_picture(const CostPanel& panel, const CostScale& scale) {
    const CostMap& map = *panel.map;
    const int width = map.width, height = cost_png_height(map);
    const int ramp_top = kTitle + map.height + 4, ramp_bottom = ramp_top + kRamp;
    OIIO::ImageBuf scaled(OIIO::ImageSpec(width, height, 1, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x) {
            const float shown = position(
                map.value[std::size_t(y) * std::size_t(map.width) + std::size_t(x)], scale);
            scaled.setpixel(x, kTitle + y, &shown);
        }
    for (int y = ramp_top; y < ramp_bottom; ++y)
        for (int x = 0; x < width; ++x) {
            const float ramp = width > 1 ? float(x) / float(width - 1) : 1.0f;
            scaled.setpixel(x, y, &ramp);
        }
    OIIO::ImageBuf picture = IBA::color_map(scaled, 0, "inferno");
    IBA::fill(picture, kBlack, OIIO::ROI(0, width, 0, kTitle));
    IBA::fill(picture, kBlack, OIIO::ROI(0, width, kTitle + map.height, ramp_top));
    IBA::fill(picture, kBlack, OIIO::ROI(0, width, ramp_bottom, height));
    // Labels are best effort: they need a font OpenImageIO can find; without one the
    // picture and its ticks are still right, only unlabelled.
    IBA::render_text(picture, 3, 15, panel.title, 13, kFont, kWhite);
    const int numbers = ramp_bottom + kTick + 12;
    for (float v : ticks(scale, width)) {
        const int x = int(std::lround(position(v, scale) * float(width - 1)));
        IBA::fill(picture, kWhite, OIIO::ROI(x, x + 1, ramp_bottom, ramp_bottom + kTick));
        const auto align = x < 12           ? IBA::TextAlignX::Left
                           : x > width - 12 ? IBA::TextAlignX::Right
                                            : IBA::TextAlignX::Center;
        IBA::render_text(picture, x, numbers, number(v), kFontSize, kFont, kWhite, align);
    }
    IBA::render_text(picture, 2, numbers + kLine, scale.describe(map), kFontSize, kFont,
                     kWhite);
    picture.geterror();  // a missing font is not a failure of the picture
    // The ramp's colours are meant for display as they are: sRGB, said so in the file.
    picture.specmod().attribute("oiio:ColorSpace", "sRGB");
    return picture;
}

}  // namespace

std::string CostScale::describe(const CostMap& map) const {
    return map.unit() + (log ? ", log scale" : ", linear") + ", 0 to " + number(top);
}

std::optional<bool> parse_cost_scale(std::string_view text) {
    if (text == "linear") return false;
    if (text == "log") return true;
    return std::nullopt;
}

int cost_png_height(const CostMap& map) {
    return kTitle + map.height + kBand;
}

int cost_mosaic_width(std::span<const CostPanel> panels) {
    int width = 0;
    for (const CostPanel& p : panels) width += p.map->width;
    return width + kPad * int(panels.empty() ? 0 : panels.size() - 1);
}

void write_cost_png(const CostPanel& panel, const CostScale& scale, const std::string& path) {
    OIIO::ImageBuf picture = panel_picture(panel, scale);
    save(picture, path, OIIO::TypeDesc::UINT8);
}

void write_cost_mosaic(std::span<const CostPanel> panels, const CostScale& scale,
                       const std::string& path) {
    if (panels.empty()) throw std::invalid_argument("a mosaic needs a panel");
    const int height = cost_png_height(*panels.front().map);
    OIIO::ImageBuf mosaic(
        OIIO::ImageSpec(cost_mosaic_width(panels), height, 3, OIIO::TypeDesc::FLOAT));
    int x = 0;
    for (const CostPanel& panel : panels) {
        if (cost_png_height(*panel.map) != height)
            throw std::invalid_argument("mosaic panels must share a height");
        IBA::paste(mosaic, x, 0, 0, 0, panel_picture(panel, scale));
        x += panel.map->width + kPad;
    }
    mosaic.specmod().attribute("oiio:ColorSpace", "sRGB");
    save(mosaic, path, OIIO::TypeDesc::UINT8);
}

void write_cost_exr(const CostMap& map, const std::string& path) {
    OIIO::ImageBuf buffer(OIIO::ImageSpec(map.width, map.height, 1, OIIO::TypeDesc::FLOAT));
    buffer.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, map.value.data());
    buffer.specmod().channelnames = {"Y"};
    buffer.specmod().attribute("ImageDescription", "sphereflake cost: " + map.unit());
    save(buffer, path, OIIO::TypeDesc::FLOAT);
}

}  // namespace sphereflake
