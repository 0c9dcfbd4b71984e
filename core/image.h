#pragma once
// A rendered picture: the linear mean of each pixel's samples, in double so that the 8-bit
// value floor(256 * mean) is the one the 2005 program computed.

#include <cstdint>
#include <vector>

namespace sphereflake {

struct Image {
    int width = 0;
    int height = 0;
    int channels = 1;          ///< 1: grey (the 2005 scene); 3: RGB (balls)
    std::vector<double> mean;  ///< row-major, first row at the top, channels interleaved

    Image() = default;
    Image(int w, int h, int c = 1)
        : width(w), height(h), channels(c), mean(static_cast<std::size_t>(w) * h * c, 0.0) {}

    /// floor(256 * mean) clamped to [0, 255]: linear, no gamma, as in 2005 (NaN: 0).
    static std::uint8_t to_8bit(double mean);
    std::vector<std::uint8_t> pixels_8bit() const;
    std::vector<float> pixels_float() const;
};

}  // namespace sphereflake
