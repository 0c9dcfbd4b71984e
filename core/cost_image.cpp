#include "core/cost_image.h"

#include <vector>

#include "core/image_codec.h"

namespace sphereflake {
namespace {

constexpr int kPad = 8;  // between mosaic panels

CostPicture picture(const CostPanel& panel, const CostScale& scale) {
    const CostMap& map = *panel.map;
    return {map.width, map.height,  map.value.data(),   scale.top,
            scale.log, panel.title, scale.describe(map)};
}

}  // namespace

std::string CostScale::describe(const CostMap& map) const {
    return map.unit() + (log ? ", log scale" : ", linear") + ", 0 to " + short_number(top);
}

std::optional<bool> parse_cost_scale(std::string_view text) {
    if (text == "linear") return false;
    if (text == "log") return true;
    return std::nullopt;
}

int cost_png_height(const CostMap& map) {
    return CostPanelBands::height(map.height);
}

int cost_mosaic_width(std::span<const CostPanel> panels) {
    int width = 0;
    for (const CostPanel& p : panels) width += p.map->width;
    return width + kPad * int(panels.empty() ? 0 : panels.size() - 1);
}

void write_cost_png(const CostPanel& panel, const CostScale& scale, const std::string& path) {
    const CostPicture one = picture(panel, scale);
    image_codec().write_cost_png(std::span(&one, 1), kPad, path);
}

void write_cost_mosaic(std::span<const CostPanel> panels, const CostScale& scale,
                       const std::string& path) {
    std::vector<CostPicture> pictures;
    for (const CostPanel& panel : panels) pictures.push_back(picture(panel, scale));
    image_codec().write_cost_png(pictures, kPad, path);
}

void write_cost_exr(const CostMap& map, const std::string& path) {
    image_codec().write_cost_exr({map.width, map.height, map.value.data(), 0, false, "", ""},
                                 map.unit(), path);
}

}  // namespace sphereflake
