#include "core/cost_image.h"

#include <algorithm>
#include <cstdio>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "core/image_io.h"

namespace sphereflake {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

constexpr int kBand = 40;  // pixels below the picture: the ramp, then its labels

OIIO::ImageBuf values_buffer(const CostMap& map) {
    OIIO::ImageBuf buffer(OIIO::ImageSpec(map.width, map.height, 1, OIIO::TypeDesc::FLOAT));
    buffer.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, map.value.data());
    return buffer;
}

void save(OIIO::ImageBuf& buffer, const std::string& path, OIIO::TypeDesc type) {
    if (!buffer.write(path, type))
        throw ImageFileError("cannot write '" + path + "': " + buffer.geterror());
}

std::string number(float v) {
    char text[32];
    std::snprintf(text, sizeof text, v >= 100 ? "%.0f" : "%.3g", double(v));
    return text;
}

}  // namespace

int cost_png_height(const CostMap& map) {
    return map.height + kBand;
}

void write_cost_png(const CostMap& map, float scale_max, const std::string& path) {
    const float scale = scale_max > 0 ? scale_max : 1.0f;
    // Values scaled to [0, 1] above a ramp of the same range, then coloured together.
    const int width = map.width, height = cost_png_height(map);
    OIIO::ImageBuf scaled(OIIO::ImageSpec(width, height, 1, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x) {
            const float v = map.value[std::size_t(y) * std::size_t(map.width) + std::size_t(x)];
            const float shown = std::min(v / scale, 1.0f);
            scaled.setpixel(x, y, &shown);
        }
    for (int y = map.height + 4; y < map.height + 16; ++y)
        for (int x = 0; x < width; ++x) {
            const float ramp = float(x) / float(width - 1);
            scaled.setpixel(x, y, &ramp);
        }
    OIIO::ImageBuf coloured = IBA::color_map(scaled, 0, "inferno");
    // Labels: best effort, since they need a font OpenImageIO can find (DejaVu, which
    // .ci/bootstrap installs); without one the picture is still right, only unlabelled.
    const float white[3] = {1, 1, 1};
    const int baseline = height - 6;
    IBA::render_text(coloured, 2, baseline, "0", 13, "DejaVuSans", white);
    IBA::render_text(coloured, width - 2, baseline, number(scale) + " " + map.unit(), 13,
                     "DejaVuSans", white, IBA::TextAlignX::Right);
    coloured.geterror();  // a missing font is not a failure of the picture
    save(coloured, path, OIIO::TypeDesc::UINT8);
}

void write_cost_exr(const CostMap& map, const std::string& path) {
    OIIO::ImageBuf buffer = values_buffer(map);
    buffer.specmod().channelnames = {"Y"};
    buffer.specmod().attribute("ImageDescription", "sphereflake cost: " + map.unit());
    save(buffer, path, OIIO::TypeDesc::FLOAT);
}

}  // namespace sphereflake
