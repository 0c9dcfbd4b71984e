#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <OpenImageIO/imagebufalgo.h>

#include "core/image_module/oiio_module.h"

namespace sphereflake::oiio {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

constexpr int kTitle = CostPanelBands::kTitle;
constexpr int kRamp = CostPanelBands::kRamp;
constexpr int kTick = CostPanelBands::kTick;
constexpr int kLine = CostPanelBands::kLine;
constexpr float kFontSize = 12;
constexpr const char* kFont = "DejaVuSans";  // .ci/bootstrap installs it
const float kWhite[3] = {1, 1, 1};
const float kBlack[3] = {0, 0, 0};

/// Where `v` lies on the panel's scale, 0 to 1.
float position(float v, const CostPicture& p) {
    const float top = p.top > 0 ? p.top : 1.0f;
    const float at = p.log ? std::log1p(std::max(v, 0.0f)) / std::log1p(top) : v / top;
    return std::clamp(at, 0.0f, 1.0f);
}

/// Round values to mark: linear, steps of 1, 2 or 5 times a power of ten, about one per 64
/// pixels; log, 0 and the powers of ten, those too close to the last dropped.
std::vector<float> ticks(const CostPicture& p) {
    std::vector<float> marks{0.0f};
    if (!(p.top > 0)) return marks;
    if (p.log) {
        for (float v = 1; v <= p.top; v *= 10)
            if ((position(v, p) - position(marks.back(), p)) * float(p.width) >= 28)
                marks.push_back(v);
        return marks;
    }
    const double wanted = double(p.top) / std::clamp(p.width / 64, 1, 4);
    const double decade = std::pow(10.0, std::floor(std::log10(wanted)));
    double step = decade * 10;
    for (double m : {1.0, 2.0, 5.0})
        if (decade * m >= wanted) {
            step = decade * m;
            break;
        }
    for (double v = step; v <= double(p.top) * (1 + 1e-6); v += step) marks.push_back(float(v));
    return marks;
}

/// One panel: title, false colour, ramp with its ticks and numbers, the legend line.
OIIO::ImageBuf panel_picture(const CostPicture& p, int height) {
    const int width = p.width;
    const int ramp_top = kTitle + p.height + CostPanelBands::kGap,
              ramp_bottom = ramp_top + kRamp;
    OIIO::ImageBuf scaled(OIIO::ImageSpec(width, height, 1, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < width; ++x) {
            const float shown =
                position(p.values[std::size_t(y) * std::size_t(width) + std::size_t(x)], p);
            scaled.setpixel(x, kTitle + y, &shown);
        }
    for (int y = ramp_top; y < ramp_bottom; ++y)
        for (int x = 0; x < width; ++x) {
            const float ramp = width > 1 ? float(x) / float(width - 1) : 1.0f;
            scaled.setpixel(x, y, &ramp);
        }
    OIIO::ImageBuf picture = IBA::color_map(scaled, 0, "inferno");
    IBA::fill(picture, kBlack, OIIO::ROI(0, width, 0, kTitle));
    IBA::fill(picture, kBlack, OIIO::ROI(0, width, kTitle + p.height, ramp_top));
    IBA::fill(picture, kBlack, OIIO::ROI(0, width, ramp_bottom, height));
    // Labels are best effort: they need a font OpenImageIO can find; without one the
    // picture and its ticks are still right, only unlabelled.
    IBA::render_text(picture, 3, 15, p.title, 13, kFont, kWhite);
    const int numbers = ramp_bottom + kTick + 12;
    for (float v : ticks(p)) {
        const int x = int(std::lround(position(v, p) * float(width - 1)));
        IBA::fill(picture, kWhite, OIIO::ROI(x, x + 1, ramp_bottom, ramp_bottom + kTick));
        const auto align = x < 12           ? IBA::TextAlignX::Left
                           : x > width - 12 ? IBA::TextAlignX::Right
                                            : IBA::TextAlignX::Center;
        IBA::render_text(picture, x, numbers, short_number(v), kFontSize, kFont, kWhite, align);
    }
    IBA::render_text(picture, 2, numbers + kLine, p.legend, kFontSize, kFont, kWhite);
    picture.geterror();  // a missing font is not a failure of the picture
    return picture;
}

}  // namespace

void write_cost_png(std::span<const CostPicture> panels, int pad,
                    const std::string& temporary) {
    if (panels.empty()) throw std::invalid_argument("a cost picture needs a panel");
    int width = pad * int(panels.size() - 1);
    for (const CostPicture& p : panels) width += p.width;
    const int height = CostPanelBands::height(panels.front().height);
    OIIO::ImageBuf picture(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
    int x = 0;
    for (const CostPicture& p : panels) {
        if (p.height != panels.front().height)
            throw std::invalid_argument("the panels of a cost picture must share a height");
        IBA::paste(picture, x, 0, 0, 0, panel_picture(p, height));
        x += p.width + pad;
    }
    // The ramp's colours are meant for display as they are: sRGB, said so in the file.
    picture.specmod().attribute("oiio:ColorSpace", "sRGB");
    save(picture, temporary, OIIO::TypeDesc::UINT8, "png");
}

void write_cost_exr(const CostPicture& p, const std::string& unit,
                    const std::string& temporary) {
    OIIO::ImageBuf buffer(OIIO::ImageSpec(p.width, p.height, 1, OIIO::TypeDesc::FLOAT));
    buffer.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, p.values);
    buffer.specmod().channelnames = {"Y"};
    buffer.specmod().attribute("ImageDescription", "sphereflake cost: " + unit);
    save(buffer, temporary, OIIO::TypeDesc::FLOAT, "openexr");
}

}  // namespace sphereflake::oiio
