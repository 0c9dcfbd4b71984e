#include "core/image.h"

#include <algorithm>
#include <cmath>

namespace sphereflake {

std::uint8_t Image::to_8bit(double mean) {
    if (std::isnan(mean)) return 0;  // a cast of NaN is undefined; comparisons flag it
    return static_cast<std::uint8_t>(std::clamp(std::floor(256.0 * mean), 0.0, 255.0));
}

std::vector<std::uint8_t> Image::pixels_8bit() const {
    std::vector<std::uint8_t> out(mean.size());
    std::transform(mean.begin(), mean.end(), out.begin(), to_8bit);
    return out;
}

std::vector<float> Image::pixels_float() const {
    return {mean.begin(), mean.end()};
}

}  // namespace sphereflake
